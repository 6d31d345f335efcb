//! The agent's errors.

use candor_dialogue::DialogueError;
use candor_kb::KbError;

/// Everything that can go wrong in the agent.
#[derive(Debug, thiserror::Error)]
pub enum AgentError {
    /// Knowledge could not be read or reasoned over.
    #[error(transparent)]
    Kb(#[from] KbError),
    /// The lexicon could not be read, or something could not be said.
    #[error(transparent)]
    Dialogue(#[from] DialogueError),
    /// Another program holds the user database; nothing was written.
    #[error("user database {path} is locked by another program; nothing was written (close the other candor session and try again)")]
    Locked {
        /// The database file.
        path: String,
    },
    /// The user database file is damaged or not a database; it was left untouched.
    #[error("user database {path} is corrupt or not a candor database ({why}); it was left untouched (move it aside or pass --db with another path)")]
    Corrupt {
        /// The database file.
        path: String,
        /// What SQLite or the check found.
        why: String,
    },
    /// Any other database failure.
    #[error("user database {path}: {why}")]
    Database {
        /// The database file.
        path: String,
        /// What failed.
        why: String,
    },
    /// A file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The failure.
        source: std::io::Error,
    },
    /// The knowledge lacks something the agent needs, such as a template.
    #[error("the knowledge has no {what}")]
    Missing {
        /// What was looked for.
        what: String,
    },
    /// A component the session needs is not part of this build.
    #[error("{hook} not available: {why}")]
    Unavailable {
        /// Which: `planner`, `hint engine` or `explainer`.
        hook: &'static str,
        /// Why, such as the crate that has not landed.
        why: String,
    },
    /// A component failed on this input.
    #[error("{hook}: {why}")]
    Hook {
        /// Which component.
        hook: &'static str,
        /// What went wrong.
        why: String,
    },
}
