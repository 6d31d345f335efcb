//! Match hypotheses and their structural consistency.
//!
//! Hypotheses pair base and target expressions with identical predicates,
//! non-identical functions whose parents align, and the entities their
//! arguments align. Each is then checked, children first, for structural
//! consistency: every argument pair must have a consistent hypothesis, and a
//! hypothesis together with its descendants must be one-to-one.

use candor_kb::Symbol;
use rustc_hash::{FxHashMap, FxHashSet};

use crate::case::{Case, ItemId, ItemKind};
use crate::sme::params::SmeParams;

/// The index of a match hypothesis; ids grow with the height of the base item,
/// so a hypothesis's arguments always have smaller ids than it.
pub(crate) type MhId = u32;

/// What a hypothesis pairs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MhKind {
    /// Two entities.
    Entity,
    /// Two expressions with the same predicate.
    Expression,
    /// Two function terms with different functions.
    Function,
}

/// One match hypothesis.
#[derive(Clone, Debug)]
pub(crate) struct Mh {
    /// The base item.
    pub(crate) base: ItemId,
    /// The target item.
    pub(crate) target: ItemId,
    /// What it pairs.
    pub(crate) kind: MhKind,
    /// Its own score before any is inherited from parents, weighted by probability.
    pub(crate) local: f64,
    /// Whether it pairs two function terms.
    pub(crate) terms: bool,
}

#[derive(Clone, Debug)]
enum ArgLinks {
    None,
    /// The hypothesis for each argument position, if there is one.
    Positional(Vec<Option<MhId>>),
    /// Every pairing of a commutative predicate's arguments that has a hypothesis.
    Commutative {
        arity: (usize, usize),
        candidates: Vec<(usize, usize, MhId)>,
    },
}

/// All match hypotheses of a base and target, with their consistency.
pub(crate) struct Hypotheses {
    /// The hypotheses, by id.
    pub(crate) mhs: Vec<Mh>,
    /// How many distinct functor pairs the expression hypotheses use.
    pub(crate) functor_pairs: FxHashSet<(Symbol, Symbol)>,
    /// Whether each hypothesis is structurally consistent.
    pub(crate) consistent: Vec<bool>,
    /// The argument hypotheses each consistent hypothesis rests on.
    pub(crate) children: Vec<Vec<MhId>>,
    /// The consistent hypotheses resting on each hypothesis.
    pub(crate) parents: Vec<Vec<MhId>>,
    /// Each consistent hypothesis with all its descendants, sorted.
    pub(crate) descendants: Vec<Vec<MhId>>,
}

const NONE: u32 = u32::MAX;

impl Hypotheses {
    /// Builds every hypothesis between `base` and `target` and checks its consistency.
    pub(crate) fn build(base: &Case, target: &Case, params: &SmeParams) -> Hypotheses {
        let mut builder = Builder {
            base,
            target,
            params,
            mhs: Vec::new(),
            links: Vec::new(),
            index: FxHashMap::default(),
        };
        builder.identical_predicates();
        builder.link_arguments();
        let Builder { mhs, links, .. } = builder;
        let (mhs, links) = renumber_by_height(base, mhs, links);
        let functor_pairs = mhs
            .iter()
            .filter(|m| m.kind != MhKind::Entity)
            .filter_map(|m| {
                Some((
                    base.items[m.base as usize].functor()?,
                    target.items[m.target as usize].functor()?,
                ))
            })
            .collect();
        let mut hyps = Hypotheses {
            consistent: vec![false; mhs.len()],
            children: vec![Vec::new(); mhs.len()],
            parents: vec![Vec::new(); mhs.len()],
            descendants: vec![Vec::new(); mhs.len()],
            mhs,
            functor_pairs,
        };
        Consistency::new(base.items.len(), target.items.len()).run(&mut hyps, &links);
        hyps
    }

    /// The total number of hypotheses, counting one per functor pair as SME v4 does.
    pub(crate) fn count(&self) -> usize {
        self.mhs.len() + self.functor_pairs.len()
    }

