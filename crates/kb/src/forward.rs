//! Forward chaining: semi-naive evaluation to a fixpoint, stratum by
//! stratum, recording every derived fact's rule and premises; and the
//! explanations built on them, `why` and `why_not`.

use std::sync::Arc;

use rustc_hash::{FxHashMap, FxHashSet};

use crate::compiled::CGoal;
use crate::context::Context;
use crate::error::KbError;
use crate::limits::{Budget, Limit, Limits, CHECK_EVERY};
use crate::proof::{Proof, Step};
use crate::prove::{describe_rule, fire_rule};
use crate::provenance::{Justification, Support};
use crate::rule::{Goal, Pred, Rule};
use crate::store::FactIndex;
use crate::symbol::Symbol;
use crate::term::Term;

/// What one run of forward chaining did.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DeriveReport {
    /// Rules left to backward chaining: their bodies need values that only a
    /// caller's query gives (such as `(slotOfHour ?hour ?slot)` comparing an
    /// unbound hour), each with why.
    pub backward_only: Vec<String>,
    /// Facts that became true.
    pub derived: usize,
    /// Evaluation rounds, over all strata.
    pub rounds: usize,
    /// Strata evaluated.
    pub strata: usize,
}

/// A fact with the reasons it holds, down to given facts.
#[derive(Clone, Debug)]
pub struct Justified {
    /// The fact.
    pub fact: Term,
    /// Its source label: a given source, or `Rule fired`.
    pub label: Symbol,
    /// The rule that concluded it, for a derived fact.
    pub rule: Option<Arc<Rule>>,
    /// The justifications of its premises.
    pub premises: Vec<Justified>,
    /// Negated premises that had no proof.
    pub absent: Vec<Term>,
}

impl Justified {
    /// Writes the tree indented, one fact a line.
    pub fn write_tree(&self, out: &mut impl std::fmt::Write, indent: usize) -> std::fmt::Result {
        let pad = "  ".repeat(indent);
        let rule = match self.rule.as_ref().and_then(|r| r.origin.as_deref()) {
            Some(origin) => format!(" by the rule at {origin}"),
            None => String::new(),
        };
        writeln!(out, "{pad}{}  [{}{rule}]", self.fact, self.label)?;
        for premise in &self.premises {
            premise.write_tree(out, indent + 1)?;
        }
        for term in &self.absent {
            writeln!(out, "{pad}  (not {term})  [no proof]")?;
        }
        Ok(())
    }
}

/// Why a goal does not hold: the first premise that fails, and the chain of
/// goals that led to it.
#[derive(Clone, Debug, PartialEq)]
pub struct WhyNot {
    /// The goal asked about.
    pub goal: Term,
    /// The deepest premise that has no proof, as bound when it was tried.
    pub failed: Term,
    /// The goals from `goal` down to `failed`, each one a premise of the one before.
    pub chain: Vec<Term>,
    /// What is missing, in words.
    pub reason: String,
}

impl Context {
    /// Runs every rule forward to a fixpoint, storing derived facts in this
    /// layer with their justifications, under the default [`Limits`].
    pub fn derive(&mut self) -> Result<DeriveReport, KbError> {
        self.derive_with(&Limits::default())
    }

