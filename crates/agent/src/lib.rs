//! candor-agent: the integrated robot mind. It owns the event protocol
//! (JSON lines of events in, actions out), the session state (knowledge
//! contexts for the domain, the case, the person's preferences and the
//! organizer; the need model's cues; the dialogue), and the user model on
//! disk (SQLite: people, preferences with provenance and history, the log of
//! every event and action, analogy cases and SAGE pools), which is also the
//! Preference Reasoner's `PreferenceStore`.
//!
//! It does not plan, choose hint levels, word hints or explain: it asks the
//! planner, the Hint Engine (candor-assist), candor-dialogue and the
//! Explanation Synthesizer through the [`hooks`] traits, and a component
//! missing from the build is reported as not available, never imitated.
//! Preferences are asked back with candor-dialogue's `confirm`; the agent's
//! other sentences (calendar confirmations, acknowledgements, clarifying
//! questions) are the `agentSays` templates of
//! `knowledge/pill-sorting/agent-speech.krf`; what a correction implies is
//! `feedback.krf`'s `correctionImplies` rules.
//!
//! ```no_run
//! use candor_agent::{Hooks, Session, SessionConfig};
//! let dir = std::path::Path::new("knowledge/pill-sorting");
//! let config = SessionConfig {
//!     knowledge_dir: dir.into(),
//!     case: "scenarios/paper/state8.krf".into(),
//!     db: None,
//!     person: "user".into(),
//! };
//! let mut session = Session::open(&config, Hooks::available(dir)?)?;
//! for action in session.handle_line(r#"{"t": 45, "event": "hesitated", "seconds": 8}"#, 1) {
//!     println!("{}", action.to_json_line());
//! }
//! # Ok::<(), candor_agent::AgentError>(())
//! ```

pub mod cues;
mod error;
pub mod grid;
pub mod hooks;
mod learning;
mod prefs_store;
pub mod protocol;
pub mod session;
pub mod speech;
pub mod store;

pub use error::AgentError;
pub use hooks::Hooks;
pub use protocol::{Action, Event, EventKind};
pub use session::{Session, SessionConfig, Speaker};
