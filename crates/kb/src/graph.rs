//! The predicate dependency graph of a rule set: which predicates are
//! recursive, and the strata that negation as failure needs.

use std::sync::Arc;

use rustc_hash::{FxHashMap, FxHashSet};

use crate::builtin::Builtin;
use crate::error::KbError;
use crate::rule::{Goal, Pred, Rule};
use crate::symbol::Symbol;
use crate::term::Term;

/// What the prover and forward chainer need to know about a rule set.
#[derive(Debug, Default)]
pub(crate) struct RuleGraph {
    /// Predicates that depend on themselves through some rule.
    pub(crate) recursive: FxHashSet<Pred>,
    /// The rules grouped by stratum, lowest first; within one stratum a
    /// rule's negated premises are all of lower strata. Only rules that
    /// forward chaining can run are here.
    pub(crate) strata: Vec<Vec<Arc<Rule>>>,
    /// Predicates with a rule that needs a caller's bindings to run (not
    /// range-restricted), with that rule; forward chaining proves them
    /// backward when it needs them.
    pub(crate) backward: FxHashMap<Pred, Arc<Rule>>,
}

/// The predicates a rule's body uses, with whether each use is negated.
/// Built-in calls count too: `isa` depends on the isa facts and rules.
fn body_preds(rule: &Rule) -> Vec<(Pred, bool)> {
    let mut out = Vec::new();
    for goal in &rule.body {
        goal.visit_atoms(false, &mut |term, negated| {
            if let Some(pred) = Pred::of(term) {
                out.push((pred, negated));
            }
        });
    }
    out
}

impl RuleGraph {
    /// Analyses `rules`; fails when negation runs through recursion.
    pub(crate) fn build(rules: &[Arc<Rule>]) -> Result<RuleGraph, KbError> {
        let mut edges: FxHashMap<Pred, Vec<(Pred, bool)>> = FxHashMap::default();
        let mut nodes: Vec<Pred> = Vec::new();
        let mut known: FxHashSet<Pred> = FxHashSet::default();
        for rule in rules {
            let head = rule.pred();
            if known.insert(head) {
                nodes.push(head);
            }
            for (pred, negated) in body_preds(rule) {
                if known.insert(pred) {
                    nodes.push(pred);
                }
                edges.entry(head).or_default().push((pred, negated));
            }
        }
        let components = strongly_connected(&nodes, &edges);
        let mut component_of: FxHashMap<Pred, usize> = FxHashMap::default();
        for (i, component) in components.iter().enumerate() {
            for pred in component {
                component_of.insert(*pred, i);
            }
        }
        let mut recursive = FxHashSet::default();
        for component in &components {
            let members: FxHashSet<Pred> = component.iter().copied().collect();
            let cyclic = component.len() > 1
                || edges
                    .get(&component[0])
                    .is_some_and(|es| es.iter().any(|(p, _)| *p == component[0]));
            for pred in component {
                for (dep, negated) in edges.get(pred).map_or(&[][..], Vec::as_slice) {
                    if *negated && members.contains(dep) {
                        let cycle = if pred == dep {
                            format!("{pred} -> not {dep}")
                        } else {
                            format!("{pred} -> not {dep} -> … -> {pred}")
                        };
                        return Err(KbError::NotStratifiable { cycle });
                    }
                }
            }
            if cyclic {
                recursive.extend(component.iter().copied());
            }
        }
        // Components come out of Tarjan's algorithm dependencies first, so a
        // component's stratum is one above its highest negated dependency.
        let mut stratum_of_component = vec![0usize; components.len()];
        for (i, component) in components.iter().enumerate() {
            let mut level = 0;
            for pred in component {
                for (dep, negated) in edges.get(pred).map_or(&[][..], Vec::as_slice) {
                    let Some(&j) = component_of.get(dep) else {
                        continue;
                    };
                    if j == i {
                        continue;
                    }
                    level = level.max(stratum_of_component[j] + usize::from(*negated));
                }
            }
            stratum_of_component[i] = level;
        }
        let top = stratum_of_component.iter().copied().max().unwrap_or(0);
        let mut backward = FxHashMap::default();
        for rule in rules {
            if !range_restricted(rule) {
                backward
                    .entry(rule.pred())
                    .or_insert_with(|| Arc::clone(rule));
            }
        }
        let mut strata: Vec<Vec<Arc<Rule>>> = vec![Vec::new(); top + 1];
        for rule in rules.iter().filter(|r| !backward.contains_key(&r.pred())) {
            let level = component_of
                .get(&rule.pred())
                .map_or(0, |&c| stratum_of_component[c]);
            strata[level].push(Arc::clone(rule));
        }
        Ok(RuleGraph {
            recursive,
            strata,
            backward,
        })
    }
}

