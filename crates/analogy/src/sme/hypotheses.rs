//! Match hypotheses and their structural relations, as SME v4 builds them.
//!
//! Every pair of base and target expressions with the same predicate and
//! argument count is a hypothesis; their arguments are then aligned: entities
//! with entities, expressions with the same predicate, and functions with
//! functions of the same arity. An argument pair that cannot align makes the
//! hypothesis *incomplete*, and every non-commutative parent with it. A
//! commutative hypothesis keeps every alignable argument pairing as a
//! possible child; the merge settles which ones hold.
//!
//! Each expression hypothesis also pairs its two predicates (a *functor*
//! hypothesis), which is one of its descendants: one base predicate cannot
//! correspond to two target predicates within one mapping.
//!
//! SME v4 keeps, per hypothesis, its descendants and its nogoods (every
//! hypothesis inconsistent with it). Here the nogoods are implicit where they
//! can be: a hypothesis conflicts with a set when it shares a base or target
//! key with a different member (the `L` part). Only what a commutative
//! hypothesis adds beyond that (a base argument whose every remaining choice
//! excludes some pairing) is kept explicitly, as `extra`, inherited upwards.

use candor_kb::{Symbol, Term};
use rustc_hash::FxHashMap;

use crate::case::{Case, ItemId, ItemKind};
use crate::sme::lists::{Arena, Lists};
use crate::sme::params::SmeParams;

/// The index of a match hypothesis.
pub(crate) type MhId = u32;

pub(crate) const NONE: u32 = u32::MAX;

/// What a hypothesis pairs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MhKind {
    /// Two entities.
    Entity,
    /// Two expressions with the same predicate.
    Expression,
    /// Two function terms with different functions.
    Function,
    /// Two predicates (of an expression hypothesis).
    Functor,
}

/// One match hypothesis.
#[derive(Clone, Debug)]
pub(crate) struct Mh {
    /// The base item (for a functor hypothesis, its base key).
    pub(crate) base: ItemId,
    /// The target item (for a functor hypothesis, its target key).
    pub(crate) target: ItemId,
    /// The base key: the item, or past the items, the predicate.
    pub(crate) base_key: u32,
    /// The target key, likewise.
    pub(crate) target_key: u32,
    /// What it pairs.
    pub(crate) kind: MhKind,
    /// Its own score before any is inherited, weighted by probability.
    pub(crate) local: f64,
    /// The greater height of its two items.
    pub(crate) order: u32,
    /// Whether its arguments pair in any order.
    pub(crate) commutative: bool,
}

/// All match hypotheses of a base and target, with their structural relations.
pub(crate) struct Hypotheses {
    /// The hypotheses, in the order they were made.
    pub(crate) mhs: Vec<Mh>,
    /// Positional argument hypotheses (settled ones, for a commutative hypothesis).
    pub(crate) args: Arena,
    /// A commutative hypothesis's possible children (losing ones removed).
    pub(crate) possible: Vec<Vec<MhId>>,
    /// Each expression hypothesis's functor hypothesis, or `NONE`.
    pub(crate) functor: Vec<MhId>,
    /// Every hypothesis having this one as an argument or possible child.
    pub(crate) parents: Lists,
    /// Some argument pair cannot align.
    pub(crate) incomplete: Vec<bool>,
    /// Its descendants are not one-to-one (found only for complete hypotheses).
    pub(crate) inconsistent: Vec<bool>,
    /// The hypothesis with its descendants, sorted.
    pub(crate) descendants: Arena,
    /// Nogoods beyond sharing a key with a descendant, sorted.
    pub(crate) extra: Vec<Vec<MhId>>,
    /// Its score with trickle-down from every parent (SME v4's global evaluation).
    pub(crate) score: Vec<f64>,
    /// The hypotheses of each base key.
    pub(crate) by_base: Lists,
    /// The hypotheses of each target key.
    pub(crate) by_target: Lists,
    /// A commutative hypothesis's base argument items (empty for others).
    pub(crate) base_args: Vec<Box<[ItemId]>>,
    /// A commutative hypothesis's target argument items (empty for others).
    pub(crate) target_args: Vec<Box<[ItemId]>>,
}

