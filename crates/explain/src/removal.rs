//! "Why?" after a hint to take a pill out. The person's bare "Why?" is read
//! as where the medication goes on that day; when the hint was a removal,
//! the knowledge's `conclusionFor` rules for the plan's step give the
//! question the hint answers, `(removal MED DAY SLOT)`: why that pill comes
//! out (an extra pill, a dose too many, a dose the person's preference moved).

use std::sync::Arc;

use candor_kb::{Context, Term};

use crate::aggregate::constants;
use crate::error::ExplainError;
use crate::explainer::{conclusion_of, Explainer};
use crate::plan::PlanContext;
use crate::session::case_under;

impl Explainer {
    /// The question the plan's next step (the hint just given) comes to, by
    /// the knowledge's `conclusionFor` rules, when it is about everything
    /// `query` names.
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
        let asked = constants(query);
        Ok(conclusion_of(&case, &step)?.filter(|question| {
            let about = constants(question);
            question.is_ground() && asked.iter().all(|c| about.contains(c))
        }))
    }
}
