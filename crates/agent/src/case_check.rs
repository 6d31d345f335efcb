//! Checks a case file before any session starts, so that a mistake in it
//! is reported with its file, line and column instead of silently changing
//! the advice.
//!
//! The domain checks (which argument is a day, a slot, an activity class or
//! a clock time; which medications no rule can place; what each problem is
//! called and how bad it is) are rules of the knowledge folder's
//! `caseChecks` files (`knowledge/pill-sorting/case-checks.krf`). This
//! module is the machinery: it runs those rules over the case, reads clock
//! times as candor-kb's `clockHour` does, checks every predicate the case
//! uses against those the knowledge folder's files use, suggests the
//! nearest right name, and finds the fact each problem is about.

use std::collections::BTreeSet;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use candor_kb::builtin::clock_hour;
use candor_kb::{
    read_terms, Context, KbError, KnowledgeDir, Limits, Location, QueryOptions, Spanned, Symbol,
    Term,
};

use crate::error::AgentError;
use crate::mind::{load_domain, Mind};

/// The manifest role of the files with the case checks.
pub const CASE_CHECKS_ROLE: &str = "caseChecks";

/// The manifest role of the lexicon's files.
const LEXICON_ROLE: &str = "lexicon";
/// The lexicon file the task's domain context already holds.
const VOCABULARY_IN_DOMAIN: &str = "vocabulary.krf";

/// The problem kind the machinery itself reports for a misspelt predicate.
const UNKNOWN_PREDICATE: &str = "unknownPredicate";
/// The problem kind for a clock time `clockHour` cannot read.
const BAD_CLOCK_TIME: &str = "badClockTime";

/// How bad a problem is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// The case would give wrong advice: no session starts.
    Error,
    /// Worth knowing; the session goes on.
    Warning,
}

/// One problem in a case file, at the fact it is about.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CaseProblem {
    /// The case file.
    pub file: String,
    /// The line of the fact, counting from 1.
    pub line: usize,
    /// The column of the fact, counting from 1.
    pub col: usize,
    /// The problem's kind, as the knowledge names it (`unknownDay`, ...).
    pub kind: String,
    /// What is wrong, in words.
    pub message: String,
}

impl fmt::Display for CaseProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}",
            self.file, self.line, self.col, self.message
        )
    }
}

/// Everything the check found in one case file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CaseReport {
    /// Problems that stop a session.
    pub errors: Vec<CaseProblem>,
    /// Problems that are printed while the session goes on.
    pub warnings: Vec<CaseProblem>,
}

impl CaseReport {
    /// Whether the case has no errors.
    pub fn is_ok(&self) -> bool {
        self.errors.is_empty()
    }

    /// The report, or [`AgentError::Case`] with it when it has errors: what
    /// `Session::open` returns so that no session starts on a wrong case.
    pub fn into_result(self) -> Result<CaseReport, AgentError> {
        if self.is_ok() {
            Ok(self)
        } else {
            Err(AgentError::Case(self))
        }
    }

    /// Each problem as a line, errors first: `FILE:LINE:COL: error: MESSAGE`.
    pub fn lines(&self) -> Vec<String> {
        let errors = self
            .errors
            .iter()
            .map(|p| format!("{}:{}:{}: error: {}", p.file, p.line, p.col, p.message));
        let warnings = self
            .warnings
            .iter()
            .map(|p| format!("{}:{}:{}: warning: {}", p.file, p.line, p.col, p.message));
        errors.chain(warnings).collect()
    }
}

impl fmt::Display for CaseReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.lines().join("\n"))
    }
}

/// Checks the case file `path` against the mind's knowledge folder.
///
/// Fails only when the case or the knowledge cannot be read at all (a
/// parse error, already with its file:line:col); every mistake in a case
/// that reads is a problem in the report.
pub fn check_case(mind: &Mind, path: &Path) -> Result<CaseReport, AgentError> {
    check_case_with(mind, path, &Limits::default())
}

/// [`check_case`] with the checks' queries under `limits`.
pub fn check_case_with(
    mind: &Mind,
    path: &Path,
    limits: &Limits,
) -> Result<CaseReport, AgentError> {
    check_case_over(&mind.domain, mind.knowledge_dir(), path, limits)
}

