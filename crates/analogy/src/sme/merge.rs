//! Kernels and SME v4's greedy merge (Forbus and Oblinger 1990; Forbus et
//! al. 2017).
//!
//! Each kernel is a root hypothesis with its descendants; a commutative
//! hypothesis among them keeps a table of its still-open argument choices,
//! narrowed by every merge and settled ("integrated") once each argument has
//! one choice left. The merge runs in two stages: kernels are grouped by the
//! base root expressions they map (attribute kernels folded into the kernels
//! sharing their entity pair), each group is merged greedily, and then the
//! groups' results are. While merging, a mapping scores the sum of its
//! hypotheses' global scores; the greedy cutoff applies to those, and only
//! the mappings kept are rescored, each counting its own trickle-down.

use std::borrow::Cow;
use std::cell::OnceCell;

use rustc_hash::{FxHashMap, FxHashSet};

use crate::case::{Case, ItemId};
use crate::sme::hypotheses::{Hypotheses, MhId, MhKind, NONE};
use crate::sme::params::SmeParams;

/// A mapping under construction: SME v4's `mapping` object.
#[derive(Clone, Debug)]
pub(crate) struct Gmap {
    /// The kernels it was built from (indexes into the kernel list), sorted.
    pub(crate) kernels: Vec<u32>,
    /// Its hypotheses, sorted.
    pub(crate) members: Vec<MhId>,
    /// The root hypothesis of the kernel it started as.
    pub(crate) root: MhId,
    /// The sum of its hypotheses' global scores.
    pub(crate) score: f64,
    /// How many members hold each key, made when first asked for: most
    /// mappings are only ever checked against the dense mirror of a solution.
    counts: OnceCell<KeyCounts>,
    /// The members' extra nogoods, sorted.
    extra: Vec<MhId>,
    commutatives: Vec<CtEntry>,
    /// Members were appended by [`Gmap::grow`]: unsorted, the counts stale.
    dirty: bool,
}

/// How many members of a mapping hold each base and target key, sorted by key.
#[derive(Clone, Debug)]
struct KeyCounts {
    base: Vec<(u32, u32)>,
    target: Vec<(u32, u32)>,
}

impl KeyCounts {
    fn of(hyps: &Hypotheses, members: &[MhId]) -> KeyCounts {
        let mut base: Vec<u32> = Vec::with_capacity(members.len());
        let mut target: Vec<u32> = Vec::with_capacity(members.len());
        for &m in members {
            base.push(hyps.mhs[m as usize].base_key);
            target.push(hyps.mhs[m as usize].target_key);
        }
        KeyCounts {
            base: counted(base),
            target: counted(target),
        }
    }
}

/// Counts one more holder of `key`.
fn bump(counts: &mut Vec<(u32, u32)>, key: u32) {
    match counts.binary_search_by_key(&key, |&(k, _)| k) {
        Ok(i) => counts[i].1 += 1,
        Err(i) => counts.insert(i, (key, 1)),
    }
}

/// Each key with how often it occurs, sorted by key.
fn counted(mut keys: Vec<u32>) -> Vec<(u32, u32)> {
    keys.sort_unstable();
    let mut out: Vec<(u32, u32)> = Vec::new();
    for k in keys {
        match out.last_mut() {
            Some((last, n)) if *last == k => *n += 1,
            _ => out.push((k, 1)),
        }
    }
    out
}

/// How many hold `key`.
fn count(counts: &[(u32, u32)], key: u32) -> u32 {
    counts
        .binary_search_by_key(&key, |&(k, _)| k)
        .map_or(0, |i| counts[i].1)
}

/// Inserts `x` into the sorted `set`; false when it was there.
fn insert_sorted(set: &mut Vec<MhId>, x: MhId) -> bool {
    match set.binary_search(&x) {
        Ok(_) => false,
        Err(i) => {
            set.insert(i, x);
            true
        }
    }
}

