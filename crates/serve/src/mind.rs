//! The one place the service calls the agent (candor-agent): opening a
//! session on a case for a person, handing it event lines, reading its
//! organizer. Everything here runs on a worker thread, never on the async
//! runtime's.

use std::path::{Path, PathBuf};

use std::sync::Arc;

use candor_agent::{Action, AgentError, Mind, Session, SessionConfig};
use serde::Serialize;

/// What every session of this service is opened with.
#[derive(Clone, Debug)]
pub struct MindConfig {
    /// The domain knowledge folder.
    pub knowledge_dir: PathBuf,
    /// The user database: a file or a `postgres://` URL.
    pub db: PathBuf,
}

/// One live session of the agent.
pub struct AgentSession {
    session: Session,
    /// Event lines handled so far, to number the next one.
    lines: usize,
}

/// One compartment's pills, for the organizer's state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Compartment {
    /// The day.
    pub day: String,
    /// The time of day.
    pub slot: String,
    /// The medication.
    pub med: String,
    /// How many of it are there.
    pub count: usize,
}

/// The agent's knowledge, loaded once and shared by every session.
#[derive(Clone)]
pub struct LoadedMind {
    mind: Arc<Mind>,
    db: PathBuf,
}

/// Loads the agent's knowledge for the sessions opened with `config`.
pub fn load(config: &MindConfig) -> Result<LoadedMind, AgentError> {
    Ok(LoadedMind {
        mind: Mind::load(&config.knowledge_dir)?,
        db: config.db.clone(),
    })
}

/// Opens the agent's session for `person` on the case file `case`.
pub fn open_session(
    mind: &LoadedMind,
    person: &str,
    case: &Path,
) -> Result<AgentSession, AgentError> {
    let session = Session::open(
        &mind.mind,
        &SessionConfig {
            case: case.to_path_buf(),
            db: Some(mind.db.clone()),
            person: person.to_owned(),
        },
    )?;
    Ok(AgentSession { session, lines: 0 })
}

impl AgentSession {
    /// The agent's session itself.
    pub fn session_mut(&mut self) -> &mut Session {
        &mut self.session
    }

    /// Handles one frame's text as an event line; the actions come back in order.
    pub fn handle_line(&mut self, text: &str) -> Vec<Action> {
        self.lines += 1;
        self.session.handle_line(text, self.lines)
    }

    /// The organizer as the robot sees it now.
    pub fn organizer(&self) -> Vec<Compartment> {
        let grid = self.session.grid();
        let mut out: Vec<Compartment> = Vec::new();
        for (med, day, slot) in grid.placements() {
            let (med, day, slot) = (med.to_string(), day.to_string(), slot.to_string());
            match out
                .iter_mut()
                .find(|c| c.med == med && c.day == day && c.slot == slot)
            {
                Some(c) => c.count += 1,
                None => out.push(Compartment {
                    day,
                    slot,
                    med,
                    count: 1,
                }),
            }
        }
        out
    }

    /// The organizer drawn as text.
    pub fn drawing(&self) -> String {
        self.session.draw_grid()
    }
}

/// What forgetting a preference took with it, as `candor prefs forget` prints it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Forgotten {
    /// The preference.
    pub preference: String,
    /// The person's cases that showed it.
    pub cases: Vec<String>,
    /// The person's preferences inferred from those cases.
    pub inferred: Vec<String>,
    /// Other people's preferences inferred from them, as (person, preference).
    pub inferred_for_others: Vec<(String, String)>,
    /// Facts withdrawn with them.
    pub withdrawn: Vec<String>,
    /// Withdrawn facts a plan rests on.
    pub replan: Vec<String>,
}

/// Why a preference could not be forgotten.
#[derive(Debug, thiserror::Error)]
pub enum ForgetError {
    /// The knowledge or the preference did not read.
    #[error(transparent)]
    Kb(#[from] candor_kb::KbError),
    /// The Preference Reasoner refused (for one, the person does not hold it).
    #[error(transparent)]
    Prefs(#[from] candor_prefs::PrefsError),
    /// The user database failed.
    #[error(transparent)]
    Store(#[from] AgentError),
}

/// Forgets `person`'s `preference` with the Preference Reasoner, as
/// `candor prefs forget` does: the cases that showed it and what was
/// inferred from them go with it.
pub fn forget_preference(
    config: &MindConfig,
    person: &str,
    preference: &str,
) -> Result<Forgotten, ForgetError> {
    use std::sync::Arc;
    let term =
        candor_kb::read_term(preference, "<preference>").map_err(candor_kb::KbError::from)?;
    let kb = Arc::new(
        candor_kb::KnowledgeDir::open(&config.knowledge_dir)?
            .context(&[candor_prefs::KNOWLEDGE_ROLE])?,
    );
    let week = Arc::new(candor_kb::Context::child(&kb));
    let knowledge = candor_prefs::PrefsKnowledge::from_context(kb)?;
    let store = candor_agent::store::UserStore::open_existing(&config.db)?;
    let mut reasoner = candor_prefs::Reasoner::new(knowledge, store);
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64());
    let gone = reasoner.forget(person, &term, &week, now)?;
    let text = |terms: &[candor_kb::Term]| terms.iter().map(ToString::to_string).collect();
    Ok(Forgotten {
        preference: term.to_string(),
        cases: gone.cases,
        inferred: text(&gone.inferred),
        inferred_for_others: gone
            .inferred_for_others
            .iter()
            .map(|(p, t)| (p.clone(), t.to_string()))
            .collect(),
        withdrawn: text(&gone.withdrawn),
        replan: text(&gone.replan),
    })
}