impl Hypotheses {
    /// Builds every hypothesis between `base` and `target`, their structure and global scores.
    pub(crate) fn build(base: &Case, target: &Case, params: &SmeParams) -> Hypotheses {
        let mut builder = Builder::new(base, target, params);
        builder.identical_predicates();
        let mut hyps = builder.finish();
        hyps.propagate_incompleteness();
        hyps.structural_relations();
        hyps.filter_commutative_children();
        hyps.evaluate(params);
        hyps
    }

    /// How many hypotheses there are, functor hypotheses included.
    pub(crate) fn count(&self) -> usize {
        self.mhs.len()
    }

    /// Inconsistent or incomplete.
    pub(crate) fn losing(&self, m: MhId) -> bool {
        self.inconsistent[m as usize] || self.incomplete[m as usize]
    }

    /// The roots of kernels: complete, consistent, non-functor hypotheses
    /// none of whose parents is complete and consistent (entity pairs included).
    pub(crate) fn kernel_roots(&self) -> Vec<MhId> {
        (0..self.mhs.len() as MhId)
            .filter(|&m| {
                !self.losing(m)
                    && self.mhs[m as usize].kind != MhKind::Functor
                    && self.parents.get(m).iter().all(|&p| self.losing(p))
            })
            .collect()
    }

    /// The argument hypotheses a parent passes its score to within a mapping.
    pub(crate) fn score_children(&self, m: MhId) -> &[MhId] {
        let m = m as usize;
        if self.mhs[m].commutative && self.args.get(m as MhId).is_empty() {
            &self.possible[m]
        } else {
            self.args.get(m as MhId)
        }
    }

    /// Every hypothesis sharing a key with `m` (its local nogoods).
    fn local_nogoods(&self, m: MhId, out: &mut Vec<MhId>) {
        let mh = &self.mhs[m as usize];
        out.extend(self.by_base.get(mh.base_key).iter().filter(|&&x| x != m));
        out.extend(
            self.by_target
                .get(mh.target_key)
                .iter()
                .filter(|&&x| x != m),
        );
    }

    /// True when `y` is a nogood of `m`: shares a key with one of its
    /// descendants without being it, or is one of its extra nogoods.
    fn is_nogood_of(&self, y: MhId, m: MhId, keys: &KeyTable) -> bool {
        keys.conflicts(self, y) || self.extra[m as usize].binary_search(&y).is_ok()
    }

    fn propagate_incompleteness(&mut self) {
        let mut stack: Vec<MhId> = (0..self.mhs.len() as MhId)
            .filter(|&m| self.incomplete[m as usize])
            .collect();
        while let Some(m) = stack.pop() {
            for i in 0..self.parents.get(m).len() {
                let p = self.parents.get(m)[i];
                // SME v4 leaves a commutative parent to drop the losing child instead.
                if !self.incomplete[p as usize] && !self.mhs[p as usize].commutative {
                    self.incomplete[p as usize] = true;
                    stack.push(p);
                }
            }
        }
    }

    /// Descendants and nogoods, children first, marking hypotheses whose descendants clash.
    fn structural_relations(&mut self) {
        let mut order: Vec<MhId> = (0..self.mhs.len() as MhId).collect();
        order.sort_by_key(|&m| self.mhs[m as usize].order);
        let mut keys = KeyTable::default();
        let mut desc = Vec::new();
        for &m in &order {
            let mu = m as usize;
            desc.clear();
            desc.push(m);
            let mut extra = Vec::new();
            if self.functor[mu] != NONE {
                desc.push(self.functor[mu]);
            }
            if self.mhs[mu].commutative {
                self.commutative_relations(m, &mut desc, &mut extra, &mut keys);
            }
            self.add_relations_of(self.args.get(m), &mut desc, &mut extra);
            self.descendants.set(m, &desc);
            self.extra[mu] = extra;
            // An incomplete hypothesis loses anyway: whether it is also
            // inconsistent is never asked.
            self.inconsistent[mu] = !self.incomplete[mu] && !self.self_consistent(m, &mut keys);
        }
    }

