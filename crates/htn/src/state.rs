//! The planning state: ground atoms in a slot table per predicate, indexed
//! by first argument, with a trail so that backtracking undoes operators
//! exactly, and the provenance label of every initial fact.
//!
//! Atoms are answered newest first. This is the order SHOP3 answers in, so
//! plans come out as SHOP3's where the search order is the same.

use std::hash::{Hash, Hasher};

use candor_kb::{Pred, Symbol, Term};
use rustc_hash::{FxHashMap, FxHasher};

#[derive(Clone, Debug)]
enum Change {
    Added(Term, u32),
    Removed(Term, u32),
    Protected(Term),
    Unprotected(Term),
}

/// One predicate's atoms: every slot ever used on the current path, and the
/// slots that hold a live atom, in order, so that lookups never scan
/// deleted atoms.
#[derive(Clone, Debug, Default)]
struct Table {
    slots: Vec<Option<Term>>,
    live: Vec<u32>,
}

/// A mark to undo the state back to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StateMark(usize);

/// The world as the planner sees it.
#[derive(Clone, Debug, Default)]
pub struct State {
    tables: FxHashMap<Pred, Table>,
    by_first: FxHashMap<(Pred, Term), Vec<u32>>,
    position: FxHashMap<Term, u32>,
    protections: FxHashMap<Term, u32>,
    trail: Vec<Change>,
    hash: u64,
    labels: FxHashMap<Term, Symbol>,
}

/// A fact's hash, mixed well enough that sums and xors of many facts' hashes
/// stay distinct (FxHash alone leaves similar facts' hashes correlated).
fn hash_of(t: &Term) -> u64 {
    let mut h = FxHasher::default();
    t.hash(&mut h);
    let mut x = h.finish();
    x ^= x >> 30;
    x = x.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x ^= x >> 27;
    x = x.wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// The atoms of one predicate, newest slot first.
pub struct Candidates<'a> {
    slots: &'a [Option<Term>],
    index: std::iter::Rev<std::slice::Iter<'a, u32>>,
}

impl<'a> Iterator for Candidates<'a> {
    type Item = &'a Term;

    fn next(&mut self) -> Option<&'a Term> {
        loop {
            let &i = self.index.next()?;
            if let Some(Some(t)) = self.slots.get(i as usize) {
                return Some(t);
            }
        }
    }
}

impl State {
    /// A state holding `facts`, each labelled with where it came from.
    pub fn new(facts: impl IntoIterator<Item = (Term, Symbol)>) -> State {
        let mut s = State::default();
        for (fact, label) in facts {
            s.labels.insert(fact.clone(), label);
            s.add(fact);
        }
        s.trail.clear();
        s
    }

    /// True when the atom holds.
    pub fn contains(&self, fact: &Term) -> bool {
        self.position.contains_key(fact)
    }

