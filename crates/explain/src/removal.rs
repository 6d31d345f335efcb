//! "Why?" after a hint to take a pill out. The person's bare "Why?" is read
//! as where the medication goes on that day; when the hint was a removal,
//! the knowledge's `stepQuestion` rules turn it into the question the hint
//! answers, `(removal MED DAY SLOT)`: why that pill comes out (an extra pill,
//! a dose too many, a dose the person's preference moved).

use std::sync::Arc;

use candor_kb::{Context, Term};

use crate::error::ExplainError;
use crate::explainer::Explainer;
use crate::plan::PlanContext;
use crate::session::case_under;

impl Explainer {
    /// The question the plan's next step, the hint just given, makes of
    /// `query`, when the knowledge says it makes one.
    pub(crate) fn step_question(
        &self,
        view: &Arc<Context>,
        query: &Term,
        plan: &PlanContext,
    ) -> Result<Option<Term>, ExplainError> {
        let Some(step) = plan.actions().into_iter().next() else {
            return Ok(None);
        };
        let case = case_under(view, &self.rules, plan.deciding.as_ref())?;
        let goal = Term::app("stepQuestion", [step, query.clone(), Term::var("question")]);
        Ok(case
            .first_answer(&goal)?
            .and_then(|a| a.binding("question").cloned())
            .filter(Term::is_ground))
    }
}
