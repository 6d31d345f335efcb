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

impl Tables {
    /// Tables for a domain: its axioms that depend on nothing an operator changes.
    pub fn for_domain(domain: &Domain) -> Tables {
        let mut dynamic = FxHashSet::default();
        for op in domain.operators.values() {
            if changed(&op.effects, &mut dynamic).is_none() {
                return Tables::default();
            }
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
        Tables {
            static_preds: uses
                .iter()
                .map(|(p, _)| *p)
                .filter(|p| !dynamic.contains(p))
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

    /// Stores the answers of a call pattern.
    pub fn put(&self, key: u64, pred: Pred, pattern: Vec<Option<Term>>, answers: Answers) {
        self.answers
            .borrow_mut()
            .entry(key)
            .or_default()
            .push((pred, pattern, answers));
    }
}