/// The members of the solution being gathered, as flat tables, so that
/// checking a candidate against it costs a lookup per candidate member.
struct Dense {
    member: Vec<bool>,
    base: Vec<u32>,
    target: Vec<u32>,
    loaded: Vec<MhId>,
    /// The kernels one greedy merge has used so far (unset again when it ends).
    kernel_used: Vec<bool>,
}

impl Dense {
    fn new(hyps: &Hypotheses) -> Dense {
        Dense {
            member: vec![false; hyps.mhs.len()],
            base: vec![0; hyps.by_base.len()],
            target: vec![0; hyps.by_target.len()],
            loaded: Vec::new(),
            kernel_used: Vec::new(),
        }
    }

    /// Mirrors every member of `g` not yet mirrored.
    fn sync(&mut self, hyps: &Hypotheses, g: &Gmap) {
        if self.loaded.len() == g.members.len() {
            return;
        }
        for &m in &g.members {
            if !self.member[m as usize] {
                self.add(hyps, m);
            }
        }
    }

    fn add(&mut self, hyps: &Hypotheses, m: MhId) {
        self.member[m as usize] = true;
        let mh = &hyps.mhs[m as usize];
        self.base[mh.base_key as usize] += 1;
        self.target[mh.target_key as usize] += 1;
        self.loaded.push(m);
    }

    fn clashes(&self, hyps: &Hypotheses, y: MhId) -> bool {
        let mh = &hyps.mhs[y as usize];
        let own = u32::from(self.member[y as usize]);
        self.base[mh.base_key as usize] > own || self.target[mh.target_key as usize] > own
    }

    fn clear(&mut self, hyps: &Hypotheses) {
        for m in self.loaded.drain(..) {
            self.member[m as usize] = false;
            let mh = &hyps.mhs[m as usize];
            self.base[mh.base_key as usize] = 0;
            self.target[mh.target_key as usize] = 0;
        }
    }
}

/// One commutative hypothesis's argument choices within a mapping.
#[derive(Clone, Debug)]
enum CtEntry {
    Open { cmh: MhId, sets: Vec<ChoiceSet> },
    Integrated { cmh: MhId, subs: Vec<MhId> },
}

impl CtEntry {
    fn cmh(&self) -> MhId {
        match self {
            CtEntry::Open { cmh, .. } | CtEntry::Integrated { cmh, .. } => *cmh,
        }
    }
}

/// The pairings still open for one argument (`target` side or base side).
#[derive(Clone, Debug)]
struct ChoiceSet {
    target: bool,
    item: ItemId,
    choices: Vec<MhId>,
}

impl Gmap {
    fn empty() -> Gmap {
        Gmap {
            kernels: Vec::new(),
            members: Vec::new(),
            root: NONE,
            score: 0.0,
            counts: OnceCell::new(),
            extra: Vec::new(),
            commutatives: Vec::new(),
            dirty: false,
        }
    }

    /// The kernel of `root` (SME v4's `make-kernel-mapping`).
    fn kernel(hyps: &Hypotheses, root: MhId, index: u32) -> Gmap {
        let mut g = Gmap::empty();
        // Room for the few kernels most merges add.
        g.kernels = Vec::with_capacity(4);
        g.kernels.push(index);
        g.root = root;
        // The descendants are sorted and distinct: they are the members as they are.
        let members = hyps.descendants.get(root);
        g.members = members.to_vec();
        for &m in members {
            g.score += hyps.score[m as usize];
            g.extra.extend_from_slice(&hyps.extra[m as usize]);
        }
        g.extra.sort_unstable();
        g.extra.dedup();
        let cmhs: Vec<MhId> = g
            .members
            .iter()
            .copied()
            .filter(|&m| hyps.mhs[m as usize].commutative)
            .collect();
        for cmh in cmhs {
            let mut sets: Vec<ChoiceSet> = Vec::new();
            for &child in &hyps.possible[cmh as usize] {
                let ok = g.consistent_with_mh(hyps, child);
                let mh = &hyps.mhs[child as usize];
                for (target, item) in [(false, mh.base), (true, mh.target)] {
                    let at = match sets
                        .iter()
                        .position(|s| s.target == target && s.item == item)
                    {
                        Some(at) => at,
                        None => {
                            sets.push(ChoiceSet {
                                target,
                                item,
                                choices: Vec::new(),
                            });
                            sets.len() - 1
                        }
                    };
                    if ok {
                        sets[at].choices.push(child);
                    }
                }
            }
            g.commutatives.push(CtEntry::Open { cmh, sets });
        }
        g.settle_commutatives(hyps);
        g
    }