    /// Runs every rule forward to a fixpoint under `limits`. A limit reached
    /// is [`KbError::LimitReached`] naming the rule of the current stratum
    /// that derived the most facts; the facts derived until then stay stored.
    pub fn derive_with(&mut self, limits: &Limits) -> Result<DeriveReport, KbError> {
        let mut budget = Budget::new(limits);
        let graph = self.rule_graph()?;
        let mut report = DeriveReport::default();
        let mut backward: Vec<&Arc<Rule>> = graph.backward.values().collect();
        backward.sort_by_key(|r| r.origin.clone());
        for rule in backward {
            let at = rule.origin.clone().unwrap_or_else(|| rule.head.to_string());
            report.backward_only.push(format!(
                "{at}: {} needs a caller's bindings, so it is proved backward when needed",
                rule.head
            ));
        }
        for stratum in &graph.strata {
            if stratum.is_empty() {
                continue;
            }
            report.strata += 1;
            let heads: FxHashSet<Pred> = stratum.iter().map(|r| r.pred()).collect();
            // Body positions that can see facts of this stratum's own predicates.
            let positions: Vec<Vec<usize>> = stratum
                .iter()
                .map(|rule| {
                    rule.compiled
                        .body
                        .iter()
                        .enumerate()
                        .filter(|(_, g)| matches!(g, CGoal::Atom(p, _) if heads.contains(p)))
                        .map(|(i, _)| i)
                        .collect()
                })
                .collect();
            let nested: Vec<bool> = stratum
                .iter()
                .map(|rule| {
                    let mut nested = false;
                    for goal in &rule.body {
                        if !matches!(goal, Goal::Atom(_)) {
                            goal.visit_atoms(false, &mut |t, _| {
                                nested |= Pred::of(t).is_some_and(|p| heads.contains(&p));
                            });
                        }
                    }
                    nested
                })
                .collect();
            let mut delta: Option<std::ops::Range<FactIndex>> = None;
            let mut skipped: FxHashSet<usize> = FxHashSet::default();
            // New facts per rule of the stratum, to name the one growing fastest.
            let mut grown = vec![0usize; stratum.len()];
            let growing = |grown: &[usize]| {
                grown
                    .iter()
                    .enumerate()
                    .filter(|(_, n)| **n > 0)
                    .max_by_key(|(i, n)| (**n, std::cmp::Reverse(*i)))
                    .map(|(i, _)| describe_rule(&stratum[i]))
            };
            let stop = |limit: Limit, grown: &[usize]| KbError::LimitReached {
                limit,
                task: "derive".into(),
                growing: growing(grown),
                goal: None,
            };
            loop {
                report.rounds += 1;
                // A round can be long with few steps (copying terms that grow
                // every round), so each round reads the clock.
                if let Err(limit) = budget.check() {
                    return Err(stop(limit, &grown));
                }
                let mut derived: Vec<(usize, Vec<(Term, Justification)>)> = Vec::new();
                for (i, rule) in stratum.iter().enumerate() {
                    if skipped.contains(&i) {
                        continue;
                    }
                    let mut fire = |window| fire_rule(self, &graph, rule, window, &mut budget);
                    let fired = match &delta {
                        None => fire(None),
                        Some(_) if nested[i] => fire(None),
                        Some(range) => positions[i]
                            .iter()
                            .map(|&position| fire(Some((position, range.clone()))))
                            .collect::<Result<Vec<_>, _>>()
                            .map(|all| all.into_iter().flatten().collect()),
                    };
                    match fired {
                        Ok(facts) => derived.push((i, facts)),
                        // Rules of this stratum that grew say more than the
                        // rules the interrupted solver happened to be applying.
                        Err(KbError::LimitReached {
                            limit,
                            growing: inner,
                            ..
                        }) => {
                            let mut error = stop(limit, &grown);
                            if let KbError::LimitReached { growing, .. } = &mut error {
                                if growing.is_none() {
                                    *growing = inner.or_else(|| Some(describe_rule(rule)));
                                }
                            }
                            return Err(error);
                        }
                        // A rule that cannot run without a caller's bindings is
                        // for backward chaining; forward chaining leaves it be.
                        Err(error @ (KbError::Unbound { .. } | KbError::BadRule { .. })) => {
                            skipped.insert(i);
                            let at = rule.origin.clone().unwrap_or_else(|| rule.head.to_string());
                            report.backward_only.push(format!("{at}: {error}"));
                        }
                        Err(error) => return Err(error),
                    }
                }
                let start = self.store.len() as FactIndex;
                let mut new = 0;
                let mut revived = false;
                let mut added = 0u64;
                for (i, facts) in derived {
                    for (fact, justification) in facts {
                        match self.add_derived(fact, justification)? {
                            Added::New => new += 1,
                            Added::Revived => {
                                new += 1;
                                revived = true;
                            }
                            Added::Known => continue,
                        }
                        grown[i] += 1;
                        added += 1;
                        let checked = budget.add_facts(1).and_then(|()| {
                            if added.is_multiple_of(CHECK_EVERY) {
                                budget.check()
                            } else {
                                Ok(())
                            }
                        });
                        if let Err(limit) = checked {
                            return Err(stop(limit, &grown));
                        }
                    }
                }
                report.derived += new;
                if new == 0 {
                    break;
                }
                // A revived fact keeps its old index, outside the new range, so
                // the next round looks at everything.
                delta = (!revived).then(|| start..self.store.len() as FactIndex);
            }
        }
        Ok(report)
    }

