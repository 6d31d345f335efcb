//! The analogy engine's errors. Each names what was wrong and where.

use candor_kb::{KbError, Location};

/// Everything that can go wrong while reading cases or matching them.
#[derive(Debug, thiserror::Error)]
pub enum AnalogyError {
    /// The text of a `.dgr` or `.vcb` file is not well-formed.
    #[error("{location}: {message}")]
    Syntax {
        /// Where the error is.
        location: Location,
        /// What is wrong.
        message: String,
    },
    /// An expression gives a predicate the wrong number of arguments.
    #[error("{location}: {predicate} takes {expected} argument(s) but {expression} gives {found}")]
    Arity {
        /// Where the expression is.
        location: Location,
        /// The predicate.
        predicate: String,
        /// How many arguments the vocabulary says it takes.
        expected: usize,
        /// How many it was given.
        found: usize,
        /// The offending expression.
        expression: String,
    },
    /// Expression names in a description refer to each other in a cycle.
    #[error("{location}: expression names form a cycle: {cycle}")]
    CyclicNames {
        /// Where the first expression of the cycle is defined.
        location: Location,
        /// The names around the cycle, `a -> b -> a`.
        cycle: String,
    },
    /// A term cannot be a fact of a case.
    #[error("{location}: not a case fact: {term}: {why}")]
    BadFact {
        /// Where the term is (its origin only when it did not come from a file).
        location: Location,
        /// The offending term.
        term: String,
        /// Why it cannot be used.
        why: String,
    },
    /// A file could not be read or written.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// Reading a `.krf` file failed.
    #[error(transparent)]
    Kb(#[from] KbError),
    /// A named parameter set that does not exist.
    #[error("unknown SME parameter set {0:?}; known sets are \"default\" and \"sme3b\"")]
    UnknownParameters(String),
    /// A SAGE pool file that does not describe a pool.
    #[error("{location}: bad pool file: {why}")]
    BadPool {
        /// Where the offending statement is.
        location: Location,
        /// What is wrong.
        why: String,
    },
}

/// A location naming only the origin of a text, for terms that did not come from a file.
pub(crate) fn origin_only(origin: &str) -> Location {
    Location {
        origin: origin.to_owned(),
        line: 0,
        column: 0,
    }
}
