//! placeholder
mod aggregate;
mod chain;
mod contrast;
mod error;
mod explainer;
mod help;
mod json;
mod judge;
mod plan;
mod rules;
mod session;

pub use chain::{Line, LineKind, Score};
pub use contrast::WhyNotAnswer;
pub use error::ExplainError;
pub use explainer::{Explained, Explainer, Explanation, MissingPremise, Outcome};
pub use help::HelpAnswer;
pub use judge::Verdict;
pub use plan::{Alternative, HelpJustification, PlanContext};
pub use rules::{ExplanationRules, LookupBounds, BUNDLED_ORIGIN, BUNDLED_RULES};
