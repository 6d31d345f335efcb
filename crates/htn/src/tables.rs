//! Answer tables for the domain's static derived predicates: axioms and
//! rules whose answers no operator can change (in the pill domain, where a
//! medication is required, which the calendar and the preferences decide).
//! Their answers are worked out once per call pattern and reused for the
//! whole search; answers are the same as without the table.

use std::cell::RefCell;
use std::rc::Rc;

use candor_kb::{Builtin, Pred, Symbol, Term};
use rustc_hash::{FxHashMap, FxHashSet};

use crate::domain::{Cond, Domain, Effect};
use crate::prover::Support;

/// The answers of one call pattern: each answer's arguments and the facts it used.
pub type Answers = Rc<Vec<(Vec<Term>, Vec<Support>)>>;

/// Stored answers under one hash: the call patterns and their answers.
type Bucket = Vec<(Pred, Vec<Option<Term>>, Answers)>;

/// Which derived predicates are static, and their answers so far.
#[derive(Default)]
pub struct Tables {
    static_preds: FxHashSet<Pred>,
    answers: RefCell<FxHashMap<u64, Bucket>>,
}

/// The predicates a condition asks about (`isa` asks about `isa` and `genls`).
pub fn mentions(c: &Cond, out: &mut Vec<Pred>) {
    match c {
        Cond::True | Cond::Assign(..) | Cond::Test(_) => {}
        Cond::Atom { pred, .. } => out.push(*pred),
        Cond::Builtin(Builtin::Isa, _) => {
            out.push(Pred {
                name: Symbol::new("isa"),
                arity: 2,
            });
            out.push(Pred {
                name: Symbol::new("genls"),
                arity: 2,
            });
        }
        Cond::Builtin(..) => {}
        Cond::And(cs) | Cond::Or(cs) => cs.iter().for_each(|c| mentions(c, out)),
        Cond::Not(c) | Cond::First(c) => mentions(c, out),
        Cond::Forall(a, b) => {
            mentions(a, out);
            mentions(b, out);
        }
        Cond::SortBy { inner, .. } | Cond::Count(_, _, inner) => mentions(inner, out),
    }
}

/// The predicates an effect list changes; `None` when it may change any.
fn changed(effects: &[Effect], out: &mut FxHashSet<Pred>) -> Option<()> {
    for e in effects {
        match e {
            Effect::Add(p) | Effect::Del(p) => {
                let name = p.functor()?;
                out.insert(Pred {
                    name,
                    arity: p.arity(),
                });
            }
            Effect::Protect(_) | Effect::Unprotect(_) => {}
            Effect::AddAll(_) | Effect::DelAll(_) => return None,
            Effect::Forall(_, inner) | Effect::When(_, inner) => changed(inner, out)?,
        }
    }
    Some(())
}

/// How a predicate's axioms call it again.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Recursion {
    /// They do not.
    None,
    /// Only after a goal of another predicate, which binds something first.
    Later,
    /// As an axiom's first goal: the same question can come back before
    /// anything is bound, as deep as the prover's depth limit.
    First,
}

/// The first goal of a condition that asks about a predicate.
fn first_asked(c: &Cond) -> Option<Pred> {
    match c {
        Cond::Atom { pred, .. } => Some(*pred),
        Cond::And(cs) => cs
            .iter()
            .find(|c| {
                !matches!(
                    c,
                    Cond::True | Cond::Builtin(..) | Cond::Assign(..) | Cond::Test(_)
                )
            })
            .and_then(first_asked),
        _ => None,
    }
}

/// The domain's axiom predicates whose answers no operator can change, each
/// with how its axioms call it again (directly or through others); `None`
/// when an operator may change any predicate.
fn static_axioms(domain: &Domain) -> Option<Vec<(Pred, Recursion)>> {
    let mut dynamic = FxHashSet::default();
    for op in domain.operators.values() {
        changed(&op.effects, &mut dynamic)?;
    }
    let uses: Vec<(Pred, Vec<Pred>)> = domain
        .axioms
        .iter()
        .map(|(p, axs)| {
            let mut m = Vec::new();
            for a in axs {
                a.branches.iter().for_each(|b| mentions(b, &mut m));
            }
            (*p, m)
        })
        .collect();
    loop {
        let before = dynamic.len();
        for (p, m) in &uses {
            if m.iter().any(|q| dynamic.contains(q)) {
                dynamic.insert(*p);
            }
        }
        if dynamic.len() == before {
            break;
        }
    }
    let graph: FxHashMap<Pred, &Vec<Pred>> = uses.iter().map(|(p, m)| (*p, m)).collect();
    let reaches = |from: Pred, to: Pred| {
        let mut seen = FxHashSet::default();
        let mut work = vec![from];
        while let Some(p) = work.pop() {
            if seen.insert(p) {
                if let Some(m) = graph.get(&p) {
                    if m.contains(&to) {
                        return true;
                    }
                    work.extend(m.iter().copied());
                }
            }
        }
        false
    };
    let recursion = |p: Pred| {
        if !reaches(p, p) {
            return Recursion::None;
        }
        let first = domain.axioms[&p]
            .iter()
            .flat_map(|a| a.branches.iter().filter_map(first_asked))
            .any(|q| q == p || reaches(q, p));
        if first {
            Recursion::First
        } else {
            Recursion::Later
        }
    };
    Some(
        uses.iter()
            .map(|(p, _)| *p)
            .filter(|p| !dynamic.contains(p))
            .map(|p| (p, recursion(p)))
            .collect(),
    )
}

