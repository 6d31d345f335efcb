//! The Hint Engine's errors.

use candor_kb::{KbError, Term};

use crate::safety::Violation;

/// What can go wrong in the Hint Engine.
#[derive(Debug, thiserror::Error)]
pub enum AssistError {
    /// A model's knowledge could not be loaded or queried.
    #[error(transparent)]
    Kb(#[from] KbError),
    /// The planner failed, or found no plan within its limits.
    #[error(transparent)]
    Plan(#[from] candor_htn::HtnError),
    /// Knowledge text that does not read.
    #[error(transparent)]
    Parse(#[from] candor_kb::ParseError),
    /// A model's knowledge lacks something the engine needs.
    #[error("{file}: {what}")]
    Model {
        /// The knowledge file.
        file: String,
        /// What is missing or wrong.
        what: String,
    },
    /// A hint is not an action on the organizer.
    #[error(
        "{hint} is not an (addPill MED DAY SLOT) or (removePill MED DAY SLOT) with grid indexes"
    )]
    NotAnAction {
        /// The hint.
        hint: Term,
    },
    /// Following the hint would break a prescription constraint.
    #[error("{hint} would break a prescription: {}", .violations.iter().map(|v| v.to_string()).collect::<Vec<_>>().join("; "))]
    Unsafe {
        /// The hint.
        hint: Term,
        /// The constraints it would break.
        violations: Vec<Violation>,
    },
}
