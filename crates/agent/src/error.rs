//! The agent's errors.

use candor_assist::AssistError;
use candor_commonsense::CommonsenseError;
use candor_dialogue::DialogueError;
use candor_explain::ExplainError;
use candor_kb::KbError;
use candor_prefs::PrefsError;

/// Everything that can go wrong in the agent.
#[derive(Debug, thiserror::Error)]
pub enum AgentError {
    /// Knowledge could not be read or reasoned over.
    #[error(transparent)]
    Kb(#[from] KbError),
    /// The lexicon could not be read, or something could not be said.
    #[error(transparent)]
    Dialogue(#[from] DialogueError),
    /// The Hint Engine (its models, the planner or the safety guard) failed.
    #[error(transparent)]
    Assist(#[from] AssistError),
    /// The Explanation Synthesizer failed.
    #[error(transparent)]
    Explain(#[from] ExplainError),
    /// The Preference Reasoner failed.
    #[error(transparent)]
    Prefs(#[from] PrefsError),
    /// The bundled commonsense could not be indexed.
    #[error(transparent)]
    Commonsense(#[from] CommonsenseError),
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
}
