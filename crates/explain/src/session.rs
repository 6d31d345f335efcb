//! The contexts one explanation reasons in: the case under the preference
//! in force (asked backward), and a forward-chained copy of it with the
//! commonsense facts, the explanation rules and their derivations.

use std::ops::ControlFlow;
use std::sync::Arc;

use candor_commonsense::Index;
use candor_kb::{Context, Pred, Source, Support, Symbol, Term, RULE_FIRED};
use rustc_hash::FxHashSet;

use crate::aggregate::{aggregate, Aggregation};
use crate::error::ExplainError;
use crate::plan::same_choice;
use crate::rules::ExplanationRules;

/// The contexts of one explanation.
pub(crate) struct Session {
    /// The case under the preference in force, with the explanation's
    /// backward rules: where pills are right, what a query concludes.
    pub case: Context,
    /// A copy of the case's facts with the commonsense facts and background,
    /// the forward rules, and all they derive.
    pub derived: Context,
    /// Every constant the case's facts mention.
    pub constants: FxHashSet<Term>,
    /// What step 1 found.
    pub aggregation: Aggregation,
}

impl Session {
    /// Steps 1 and 2 for `query` over `kb`, under `preference` when given
    /// (it replaces the case's preferences about the same choice).
    pub fn open(
        kb: &Arc<Context>,
        index: &Index,
        rules: &ExplanationRules,
        query: &Term,
        preference: Option<&Term>,
    ) -> Result<Session, ExplainError> {
        let case = case_under(kb, rules, preference)?;

        // The kb's own rules are asked backward only (some, such as the
        // slot-of-hour rule, compare numbers no forward step has bound), so
        // forward chaining runs over a copy of the facts alone.
        let mut derived = Context::new();
        let mut facts = Vec::new();
        let mut constants = FxHashSet::default();
        let mut failure = None;
        for pred in case.preds() {
            let _ = case.for_each_fact(pred, &[], &mut |at, fact| {
                let source = case
                    .fact(at)
                    .and_then(|(_, supports)| {
                        supports.iter().find_map(|s| match s {
                            Support::Given(source) => Some((**source).clone()),
                            Support::Derived(_) => None,
                        })
                    })
                    .unwrap_or_else(|| Source::labelled(RULE_FIRED));
                if let Err(e) = derived.assert(fact.clone(), source) {
                    failure = Some(e);
                    return ControlFlow::Break(());
                }
                collect_constants(fact, &mut constants);
                facts.push(fact.clone());
                ControlFlow::Continue(())
            });
            if let Some(e) = failure.take() {
                return Err(e.into());
            }
        }
        for (fact, source) in &rules.background {
            derived.assert(fact.clone(), source.clone())?;
        }
        let aggregation = aggregate(index, &rules.lookup, query, &facts)?;
        for fact in &aggregation.facts {
            derived.assert(fact.term.clone(), fact.source.clone())?;
        }
        for rule in &rules.forward {
            derived.add_rule(rule.clone());
        }
        derived.derive()?;
        Ok(Session {
            case,
            derived,
            constants,
            aggregation,
        })
    }

    /// The case, with the backward rules, seeing what forward chaining
    /// derived: for queries such as `(inSlot …)` whose proof needs both the
    /// explanation's derivations and the domain's backward-only rules. Only
    /// derived facts of predicates the case does not use are shown, so the
    /// domain's rules see the case's facts as they are (`(atTime appt "1pm")`,
    /// not `(atTime appt afternoon)`). They are labelled `Rule fired`; their
    /// chains come from `derived`.
    pub fn bridge(&self) -> Result<Context, ExplainError> {
        let case_preds = self.case.preds();
        let mut bridge = Context::child(&Arc::new(self.case.clone()));
        for (fact, _) in self.derived.derived_facts() {
            if Pred::of(&fact).is_some_and(|p| !case_preds.contains(&p)) {
                bridge.assert(fact, Source::labelled(RULE_FIRED))?;
            }
        }
        Ok(bridge)
    }