    /// The roots of kernels: consistent expression hypotheses with no consistent parent.
    pub(crate) fn kernel_roots(&self) -> Vec<MhId> {
        (0..self.mhs.len() as MhId)
            .filter(|&m| {
                self.consistent[m as usize]
                    && self.mhs[m as usize].kind != MhKind::Entity
                    && self.parents[m as usize].is_empty()
            })
            .collect()
    }
}

struct Builder<'a> {
    base: &'a Case,
    target: &'a Case,
    params: &'a SmeParams,
    mhs: Vec<Mh>,
    links: Vec<ArgLinks>,
    index: FxHashMap<(ItemId, ItemId), MhId>,
}

impl Builder<'_> {
    fn push(&mut self, base: ItemId, target: ItemId, kind: MhKind) -> MhId {
        let local = match kind {
            MhKind::Entity => 0.0,
            MhKind::Expression => self.params.same_functor,
            MhKind::Function => self.params.same_function,
        };
        let weight = 1.0
            - (self.base.probability[base as usize] - self.target.probability[target as usize])
                .abs();
        let id = self.mhs.len() as MhId;
        let terms = self.base.items[base as usize].is_function()
            && self.target.items[target as usize].is_function();
        self.mhs.push(Mh {
            base,
            target,
            kind,
            local: local * weight,
            terms,
        });
        self.links.push(ArgLinks::None);
        self.index.insert((base, target), id);
        id
    }

    fn identical_predicates(&mut self) {
        let mut by_functor: FxHashMap<Symbol, Vec<ItemId>> = FxHashMap::default();
        for (t, item) in self.target.items.iter().enumerate() {
            if let Some(f) = item.functor() {
                by_functor.entry(f).or_default().push(t as ItemId);
            }
        }
        for (b, item) in self.base.items.iter().enumerate() {
            let Some(f) = item.functor() else { continue };
            if let Some(targets) = by_functor.get(&f) {
                let arity = item.args().len();
                for &t in targets {
                    // SME pairs identical predicates only when their argument counts agree.
                    if self.target.items[t as usize].args().len() == arity {
                        self.push(b as ItemId, t, MhKind::Expression);
                    }
                }
            }
        }
    }

    /// Pairs the arguments of every expression hypothesis, creating entity and
    /// function hypotheses as they are needed (and the arguments of those in turn).
    fn link_arguments(&mut self) {
        let mut next = 0;
        while next < self.mhs.len() {
            let Mh {
                base, target, kind, ..
            } = self.mhs[next];
            if kind != MhKind::Entity {
                let b_item = &self.base.items[base as usize];
                let t_item = &self.target.items[target as usize];
                let (b_args, t_args) = (b_item.args(), t_item.args());
                let links = if b_item.info.commutative && t_item.info.commutative {
                    let mut candidates = Vec::new();
                    for (i, &x) in b_args.iter().enumerate() {
                        for (j, &y) in t_args.iter().enumerate() {
                            if let Some(m) = self.link(x, y) {
                                candidates.push((i, j, m));
                            }
                        }
                    }
                    ArgLinks::Commutative {
                        arity: (b_args.len(), t_args.len()),
                        candidates,
                    }
                } else {
                    // Paired expressions always agree in argument count.
                    ArgLinks::Positional(
                        b_args
                            .iter()
                            .zip(t_args)
                            .map(|(&x, &y)| self.link(x, y))
                            .collect(),
                    )
                };
                self.links[next] = links;
            }
            next += 1;
        }
    }

    fn link(&mut self, x: ItemId, y: ItemId) -> Option<MhId> {
        let (bx, ty) = (&self.base.items[x as usize], &self.target.items[y as usize]);
        match (&bx.kind, &ty.kind) {
            (ItemKind::Entity(_), ItemKind::Entity(_)) => Some(
                self.index
                    .get(&(x, y))
                    .copied()
                    .unwrap_or_else(|| self.push(x, y, MhKind::Entity)),
            ),
            (ItemKind::Expr { functor: f, .. }, ItemKind::Expr { functor: g, .. }) => {
                if f == g {
                    self.index.get(&(x, y)).copied()
                } else if bx.is_function() && ty.is_function() && bx.args().len() == ty.args().len()
                {
                    Some(
                        self.index
                            .get(&(x, y))
                            .copied()
                            .unwrap_or_else(|| self.push(x, y, MhKind::Function)),
                    )
                } else {
                    None
                }
            }
            _ => None,
        }
    }
}

