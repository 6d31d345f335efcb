//! The Explanation Synthesizer's errors.

use candor_commonsense::CommonsenseError;
use candor_dialogue::DialogueError;
use candor_kb::KbError;

/// Everything that can go wrong in explaining.
#[derive(Debug, thiserror::Error)]
pub enum ExplainError {
    /// The knowledge base failed: a rule file that does not parse, a query it rejects.
    #[error(transparent)]
    Kb(#[from] KbError),
    /// The commonsense index could not be read.
    #[error(transparent)]
    Commonsense(#[from] CommonsenseError),
    /// candor-dialogue could not put an explanation in words.
    #[error(transparent)]
    Dialogue(#[from] DialogueError),
    /// A fact of the explanation rules has the wrong shape.
    #[error("{origin}: explanation setting {fact}: {why}")]
    BadSetting {
        /// The rules file.
        origin: String,
        /// The offending fact, printed.
        fact: String,
        /// What is wrong with it.
        why: String,
    },
    /// The explanation rules lack a setting or sentence the explainer needs.
    #[error("{origin}: the explanation rules have no {what}")]
    Missing {
        /// The rules file.
        origin: String,
        /// What was looked for, such as `sentence whyNot`.
        what: String,
    },
    /// A term of the plan context has the wrong shape.
    #[error("plan context: {term}: {why}")]
    BadPlan {
        /// The term, printed.
        term: String,
        /// What is wrong with it.
        why: String,
    },
    /// A query that is not a goal the explainer can take.
    #[error("query {query}: {why}")]
    BadQuery {
        /// The query, printed.
        query: String,
        /// What is wrong with it.
        why: String,
    },
    /// The explainer produced no answer at all for the query.
    #[error("no answer for {query}")]
    NoAnswer {
        /// The query.
        query: candor_kb::Term,
    },
}
