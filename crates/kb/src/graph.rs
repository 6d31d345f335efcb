//! The predicate dependency graph of a rule set: which predicates are
//! recursive, and the strata that negation as failure needs.

use std::sync::Arc;

use rustc_hash::{FxHashMap, FxHashSet};

use crate::error::KbError;
use crate::rule::{Pred, Rule};

/// What the prover and forward chainer need to know about a rule set.
#[derive(Debug, Default)]
pub(crate) struct RuleGraph {
    /// Predicates that depend on themselves through some rule.
    pub(crate) recursive: FxHashSet<Pred>,
    /// The rules grouped by stratum, lowest first; within one stratum a
    /// rule's negated premises are all of lower strata.
    pub(crate) strata: Vec<Vec<Arc<Rule>>>,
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
        let mut strata: Vec<Vec<Arc<Rule>>> = vec![Vec::new(); top + 1];
        for rule in rules {
            let level = component_of
                .get(&rule.pred())
                .map_or(0, |&c| stratum_of_component[c]);
            strata[level].push(Arc::clone(rule));
        }
        Ok(RuleGraph { recursive, strata })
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