    /// A commutative hypothesis's descendants and nogoods: for each argument,
    /// what every one of its possible pairings has in common.
    fn commutative_relations(
        &self,
        m: MhId,
        desc: &mut Vec<MhId>,
        extra: &mut Vec<MhId>,
        keys: &mut KeyTable,
    ) {
        for choices in self.choice_sets(m, &self.possible[m as usize]) {
            let Some((&first, rest)) = choices.split_first() else {
                continue;
            };
            let mut common = self.descendants.get(first).to_vec();
            for &c in rest {
                let other = self.descendants.get(c);
                common.retain(|x| other.binary_search(x).is_ok());
            }
            desc.extend_from_slice(&common);
            if rest.is_empty() {
                extra.extend_from_slice(&self.extra[first as usize]);
                continue;
            }
            let mut nogoods = Vec::new();
            for &d in self.descendants.get(first) {
                self.local_nogoods(d, &mut nogoods);
            }
            nogoods.extend_from_slice(&self.extra[first as usize]);
            nogoods.sort_unstable();
            nogoods.dedup();
            for &c in rest {
                keys.fill(self, self.descendants.get(c));
                nogoods.retain(|&y| self.is_nogood_of(y, c, keys));
                keys.clear();
            }
            extra.extend_from_slice(&nogoods);
        }
    }

    /// The choice sets of a commutative hypothesis: for each base argument and
    /// each target argument, the children pairing it (an argument given twice
    /// has an empty set for its second place, as in SME v4).
    pub(crate) fn choice_sets(&self, m: MhId, children: &[MhId]) -> Vec<Vec<MhId>> {
        let side = |args: &[ItemId], item_of: &dyn Fn(&Mh) -> ItemId| -> Vec<Vec<MhId>> {
            args.iter()
                .enumerate()
                .map(|(i, &x)| {
                    if args[..i].contains(&x) {
                        return Vec::new();
                    }
                    children
                        .iter()
                        .copied()
                        .filter(|&c| item_of(&self.mhs[c as usize]) == x)
                        .collect()
                })
                .collect()
        };
        let mut sets = side(&self.base_args[m as usize], &|mh| mh.base);
        sets.extend(side(&self.target_args[m as usize], &|mh| mh.target));
        sets
    }

    /// Whether `m`'s descendants are one-to-one and none is one of its nogoods.
    fn self_consistent(&self, m: MhId, keys: &mut KeyTable) -> bool {
        let ok = keys.fill(self, self.descendants.get(m))
            && !self.extra[m as usize]
                .iter()
                .any(|y| self.descendants.get(m).binary_search(y).is_ok());
        keys.clear();
        ok
    }

    /// SME v4's `filter-commutative-mh-children`: drop losing possible
    /// children; an argument left with none makes the hypothesis incomplete;
    /// when every argument has one choice left, they become its arguments.
    fn filter_commutative_children(&mut self) {
        let mut order: Vec<MhId> = (0..self.mhs.len() as MhId)
            .filter(|&m| self.mhs[m as usize].commutative)
            .collect();
        order.sort_by_key(|&m| self.mhs[m as usize].order);
        let mut keys = KeyTable::default();
        for m in order {
            let mu = m as usize;
            let kept: Vec<MhId> = self.possible[mu]
                .iter()
                .copied()
                .filter(|&c| !self.losing(c))
                .collect();
            self.possible[mu] = kept;
            let sets = self.choice_sets(m, &self.possible[mu]);
            if sets.iter().any(Vec::is_empty) {
                self.incomplete[mu] = true;
                continue;
            }
            if sets.iter().all(|s| s.len() == 1) {
                let n_base = self.base_arg_count(m);
                let settled: Vec<MhId> = sets[..n_base].iter().map(|s| s[0]).collect();
                self.absorb(m, &settled);
                self.args.set(m, &settled);
                if !self.self_consistent(m, &mut keys) {
                    self.inconsistent[mu] = true;
                }
                self.propagate_upward(m, &mut keys);
            }
        }
    }

    /// Adds the descendants and extra nogoods of `from` to those of `m`.
    fn absorb(&mut self, m: MhId, from: &[MhId]) {
        let mut desc = self.descendants.get(m).to_vec();
        let mut extra = std::mem::take(&mut self.extra[m as usize]);
        self.add_relations_of(from, &mut desc, &mut extra);
        self.descendants.set(m, &desc);
        self.extra[m as usize] = extra;
    }

