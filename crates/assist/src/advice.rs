//! The domain model bound to the Hint Engine: plan the rest of the task,
//! pick the first step the safety guard accepts as the focus, and choose
//! the help for it. This is the one path from a state of the task to a
//! hint: the robot's session and every test of hint safety go through it.

use std::sync::Arc;

use candor_htn::pill::{plan_case, plan_with_alternatives, PillPlan, PillPlans};
use candor_kb::{Context, Term};

use crate::assistance::{AssistState, Assistance};
use crate::error::AssistError;
use crate::need::{Cues, Need};
use crate::safety::Violation;
use crate::HintEngine;

/// What the Hint Engine makes of one moment of the task.
#[derive(Clone, Debug)]
pub struct Advice {
    /// The plan step the help is about: the first one the guard accepts.
    pub focus: Option<Term>,
    /// How much help the person needs, and why.
    pub need: Need,
    /// The help to give now, if any; always about `focus`.
    pub assistance: Option<Assistance>,
    /// Plan steps the safety guard refused, with what they would break.
    pub refused: Vec<(Term, Vec<Violation>)>,
}

/// A refused step and what it would break.
pub type Refusal = (Term, Vec<Violation>);

impl HintEngine {
    /// The plan for the rest of the task in `view` (domain knowledge, the
    /// case, the person's preferences and the organizer).
    pub fn plan(&self, view: &Context) -> Result<PillPlan, AssistError> {
        Ok(plan_case(&self.htn, view, &self.plan_options)?)
    }

    /// The plan with the plans the other values of the deciding preference
    /// give, which explanations need and hints do not.
    pub fn plans(&self, view: &Arc<Context>) -> Result<PillPlans, AssistError> {
        Ok(plan_with_alternatives(&self.htn, view, &self.plan_options)?)
    }

    /// The index of the first of `steps` that the safety guard accepts in
    /// `grid`, if any, and the steps before it that it refused, with what
    /// they would break. A hint is only ever about that first safe step.
    pub fn first_safe_step(
        &self,
        grid: &Arc<Context>,
        steps: &[Term],
    ) -> Result<(Option<usize>, Vec<Refusal>), AssistError> {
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

    /// The help for the plan `steps` of the task in `view`, for the person
    /// showing `cues` at session time `now`. The focus is the first step the
    /// safety guard accepts; when no help is called for, no step is checked.
    pub fn advise(
        &self,
        view: &Arc<Context>,
        steps: &[Term],
        cues: &Cues,
        state: &AssistState,
        now: f64,
    ) -> Result<Advice, AssistError> {
        let need = self.assess_need(cues)?;
        if self.choose(&need, steps, state, now)?.is_none() {
            return Ok(Advice {
                focus: None,
                need,
                assistance: None,
                refused: Vec::new(),
            });
        }
        let (safe_from, refused) = self.first_safe_step(view, steps)?;
        let rest = safe_from.map_or(&[][..], |i| &steps[i..]);
        let assistance = self.choose(&need, rest, state, now)?;
        Ok(Advice {
            focus: rest.first().cloned(),
            need,
            assistance,
            refused,
        })
    }
}