/// Renumbers hypotheses so that ids grow with the base item's height.
fn renumber_by_height(base: &Case, mhs: Vec<Mh>, links: Vec<ArgLinks>) -> (Vec<Mh>, Vec<ArgLinks>) {
    let mut order: Vec<MhId> = (0..mhs.len() as MhId).collect();
    order.sort_by_key(|&m| base.items[mhs[m as usize].base as usize].height);
    let mut new_id = vec![0; mhs.len()];
    for (new, &old) in order.iter().enumerate() {
        new_id[old as usize] = new as MhId;
    }
    let remap = |m: MhId| new_id[m as usize];
    let mut out_mhs = Vec::with_capacity(mhs.len());
    let mut out_links = Vec::with_capacity(mhs.len());
    for &old in &order {
        out_mhs.push(mhs[old as usize].clone());
        out_links.push(match &links[old as usize] {
            ArgLinks::None => ArgLinks::None,
            ArgLinks::Positional(args) => {
                ArgLinks::Positional(args.iter().map(|a| a.map(remap)).collect())
            }
            ArgLinks::Commutative { arity, candidates } => ArgLinks::Commutative {
                arity: *arity,
                candidates: candidates
                    .iter()
                    .map(|&(i, j, m)| (i, j, remap(m)))
                    .collect(),
            },
        });
    }
    (out_mhs, out_links)
}

/// The one-to-one bookkeeping of a set of hypotheses being grown.
struct Consistency {
    base_to: Vec<u32>,
    target_to: Vec<u32>,
    touched: Vec<MhId>,
    scratch: Vec<MhId>,
}

impl Consistency {
    fn new(base_items: usize, target_items: usize) -> Consistency {
        Consistency {
            base_to: vec![NONE; base_items],
            target_to: vec![NONE; target_items],
            touched: Vec::new(),
            scratch: Vec::new(),
        }
    }

    fn run(&mut self, hyps: &mut Hypotheses, links: &[ArgLinks]) {
        let support = positional_support(hyps.mhs.len(), links);
        for (m, link) in links.iter().enumerate() {
            let children = match link {
                ArgLinks::None => Some(Vec::new()),
                ArgLinks::Positional(args) => {
                    // A function term denotes a thing, so two function terms may
                    // correspond even where an argument pair cannot (SME v4 counts
                    // such pairs as kernels of their own).
                    let terms = hyps.mhs[m].terms;
                    let all: Option<Vec<MhId>> = args
                        .iter()
                        .filter(|a| !(terms && a.is_none()))
                        .map(|a| a.filter(|&c| hyps.consistent[c as usize]))
                        .collect();
                    all.filter(|children| self.union_is_one_to_one(hyps, children, m as MhId))
                }
                ArgLinks::Commutative { arity, candidates } => {
                    self.assign_commutative(hyps, *arity, candidates, &support, m as MhId)
                }
            };
            if let Some(mut children) = children {
                // `union_is_one_to_one` left the sorted union (with `m`) in `scratch`.
                if children.is_empty() {
                    self.scratch.clear();
                    self.scratch.push(m as MhId);
                }
                hyps.descendants[m] = std::mem::take(&mut self.scratch);
                children.sort_unstable();
                children.dedup();
                for &c in &children {
                    hyps.parents[c as usize].push(m as MhId);
                }
                hyps.children[m] = children;
                hyps.consistent[m] = true;
            }
        }
    }