/// Tarjan's algorithm, iteratively; components come out dependencies first.
fn strongly_connected(
    nodes: &[Pred],
    edges: &FxHashMap<Pred, Vec<(Pred, bool)>>,
) -> Vec<Vec<Pred>> {
    let index_of: FxHashMap<Pred, usize> = nodes.iter().enumerate().map(|(i, p)| (*p, i)).collect();
    let succ: Vec<Vec<usize>> = nodes
        .iter()
        .map(|p| {
            edges
                .get(p)
                .map(|es| {
                    es.iter()
                        .filter_map(|(q, _)| index_of.get(q).copied())
                        .collect()
                })
                .unwrap_or_default()
        })
        .collect();
    let n = nodes.len();
    let mut index = vec![usize::MAX; n];
    let mut low = vec![0; n];
    let mut on_stack = vec![false; n];
    let mut stack = Vec::new();
    let mut next_index = 0;
    let mut out = Vec::new();
    for start in 0..n {
        if index[start] != usize::MAX {
            continue;
        }
        let mut call: Vec<(usize, usize)> = vec![(start, 0)];
        index[start] = next_index;
        low[start] = next_index;
        next_index += 1;
        stack.push(start);
        on_stack[start] = true;
        while let Some(&mut (v, ref mut child)) = call.last_mut() {
            if let Some(&w) = succ[v].get(*child) {
                *child += 1;
                if index[w] == usize::MAX {
                    index[w] = next_index;
                    low[w] = next_index;
                    next_index += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    call.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
            } else {
                call.pop();
                if let Some(&(parent, _)) = call.last() {
                    low[parent] = low[parent].min(low[v]);
                }
                if low[v] == index[v] {
                    let mut component = Vec::new();
                    while let Some(w) = stack.pop() {
                        on_stack[w] = false;
                        component.push(nodes[w]);
                        if w == v {
                            break;
                        }
                    }
                    out.push(component);
                }
            }
        }
    }
    out
}

/// True when evaluating the body left to right over stored facts binds
/// every variable before a built-in needs it, and every head variable.
fn range_restricted(rule: &Rule) -> bool {
    let mut bound: FxHashSet<Symbol> = FxHashSet::default();
    rule.body.iter().all(|g| binds(g, &mut bound))
        && rule.head.vars().iter().all(|v| bound.contains(v))
}

/// Adds the variables `goal` binds to `bound`; false if it needs one unbound.
fn binds(goal: &Goal, bound: &mut FxHashSet<Symbol>) -> bool {
    let all_bound =
        |t: &Term, bound: &FxHashSet<Symbol>| t.vars().iter().all(|v| bound.contains(v));
    match goal {
        Goal::Atom(t) => {
            bound.extend(t.vars());
            true
        }
        Goal::And(goals) => goals.iter().all(|g| binds(g, bound)),
        Goal::Or(goals) => {
            let mut common: Option<FxHashSet<Symbol>> = None;
            for g in goals {
                let mut branch = bound.clone();
                if !binds(g, &mut branch) {
                    return false;
                }
                common = Some(match common {
                    None => branch,
                    Some(c) => c.intersection(&branch).copied().collect(),
                });
            }
            if let Some(c) = common {
                *bound = c;
            }
            true
        }
        Goal::Not(inner) => {
            let mut scratch = bound.clone();
            binds(inner, &mut scratch)
        }
        Goal::Builtin(builtin, call) => {
            let args = call.args();
            match builtin {
                Builtin::Equal => {
                    if all_bound(&args[0], bound) || all_bound(&args[1], bound) {
                        bound.extend(call.vars());
                        true
                    } else {
                        false
                    }
                }
                Builtin::Different | Builtin::Compare(_) => all_bound(call, bound),
                Builtin::Arithmetic(_) => {
                    let known = args.iter().filter(|a| all_bound(a, bound)).count();
                    if known >= 2 {
                        bound.extend(call.vars());
                        true
                    } else {
                        false
                    }
                }
                Builtin::Member | Builtin::ClockHour => {
                    let input = if matches!(builtin, Builtin::Member) {
                        &args[1]
                    } else {
                        &args[0]
                    };
                    if all_bound(input, bound) {
                        bound.extend(call.vars());
                        true
                    } else {
                        false
                    }
                }
                Builtin::Isa => {
                    bound.extend(call.vars());
                    true
                }
                Builtin::Count => {
                    bound.extend(args[0].vars());
                    true
                }
            }
        }
    }
}