    fn contains(&self, m: MhId) -> bool {
        self.members.binary_search(&m).is_ok()
    }

    fn add(&mut self, hyps: &Hypotheses, m: MhId) {
        if !insert_sorted(&mut self.members, m) {
            return;
        }
        if let Some(counts) = self.counts.get_mut() {
            let mh = &hyps.mhs[m as usize];
            bump(&mut counts.base, mh.base_key);
            bump(&mut counts.target, mh.target_key);
        }
        self.score += hyps.score[m as usize];
        for &e in &hyps.extra[m as usize] {
            insert_sorted(&mut self.extra, e);
        }
    }

    /// True when `y` shares a key with a different member.
    fn clashes(&self, hyps: &Hypotheses, y: MhId) -> bool {
        let mh = &hyps.mhs[y as usize];
        let own = u32::from(self.contains(y));
        let counts = self
            .counts
            .get_or_init(|| KeyCounts::of(hyps, &self.members));
        count(&counts.base, mh.base_key) > own || count(&counts.target, mh.target_key) > own
    }

    /// True when `y` is one of the mapping's nogoods.
    fn nogood(&self, hyps: &Hypotheses, y: MhId) -> bool {
        self.clashes(hyps, y) || self.extra.binary_search(&y).is_ok()
    }

    /// SME v4's `mutually-consistent?` of a hypothesis and a mapping.
    fn consistent_with_mh(&self, hyps: &Hypotheses, y: MhId) -> bool {
        hyps.descendants
            .get(y)
            .iter()
            .all(|&z| !self.nogood(hyps, z))
            && !hyps.extra[y as usize].iter().any(|&z| self.contains(z))
    }

    /// SME v4's `mappings-mutually-consistent?`.
    pub(crate) fn consistent(&self, hyps: &Hypotheses, other: &Gmap) -> bool {
        let (small, large) = if self.members.len() <= other.members.len() {
            (self, other)
        } else {
            (other, self)
        };
        if small.members.iter().any(|&y| large.clashes(hyps, y)) {
            return false;
        }
        let crosses = |a: &Gmap, b: &Gmap| {
            if a.extra.len() <= b.members.len() {
                a.extra.iter().any(|&y| b.contains(y))
            } else {
                b.members.iter().any(|&y| a.extra.binary_search(&y).is_ok())
            }
        };
        if crosses(self, other) || crosses(other, self) {
            return false;
        }
        if self.commutatives.is_empty() && other.commutatives.is_empty() {
            return true;
        }
        let blocked = |m: &Gmap, table: &[CtEntry]| {
            table.iter().any(|entry| match entry {
                CtEntry::Open { sets, .. } => sets
                    .iter()
                    .any(|s| s.choices.iter().all(|&c| m.nogood(hyps, c))),
                CtEntry::Integrated { .. } => false,
            })
        };
        if blocked(self, &other.commutatives) || blocked(other, &self.commutatives) {
            return false;
        }
        self.commutatives.iter().all(|e1| {
            match other.commutatives.iter().find(|e2| e2.cmh() == e1.cmh()) {
                Some(e2) => entries_consistent(e1, e2),
                None => true,
            }
        })
    }

