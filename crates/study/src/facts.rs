//! Reading the study's knowledge files into facts that keep where they
//! stand, so that a fact of the wrong shape is reported at file:line:col.

use std::path::Path;

use candor_kb::{read_knowledge, Statement, Term};

use crate::error::{io, StudyError};

/// One fact of a knowledge file with its place and source label.
#[derive(Clone, Debug)]
pub struct Fact {
    /// The fact.
    pub term: Term,
    /// Where it is, as file:line:col.
    pub location: String,
    /// The `(source ...)` in force where it stands.
    pub source: String,
}

impl Fact {
    /// The fact's predicate name.
    pub fn name(&self) -> &str {
        match self.term.functor() {
            Some(f) => f.as_str(),
            None => "",
        }
    }

    /// An error about this fact.
    pub fn bad(&self, message: impl Into<String>) -> StudyError {
        StudyError::BadFact {
            location: self.location.clone(),
            message: format!("{}: {}", self.term, message.into()),
        }
    }

    /// Argument `i` (from 0, after the predicate) as a symbol name.
    pub fn sym(&self, i: usize) -> Result<String, StudyError> {
        self.term
            .args()
            .get(i)
            .and_then(Term::as_sym)
            .map(|s| s.as_str().to_owned())
            .ok_or_else(|| self.bad(format!("argument {} should be a name", i + 1)))
    }

    /// Argument `i` as a number.
    pub fn num(&self, i: usize) -> Result<f64, StudyError> {
        self.term
            .args()
            .get(i)
            .and_then(Term::as_number)
            .ok_or_else(|| self.bad(format!("argument {} should be a number", i + 1)))
    }

    /// Argument `i` as a whole number, not negative.
    pub fn count(&self, i: usize) -> Result<usize, StudyError> {
        let n = self.num(i)?;
        if n < 0.0 || n.fract() != 0.0 {
            return Err(self.bad(format!("argument {} should be a whole number", i + 1)));
        }
        Ok(n as usize)
    }

    /// Argument `i` as a string.
    pub fn text(&self, i: usize) -> Result<String, StudyError> {
        match self.term.args().get(i) {
            Some(Term::Str(s)) => Ok(s.to_string()),
            _ => Err(self.bad(format!("argument {} should be a \"string\"", i + 1))),
        }
    }

    /// The argument count must be `n`.
    pub fn arity(&self, n: usize) -> Result<&Fact, StudyError> {
        if self.term.args().len() == n {
            Ok(self)
        } else {
            Err(self.bad(format!(
                "expected {n} arguments, found {}",
                self.term.args().len()
            )))
        }
    }
}

/// Reads every fact of a `.krf` file (rules are not expected in the study's files).
pub fn read_facts(path: &Path) -> Result<Vec<Fact>, StudyError> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    let origin = path.display().to_string();
    let items = read_knowledge(&text, &origin)?;
    let mut facts = Vec::new();
    for item in items {
        match item.statement {
            Statement::Fact(term) => facts.push(Fact {
                term,
                location: item.location.to_string(),
                source: item.source.as_str().to_owned(),
            }),
            Statement::Rule(_) => {
                return Err(StudyError::BadFact {
                    location: item.location.to_string(),
                    message: "the study's knowledge files hold facts, not rules".into(),
                })
            }
        }
    }
    Ok(facts)
}