/// [`check_case`] without a loaded [`Mind`]: reads the task's knowledge of
/// `knowledge_dir` itself, which is much faster than loading a whole mind
/// (for `candor check` and `candor plan`).
pub fn check_case_in(knowledge_dir: &Path, path: &Path) -> Result<CaseReport, AgentError> {
    check_case_within(knowledge_dir, path, &Limits::default())
}

/// [`check_case_in`] with the checks' queries under `limits` (`candor plan`
/// gives its own, so that a case rule that grows for ever is stopped by the
/// limits the person asked for, naming the rule).
pub fn check_case_within(
    knowledge_dir: &Path,
    path: &Path,
    limits: &Limits,
) -> Result<CaseReport, AgentError> {
    let domain = Arc::new(load_domain(knowledge_dir)?);
    check_case_over(&domain, knowledge_dir, path, limits)
}

fn check_case_over(
    domain: &Arc<Context>,
    knowledge_dir: &Path,
    path: &Path,
    limits: &Limits,
) -> Result<CaseReport, AgentError> {
    let within = QueryOptions {
        limits: limits.clone(),
        ..QueryOptions::default()
    };
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| AgentError::Io {
        path: origin.clone(),
        source,
    })?;
    let case_terms = read_terms(&text, &origin).map_err(KbError::from)?;
    let folder = KnowledgeDir::open(knowledge_dir)?;

    let mut kb = Context::child(domain);
    kb.load_str(&text, &origin)?;
    // The lexicon says what each predicate's arguments are, which the
    // checks read (its argumentRoles name predicates a case may use).
    for file in folder.files(LEXICON_ROLE)? {
        if !file.ends_with(VOCABULARY_IN_DOMAIN) {
            kb.load_file(file)?;
        }
    }
    for file in folder.files(CASE_CHECKS_ROLE)? {
        kb.load_file(file)?;
    }
    // A clock time `clockHour` cannot read is an error in every rule that
    // reads it; once reported, its fact leaves the check's context so the
    // other checks still run.
    let mut report = CaseReport::default();
    let mut unreadable = Vec::new();
    {
        let checker = Checker {
            kb: &kb,
            case_terms: &case_terms,
            origin: &origin,
        };
        for answer in kb.query_with(&goal("caseClockTime", false), &within)? {
            let (Some(subject), Some(value)) = (answer.binding("subject"), answer.binding("value"))
            else {
                continue;
            };
            let readable = match value {
                Term::Str(text) => clock_hour(text).is_some(),
                _ => false,
            };
            if !readable {
                let message = checker.message(BAD_CLOCK_TIME, subject, value)?;
                let location = checker.locate(subject, value);
                checker.file(&mut report, BAD_CLOCK_TIME, &location, message)?;
                if let Some(fact) = checker.fact_holding(subject, value) {
                    unreadable.push(fact.clone());
                }
            }
        }
    }
    for fact in unreadable {
        kb.retract(&fact);
    }
    let checker = Checker {
        kb: &kb,
        case_terms: &case_terms,
        origin: &origin,
    };

    let mut known = known_predicates(&folder)?;
    for answer in kb.query_with(&Term::app("casePredicate", [Term::var("p")]), &within)? {
        if let Some(p) = answer.binding("p").and_then(Term::as_sym) {
            known.insert(p);
        }
    }
    for (location, name) in unknown_predicates(&case_terms, &known) {
        let message = checker.message(UNKNOWN_PREDICATE, &Term::Sym(name), &Term::Sym(name))?;
        let suggestion = suggest(name.as_str(), known.iter().map(|s| s.as_str()));
        checker.file(
            &mut report,
            UNKNOWN_PREDICATE,
            &location,
            with_suggestion(message, suggestion),
        )?;
    }
    let mut seen = BTreeSet::new();
    for answer in kb.query_with(&goal("caseProblem", true), &within)? {
        let (Some(kind), Some(subject), Some(value)) = (
            answer.binding("kind").and_then(Term::as_sym),
            answer.binding("subject"),
            answer.binding("value"),
        ) else {
            continue;
        };
        if !seen.insert((kind, subject.clone(), value.clone())) {
            continue;
        }
        let message = checker.message(kind.as_str(), subject, value)?;
        let alternatives = checker.alternatives(kind.as_str())?;
        let suggestion = value
            .as_sym()
            .and_then(|v| suggest(v.as_str(), alternatives.iter().map(|s| s.as_str())));
        let location = checker.locate(subject, value);
        checker.file(
            &mut report,
            kind.as_str(),
            &location,
            with_suggestion(message, suggestion),
        )?;
    }
    Ok(report)
}