    /// [`Gmap::consistent`] with a solution whose members `dense` mirrors.
    fn consistent_with_solution(&self, hyps: &Hypotheses, solution: &Gmap, dense: &Dense) -> bool {
        if self.members.iter().any(|&y| dense.clashes(hyps, y)) {
            return false;
        }
        if self.extra.iter().any(|&y| dense.member[y as usize]) {
            return false;
        }
        if !solution.extra.is_empty()
            && self
                .members
                .iter()
                .any(|y| solution.extra.binary_search(y).is_ok())
        {
            return false;
        }
        if self.commutatives.is_empty() && solution.commutatives.is_empty() {
            return true;
        }
        solution.consistent(hyps, self)
    }

    /// SME v4's `merge-mapping-pair`, in place: the union, its commutative
    /// choices narrowed by the union's nogoods and settled where one is left.
    pub(crate) fn absorb(&mut self, hyps: &Hypotheses, other: &Gmap) {
        // SME v4 finds an existing mapping built from the same kernels instead of making one.
        if is_subset(&other.kernels, &self.kernels) {
            return;
        }
        if is_subset(&self.kernels, &other.kernels) {
            *self = other.clone();
            return;
        }
        for &m in &other.members {
            self.add(hyps, m);
        }
        self.take_kernels_of(other);
        if self.commutatives.is_empty() && other.commutatives.is_empty() {
            return;
        }
        self.commutatives.extend(other.commutatives.iter().cloned());
        let mut table = std::mem::take(&mut self.commutatives);
        for entry in &mut table {
            if let CtEntry::Open { sets, .. } = entry {
                for s in sets.iter_mut() {
                    s.choices.retain(|&c| !self.nogood(hyps, c));
                }
            }
        }
        self.commutatives = table;
        self.settle_commutatives(hyps);
    }

    /// [`Gmap::absorb`] for a solution mirrored in `dense`, appending
    /// members without sorting them when no commutative choices are open.
    fn grow(&mut self, hyps: &Hypotheses, other: &Gmap, dense: &mut Dense) {
        if is_subset(&other.kernels, &self.kernels) {
            return;
        }
        if !self.commutatives.is_empty()
            || !other.commutatives.is_empty()
            || is_subset(&self.kernels, &other.kernels)
        {
            self.normalize();
            self.absorb(hyps, other);
            dense.sync(hyps, self);
            return;
        }
        // The key counts are made again when next asked for.
        self.counts = OnceCell::new();
        self.members.reserve(other.members.len());
        for &m in &other.members {
            if !dense.member[m as usize] {
                dense.add(hyps, m);
                self.members.push(m);
                self.score += hyps.score[m as usize];
                for &e in &hyps.extra[m as usize] {
                    insert_sorted(&mut self.extra, e);
                }
                self.dirty = true;
            }
        }
        self.take_kernels_of(other);
    }

    /// Sorts the members appended by [`Gmap::grow`].
    fn normalize(&mut self) {
        if !self.dirty {
            return;
        }
        self.members.sort_unstable();
        self.dirty = false;
    }

    /// Adds `other`'s kernels to this mapping's.
    fn take_kernels_of(&mut self, other: &Gmap) {
        if let [k] = other.kernels[..] {
            insert_sorted(&mut self.kernels, k);
            return;
        }
        let mut merged = Vec::with_capacity(self.kernels.len() + other.kernels.len());
        let (mut a, mut b) = (
            self.kernels.iter().peekable(),
            other.kernels.iter().peekable(),
        );
        while let (Some(&&x), Some(&&y)) = (a.peek(), b.peek()) {
            merged.push(x.min(y));
            if x <= y {
                a.next();
            }
            if y <= x {
                b.next();
            }
        }
        merged.extend(a);
        merged.extend(b);
        self.kernels = merged;
    }

    fn has_kernel(&self, k: u32) -> bool {
        self.kernels.binary_search(&k).is_ok()
    }

