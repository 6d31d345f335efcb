//! Structural evaluation (trickle-down scoring) and the greedy merge of
//! kernels into mappings (Forbus and Oblinger 1990).

use crate::sme::hypotheses::{Hypotheses, MhId};
use crate::sme::params::SmeParams;

const NONE: u32 = u32::MAX;

/// Scores sets of hypotheses: each scores its local score plus the
/// trickle-down factor times the scores of its parents within the set.
pub(crate) struct Evaluator {
    score: Vec<f64>,
    member: Vec<u32>,
    epoch: u32,
}

impl Evaluator {
    /// An evaluator for the hypotheses of one match.
    pub(crate) fn new(hyps: &Hypotheses) -> Evaluator {
        Evaluator {
            score: vec![0.0; hyps.mhs.len()],
            member: vec![0; hyps.mhs.len()],
            epoch: 0,
        }
    }

    /// The score of `set`, which must be sorted by id (parents after children).
    pub(crate) fn evaluate(&mut self, hyps: &Hypotheses, set: &[MhId], params: &SmeParams) -> f64 {
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.member.fill(0);
            self.epoch = 1;
        }
        for &m in set {
            self.member[m as usize] = self.epoch;
        }
        let mut total = 0.0;
        for &m in set.iter().rev() {
            let inherited: f64 = hyps.parents[m as usize]
                .iter()
                .filter(|&&p| self.member[p as usize] == self.epoch)
                .map(|&p| self.score[p as usize])
                .sum();
            let mut s = hyps.mhs[m as usize].local + params.trickle_down * inherited;
            if let Some(cap) = params.max_local_score {
                s = s.min(cap);
            }
            self.score[m as usize] = s;
            total += s;
        }
        total
    }
}

/// A kernel: a root hypothesis with its descendants, and its score alone.
#[derive(Clone, Debug)]
pub(crate) struct Kernel {
    pub(crate) root: MhId,
    pub(crate) score: f64,
}

/// A mapping as a sorted set of hypotheses with its score.
#[derive(Clone, Debug)]
pub(crate) struct RawMapping {
    pub(crate) members: Vec<MhId>,
    pub(crate) score: f64,
}

/// The kernels of a match, best first.
pub(crate) fn kernels(
    hyps: &Hypotheses,
    evaluator: &mut Evaluator,
    params: &SmeParams,
) -> Vec<Kernel> {
    let mut kernels: Vec<Kernel> = hyps
        .kernel_roots()
        .into_iter()
        .map(|root| Kernel {
            root,
            score: evaluator.evaluate(hyps, &hyps.descendants[root as usize], params),
        })
        .collect();
    kernels.sort_by(|a, b| b.score.total_cmp(&a.score));
    kernels
}

/// Greedily merges kernels into at most `max_mappings` mappings: each starts
/// from the best kernel not yet in an earlier mapping and takes every further
/// kernel, best first, that stays one-to-one. Mappings below the cutoff
/// fraction of the best are dropped.
pub(crate) fn greedy_merge(
    hyps: &Hypotheses,
    kernels: &[Kernel],
    evaluator: &mut Evaluator,
    params: &SmeParams,
    base_items: usize,
    target_items: usize,
) -> Vec<RawMapping> {
    let mut state = MergeState {
        member: vec![false; hyps.mhs.len()],
        base_to: vec![NONE; base_items],
        target_to: vec![NONE; target_items],
        members: Vec::new(),
    };
    let mut used = vec![false; hyps.mhs.len()];
    let mut mappings: Vec<RawMapping> = Vec::new();
    for (seed_at, seed) in kernels.iter().enumerate() {
        if mappings.len() >= params.max_mappings {
            break;
        }
        if used[seed.root as usize] {
            continue;
        }
        state.add(hyps, seed.root);
        for (at, kernel) in kernels.iter().enumerate() {
            if at != seed_at && state.fits(hyps, kernel.root) {
                state.add(hyps, kernel.root);
            }
        }
        let mut members = state.clear(hyps);
        members.sort_unstable();
        for &m in &members {
            used[m as usize] = true;
        }
        if mappings.iter().any(|other| other.members == members) {
            continue;
        }
        let score = evaluator.evaluate(hyps, &members, params);
        mappings.push(RawMapping { members, score });
    }
    mappings.sort_by(|a, b| b.score.total_cmp(&a.score));
    if let Some(best) = mappings.first().map(|m| m.score) {
        let floor = best * params.greedy_cutoff - best.abs() * 1e-9;
        mappings.retain(|m| m.score >= floor);
    }
    mappings
}

struct MergeState {
    member: Vec<bool>,
    base_to: Vec<u32>,
    target_to: Vec<u32>,
    members: Vec<MhId>,
}

impl MergeState {
    fn fits(&self, hyps: &Hypotheses, root: MhId) -> bool {
        if self.member[root as usize] {
            return false;
        }
        hyps.descendants[root as usize].iter().all(|&m| {
            if self.member[m as usize] {
                return true;
            }
            let mh = &hyps.mhs[m as usize];
            let (bt, tb) = (
                self.base_to[mh.base as usize],
                self.target_to[mh.target as usize],
            );
            (bt == NONE || bt == mh.target) && (tb == NONE || tb == mh.base)
        })
    }

    fn add(&mut self, hyps: &Hypotheses, root: MhId) {
        for &m in &hyps.descendants[root as usize] {
            if !self.member[m as usize] {
                self.member[m as usize] = true;
                self.members.push(m);
                let mh = &hyps.mhs[m as usize];
                self.base_to[mh.base as usize] = mh.target;
                self.target_to[mh.target as usize] = mh.base;
            }
        }
    }

    fn clear(&mut self, hyps: &Hypotheses) -> Vec<MhId> {
        for &m in &self.members {
            self.member[m as usize] = false;
            let mh = &hyps.mhs[m as usize];
            self.base_to[mh.base as usize] = NONE;
            self.target_to[mh.target as usize] = NONE;
        }
        std::mem::take(&mut self.members)
    }
}