/// The goal `(PREDICATE ?subject ?value)`, or `(PREDICATE ?kind ?subject ?value)`
/// when `with_kind`.
fn goal(predicate: &str, with_kind: bool) -> Term {
    let kind = with_kind.then(|| Term::var("kind"));
    Term::app(
        predicate,
        kind.into_iter()
            .chain([Term::var("subject"), Term::var("value")]),
    )
}

/// The case, the knowledge with the checks, and where things are.
struct Checker<'a> {
    kb: &'a Context,
    case_terms: &'a [Spanned],
    origin: &'a str,
}

impl Checker<'_> {
    /// The knowledge's message for `kind`, with the subject and value filled in.
    fn message(&self, kind: &str, subject: &Term, value: &Term) -> Result<String, AgentError> {
        let query = Term::app("caseProblemSays", [Term::sym(kind), Term::var("text")]);
        let template = self
            .kb
            .first_answer(&query)?
            .and_then(|a| match a.binding("text") {
                Some(Term::Str(text)) => Some(text.to_string()),
                _ => None,
            })
            .ok_or_else(|| AgentError::Missing {
                what: format!("(caseProblemSays {kind} \"…\") in the case checks"),
            })?;
        Ok(template
            .replace("{subject}", &shown(subject))
            .replace("{value}", &shown(value)))
    }

    /// Whether the knowledge calls `kind` an error or a warning.
    fn severity(&self, kind: &str) -> Result<Severity, AgentError> {
        let query = Term::app(
            "caseProblemSeverity",
            [Term::sym(kind), Term::var("severity")],
        );
        let severity = self
            .kb
            .first_answer(&query)?
            .and_then(|a| a.binding("severity").and_then(Term::as_sym));
        match severity.as_ref().map(|s| s.as_str()) {
            Some("error") => Ok(Severity::Error),
            Some("warning") => Ok(Severity::Warning),
            _ => Err(AgentError::Missing {
                what: format!("(caseProblemSeverity {kind} error|warning) in the case checks"),
            }),
        }
    }

    /// The right values the knowledge lists for `kind`.
    fn alternatives(&self, kind: &str) -> Result<Vec<Symbol>, AgentError> {
        let query = Term::app("caseProblemAlternative", [Term::sym(kind), Term::var("x")]);
        let mut found: Vec<Symbol> = Vec::new();
        for answer in self.kb.query(&query)? {
            if let Some(x) = answer.binding("x").and_then(Term::as_sym) {
                if !found.contains(&x) {
                    found.push(x);
                }
            }
        }
        Ok(found)
    }

    /// The first case fact that holds both `subject` and `value`, else one
    /// that holds `value`, else one that holds `subject`, else the file's start.
    fn locate(&self, subject: &Term, value: &Term) -> Location {
        let found = self
            .spanned_holding(subject, value)
            .or_else(|| self.case_terms.iter().find(|s| contains(&s.term, value)))
            .or_else(|| self.case_terms.iter().find(|s| contains(&s.term, subject)));
        match found {
            Some(spanned) => spanned.location.clone(),
            None => Location {
                origin: self.origin.to_owned(),
                line: 1,
                column: 1,
            },
        }
    }

    /// The first case statement that holds both `subject` and `value`.
    fn spanned_holding(&self, subject: &Term, value: &Term) -> Option<&Spanned> {
        self.case_terms
            .iter()
            .find(|s| contains(&s.term, subject) && contains(&s.term, value))
    }

    /// The first case fact that holds both `subject` and `value`.
    fn fact_holding(&self, subject: &Term, value: &Term) -> Option<&Term> {
        self.spanned_holding(subject, value).map(|s| &s.term)
    }

    /// Files the problem under its severity.
    fn file(
        &self,
        report: &mut CaseReport,
        kind: &str,
        at: &Location,
        message: String,
    ) -> Result<(), AgentError> {
        let problem = CaseProblem {
            file: at.origin.clone(),
            line: at.line,
            col: at.column,
            kind: kind.to_owned(),
            message,
        };
        match self.severity(kind)? {
            Severity::Error => report.errors.push(problem),
            Severity::Warning => report.warnings.push(problem),
        }
        Ok(())
    }
}