    /// Integrates every open entry whose arguments each have one choice left.
    fn settle_commutatives(&mut self, hyps: &Hypotheses) {
        for i in 0..self.commutatives.len() {
            let subs = match &self.commutatives[i] {
                CtEntry::Open { sets, .. } if sets.iter().all(|s| s.choices.len() == 1) => {
                    let mut subs: Vec<MhId> = sets.iter().map(|s| s.choices[0]).collect();
                    subs.sort_unstable();
                    subs.dedup();
                    subs
                }
                _ => continue,
            };
            for &sub in &subs {
                for &d in hyps.descendants.get(sub) {
                    self.add(hyps, d);
                }
            }
            let cmh = self.commutatives[i].cmh();
            self.commutatives[i] = CtEntry::Integrated { cmh, subs };
        }
    }
}

fn entries_consistent(e1: &CtEntry, e2: &CtEntry) -> bool {
    match (e1, e2) {
        (CtEntry::Integrated { subs: a, .. }, CtEntry::Integrated { subs: b, .. }) => {
            a.len() == b.len() && a.iter().all(|x| b.contains(x))
        }
        (CtEntry::Open { sets: s1, .. }, CtEntry::Open { sets: s2, .. }) => s1.iter().all(|c1| {
            match s2
                .iter()
                .find(|c2| c2.target == c1.target && c2.item == c1.item)
            {
                Some(c2) => c1.choices.iter().any(|x| c2.choices.contains(x)),
                None => true,
            }
        }),
        _ => false,
    }
}

fn is_subset(small: &[u32], large: &[u32]) -> bool {
    small.iter().all(|x| large.binary_search(x).is_ok())
}

/// What the merge did, step by step, for `--explain-merge`.
#[derive(Default)]
pub(crate) struct Trace {
    pub(crate) enabled: bool,
    pub(crate) lines: Vec<String>,
}

impl Trace {
    pub(crate) fn note(&mut self, line: impl FnOnce() -> String) {
        if self.enabled {
            self.lines.push(line());
        }
    }
}

/// Names hypotheses and mappings for the trace.
pub(crate) struct Namer<'a> {
    pub(crate) base: &'a Case,
    pub(crate) target: &'a Case,
    pub(crate) hyps: &'a Hypotheses,
}

impl Namer<'_> {
    pub(crate) fn mh(&self, m: MhId) -> String {
        let mh = &self.hyps.mhs[m as usize];
        if mh.kind == MhKind::Functor {
            return format!("functor #{m}");
        }
        format!(
            "{} <-> {}",
            self.base.term(mh.base),
            self.target.term(mh.target)
        )
    }

    fn entities(&self, g: &Gmap) -> String {
        let mut pairs: Vec<String> = g
            .members
            .iter()
            .filter(|&&m| self.hyps.mhs[m as usize].kind == MhKind::Entity)
            .map(|&m| {
                let mh = &self.hyps.mhs[m as usize];
                format!(
                    "{}={}",
                    self.base.term(mh.base),
                    self.target.term(mh.target)
                )
            })
            .collect();
        pairs.sort();
        pairs.join(" ")
    }

    fn gmap(&self, g: &Gmap) -> String {
        let mut kernels = g.kernels.clone();
        kernels.truncate(12);
        let more = if g.kernels.len() > 12 { ", …" } else { "" };
        let open = g
            .commutatives
            .iter()
            .filter(|e| matches!(e, CtEntry::Open { .. }))
            .count();
        let settled = g.commutatives.len() - open;
        let choices = if g.commutatives.is_empty() {
            String::new()
        } else {
            format!(", commutatives {open} open {settled} settled")
        };
        format!(
            "score {:.6}, {} hypotheses, kernels {:?}{more}{choices}",
            g.score,
            g.members.len(),
            kernels
        )
    }
}

/// The kernels of a match, in the order SME v4 makes them.
pub(crate) fn kernels(hyps: &Hypotheses, trace: &mut Trace, namer: &Namer) -> Vec<Gmap> {
    let kernels: Vec<Gmap> = hyps
        .kernel_roots()
        .into_iter()
        .enumerate()
        .map(|(i, root)| Gmap::kernel(hyps, root, i as u32))
        .collect();
    for (i, k) in kernels.iter().enumerate() {
        trace.note(|| {
            format!(
                "kernel {i}: {} (score {:.6}, {} hypotheses{})",
                namer.mh(k.root),
                k.score,
                k.members.len(),
                if k.commutatives
                    .iter()
                    .any(|e| matches!(e, CtEntry::Open { .. }))
                {
                    ", open commutative choices"
                } else {
                    ""
                }
            )
        });
    }
    kernels
}