/// The axiom predicates no operator can change whose axioms ask about them
/// again as their first goal (such as `(<- (atTime ?e ?part) (atTime ?e
/// ?clock) …)`): the planner's prover does not table recursion, so their
/// answers are best worked out once, before planning, by one that does.
/// Recursion after another goal has bound something is left to the planner.
pub fn static_left_recursive(domain: &Domain) -> Vec<Pred> {
    let mut out: Vec<Pred> = static_axioms(domain)
        .unwrap_or_default()
        .into_iter()
        .filter_map(|(p, r)| (r == Recursion::First).then_some(p))
        .collect();
    out.sort();
    out
}

impl Tables {
    /// Tables for a domain: its axioms that depend on nothing an operator
    /// changes. A recursive one is answered directly: its table would be
    /// asked for itself while it is being filled.
    pub fn for_domain(domain: &Domain) -> Tables {
        Tables {
            static_preds: static_axioms(domain)
                .unwrap_or_default()
                .into_iter()
                .filter_map(|(p, r)| (r == Recursion::None).then_some(p))
                .collect(),
            answers: RefCell::default(),
        }
    }

    /// True when `pred`'s answers are tabled.
    pub fn is_static(&self, pred: Pred) -> bool {
        self.static_preds.contains(&pred)
    }

    /// The hash a call pattern is stored under.
    pub fn key(pred: Pred, pattern: &[Option<Term>]) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = rustc_hash::FxHasher::default();
        pred.hash(&mut h);
        pattern.hash(&mut h);
        h.finish()
    }

    /// The answers stored for a call pattern.
    pub fn get(&self, key: u64, pred: Pred, pattern: &[Option<Term>]) -> Option<Answers> {
        self.answers
            .borrow()
            .get(&key)?
            .iter()
            .find(|(p, pat, _)| *p == pred && pat.as_slice() == pattern)
            .map(|(_, _, a)| Rc::clone(a))
    }

    /// The answers stored for a call pattern like `pattern` with one of its
    /// bound arguments left open, the last first: a superset, which the
    /// caller's unification narrows to `pattern`'s own answers.
    pub fn more_general(&self, pred: Pred, pattern: &[Option<Term>]) -> Option<Answers> {
        let mut general = pattern.to_vec();
        for i in (0..pattern.len()).rev() {
            let Some(value) = general[i].take() else {
                continue;
            };
            if let Some(a) = self.get(Tables::key(pred, &general), pred, &general) {
                return Some(a);
            }
            general[i] = Some(value);
        }
        None
    }

    /// Stores the answers of a call pattern.
    pub fn put(&self, key: u64, pred: Pred, pattern: Vec<Option<Term>>, answers: Answers) {
        self.answers
            .borrow_mut()
            .entry(key)
            .or_default()
            .push((pred, pattern, answers));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sexpr::Case;
    use crate::shop::read_shop;

    #[test]
    fn recursion_is_told_apart_by_where_it_asks_again() {
        let text = "(defdomain d (
            (:operator (!move ?x) () ((at ?x)) ((at next)))
            (:- (before ?x ?y) ((before ?x ?z) (edge ?z ?y)))
            (:- (before ?x ?y) ((edge ?x ?y)))
            (:- (reach ?x ?y) ((edge ?x ?z) (reach ?z ?y)))
            (:- (near ?x) ((edge ?x ?y)))
            (:- (here ?x) ((at ?x) (before ?x ?x)))))";
        let domain = read_shop(text, "d.shop", Case::Fold)
            .unwrap()
            .domains
            .remove(0);
        let name = |p: &Pred| p.name.as_str().to_string();
        let left: Vec<String> = static_left_recursive(&domain).iter().map(name).collect();
        assert_eq!(left, ["before"]);
        let tables = Tables::for_domain(&domain);
        let pred = |n: &str, arity| Pred {
            name: Symbol::new(n),
            arity,
        };
        // Tabled: static and not recursive. `reach` is recursive, `here`
        // depends on what `!move` changes.
        assert!(tables.is_static(pred("near", 1)));
        assert!(!tables.is_static(pred("reach", 2)));
        assert!(!tables.is_static(pred("before", 2)));
        assert!(!tables.is_static(pred("here", 1)));
    }
}