    /// Stores one derived fact, unless it is already visible; a known fact of
    /// this layer gains the justification if it is new.
    fn add_derived(&mut self, fact: Term, justification: Justification) -> Result<Added, KbError> {
        let looked = self.store.lookup(&fact);
        if let Some(entry) = looked.index.and_then(|index| self.store.entry(index)) {
            let alive = entry.alive();
            let duplicate = entry.supports.iter().any(|s| match s {
                Support::Derived(j) => {
                    Arc::ptr_eq(&j.rule, &justification.rule)
                        && j.premises == justification.premises
                }
                Support::Given(_) => false,
            });
            if duplicate {
                return Ok(Added::Known);
            }
            self.assert_known(fact, Support::Derived(Box::new(justification)), looked)?;
            return Ok(if alive { Added::Known } else { Added::Revived });
        }
        if self.parent().is_some_and(|p| p.find(&fact).is_some()) && self.find(&fact).is_some() {
            return Ok(Added::Known);
        }
        self.assert_known(fact, Support::Derived(Box::new(justification)), looked)?;
        Ok(Added::New)
    }

    /// The facts of this layer that forward chaining derived, with their
    /// justifications, in the order they were derived.
    pub fn derived_facts(&self) -> Vec<(Term, Vec<Justification>)> {
        self.store
            .iter()
            .filter_map(|(index, term)| {
                let entry = self.store.entry(index)?;
                let justifications: Vec<Justification> = entry
                    .supports
                    .iter()
                    .filter_map(|s| match s {
                        Support::Derived(j) => Some((**j).clone()),
                        Support::Given(_) => None,
                    })
                    .collect();
                (!justifications.is_empty()).then(|| (term.clone(), justifications))
            })
            .collect()
    }

    /// Why `fact` holds: its justification tree down to given facts, from the
    /// store if it is there, otherwise from a backward proof under the
    /// default [`Limits`].
    pub fn why(&self, fact: &Term) -> Result<Option<Justified>, KbError> {
        self.why_with(fact, &Limits::default())
    }

    /// [`why`](Context::why), proving under `limits`.
    pub fn why_with(&self, fact: &Term, limits: &Limits) -> Result<Option<Justified>, KbError> {
        if self.find(fact).is_some() {
            return Ok(self.justify_stored(fact, &mut FxHashSet::default()));
        }
        Ok(self
            .first_answer_with(fact, limits)?
            .and_then(|answer| answer.proofs.into_iter().next())
            .map(|proof| self.justify_proof(&proof)))
    }

    fn justify_stored(&self, fact: &Term, path: &mut FxHashSet<Term>) -> Option<Justified> {
        if !path.insert(fact.clone()) {
            return None;
        }
        let supports = self.supports(fact);
        let given = supports.iter().find(|s| matches!(s, Support::Given(_)));
        let result = match given.or(supports.first())? {
            support @ Support::Given(_) => Justified {
                fact: fact.clone(),
                label: support.label(),
                rule: None,
                premises: Vec::new(),
                absent: Vec::new(),
            },
            support @ Support::Derived(just) => Justified {
                fact: fact.clone(),
                label: support.label(),
                rule: Some(Arc::clone(&just.rule)),
                premises: just
                    .premises
                    .iter()
                    .filter_map(|p| self.fact(*p).map(|(t, _)| t.clone()))
                    .filter_map(|t| self.justify_stored(&t, path))
                    .collect(),
                absent: just.absent.to_vec(),
            },
        };
        path.remove(fact);
        Some(result)
    }