/// SME v4's `greedy-merge`: group, merge each group, merge the groups' results.
pub(crate) fn greedy_merge(
    hyps: &Hypotheses,
    kernels: &[Gmap],
    base: &Case,
    params: &SmeParams,
    trace: &mut Trace,
    namer: &Namer,
) -> Vec<Gmap> {
    let mut dense = Dense::new(hyps);
    let candidates = group_candidates(hyps, kernels, base, &mut dense, trace, namer);
    trace.note(|| format!("final merge over {} candidate(s)", candidates.len()));
    // SME v4 merges each new candidate in before those scoring no more than
    // it: best first, ties newest first.
    let mut ordered: Vec<&Gmap> = candidates.iter().rev().map(|c| &**c).collect();
    ordered.sort_by(|a, b| b.score.total_cmp(&a.score));
    greedy_cream(
        hyps,
        kernels,
        ordered,
        (params.greedy_cutoff, params.max_mappings),
        &mut dense,
        trace,
        namer,
    )
    .into_iter()
    .map(Cow::into_owned)
    .collect()
}

/// The first stage: each group's greedy merge, in the order found (a
/// group of one gives its kernel as it is).
fn group_candidates<'k>(
    hyps: &Hypotheses,
    kernels: &'k [Gmap],
    base: &Case,
    dense: &mut Dense,
    trace: &mut Trace,
    namer: &Namer,
) -> Vec<Cow<'k, Gmap>> {
    let groups = groups_by_base_root(kernels, hyps, base);
    trace.note(|| format!("{} group(s) by base root", groups.len()));
    let mut candidates: Vec<Cow<'k, Gmap>> = Vec::new();
    // Kernel sets already among the candidates: single kernels by index,
    // larger sets by value.
    let mut seen_single = vec![false; kernels.len()];
    let mut seen: FxHashSet<Vec<u32>> = FxHashSet::default();
    for (root_expr, list) in groups {
        let size = list.len();
        trace.note(|| format!("group {}: {size} kernel(s)", base.term(root_expr)));
        let group = careful_sort(list.iter().map(|&k| &kernels[k as usize]).collect());
        for solution in greedy_cream(hyps, kernels, group, (0.0, size), dense, trace, namer) {
            let new = match solution.kernels[..] {
                [k] => !std::mem::replace(&mut seen_single[k as usize], true),
                _ => seen.insert(solution.kernels.clone()),
            };
            if new {
                candidates.push(solution);
            }
        }
    }
    candidates
}

/// SME v4's `careful-candidate-sort`: best first, ties in reverse of the given order.
fn careful_sort(mut list: Vec<&Gmap>) -> Vec<&Gmap> {
    list.reverse();
    list.sort_by(|a, b| b.score.total_cmp(&a.score));
    list
}

/// SME v4's `partition-mappings-via-roots`: every kernel joins the group of
/// each top-level base expression its root lies in, best first (ties in the
/// order SME v4 meets them). SME v4 can also fold attribute kernels into the
/// kernels sharing their entity pair, but only with
/// `*minimal-ascend-attributes*` off, and it is on by default, so every
/// kernel is grouped by its base roots.
fn groups_by_base_root(
    kernels: &[Gmap],
    hyps: &Hypotheses,
    base: &Case,
) -> Vec<(ItemId, Vec<u32>)> {
    let mut roots_memo: Vec<Option<Vec<ItemId>>> = vec![None; base.items.len()];
    let mut table: Vec<(ItemId, Vec<u32>)> = Vec::new();
    let mut table_at: Vec<u32> = vec![NONE; base.items.len()];
    // SME v4 pushes kernels as it makes them, so it walks them newest first.
    for (k, kernel) in kernels.iter().enumerate().rev() {
        let item = hyps.mhs[kernel.root as usize].base;
        find_base_roots(base, item, &mut roots_memo);
        for &root_expr in roots_memo[item as usize].iter().flatten() {
            let at = &mut table_at[root_expr as usize];
            if *at == NONE {
                *at = table.len() as u32;
                table.push((root_expr, Vec::new()));
            }
            let list = &mut table[*at as usize].1;
            let score = kernel.score;
            let pos = list
                .iter()
                .position(|&x| kernels[x as usize].score <= score)
                .unwrap_or(list.len());
            list.insert(pos, k as u32);
        }
    }
    // SME v4 pushes each new group onto its table.
    table.reverse();
    table
}