/// A term as the message shows it: strings with their quotes.
fn shown(term: &Term) -> String {
    term.to_string()
}

/// Whether `part` occurs in `term`, at any depth.
fn contains(term: &Term, part: &Term) -> bool {
    term == part
        || term
            .items()
            .is_some_and(|items| items.iter().any(|t| contains(t, part)))
}

fn with_suggestion(message: String, suggestion: Option<&str>) -> String {
    match suggestion {
        Some(name) => format!("{message} (did you mean {name}?)"),
        None => message,
    }
}

/// Every functor any file of the knowledge folder (and its manifest) uses,
/// at any depth: facts, rule heads and bodies, planner conditions.
fn known_predicates(folder: &KnowledgeDir) -> Result<BTreeSet<Symbol>, AgentError> {
    let mut files: Vec<PathBuf> = vec![folder.manifest()];
    for entry in folder.entries() {
        let file = folder.dir().join(&entry.file);
        if !files.contains(&file) {
            files.push(file);
        }
    }
    let mut known = BTreeSet::new();
    for file in files {
        let origin = file.display().to_string();
        let text = std::fs::read_to_string(&file).map_err(|source| AgentError::Io {
            path: origin.clone(),
            source,
        })?;
        for spanned in read_terms(&text, &origin).map_err(KbError::from)? {
            collect_functors(&spanned.term, &mut known);
        }
    }
    Ok(known)
}

fn collect_functors(term: &Term, into: &mut BTreeSet<Symbol>) {
    if let Some(functor) = term.functor() {
        into.insert(functor);
    }
    for item in term.items().unwrap_or(&[]) {
        collect_functors(item, into);
    }
}

/// The predicates the case uses that neither the knowledge nor the case's
/// own rules define, each at the statement it stands in.
fn unknown_predicates(case: &[Spanned], known: &BTreeSet<Symbol>) -> Vec<(Location, Symbol)> {
    let mut defined = known.clone();
    for spanned in case {
        if spanned.term.functor().is_some_and(|f| f.as_str() == "<-") {
            if let Some(head) = spanned.term.args().first().and_then(Term::functor) {
                defined.insert(head);
            }
        }
    }
    let mut unknown = Vec::new();
    for spanned in case {
        let mut used = BTreeSet::new();
        collect_functors(&spanned.term, &mut used);
        for name in used {
            if !defined.contains(&name) {
                unknown.push((spanned.location.clone(), name));
            }
        }
    }
    unknown
}

/// The candidate closest to `name`: one equal to it but for case, else one
/// it begins (`Tues` → `Tuesday`), else one at most two edits away.
fn suggest<'a>(name: &str, candidates: impl Iterator<Item = &'a str> + Clone) -> Option<&'a str> {
    let lower = name.to_lowercase();
    if let Some(same) = candidates
        .clone()
        .find(|c| c.to_lowercase() == lower && *c != name)
    {
        return Some(same);
    }
    if lower.len() >= 3 {
        if let Some(longer) = candidates
            .clone()
            .find(|c| c.to_lowercase().starts_with(&lower))
        {
            return Some(longer);
        }
    }
    candidates
        .map(|c| (edit_distance(&lower, &c.to_lowercase()), c))
        .filter(|(d, _)| *d <= 2)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Levenshtein distance in characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut previous = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let current = row[j + 1];
            row[j + 1] = (previous + usize::from(ca != *cb))
                .min(row[j] + 1)
                .min(current + 1);
            previous = current;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::{edit_distance, suggest};

    #[test]
    fn suggestions_prefer_case_then_prefix_then_few_edits() {
        let names = ["takenAt", "Tuesday", "Thursday", "onDay"];
        assert_eq!(suggest("takenat", names.iter().copied()), Some("takenAt"));
        assert_eq!(suggest("Tues", names.iter().copied()), Some("Tuesday"));
        assert_eq!(suggest("onDy", names.iter().copied()), Some("onDay"));
        assert_eq!(suggest("Levodopa", names.iter().copied()), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