    /// True when `m` with the descendants of `children` is one-to-one; leaves that set in `scratch`.
    fn union_is_one_to_one(&mut self, hyps: &Hypotheses, children: &[MhId], m: MhId) -> bool {
        self.scratch.clear();
        for &c in children {
            self.scratch
                .extend_from_slice(&hyps.descendants[c as usize]);
        }
        self.scratch.push(m);
        self.scratch.sort_unstable();
        self.scratch.dedup();
        let ok = self.try_add(hyps, 0);
        self.undo(hyps);
        ok
    }

    /// Adds `scratch[from..]` to the bookkeeping, stopping at the first conflict.
    fn try_add(&mut self, hyps: &Hypotheses, from: usize) -> bool {
        for k in from..self.scratch.len() {
            let mh = &hyps.mhs[self.scratch[k] as usize];
            let (b, t) = (mh.base as usize, mh.target as usize);
            match (self.base_to[b], self.target_to[t]) {
                (NONE, NONE) => {
                    self.base_to[b] = mh.target;
                    self.target_to[t] = mh.base;
                    self.touched.push(self.scratch[k]);
                }
                (bt, tb) if bt == mh.target && tb == mh.base => {}
                _ => return false,
            }
        }
        true
    }

    fn undo(&mut self, hyps: &Hypotheses) {
        for m in self.touched.drain(..) {
            let mh = &hyps.mhs[m as usize];
            self.base_to[mh.base as usize] = NONE;
            self.target_to[mh.target as usize] = NONE;
        }
    }

    /// Chooses how a commutative expression's arguments pair up: a one-to-one
    /// assignment of consistent argument hypotheses, preferring those that
    /// other (ordered) expressions also support.
    fn assign_commutative(
        &mut self,
        hyps: &Hypotheses,
        arity: (usize, usize),
        candidates: &[(usize, usize, MhId)],
        support: &[u32],
        m: MhId,
    ) -> Option<Vec<MhId>> {
        if arity.0 != arity.1 || arity.0 == 0 {
            return None;
        }
        let mut ranked: Vec<(usize, usize, MhId)> = candidates
            .iter()
            .copied()
            .filter(|&(_, _, c)| hyps.consistent[c as usize])
            .collect();
        ranked.sort_by_key(|&(i, j, c)| (std::cmp::Reverse(support[c as usize]), i != j, i, j));
        let mut row_used = vec![false; arity.0];
        let mut col_used = vec![false; arity.1];
        let mut chosen = Vec::with_capacity(arity.0);
        self.scratch.clear();
        self.scratch.push(m);
        self.try_add(hyps, 0);
        for &(i, j, c) in &ranked {
            if row_used[i] || col_used[j] {
                continue;
            }
            let before = self.scratch.len();
            self.scratch
                .extend_from_slice(&hyps.descendants[c as usize]);
            let mark = self.touched.len();
            if self.try_add(hyps, before) {
                row_used[i] = true;
                col_used[j] = true;
                chosen.push(c);
            } else {
                for m in self.touched.drain(mark..) {
                    let mh = &hyps.mhs[m as usize];
                    self.base_to[mh.base as usize] = NONE;
                    self.target_to[mh.target as usize] = NONE;
                }
                self.scratch.truncate(before);
            }
        }
        self.undo(hyps);
        if chosen.len() != arity.0 {
            return None;
        }
        self.scratch.sort_unstable();
        self.scratch.dedup();
        Some(chosen)
    }
}

/// How many ordered (non-commutative) expression hypotheses use each hypothesis as an argument.
fn positional_support(count: usize, links: &[ArgLinks]) -> Vec<u32> {
    let mut support = vec![0u32; count];
    for link in links {
        if let ArgLinks::Positional(args) = link {
            for c in args.iter().flatten() {
                support[*c as usize] += 1;
            }
        }
    }
    support
}