    fn justify_proof(&self, proof: &Proof) -> Justified {
        if let Step::Fact { .. } = proof.step {
            if let Some(stored) = self.justify_stored(&proof.goal, &mut FxHashSet::default()) {
                return stored;
            }
        }
        let rule = match &proof.step {
            Step::Rule { rule, .. } => Some(Arc::clone(rule)),
            _ => None,
        };
        Justified {
            fact: proof.goal.clone(),
            label: proof
                .label()
                .unwrap_or(Symbol::new(crate::source::COMPUTED)),
            rule,
            premises: proof
                .premises()
                .iter()
                .filter(|p| !matches!(p.step, Step::Absent))
                .map(|p| self.justify_proof(p))
                .collect(),
            absent: proof
                .premises()
                .iter()
                .filter(|p| matches!(p.step, Step::Absent))
                .map(|p| p.goal.clone())
                .collect(),
        }
    }

    /// Why `goal` has no proof: the first premise that fails, followed down
    /// through the rules that could have concluded it. `None` when it holds.
    /// Proves under the default [`Limits`].
    pub fn why_not(&self, goal: &Term) -> Result<Option<WhyNot>, KbError> {
        self.why_not_with(goal, &Limits::default())
    }

    /// [`why_not`](Context::why_not) under `limits`, shared by every proof
    /// it tries.
    pub fn why_not_with(&self, goal: &Term, limits: &Limits) -> Result<Option<WhyNot>, KbError> {
        let mut budget = Budget::new(limits);
        if self.first_answer_in(goal, &mut budget)?.is_some() {
            return Ok(None);
        }
        let mut chain = vec![goal.clone()];
        let (failed, reason) = self.first_failure(goal, &mut chain, 0, &mut budget)?;
        Ok(Some(WhyNot {
            goal: goal.clone(),
            failed,
            chain,
            reason,
        }))
    }

    /// The deepest failing premise under `goal`, which does not hold.
    fn first_failure(
        &self,
        goal: &Term,
        chain: &mut Vec<Term>,
        depth: usize,
        budget: &mut Budget,
    ) -> Result<(Term, String), KbError> {
        let holds = |goal: &Term, budget: &mut Budget| -> Result<bool, KbError> {
            Ok(self.first_answer_in(goal, budget)?.is_some())
        };
        let Some(pred) = Pred::of(goal) else {
            return Ok((goal.clone(), format!("{goal} is not a goal")));
        };
        match pred.name.as_str() {
            "and" => {
                for (k, conjunct) in goal.args().iter().enumerate() {
                    let prefix = conjunction(goal.args()[..=k].iter().cloned());
                    if !holds(&prefix, budget)? {
                        let before = conjunction(goal.args()[..k].iter().cloned());
                        let bound = match self.first_answer_in(&before, budget)? {
                            Some(answer) => substitute(conjunct, &answer.bindings),
                            None => conjunct.clone(),
                        };
                        chain.push(bound.clone());
                        return self.first_failure(&bound, chain, depth + 1, budget);
                    }
                }
                Ok((goal.clone(), format!("{goal} has no proof")))
            }
            "not" => Ok((
                goal.clone(),
                format!(
                    "{} holds, so {goal} does not",
                    goal.args().first().map(Term::to_string).unwrap_or_default()
                ),
            )),
            _ => {
                if crate::builtin::Builtin::lookup(pred.name, pred.arity, goal)?.is_some()
                    && pred.name.as_str() != "isa"
                {
                    return Ok((goal.clone(), format!("{goal} is false")));
                }
                let has_facts = self.preds().contains(&pred);
                let has_rules = self.has_rules_for(pred);
                if !has_rules {
                    let reason = if has_facts {
                        format!("no fact {goal} is known")
                    } else {
                        format!("nothing is known about {pred}: it has no facts and no rules")
                    };
                    return Ok((goal.clone(), reason));
                }
                if depth >= 8 {
                    return Ok((goal.clone(), format!("{goal} has no proof")));
                }
                // Follow the first rule whose head matches into its body.
                let mut rules = Vec::new();
                let _ = self.for_each_rule(pred, &mut |r| {
                    rules.push(Arc::clone(r));
                    std::ops::ControlFlow::Continue(())
                });
                // Follow the rule that got furthest: the one whose body holds
                // for the longest prefix before a premise fails.
                let mut best: Option<(usize, Term)> = None;
                for rule in rules {
                    let renamed = rename_apart(&rule, depth);
                    let mut bindings = FxHashMap::default();
                    if !unify_terms(&renamed.0, goal, &mut bindings) {
                        continue;
                    }
                    let pairs: Vec<(Symbol, Term)> = bindings.into_iter().collect();
                    let premises: Vec<Term> =
                        renamed.1.iter().map(|t| substitute(t, &pairs)).collect();
                    let mut held = 0;
                    while held < premises.len() {
                        let prefix = conjunction(premises[..=held].iter().cloned());
                        if !holds(&prefix, budget)? {
                            break;
                        }
                        held += 1;
                    }
                    if best.as_ref().is_none_or(|(most, _)| held > *most) {
                        let body = conjunction(premises);
                        best = Some((held, body));
                    }
                }
                if let Some((_, body)) = best {
                    return self.first_failure(&body, chain, depth + 1, budget);
                }
                Ok((goal.clone(), format!("no rule for {pred} matches {goal}")))
            }
        }
    }
}

