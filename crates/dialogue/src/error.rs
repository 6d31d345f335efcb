//! The dialogue layer's errors.

use candor_kb::KbError;

/// Everything that can go wrong in understanding or speaking.
#[derive(Debug, thiserror::Error)]
pub enum DialogueError {
    /// The lexicon or a context file could not be read or parsed.
    #[error(transparent)]
    Kb(#[from] KbError),
    /// A lexicon fact has the wrong shape.
    #[error("{origin}: lexicon fact {fact}: {why}")]
    BadLexicon {
        /// The file the lexicon came from.
        origin: String,
        /// The offending fact, printed.
        fact: String,
        /// What is wrong with it.
        why: String,
    },
    /// The lexicon lacks something a realization needs.
    #[error("the lexicon has no {what}")]
    Missing {
        /// What was looked for, such as `hintTemplate directive addPill`.
        what: String,
    },
    /// A term given to the realizer is not one it can speak.
    #[error("cannot say {term}: {why}")]
    Unspeakable {
        /// The term, printed.
        term: String,
        /// Why it cannot be said.
        why: String,
    },
    /// A dialogue context file has a fact of the wrong shape.
    #[error("{origin}: context fact {fact}: {why}")]
    BadContext {
        /// The file the context came from.
        origin: String,
        /// The offending fact, printed.
        fact: String,
        /// What is wrong with it.
        why: String,
    },
}