/// Records in `memo` the top-level expressions of the base containing
/// `item` (itself if it is one), in the order SME v4 finds them.
fn find_base_roots(base: &Case, item: ItemId, memo: &mut [Option<Vec<ItemId>>]) {
    if memo[item as usize].is_some() {
        return;
    }
    let parents = &base.parents[item as usize];
    let roots = if parents.is_empty() {
        vec![item]
    } else {
        let mut roots = Vec::new();
        for &p in parents {
            find_base_roots(base, p, memo);
            for &r in memo[p as usize].iter().flatten() {
                if !roots.contains(&r) {
                    roots.push(r);
                }
            }
        }
        roots
    };
    memo[item as usize] = Some(roots);
}

/// SME v4's `greedy-cream`: repeatedly gather the best remaining candidate
/// with every consistent one, give it the kernels earlier solutions used,
/// and keep it while it scores at least `cutoff` of the best.
fn greedy_cream<'k>(
    hyps: &Hypotheses,
    kernels: &[Gmap],
    candidates: Vec<&'k Gmap>,
    (cutoff, mut max): (f64, usize),
    dense: &mut Dense,
    trace: &mut Trace,
    namer: &Namer,
) -> Vec<Cow<'k, Gmap>> {
    if candidates.len() <= 1 {
        return candidates.into_iter().map(Cow::Borrowed).collect();
    }
    let mut remaining = careful_sort(candidates);
    let mut solutions: Vec<Cow<'k, Gmap>> = Vec::new();
    let mut used: Vec<u32> = Vec::with_capacity(remaining.len());
    let mut in_used = std::mem::take(&mut dense.kernel_used);
    in_used.resize(kernels.len(), false);
    let mut best = -1.0f64;
    while let Some(mut solution) = gather(hyps, &mut remaining, dense, trace, namer) {
        let earlier = used.len();
        for &k in &solution.kernels {
            if !std::mem::replace(&mut in_used[k as usize], true) {
                used.push(k);
            }
        }
        for &k in &used[..earlier] {
            let kernel = &kernels[k as usize];
            if solution.has_kernel(k) {
                continue;
            }
            if !kernel.commutatives.is_empty() {
                normalize(&mut solution);
            }
            if kernel.consistent_with_solution(hyps, &solution, dense) {
                grow(&mut solution, hyps, kernel, dense);
            }
        }
        dense.clear(hyps);
        normalize(&mut solution);
        if solution.score >= cutoff * best {
            best = best.max(solution.score);
            trace.note(|| format!("  solution: {}", namer.gmap(&solution)));
            solutions.push(solution);
        } else {
            trace.note(|| {
                format!(
                    "  stop: {} is below {cutoff} of the best",
                    namer.gmap(&solution)
                )
            });
            break;
        }
        max = max.saturating_sub(1);
        if max == 0 {
            break;
        }
    }
    for &k in &used {
        in_used[k as usize] = false;
    }
    dense.kernel_used = in_used;
    // Best first, ties in the order they were found.
    solutions.sort_by(|a, b| b.score.total_cmp(&a.score));
    solutions.retain(|s| s.score >= cutoff * best);
    solutions
}