enum Added {
    New,
    Revived,
    Known,
}

/// A rule's head and body terms with variables renamed for one use.
fn rename_apart(rule: &Rule, depth: usize) -> (Term, Vec<Term>) {
    fn rename(t: &Term, depth: usize) -> Term {
        match t {
            Term::Var(v) => Term::Var(Symbol::new(&format!("{v}_{depth}"))),
            Term::List(items) if !t.is_ground() => {
                Term::List(items.iter().map(|i| rename(i, depth)).collect())
            }
            other => other.clone(),
        }
    }
    let body = rule
        .body
        .iter()
        .map(|g| rename(&goal_term(g), depth))
        .collect();
    (rename(&rule.head, depth), body)
}

fn goal_term(goal: &Goal) -> Term {
    match goal {
        Goal::Atom(t) | Goal::Builtin(_, t) => t.clone(),
        Goal::And(gs) => conjunction(gs.iter().map(goal_term)),
        Goal::Or(gs) => Term::List(
            std::iter::once(Term::sym("or"))
                .chain(gs.iter().map(goal_term))
                .collect(),
        ),
        Goal::Not(inner) => Term::app("not", [goal_term(inner)]),
    }
}

/// Replaces variables by their values.
fn substitute(term: &Term, bindings: &[(Symbol, Term)]) -> Term {
    match term {
        Term::Var(v) => bindings
            .iter()
            .find(|(name, _)| name == v)
            .map(|(_, value)| substitute(value, bindings))
            .unwrap_or_else(|| term.clone()),
        Term::List(items) if !term.is_ground() => {
            Term::List(items.iter().map(|i| substitute(i, bindings)).collect())
        }
        other => other.clone(),
    }
}

/// Unifies two terms, extending `bindings`.
fn unify_terms(a: &Term, b: &Term, bindings: &mut FxHashMap<Symbol, Term>) -> bool {
    let walk = |t: &Term, bindings: &FxHashMap<Symbol, Term>| {
        let mut t = t.clone();
        while let Term::Var(v) = &t {
            match bindings.get(v) {
                Some(next) => t = next.clone(),
                None => break,
            }
        }
        t
    };
    let (a, b) = (walk(a, bindings), walk(b, bindings));
    match (&a, &b) {
        (Term::Var(x), Term::Var(y)) if x == y => true,
        (Term::Var(x), _) => {
            bindings.insert(*x, b.clone());
            true
        }
        (_, Term::Var(y)) => {
            bindings.insert(*y, a.clone());
            true
        }
        (Term::List(xs), Term::List(ys)) => {
            xs.len() == ys.len()
                && xs
                    .iter()
                    .zip(ys.iter())
                    .all(|(x, y)| unify_terms(x, y, bindings))
        }
        _ => a == b,
    }
}

/// The goal `(and GOALS…)`.
fn conjunction(goals: impl IntoIterator<Item = Term>) -> Term {
    Term::List(std::iter::once(Term::sym("and")).chain(goals).collect())
}
