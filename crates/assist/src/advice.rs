//! The domain model bound to the Hint Engine: plan, pick the first safe step
//! as the focus, and choose the help for it.

use std::sync::Arc;

use candor_htn::pill::{plan_with_alternatives, PillPlans};
use candor_htn::{Domain, Options};
use candor_kb::{Context, Term};

use crate::assistance::{AssistState, Assistance};
use crate::error::AssistError;
use crate::need::{Cues, Need};
use crate::safety::Violation;
use crate::HintEngine;

/// What the Hint Engine makes of one moment of the task.
#[derive(Clone, Debug)]
pub struct Advice {
    /// The plan under the person's preferences, and the alternative plans.
    pub plans: PillPlans,
    /// The plan step the help is about: the first one the guard accepts.
    pub focus: Option<Term>,
    /// How much help the person needs, and why.
    pub need: Need,
    /// The help to give now, if any.
    pub assistance: Option<Assistance>,
    /// Plan steps the safety guard refused, with what they would break.
    pub refused: Vec<(Term, Vec<Violation>)>,
}

impl HintEngine {
    /// The index of the first of `steps` that the safety guard accepts in
    /// `grid`, if any, and the steps before it that it refused, with what
    /// they would break. A hint is only ever about that first safe step.
    #[allow(clippy::type_complexity)]
    pub fn first_safe_step(
        &self,
        grid: &Arc<Context>,
        steps: &[Term],
    ) -> Result<(Option<usize>, Vec<(Term, Vec<Violation>)>), AssistError> {
        let mut refused = Vec::new();
        for (i, step) in steps.iter().enumerate() {
            match self.check_safe(grid, step) {
                Ok(()) => return Ok((Some(i), refused)),
                Err(AssistError::Unsafe { violations, .. }) => {
                    refused.push((step.clone(), violations))
                }
                Err(other) => return Err(other),
            }
        }
        Ok((None, refused))
    }

    /// Plans the rest of the task over `view` (domain knowledge, the case, the
    /// person's preferences and the grid) and chooses the help to give.
    pub fn advise(
        &self,
        domain: &Domain,
        view: &Arc<Context>,
        cues: &Cues,
        state: &AssistState,
        now: f64,
        options: &Options,
    ) -> Result<Advice, AssistError> {
        let plans = plan_with_alternatives(domain, view, options)?;
        let steps = plans.main.steps();
        let (safe_from, refused) = self.first_safe_step(view, &steps)?;
        let need = self.assess_need(cues)?;
        let rest = safe_from.map_or(&[][..], |i| &steps[i..]);
        let assistance = self.choose(&need, rest, state, now)?;
        Ok(Advice {
            focus: rest.first().cloned(),
            plans,
            need,
            assistance,
            refused,
        })
    }
}
