//! candor-explain: the Explanation Synthesizer.
mod aggregate;
mod chain;
mod error;
mod explainer;
mod plan;
mod rules;
mod session;

pub use chain::{Line, LineKind, Score};
pub use error::ExplainError;
pub use explainer::{Explained, Explainer, Explanation, MissingPremise, Outcome};
pub use plan::{Alternative, HelpJustification, PlanContext};
pub use rules::{ExplanationRules, LookupBounds, BUNDLED_ORIGIN, BUNDLED_RULES};