    /// True when the case or the commonsense index knows `constant`.
    pub fn knows(&self, constant: &Term) -> bool {
        self.constants.contains(constant) || self.aggregation.known.contains(constant)
    }
}

/// The case under `preference` when given, with the explanation's backward rules.
pub(crate) fn case_under(
    kb: &Arc<Context>,
    rules: &ExplanationRules,
    preference: Option<&Term>,
) -> Result<Context, ExplainError> {
    let mut case = Context::child(kb);
    if let Some(preference) = preference {
        prefer(&mut case, preference)?;
    }
    for rule in &rules.queries {
        case.add_rule(rule.clone());
    }
    Ok(case)
}

/// Makes `preference` the one in force: the case's preferences about the same
/// choice are hidden, and it is asserted as a given preference.
fn prefer(case: &mut Context, preference: &Term) -> Result<(), ExplainError> {
    for other in preferences_like(case, preference) {
        if other != *preference {
            case.retract(&other);
        }
    }
    if !case.contains(preference) {
        case.assert(
            preference.clone(),
            Source::labelled(candor_kb::source::GIVEN_PREFERENCE),
        )?;
    }
    Ok(())
}

/// The `(prefers …)` facts of `case` about the same choice as `preference`.
pub(crate) fn preferences_like(case: &Context, preference: &Term) -> Vec<Term> {
    let mut out = Vec::new();
    let Some(pred) = Pred::of(preference) else {
        return out;
    };
    let _ = case.for_each_fact(pred, &[], &mut |_, fact| {
        if same_choice(fact, preference) {
            out.push(fact.clone());
        }
        ControlFlow::Continue(())
    });
    out
}

fn collect_constants(term: &Term, out: &mut FxHashSet<Term>) {
    match term {
        Term::List(items) => {
            for item in items.iter() {
                collect_constants(item, out);
            }
        }
        Term::Sym(_) | Term::Str(_) => {
            out.insert(term.clone());
        }
        Term::Var(_) | Term::Int(_) | Term::Dec(_) => {}
    }
}

/// `term` with each variable of `bindings` replaced by its value.
pub(crate) fn substitute(term: &Term, bindings: &[(Symbol, Term)]) -> Term {
    match term {
        Term::Var(v) => bindings
            .iter()
            .find(|(name, _)| name == v)
            .map_or_else(|| term.clone(), |(_, value)| value.clone()),
        Term::List(items) if !term.is_ground() => {
            Term::List(items.iter().map(|i| substitute(i, bindings)).collect())
        }
        _ => term.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candor_kb::read_term;

    #[test]
    fn substitute_binds_nested_variables_only() {
        let query = read_term("(onDate ?med (at ?day ?other))", "<test>").unwrap();
        let bound = substitute(
            &query,
            &[
                (Symbol::new("med"), Term::sym("Levodopa")),
                (Symbol::new("day"), Term::sym("Friday")),
            ],
        );
        assert_eq!(bound.to_string(), "(onDate Levodopa (at Friday ?other))");
    }

    #[test]
    fn a_preference_replaces_the_case_preference_about_the_same_choice() {
        let mut kb = Context::new();
        kb.load_str(
            "(prefers user (medicationBeforeActivityBy Levodopa 1)) (prefers user (sortOrder byDay))",
            "<test>",
        )
        .unwrap();
        let kb = Arc::new(kb);
        let rules = ExplanationRules::bundled().unwrap();
        let zero = read_term(
            "(prefers user (medicationBeforeActivityBy Levodopa 0))",
            "<t>",
        )
        .unwrap();
        let case = case_under(&kb, &rules, Some(&zero)).unwrap();
        assert!(case.contains(&zero));
        let one = read_term(
            "(prefers user (medicationBeforeActivityBy Levodopa 1))",
            "<t>",
        )
        .unwrap();
        assert!(!case.contains(&one));
        assert!(case.contains(&read_term("(prefers user (sortOrder byDay))", "<t>").unwrap()));
    }
}