    /// The atoms of `pred`, narrowed to those whose first argument is
    /// `first` when it is given.
    pub fn candidates(&self, pred: Pred, first: Option<&Term>) -> Candidates<'_> {
        let table = self.tables.get(&pred);
        let slots = table.map(|t| t.slots.as_slice()).unwrap_or(&[]);
        let index: &[u32] = match first {
            Some(f) if pred.arity > 0 => self
                .by_first
                .get(&(pred, f.clone()))
                .map(|v| v.as_slice())
                .unwrap_or(&[]),
            _ => table.map(|t| t.live.as_slice()).unwrap_or(&[]),
        };
        Candidates {
            slots,
            index: index.iter().rev(),
        }
    }

    /// The provenance label of an initial fact; facts made by operators have none.
    pub fn label(&self, fact: &Term) -> Option<Symbol> {
        self.labels.get(fact).copied()
    }

    /// A hash of the atoms and protections that hold, independent of order.
    pub fn hash(&self) -> u64 {
        self.hash
    }

    /// Every atom that holds, by predicate, oldest slot first.
    pub fn facts(&self) -> Vec<Term> {
        let mut preds: Vec<&Pred> = self.tables.keys().collect();
        preds.sort();
        preds
            .into_iter()
            .flat_map(|p| self.tables[p].slots.iter().flatten().cloned())
            .collect()
    }

    fn index_insert(&mut self, pred: Pred, fact: &Term, slot: u32) {
        if let Some(a) = fact.args().first() {
            let list = self.by_first.entry((pred, a.clone())).or_default();
            let at = list.partition_point(|&s| s < slot);
            list.insert(at, slot);
        }
    }

    fn index_remove(&mut self, pred: Pred, fact: &Term, slot: u32) {
        if let Some(a) = fact.args().first() {
            if let Some(list) = self.by_first.get_mut(&(pred, a.clone())) {
                if let Ok(at) = list.binary_search(&slot) {
                    list.remove(at);
                }
            }
        }
    }

    /// Adds an atom; no change if it already holds.
    pub fn add(&mut self, fact: Term) {
        if self.position.contains_key(&fact) {
            return;
        }
        let Some(pred) = Pred::of(&fact) else {
            return;
        };
        let table = self.tables.entry(pred).or_default();
        table.slots.push(Some(fact.clone()));
        let slot = (table.slots.len() - 1) as u32;
        table.live.push(slot);
        self.index_insert(pred, &fact, slot);
        self.hash ^= hash_of(&fact);
        self.position.insert(fact.clone(), slot);
        self.trail.push(Change::Added(fact, slot));
    }

    /// Deletes an atom; no change if it does not hold.
    pub fn remove(&mut self, fact: &Term) {
        let Some(pred) = Pred::of(fact) else {
            return;
        };
        let Some(slot) = self.position.remove(fact) else {
            return;
        };
        if let Some(table) = self.tables.get_mut(&pred) {
            table.slots[slot as usize] = None;
            if let Ok(at) = table.live.binary_search(&slot) {
                table.live.remove(at);
            }
        }
        self.index_remove(pred, fact, slot);
        self.hash ^= hash_of(fact);
        self.trail.push(Change::Removed(fact.clone(), slot));
    }

    /// Protects an atom from deletion (counted).
    pub fn protect(&mut self, fact: Term) {
        *self.protections.entry(fact.clone()).or_default() += 1;
        self.hash = self.hash.wrapping_add(hash_of(&fact).rotate_left(1));
        self.trail.push(Change::Protected(fact));
    }

    /// Ends one protection of an atom, if it has one.
    pub fn unprotect(&mut self, fact: &Term) {
        if let Some(n) = self.protections.get_mut(fact) {
            *n -= 1;
            if *n == 0 {
                self.protections.remove(fact);
            }
            self.hash = self.hash.wrapping_sub(hash_of(fact).rotate_left(1));
            self.trail.push(Change::Unprotected(fact.clone()));
        }
    }

    /// True when every protected atom still holds.
    pub fn protections_hold(&self) -> bool {
        self.protections.keys().all(|f| self.contains(f))
    }

    /// A mark to undo back to.
    pub fn mark(&self) -> StateMark {
        StateMark(self.trail.len())
    }

    /// Undoes every change since `mark`.
    pub fn undo(&mut self, mark: StateMark) {
        while self.trail.len() > mark.0 {
            let Some(change) = self.trail.pop() else {
                break;
            };
            match change {
                Change::Added(fact, slot) => {
                    let Some(pred) = Pred::of(&fact) else {
                        continue;
                    };
                    self.position.remove(&fact);
                    self.hash ^= hash_of(&fact);
                    if let Some(table) = self.tables.get_mut(&pred) {
                        table.slots.pop();
                        table.live.pop();
                    }
                    self.index_remove(pred, &fact, slot);
                }
                Change::Removed(fact, slot) => {
                    let Some(pred) = Pred::of(&fact) else {
                        continue;
                    };
                    if let Some(table) = self.tables.get_mut(&pred) {
                        table.slots[slot as usize] = Some(fact.clone());
                        let at = table.live.partition_point(|&s| s < slot);
                        table.live.insert(at, slot);
                    }
                    self.index_insert(pred, &fact, slot);
                    self.hash ^= hash_of(&fact);
                    self.position.insert(fact, slot);
                }
                Change::Protected(fact) => {
                    if let Some(n) = self.protections.get_mut(&fact) {
                        *n -= 1;
                        if *n == 0 {
                            self.protections.remove(&fact);
                        }
                    }
                    self.hash = self.hash.wrapping_sub(hash_of(&fact).rotate_left(1));
                }
                Change::Unprotected(fact) => {
                    self.hash = self.hash.wrapping_add(hash_of(&fact).rotate_left(1));
                    *self.protections.entry(fact).or_default() += 1;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: &str) -> Term {
        candor_kb::read_term(s, "t").unwrap()
    }

    #[test]
    fn undo_restores_facts_order_and_hash() {
        let g = Symbol::new("Given");
        let mut s = State::new([(t("(on a b)"), g), (t("(on b c)"), g)]);
        let on = Pred {
            name: Symbol::new("on"),
            arity: 2,
        };
        let h = s.hash();
        let m = s.mark();
        s.remove(&t("(on a b)"));
        s.add(t("(on a c)"));
        assert_eq!(
            s.candidates(on, None).cloned().collect::<Vec<_>>(),
            [t("(on a c)"), t("(on b c)")]
        );
        s.add(t("(on a b)"));
        assert_ne!(s.hash(), h);
        s.undo(m);
        assert_eq!(s.hash(), h);
        assert_eq!(s.facts(), vec![t("(on a b)"), t("(on b c)")]);
        assert_eq!(s.candidates(on, Some(&t("a"))).count(), 1);
        assert_eq!(s.candidates(on, None).next(), Some(&t("(on b c)")));
    }
}
