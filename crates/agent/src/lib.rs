//! candor-agent: the integrated robot mind. It owns the event protocol
//! (JSON lines of events in, actions out), the session state (knowledge
//! contexts for the domain, the case, the person's preferences and the
//! organizer; the need model's cues; the dialogue), and the user model on
//! disk (SQLite: people, preferences with provenance and history, the log of
//! every event and action, analogy cases and SAGE pools), which is also the
//! Preference Reasoner's `PreferenceStore`.
//!
//! It does not plan, choose hint levels, word hints or explain: it
//! composes the components that do, loaded once into a shared [`Mind`]: the
//! Hint Engine (candor-assist, which owns the planner's binding to the
//! knowledge base and the safety guard), candor-dialogue and the
//! Explanation Synthesizer (candor-explain).
//! Preferences are asked back with candor-dialogue's `confirm`; the agent's
//! other sentences (calendar confirmations, acknowledgements, clarifying
//! questions) are the `agentSays` templates of
//! `knowledge/pill-sorting/agent-speech.krf`; what a correction implies is
//! `feedback.krf`'s `correctionImplies` rules.
//!
//! ```no_run
//! use candor_agent::{Mind, Session, SessionConfig};
//! let mind = Mind::load("knowledge/pill-sorting")?;
//! let config = SessionConfig {
//!     case: "scenarios/paper/state8.krf".into(),
//!     db: None,
//!     person: "user".into(),
//! };
//! let mut session = Session::open(&mind, &config)?;
//! for action in session.handle_line(r#"{"t": 45, "event": "hesitated", "seconds": 8}"#, 1) {
//!     println!("{}", action.to_json_line());
//! }
//! # Ok::<(), candor_agent::AgentError>(())
//! ```

pub mod case_check;
pub mod cues;
mod error;
pub mod grid;
pub mod learning;
mod mind;
mod prefs_store;
pub mod protocol;
pub mod session;
pub mod speech;
pub mod store;

pub use case_check::{
    check_case, check_case_in, check_case_with, check_case_within, CaseProblem, CaseReport,
    Severity,
};
pub use error::AgentError;
pub use mind::Mind;
pub use protocol::{Action, Event, EventKind};
pub use session::{CurrentPlan, Remembered, Session, SessionConfig, Speaker};
