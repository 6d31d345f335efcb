//! One layer of ground facts, indexed by predicate and by each argument
//! position, with every fact's supports.

use std::ops::ControlFlow;

use rustc_hash::FxHashMap;

use crate::provenance::Support;
use crate::rule::Pred;
use crate::term::Term;

fn hash_of(term: &Term) -> u64 {
    use std::hash::BuildHasher;
    rustc_hash::FxBuildHasher.hash_one(term)
}

/// Where a term is in a store, with its hash.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lookup {
    hash: u64,
    /// The entry, live or dead, if the store has one.
    pub(crate) index: Option<FactIndex>,
}

/// A fact's supports.
pub(crate) type Supports = smallvec::SmallVec<[Support; 1]>;

/// A fact's index within its store.
pub type FactIndex = u32;

#[derive(Clone, Debug)]
pub(crate) struct Entry {
    pub(crate) term: Term,
    /// Nearly every fact has one support, kept inline.
    pub(crate) supports: Supports,
}

impl Entry {
    pub(crate) fn alive(&self) -> bool {
        !self.supports.is_empty()
    }
}

/// Ground facts with indexes. A fact asserted twice is one entry with two
/// supports; a fact whose last support is withdrawn stays in place, dead, so
/// that indexes held by justifications stay valid.
#[derive(Clone, Debug, Default)]
pub struct FactStore {
    entries: Vec<Entry>,
    /// Each entry's index, found by the hash of its term: the terms
    /// themselves stay in `entries`, stored once. The hash is kept beside
    /// the index, so that growing the table never hashes a term again (it
    /// was a seventh of forward chaining's time).
    by_term: hashbrown::HashTable<(u64, FactIndex)>,
    by_pred: FxHashMap<Pred, Vec<FactIndex>>,
    by_arg: FxHashMap<(Pred, u32, Term), Vec<FactIndex>>,
}

impl FactStore {
    /// How many entries the store holds, live or dead.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when the store has never held a fact.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The entry of `fact`, live or dead.
    pub fn find(&self, fact: &Term) -> Option<FactIndex> {
        self.lookup(fact).index
    }

    /// Looks `fact` up, keeping its hash for an insert that follows.
    pub(crate) fn lookup(&self, fact: &Term) -> Lookup {
        let hash = hash_of(fact);
        let entries = &self.entries;
        let index = self
            .by_term
            .find(hash, |&(h, i)| {
                h == hash && entries[i as usize].term == *fact
            })
            .map(|&(_, i)| i);
        Lookup { hash, index }
    }

    pub(crate) fn entry(&self, index: FactIndex) -> Option<&Entry> {
        self.entries.get(index as usize)
    }

    pub(crate) fn entry_mut(&mut self, index: FactIndex) -> Option<&mut Entry> {
        self.entries.get_mut(index as usize)
    }

    /// Adds a support for `fact`, creating its entry if needed; `looked`
    /// is this store's [`lookup`](Self::lookup) of the fact. Returns the
    /// index and whether the fact was not live before.
    pub(crate) fn insert(
        &mut self,
        fact: Term,
        support: Support,
        looked: Lookup,
    ) -> (FactIndex, bool) {
        if let Some(known) = looked.index {
            let entry = &mut self.entries[known as usize];
            let was_dead = !entry.alive();
            entry.supports.push(support);
            return (known, was_dead);
        }
        let index = self.entries.len() as FactIndex;
        self.by_term
            .insert_unique(looked.hash, (looked.hash, index), |&(h, _)| h);
        if let Some(pred) = Pred::of(&fact) {
            self.by_pred.entry(pred).or_default().push(index);
            for (pos, arg) in fact.args().iter().enumerate() {
                self.by_arg
                    .entry((pred, pos as u32, arg.clone()))
                    .or_default()
                    .push(index);
            }
        }
        self.entries.push(Entry {
            term: fact,
            supports: smallvec::smallvec![support],
        });
        (index, true)
    }

    /// Removes the newest entry, which must be `index`; used to undo an insert.
    pub(crate) fn pop(&mut self, index: FactIndex) {
        if index as usize + 1 != self.entries.len() {
            return;
        }
        let Some(entry) = self.entries.pop() else {
            return;
        };
        if let Ok(slot) = self
            .by_term
            .find_entry(hash_of(&entry.term), |&(_, i)| i == index)
        {
            slot.remove();
        }
        if let Some(pred) = Pred::of(&entry.term) {
            if let Some(list) = self.by_pred.get_mut(&pred) {
                list.pop();
            }
            for (pos, arg) in entry.term.args().iter().enumerate() {
                let key = (pred, pos as u32, arg.clone());
                if let Some(list) = self.by_arg.get_mut(&key) {
                    list.pop();
                    if list.is_empty() {
                        self.by_arg.remove(&key);
                    }
                }
            }
        }
    }

    /// Calls `visit` with every live fact of `pred` whose arguments at the
    /// given positions equal the given terms. Uses the smallest index.
    pub fn for_each(
        &self,
        pred: Pred,
        bound: &[(usize, &Term)],
        visit: &mut dyn FnMut(FactIndex, &Term) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        self.for_each_in(pred, bound, 0..FactIndex::MAX, visit)
    }

    /// True when any entry, live or retracted, is of `pred`.
    pub fn has_pred(&self, pred: Pred) -> bool {
        self.by_pred.get(&pred).is_some_and(|list| !list.is_empty())
    }

    /// As `for_each`, for entries whose index lies in `range`. Index lists
    /// are in insertion order, so the range is found by binary search.
    pub fn for_each_in(
        &self,
        pred: Pred,
        bound: &[(usize, &Term)],
        range: std::ops::Range<FactIndex>,
        visit: &mut dyn FnMut(FactIndex, &Term) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let mut best: Option<&[FactIndex]> = None;
        for (pos, value) in bound {
            let list = self
                .by_arg
                .get(&(pred, *pos as u32, (*value).clone()))
                .map_or(&[][..], Vec::as_slice);
            if best.is_none_or(|b| list.len() < b.len()) {
                best = Some(list);
            }
            if list.is_empty() {
                break;
            }
        }
        let candidates = match best {
            Some(list) => list,
            None => self.by_pred.get(&pred).map_or(&[][..], Vec::as_slice),
        };
        let from = candidates.partition_point(|&i| i < range.start);
        let to = candidates.partition_point(|&i| i < range.end);
        for &index in &candidates[from..to.max(from)] {
            let entry = &self.entries[index as usize];
            if !entry.alive() {
                continue;
            }
            let args = entry.term.args();
            if bound
                .iter()
                .all(|(pos, value)| args.get(*pos) == Some(*value))
            {
                visit(index, &entry.term)?;
            }
        }
        ControlFlow::Continue(())
    }

    /// Every live fact, in the order they were first asserted.
    pub fn iter(&self) -> impl Iterator<Item = (FactIndex, &Term)> {
        self.entries
            .iter()
            .enumerate()
            .filter(|(_, e)| e.alive())
            .map(|(i, e)| (i as FactIndex, &e.term))
    }

    /// The predicates that have at least one entry.
    pub fn preds(&self) -> impl Iterator<Item = Pred> + '_ {
        self.by_pred.keys().copied()
    }
}