    /// Adds the descendants and extra nogoods of `from` to `desc` and
    /// `extra`, leaving both sorted and without repeats.
    fn add_relations_of(&self, from: &[MhId], desc: &mut Vec<MhId>, extra: &mut Vec<MhId>) {
        for &a in from {
            desc.extend_from_slice(self.descendants.get(a));
            extra.extend_from_slice(&self.extra[a as usize]);
        }
        desc.sort_unstable();
        desc.dedup();
        extra.sort_unstable();
        extra.dedup();
    }

    fn base_arg_count(&self, m: MhId) -> usize {
        self.base_args[m as usize].len()
    }

    /// Adds a settled commutative hypothesis's descendants and nogoods to every ancestor.
    fn propagate_upward(&mut self, m: MhId, keys: &mut KeyTable) {
        let mut seen = rustc_hash::FxHashSet::default();
        let mut queue: Vec<MhId> = self.parents.get(m).to_vec();
        while let Some(p) = queue.pop() {
            if !seen.insert(p) {
                continue;
            }
            let pu = p as usize;
            self.absorb(p, &[m]);
            if !self.self_consistent(p, keys) {
                self.inconsistent[pu] = true;
            }
            queue.extend_from_slice(self.parents.get(p));
        }
    }

    /// SME v4's global structural evaluation: each hypothesis scores its
    /// local score plus the trickle-down factor times the scores of its
    /// parents, taking parents best first and only one per base item and per
    /// target item. These are the scores the merge works with.
    fn evaluate(&mut self, params: &SmeParams) {
        let mut order: Vec<MhId> = (0..self.mhs.len() as MhId)
            .filter(|&m| !self.losing(m))
            .collect();
        order.sort_by_key(|&m| std::cmp::Reverse(self.mhs[m as usize].order));
        let mut used_base = Vec::new();
        let mut used_target = Vec::new();
        let mut parents = Vec::new();
        for m in order {
            let mu = m as usize;
            let mut s = self.mhs[mu].local;
            if self.mhs[mu].kind != MhKind::Functor {
                parents.clear();
                parents.extend_from_slice(self.parents.get(m));
                parents.sort_by(|a: &MhId, b: &MhId| {
                    self.score[*b as usize].total_cmp(&self.score[*a as usize])
                });
                used_base.clear();
                used_target.clear();
                for &p in &parents {
                    let (pb, pt) = (self.mhs[p as usize].base, self.mhs[p as usize].target);
                    if used_base.contains(&pb) || used_target.contains(&pt) {
                        continue;
                    }
                    used_base.push(pb);
                    used_target.push(pt);
                    s += params.trickle_down * self.score[p as usize];
                }
            }
            if let Some(cap) = params.max_local_score {
                s = s.min(cap);
            }
            self.score[mu] = s;
        }
    }
}

/// Which hypotheses of a set hold each base and target key, to answer
/// "does this hypothesis share a key with a different member?" in constant time.
/// A key's entries count only when stamped with the current generation, so
/// forgetting the set is one increment.
#[derive(Default)]
pub(crate) struct KeyTable {
    base: Vec<KeyEntry>,
    target: Vec<KeyEntry>,
    generation: u32,
}

/// The first holder of a key and how many hold it, valid in one generation.
#[derive(Clone, Copy, Default)]
struct KeyEntry {
    generation: u32,
    first: MhId,
    count: u32,
}

impl KeyEntry {
    /// Counts `m` as a holder; false when a different hypothesis held it already.
    fn hold(&mut self, m: MhId, generation: u32) -> bool {
        if self.generation != generation {
            *self = KeyEntry {
                generation,
                first: m,
                count: 1,
            };
            return true;
        }
        self.count += 1;
        self.first == m
    }

    /// True when a hypothesis other than `y` holds the key.
    fn held_by_other(&self, y: MhId, generation: u32) -> bool {
        self.generation == generation && (self.count > 1 || self.first != y)
    }
}

