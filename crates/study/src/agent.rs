//! The one place the study calls the agent: opening a person's week,
//! handing it events, and reading back what the study measures (the
//! preferences in force and whether an explanation's triples resolve).
//! When the agent's API changes, this module is what changes.

use std::ops::ControlFlow;
use std::path::Path;
use std::sync::Arc;

use candor_agent::{Action, AgentError, Event, Session, SessionConfig};
use candor_kb::{read_term, Pred, Symbol, Term};

/// The agent's knowledge, loaded once and shared by every session of the study.
pub struct Mind {
    mind: Arc<candor_agent::Mind>,
}

impl Mind {
    /// Loads the agent's domain folder (`knowledge/pill-sorting`).
    pub fn new(knowledge_dir: &Path) -> Result<Mind, AgentError> {
        Ok(Mind {
            mind: candor_agent::Mind::load(knowledge_dir)?,
        })
    }

    /// Opens a week's session on `case`, with the user model in `db`
    /// (none: nothing is kept).
    pub fn open(&self, case: &Path, db: Option<&Path>, person: &str) -> Result<Week, AgentError> {
        let config = SessionConfig {
            case: case.to_path_buf(),
            db: db.map(Path::to_path_buf),
            person: person.to_owned(),
        };
        Ok(Week {
            session: Session::open(&self.mind, &config)?,
        })
    }
}

/// One open week of one person.
pub struct Week {
    session: Session,
}

impl Week {
    /// What the robot does on `event`.
    pub fn handle(&mut self, event: &Event) -> Vec<Action> {
        self.session.handle(event)
    }

    /// The preferences the robot holds now, printed, with their source labels.
    pub fn preferences(&self) -> Vec<(String, String)> {
        let kb = self.session.kb();
        let user = Term::sym("user");
        let mut out = Vec::new();
        let pred = Pred {
            name: Symbol::new("prefers"),
            arity: 2,
        };
        let _ = kb.for_each_fact(pred, &[(0, &user)], &mut |_, fact| {
            let label = kb
                .supports(fact)
                .first()
                .map(|s| s.label().as_str().to_owned())
                .unwrap_or_default();
            out.push((fact.to_string(), label));
            ControlFlow::Continue(())
        });
        out.sort();
        out
    }

    /// Whether an explanation is faithful to the session: every triple
    /// holds in the session's knowledge or is grounded by the explanation's
    /// trace in a named source, and every fact the trace says came from the
    /// calendar or from perception does hold in the session.
    pub fn faithful(&self, triples: &[String], trace: &[(String, String)]) -> bool {
        let grounded = |t: &String| trace.iter().any(|(f, l)| f == t && !l.is_empty());
        triples.iter().all(|t| self.holds(t) || grounded(t))
            && trace
                .iter()
                .filter(|(_, l)| l == "calendar" || l == "Observed")
                .all(|(f, _)| self.holds(f))
    }

    /// Whether a printed fact holds in the session's knowledge (a fact of
    /// it, or one its rules derive).
    pub fn holds(&self, fact: &str) -> bool {
        match read_term(fact, "<triple>") {
            Ok(term) => self.session.kb().holds(&term).unwrap_or(false),
            Err(_) => false,
        }
    }
}