/// [`Gmap::grow`], copying a borrowed solution only when it changes.
fn grow(solution: &mut Cow<Gmap>, hyps: &Hypotheses, other: &Gmap, dense: &mut Dense) {
    if !is_subset(&other.kernels, &solution.kernels) {
        solution.to_mut().grow(hyps, other, dense);
    }
}

/// [`Gmap::normalize`], which a borrowed solution never needs: it is a
/// kernel or a finished solution, both sorted.
fn normalize(solution: &mut Cow<Gmap>) {
    if solution.dirty {
        solution.to_mut().normalize();
    }
}

/// SME v4's `basic-greedy-gatherer`: the first candidate merged with every
/// later one consistent with it; the rest stay for the next round.
fn gather<'k>(
    hyps: &Hypotheses,
    remaining: &mut Vec<&'k Gmap>,
    dense: &mut Dense,
    trace: &mut Trace,
    namer: &Namer,
) -> Option<Cow<'k, Gmap>> {
    if remaining.is_empty() {
        return None;
    }
    let mut rest = std::mem::take(remaining).into_iter();
    // The seed is copied only if something joins it.
    let mut solution = Cow::Borrowed(rest.next()?);
    dense.sync(hyps, &solution);
    trace.note(|| {
        format!(
            "  seed: {} entities {}",
            namer.gmap(&solution),
            namer.entities(&solution)
        )
    });
    let mut left = Vec::with_capacity(rest.len());
    let had_more = rest.len() > 0;
    for candidate in rest {
        if !candidate.commutatives.is_empty() {
            normalize(&mut solution);
        }
        if candidate.consistent_with_solution(hyps, &solution, dense) {
            grow(&mut solution, hyps, candidate, dense);
            trace.note(|| format!("    + {}", namer.gmap(candidate)));
        } else {
            trace.note(|| {
                format!(
                    "    x {} (inconsistent) {}",
                    namer.gmap(candidate),
                    namer.entities(candidate)
                )
            });
            left.push(candidate);
        }
    }
    if had_more {
        *remaining = left;
    }
    Some(solution)
}

/// SME v4's final structural evaluation of a mapping: its hypotheses (and
/// consistent possible descendants of its open commutative hypotheses), each
/// scoring its local score plus the trickle-down factor times the scores of
/// its parents within that set.
pub(crate) fn rescore(hyps: &Hypotheses, g: &Gmap, params: &SmeParams) -> f64 {
    let mut queue: Vec<MhId> = g.members.clone();
    let mut added = Gmap::empty();
    let mut queued: FxHashSet<MhId> = FxHashSet::default();
    for &m in &g.members {
        if !hyps.mhs[m as usize].commutative {
            continue;
        }
        for &child in &hyps.possible[m as usize] {
            for &pd in hyps.descendants.get(child) {
                if g.contains(pd) || queued.contains(&pd) {
                    continue;
                }
                if g.consistent_with_mh(hyps, pd) && added.consistent_with_mh(hyps, pd) {
                    for &d in hyps.descendants.get(pd) {
                        added.add(hyps, d);
                    }
                    queued.insert(pd);
                    queue.push(pd);
                }
            }
        }
    }
    queue.sort_by_key(|&m| std::cmp::Reverse(hyps.mhs[m as usize].order));
    let mut score: FxHashMap<MhId, f64> = queue
        .iter()
        .map(|&m| (m, hyps.mhs[m as usize].local))
        .collect();
    let cap = |s: f64| params.max_local_score.map_or(s, |c| s.min(c));
    for &m in &queue {
        let kind = hyps.mhs[m as usize].kind;
        if kind != MhKind::Expression && kind != MhKind::Function {
            continue;
        }
        let own = score.get(&m).copied().unwrap_or(0.0);
        for &c in hyps.score_children(m) {
            if let Some(s) = score.get_mut(&c) {
                *s = cap(*s + params.trickle_down * own);
            }
        }
    }
    queue.iter().filter_map(|m| score.get(m)).sum()
}