impl KeyTable {
    /// Records `set`; true when no two of its members share a key.
    pub(crate) fn fill(&mut self, hyps: &Hypotheses, set: &[MhId]) -> bool {
        if self.generation == 0 {
            // Generation 0 is what fresh entries carry: never current.
            self.generation = 1;
        }
        if self.base.len() < hyps.by_base.len() {
            self.base.resize(hyps.by_base.len(), KeyEntry::default());
        }
        if self.target.len() < hyps.by_target.len() {
            self.target
                .resize(hyps.by_target.len(), KeyEntry::default());
        }
        let generation = self.generation;
        let mut one_to_one = true;
        for &m in set {
            let mh = &hyps.mhs[m as usize];
            one_to_one &= self.base[mh.base_key as usize].hold(m, generation);
            one_to_one &= self.target[mh.target_key as usize].hold(m, generation);
        }
        one_to_one
    }

    /// True when `y` shares a base or target key with a recorded hypothesis other than itself.
    pub(crate) fn conflicts(&self, hyps: &Hypotheses, y: MhId) -> bool {
        let mh = &hyps.mhs[y as usize];
        let held = |entries: &[KeyEntry], k: u32| {
            entries
                .get(k as usize)
                .is_some_and(|e| e.held_by_other(y, self.generation))
        };
        held(&self.base, mh.base_key) || held(&self.target, mh.target_key)
    }

    /// Forgets every recorded hypothesis.
    pub(crate) fn clear(&mut self) {
        self.generation += 1;
    }
}

struct Builder<'a> {
    base: &'a Case,
    target: &'a Case,
    params: &'a SmeParams,
    mhs: Vec<Mh>,
    args: Arena,
    /// Argument hypotheses of the expressions being aligned, innermost last.
    arg_stack: Vec<MhId>,
    possible: Vec<Vec<MhId>>,
    functor: Vec<MhId>,
    /// (child, parent) pairs, in the order they were found.
    parent_pairs: Vec<(MhId, MhId)>,
    incomplete: Vec<bool>,
    base_args: Vec<Box<[ItemId]>>,
    target_args: Vec<Box<[ItemId]>>,
    index: FxHashMap<(ItemId, ItemId), MhId>,
    functor_index: FxHashMap<(Symbol, Symbol), MhId>,
    base_functors: FxHashMap<Symbol, u32>,
    target_functors: FxHashMap<Symbol, u32>,
}

