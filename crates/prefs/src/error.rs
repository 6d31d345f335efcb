//! The Preference Reasoner's errors.

use candor_analogy::AnalogyError;
use candor_kb::KbError;

/// Everything that can go wrong in reasoning about preferences.
#[derive(Debug, thiserror::Error)]
pub enum PrefsError {
    /// Knowledge could not be read, parsed or queried.
    #[error(transparent)]
    Kb(#[from] KbError),
    /// A term written in the reasoner's own code or data could not be read.
    #[error(transparent)]
    Parse(#[from] candor_kb::ParseError),
    /// A case or pool could not be built or read.
    #[error(transparent)]
    Analogy(#[from] AnalogyError),
    /// A knowledge fact the reasoner reads has the wrong shape, or is missing.
    #[error("preference knowledge: {what}")]
    Knowledge {
        /// What was wrong, naming the fact or predicate.
        what: String,
    },
    /// A term is not a preference the reasoner can handle.
    #[error("not a preference: {term}: {why}")]
    NotAPreference {
        /// The term, printed.
        term: String,
        /// Why.
        why: String,
    },
    /// A template could not be filled.
    #[error("cannot say {what}: {why}")]
    Speech {
        /// What was being said.
        what: String,
        /// Why it failed.
        why: String,
    },
    /// A stored case or record is damaged.
    #[error("stored {what}: {why}")]
    Stored {
        /// Which stored item.
        what: String,
        /// What is wrong with it.
        why: String,
    },
    /// The storage behind a [`crate::PreferenceStore`] failed.
    #[error("preference store: {0}")]
    Store(String),
}
