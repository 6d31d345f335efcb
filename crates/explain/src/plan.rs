//! What the Hint Engine hands the explainer, as kb terms: the plan, the
//! alternative plans under other preferences, the preference that decided
//! the plan, and the justification of the help it gave.

use candor_kb::{Symbol, Term};

use crate::error::ExplainError;

/// The plan an explanation is about, and what decided it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanContext {
    /// `(planFor CASE (PREFERENCES…) (ACTIONS…))`, when there is a plan.
    pub plan: Option<Term>,
    /// The preference that decided the plan, such as
    /// `(prefers user (medicationBeforeActivityBy Levodopa 1))`.
    pub deciding: Option<Term>,
    /// The plans the planner made under other preferences.
    pub alternatives: Vec<Alternative>,
    /// Why the robot helped, when the Hint Engine says.
    pub help: Option<HelpJustification>,
}

/// A plan made under another value of the deciding preference.
#[derive(Clone, Debug, PartialEq)]
pub struct Alternative {
    /// `(alternativePlanFor CASE (PREFERENCES…) (ACTIONS…))`.
    pub plan: Term,
    /// The preference it was made under, such as
    /// `(prefers user (medicationBeforeActivityBy Levodopa 0))`.
    pub preference: Term,
}

/// The Hint Engine's reasons for helping: the need level and the cues that raised it.
#[derive(Clone, Debug, PartialEq)]
pub struct HelpJustification {
    /// The need, such as `(needLevel user 4)`.
    pub need: Term,
    /// The cues behind it, as candor-assist gives them: `(needCue user hesitated 2)`.
    pub cues: Vec<Term>,
    /// The level of the hint given, such as `directive`.
    pub hint_level: Option<Symbol>,
}

impl PlanContext {
    /// No plan: explanations rest on the kb alone.
    pub fn new() -> PlanContext {
        PlanContext::default()
    }

    /// The plan, checked to be `(planFor CASE (PREFERENCES…) (ACTIONS…))`.
    pub fn with_plan(mut self, plan: Term) -> Result<PlanContext, ExplainError> {
        plan_actions(&plan, "planFor")?;
        self.plan = Some(plan);
        Ok(self)
    }

    /// The deciding preference, checked to be `(prefers user …)`.
    pub fn with_deciding(mut self, preference: Term) -> Result<PlanContext, ExplainError> {
        check_preference(&preference)?;
        self.deciding = Some(preference);
        Ok(self)
    }

    /// Adds an alternative plan with the preference it was made under.
    pub fn with_alternative(
        mut self,
        plan: Term,
        preference: Term,
    ) -> Result<PlanContext, ExplainError> {
        plan_actions(&plan, "alternativePlanFor")?;
        check_preference(&preference)?;
        self.alternatives.push(Alternative { plan, preference });
        Ok(self)
    }

    /// The Hint Engine's justification.
    pub fn with_help(mut self, help: HelpJustification) -> PlanContext {
        self.help = Some(help);
        self
    }

    /// The plan's actions, such as `(removePill Levodopa 3 1)`.
    pub fn actions(&self) -> Vec<Term> {
        self.plan
            .as_ref()
            .and_then(|p| plan_actions(p, "planFor").ok())
            .map(<[Term]>::to_vec)
            .unwrap_or_default()
    }
}

impl Alternative {
    /// The alternative plan's actions.
    pub fn actions(&self) -> &[Term] {
        plan_actions(&self.plan, "alternativePlanFor").unwrap_or(&[])
    }
}

/// The actions of `(FUNCTOR CASE (PREFERENCES…) (ACTIONS…))`.
fn plan_actions<'t>(plan: &'t Term, functor: &str) -> Result<&'t [Term], ExplainError> {
    let bad = |why: &str| ExplainError::BadPlan {
        term: plan.to_string(),
        why: why.to_string(),
    };
    if plan.functor().map(Symbol::as_str) != Some(functor) {
        return Err(bad(&format!(
            "a plan is ({functor} CASE (PREFERENCES…) (ACTIONS…))"
        )));
    }
    match plan.args() {
        [_, preferences, actions] if preferences.items().is_some() => actions
            .items()
            .filter(|a| a.iter().all(|a| a.functor().is_some()))
            .ok_or_else(|| bad("its actions are a list of actions such as (addPill Levodopa 3 0)")),
        _ => Err(bad(&format!(
            "a plan is ({functor} CASE (PREFERENCES…) (ACTIONS…))"
        ))),
    }
}

fn check_preference(preference: &Term) -> Result<(), ExplainError> {
    match (preference.functor().map(Symbol::as_str), preference.args()) {
        (Some("prefers"), [_, what]) if what.functor().is_some() && preference.is_ground() => {
            Ok(())
        }
        _ => Err(ExplainError::BadPlan {
            term: preference.to_string(),
            why: "a preference is a ground (prefers WHO (WHAT …))".into(),
        }),
    }
}

/// True when two preferences are about the same thing for the same argument,
/// so one replaces the other: `(medicationBeforeActivityBy Levodopa 0)` and `… 1`.
pub(crate) fn same_choice(a: &Term, b: &Term) -> bool {
    let (Some(x), Some(y)) = (a.args().get(1), b.args().get(1)) else {
        return false;
    };
    a.functor() == b.functor()
        && a.args().first() == b.args().first()
        && x.functor() == y.functor()
        && x.args().len() == y.args().len()
        && (x.args().len() < 2 || x.args().first() == y.args().first())
}

#[cfg(test)]
mod tests {
    use super::*;
    use candor_kb::read_term;

    fn term(text: &str) -> Term {
        read_term(text, "<test>").unwrap()
    }

    #[test]
    fn the_papers_plan_is_taken() {
        let context = PlanContext::new()
            .with_plan(term("(planFor state8 ((preference beforeActivity 1)) ((removePill Levodopa 3 1) (addPill Levodopa 3 0) (addPill Levodopa 5 2)))"))
            .unwrap()
            .with_alternative(
                term("(alternativePlanFor state8 ((preference beforeActivity 0)) ((addPill Levodopa 5 3)))"),
                term("(prefers user (medicationBeforeActivityBy Levodopa 0))"),
            )
            .unwrap();
        assert_eq!(context.actions().len(), 3);
        assert_eq!(
            context.alternatives[0].actions()[0].to_string(),
            "(addPill Levodopa 5 3)"
        );
    }

    #[test]
    fn a_malformed_plan_is_refused_with_its_shape() {
        let err = PlanContext::new()
            .with_plan(term("(planFor state8)"))
            .unwrap_err();
        assert!(err.to_string().contains("(planFor CASE"), "{err}");
        let err = PlanContext::new()
            .with_deciding(term("(likes user tea)"))
            .unwrap_err();
        assert!(err.to_string().contains("prefers"), "{err}");
    }

    #[test]
    fn preferences_about_the_same_choice_replace_each_other() {
        let one = term("(prefers user (medicationBeforeActivityBy Levodopa 1))");
        let zero = term("(prefers user (medicationBeforeActivityBy Levodopa 0))");
        let order = term("(prefers user (sortOrder byMedication))");
        let by_day = term("(prefers user (sortOrder byDay))");
        assert!(same_choice(&one, &zero));
        assert!(!same_choice(&one, &order));
        assert!(same_choice(&order, &by_day));
    }
}