impl<'a> Builder<'a> {
    fn new(base: &'a Case, target: &'a Case, params: &'a SmeParams) -> Builder<'a> {
        Builder {
            base,
            target,
            params,
            mhs: Vec::new(),
            args: Arena::default(),
            arg_stack: Vec::new(),
            possible: Vec::new(),
            functor: Vec::new(),
            parent_pairs: Vec::new(),
            incomplete: Vec::new(),
            base_args: Vec::new(),
            target_args: Vec::new(),
            index: FxHashMap::default(),
            functor_index: FxHashMap::default(),
            base_functors: FxHashMap::default(),
            target_functors: FxHashMap::default(),
        }
    }

    fn reserve(&mut self, n: usize) {
        self.mhs.reserve(n);
        self.possible.reserve(n);
        self.functor.reserve(n);
        self.incomplete.reserve(n);
        self.base_args.reserve(n);
        self.target_args.reserve(n);
        self.parent_pairs.reserve(n);
        self.index.reserve(n);
    }

    fn push(&mut self, mh: Mh) -> MhId {
        let id = self.mhs.len() as MhId;
        self.mhs.push(mh);
        self.possible.push(Vec::new());
        self.functor.push(NONE);
        self.incomplete.push(false);
        self.base_args.push(Box::default());
        self.target_args.push(Box::default());
        id
    }

    /// Every pair of expressions with the same predicate and argument count,
    /// then every argument pair they need, in SME v4's order: its
    /// expression bins hold the newest predicate first and, within a bin, the
    /// newest expression first. The order decides ties later on.
    fn identical_predicates(&mut self) {
        let bins = |case: &Case| -> Vec<(Symbol, Vec<ItemId>)> {
            let mut bins: Vec<(Symbol, Vec<ItemId>)> = Vec::new();
            let mut at: FxHashMap<Symbol, usize> = FxHashMap::default();
            for (id, item) in case.items.iter().enumerate() {
                if let Some(f) = item.functor() {
                    let i = *at.entry(f).or_insert_with(|| {
                        bins.push((f, Vec::new()));
                        bins.len() - 1
                    });
                    bins[i].1.push(id as ItemId);
                }
            }
            bins.reverse();
            for bin in &mut bins {
                bin.1.reverse();
            }
            bins
        };
        let target_bins: FxHashMap<Symbol, Vec<ItemId>> = bins(self.target).into_iter().collect();
        let base_bins = bins(self.base);
        // Room for every expression pair and as many argument pairs again
        // as a first guess, so that the tables seldom move while they grow.
        let pairs: usize = base_bins
            .iter()
            .filter_map(|(f, items)| Some(items.len() * target_bins.get(f)?.len()))
            .sum();
        self.reserve(pairs + pairs / 2);
        for (f, base_items) in base_bins {
            let Some(targets) = target_bins.get(&f) else {
                continue;
            };
            for &b in &base_items {
                for &t in targets {
                    let arity = self.base.items[b as usize].args().len();
                    if self.target.items[t as usize].args().len() == arity {
                        self.find_or_make(b, t, MhKind::Expression);
                    }
                }
            }
        }
    }

    /// How two arguments may align, if they may (SME v4's `arguments-alignable?`).
    /// Numbers and strings stand for themselves, so they align only with an
    /// equal number or string.
    fn alignable(&self, x: ItemId, y: ItemId) -> Option<MhKind> {
        let (bx, ty) = (&self.base.items[x as usize], &self.target.items[y as usize]);
        match (&bx.kind, &ty.kind) {
            (ItemKind::Entity(a), ItemKind::Entity(b)) => (is_literal(a) == is_literal(b)
                && (!is_literal(a) || a == b))
                .then_some(MhKind::Entity),
            (
                ItemKind::Expr {
                    functor: f,
                    args: a,
                },
                ItemKind::Expr {
                    functor: g,
                    args: b,
                },
            ) => {
                if a.len() != b.len() {
                    None
                } else if f == g {
                    Some(MhKind::Expression)
                } else if bx.is_function() && ty.is_function() {
                    Some(MhKind::Function)
                } else {
                    None
                }
            }
            _ => None,
        }
    }

    fn find_or_make(&mut self, b: ItemId, t: ItemId, kind: MhKind) -> MhId {
        if let Some(&m) = self.index.get(&(b, t)) {
            return m;
        }
        let bi = &self.base.items[b as usize];
        let local = match kind {
            MhKind::Entity | MhKind::Functor => 0.0,
            MhKind::Expression => self.params.same_functor,
            MhKind::Function => self.params.same_function,
        };
        let weight =
            1.0 - (self.base.probability[b as usize] - self.target.probability[t as usize]).abs();
        let commutative = kind != MhKind::Entity && bi.info.commutative;
        // SME v4 makes an ordered hypothesis's arguments before it, and a
        // commutative one before its arguments.
        let positional = if kind == MhKind::Entity || commutative {
            None
        } else {
            Some(self.align_positional(b, t))
        };
        let (bi, ti) = (&self.base.items[b as usize], &self.target.items[t as usize]);
        let m = self.push(Mh {
            base: b,
            target: t,
            base_key: b,
            target_key: t,
            kind,
            local: local * weight,
            order: bi.height.max(ti.height),
            commutative,
        });
        self.index.insert((b, t), m);
        if let (Some(f), Some(g)) = (bi.functor(), ti.functor()) {
            self.functor[m as usize] = self.functor_mh(f, g);
        }
        match positional {
            Some(Some(start)) => {
                let args = &self.arg_stack[start..];
                self.parent_pairs.extend(args.iter().map(|&a| (a, m)));
                self.args.set(m, args);
                self.arg_stack.truncate(start);
            }
            Some(None) => self.incomplete[m as usize] = true,
            None if commutative => self.expand_commutative(m),
            None => {}
        }
        m
    }

    /// The hypotheses of each argument pair of `b` and `t`, made as needed,
    /// left on the argument stack from the returned position on; `None` when
    /// some pair cannot align (SME v4's `create-argument-expansion`).
    fn align_positional(&mut self, b: ItemId, t: ItemId) -> Option<usize> {
        let (base, target) = (self.base, self.target);
        let b_args = base.items[b as usize].args();
        let t_args = target.items[t as usize].args();
        if b_args.len() != t_args.len() {
            return None;
        }
        // Arguments made on the way use the stack above `start` and leave it as they found it.
        let start = self.arg_stack.len();
        let mut complete = true;
        for (&x, &y) in b_args.iter().zip(t_args.iter()) {
            match self.alignable(x, y) {
                Some(kind) => {
                    let a = self.find_or_make(x, y, kind);
                    if !self.arg_stack[start..].contains(&a) {
                        self.arg_stack.push(a);
                    }
                }
                None => complete = false,
            }
        }
        if !complete {
            self.arg_stack.truncate(start);
        }
        complete.then_some(start)
    }

    fn functor_mh(&mut self, f: Symbol, g: Symbol) -> MhId {
        if let Some(&m) = self.functor_index.get(&(f, g)) {
            return m;
        }
        let next = self.base_functors.len() as u32;
        let bk = self.base.items.len() as u32 + *self.base_functors.entry(f).or_insert(next);
        let next = self.target_functors.len() as u32;
        let tk = self.target.items.len() as u32 + *self.target_functors.entry(g).or_insert(next);
        let m = self.push(Mh {
            base: bk,
            target: tk,
            base_key: bk,
            target_key: tk,
            kind: MhKind::Functor,
            local: 0.0,
            order: 0,
            commutative: false,
        });
        self.functor_index.insert((f, g), m);
        m
    }

    /// Pairs every alignable argument of commutative hypothesis `m` as a
    /// possible child; with arguments left unpaired it is incomplete (SME v4's
    /// `create-commutative-argument-expansion` and its reality check).
    fn expand_commutative(&mut self, m: MhId) {
        let Mh { base, target, .. } = self.mhs[m as usize];
        let (base_case, target_case) = (self.base, self.target);
        let b_args = base_case.items[base as usize].args();
        let t_args = target_case.items[target as usize].args();
        let mut aligned_b = vec![false; b_args.len()];
        let mut aligned_t = vec![false; t_args.len()];
        for (i, &x) in b_args.iter().enumerate() {
            for (j, &y) in t_args.iter().enumerate() {
                if let Some(kind) = self.alignable(x, y) {
                    let c = self.find_or_make(x, y, kind);
                    if !self.possible[m as usize].contains(&c) {
                        self.possible[m as usize].push(c);
                        self.parent_pairs.push((c, m));
                    }
                    aligned_b[i] = true;
                    aligned_t[j] = true;
                }
            }
        }
        let missing_b = aligned_b.contains(&false);
        let missing_t = aligned_t.contains(&false);
        let base_n_ary = self.base.items[base as usize].info.n_ary;
        let target_n_ary = self.target.items[target as usize].info.n_ary;
        self.incomplete[m as usize] = match (base_n_ary, target_n_ary) {
            (true, true) => missing_b || missing_t,
            (true, false) => missing_t,
            (false, true) => missing_b,
            (false, false) => missing_b && missing_t,
        };
        self.base_args[m as usize] = b_args.into();
        self.target_args[m as usize] = t_args.into();
    }

    fn finish(self) -> Hypotheses {
        let n = self.mhs.len();
        let base_keys = self.base.items.len() + self.base_functors.len();
        let target_keys = self.target.items.len() + self.target_functors.len();
        let numbered = || self.mhs.iter().zip(0..);
        let by_base = Lists::build(base_keys, numbered().map(|(mh, m)| (mh.base_key, m)));
        let by_target = Lists::build(target_keys, numbered().map(|(mh, m)| (mh.target_key, m)));
        Hypotheses {
            mhs: self.mhs,
            args: self.args,
            possible: self.possible,
            functor: self.functor,
            parents: Lists::build(n, self.parent_pairs.iter().copied()),
            incomplete: self.incomplete,
            inconsistent: vec![false; n],
            descendants: Arena::new(n),
            extra: vec![Vec::new(); n],
            score: vec![0.0; n],
            by_base,
            by_target,
            base_args: self.base_args,
            target_args: self.target_args,
        }
    }
}

fn is_literal(term: &Term) -> bool {
    matches!(term, Term::Int(_) | Term::Dec(_) | Term::Str(_))
}
