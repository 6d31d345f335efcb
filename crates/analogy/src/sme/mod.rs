//! The Structure-Mapping Engine (Falkenhainer, Forbus and Gentner 1989;
//! SME v4, Forbus et al. 2017): match hypotheses, structural consistency,
//! kernels, trickle-down evaluation, greedy merge and candidate inferences.
//!
//! Details that SME v4's regression results pin down:
//! - identical predicates are paired only when their argument counts agree;
//! - every distinct functor pair of the expression hypotheses counts as one
//!   more hypothesis (SME v4 keeps functor hypotheses; they carry no score);
//! - two function terms may correspond even when an argument pair cannot,
//!   so `(happiness man1)` with `(success (attack …))` is a kernel of its own;
//! - a hypothesis scores its local score plus the trickle-down factor times
//!   the scores of its parents *within the mapping* (out-of-mapping parents
//!   are blocked), and a mapping scores the sum over its hypotheses;
//! - self-scores count a parent once per argument position, so an entity that
//!   is an argument twice, as in `(divide-between smith valley1 smith johnson)`,
//!   inherits twice.
//!
//! Structural consistency keeps each hypothesis's descendants as a sorted id
//! set and checks one-to-one-ness against per-item correspondence tables,
//! which answer "does this conflict?" in constant time without materialising
//! nogood sets (a 1046-fact pair has about 10^5 hypotheses).

mod hypotheses;
mod inference;
mod merge;
mod params;

use candor_kb::Term;

use crate::case::{Case, ItemId, ItemKind};
use hypotheses::{Hypotheses, MhKind};
use merge::Evaluator;

pub use inference::SKOLEM;
pub use params::SmeParams;

const NONE: u32 = u32::MAX;

/// The result of matching a base case with a target case.
#[derive(Clone, Debug)]
pub struct Match {
    /// How many match hypotheses were made (one per functor pair included, as SME v4 counts).
    pub hypothesis_count: usize,
    /// How many kernels (maximal structurally consistent hypotheses) there were.
    pub kernel_count: usize,
    /// The mappings, best first.
    pub mappings: Vec<Mapping>,
    /// The base matched against itself.
    pub base_self_score: f64,
    /// The target matched against itself.
    pub target_self_score: f64,
}

/// One mapping: a structurally consistent set of correspondences.
#[derive(Clone, Debug)]
pub struct Mapping {
    /// Its structural evaluation score.
    pub score: f64,
    /// 2 × score / (base self-score + target self-score), in [0, 1].
    pub normalized: f64,
    /// How many hypotheses it holds (functor pairs included).
    pub hypothesis_count: usize,
    /// How many of its hypotheses have no parent in it.
    pub root_count: usize,
    /// Base and target entities put in correspondence.
    pub entity_pairs: Vec<(Term, Term)>,
    /// The topmost corresponding expressions.
    pub root_pairs: Vec<(Term, Term)>,
    /// Base facts carried over to the target.
    pub candidate_inferences: Vec<Term>,
    /// Target facts carried back to the base.
    pub reverse_inferences: Vec<Term>,
    /// Every stated base fact outside the mapping that shares a part with it,
    /// nested ones included, carried over to the target.
    pub fact_inferences: Vec<Term>,
    pub(crate) correspondences: Vec<(ItemId, ItemId)>,
}

impl Match {
    /// The best mapping, if any.
    pub fn best(&self) -> Option<&Mapping> {
        self.mappings.first()
    }

    /// The best mapping's normalized similarity, 0 without one.
    pub fn similarity(&self) -> f64 {
        self.best().map_or(0.0, |m| m.normalized)
    }

    /// The match as JSON in the shape of SME v4's regression results.
    pub fn to_json(&self) -> serde_json::Value {
        let pairs = |pairs: &[(Term, Term)]| -> Vec<[String; 2]> {
            pairs
                .iter()
                .map(|(b, t)| [b.to_string(), t.to_string()])
                .collect()
        };
        let strings =
            |terms: &[Term]| -> Vec<String> { terms.iter().map(|t| t.to_string()).collect() };
        serde_json::json!({
            "mh-count": self.hypothesis_count,
            "mapping-count": self.mappings.len(),
            "kernel-count": self.kernel_count,
            "base-self-score": self.base_self_score,
            "target-self-score": self.target_self_score,
            "mappings": self.mappings.iter().enumerate().map(|(i, m)| serde_json::json!({
                "index": i + 1,
                "mh-count": m.hypothesis_count,
                "score": m.score,
                "normalized-score": m.normalized,
                "entity-pairs": pairs(&m.entity_pairs),
                "root-pairs": pairs(&m.root_pairs),
                "root-mh-count": m.root_count,
                "candidate-inferences": strings(&m.candidate_inferences),
                "reverse-inferences": strings(&m.reverse_inferences),
            })).collect::<Vec<_>>(),
        })
    }
}

impl Mapping {
    /// The target counterpart of a base term, if the mapping pairs it.
    pub fn target_of(&self, base: &Case, target: &Case, term: &Term) -> Option<Term> {
        let id = base.find(term)?;
        self.correspondences
            .iter()
            .find(|(b, _)| *b == id)
            .map(|&(_, t)| target.term(t))
    }
}

/// Matches `base` against `target`: SME's full pipeline.
pub fn match_cases(base: &Case, target: &Case, params: &SmeParams) -> Match {
    let hyps = Hypotheses::build(base, target, params);
    let mut evaluator = Evaluator::new(&hyps);
    let kernels = merge::kernels(&hyps, &mut evaluator, params);
    let raw = merge::greedy_merge(
        &hyps,
        &kernels,
        &mut evaluator,
        params,
        base.items.len(),
        target.items.len(),
    );
    let base_self_score = self_score(base, params);
    let target_self_score = self_score(target, params);
    let denominator = base_self_score + target_self_score;
    let mappings = raw
        .into_iter()
        .map(|raw| {
            let mut mapping = describe(base, target, &hyps, &raw.members, raw.score, params);
            mapping.normalized = if denominator > 0.0 {
                (2.0 * raw.score / denominator).min(1.0)
            } else {
                0.0
            };
            mapping
        })
        .collect();
    Match {
        hypothesis_count: hyps.count(),
        kernel_count: kernels.len(),
        mappings,
        base_self_score,
        target_self_score,
    }
}

/// The score of a case's identity mapping with itself, the yardstick of normalized similarity.
pub fn self_score(case: &Case, params: &SmeParams) -> f64 {
    let mut score = vec![0.0f64; case.items.len()];
    let mut total = 0.0;
    for id in (0..case.items.len()).rev() {
        let local = match case.items[id].kind {
            ItemKind::Entity(_) => 0.0,
            ItemKind::Expr { .. } => params.same_functor,
        };
        let inherited: f64 = case.parents[id].iter().map(|&p| score[p as usize]).sum();
        let mut s = local + params.trickle_down * inherited;
        if let Some(cap) = params.max_local_score {
            s = s.min(cap);
        }
        score[id] = s;
        total += s;
    }
    total
}

fn describe(
    base: &Case,
    target: &Case,
    hyps: &Hypotheses,
    members: &[u32],
    score: f64,
    params: &SmeParams,
) -> Mapping {
    let mut forward = vec![NONE; base.items.len()];
    let mut backward = vec![NONE; target.items.len()];
    let mut in_mapping = vec![false; hyps.mhs.len()];
    for &m in members {
        in_mapping[m as usize] = true;
    }
    let mut correspondences = Vec::with_capacity(members.len());
    let mut entity_pairs = Vec::new();
    let mut roots = Vec::new();
    let mut functor_pairs = rustc_hash::FxHashSet::default();
    for &m in members {
        let mh = &hyps.mhs[m as usize];
        forward[mh.base as usize] = mh.target;
        backward[mh.target as usize] = mh.base;
        correspondences.push((mh.base, mh.target));
        match mh.kind {
            MhKind::Entity => entity_pairs.push((mh.base, mh.target)),
            MhKind::Expression | MhKind::Function => {
                if let (Some(f), Some(g)) = (
                    base.items[mh.base as usize].functor(),
                    target.items[mh.target as usize].functor(),
                ) {
                    functor_pairs.insert((f, g));
                }
                if !hyps.parents[m as usize]
                    .iter()
                    .any(|&p| in_mapping[p as usize])
                {
                    roots.push((mh.base, mh.target));
                }
            }
        }
    }
    entity_pairs.sort_unstable();
    roots.sort_unstable();
    let terms = |pairs: &[(ItemId, ItemId)]| -> Vec<(Term, Term)> {
        pairs
            .iter()
            .map(|&(b, t)| (base.term(b), target.term(t)))
            .collect()
    };
    Mapping {
        score,
        normalized: 0.0,
        hypothesis_count: members.len() + functor_pairs.len(),
        root_count: roots.len(),
        entity_pairs: terms(&entity_pairs),
        root_pairs: terms(&roots),
        candidate_inferences: inference::candidate_inferences(
            base,
            target,
            &forward,
            params.entity_supported_inferences,
        ),
        fact_inferences: inference::fact_inferences(
            base,
            target,
            &forward,
            params.entity_supported_inferences,
        ),
        reverse_inferences: inference::candidate_inferences(
            target,
            base,
            &backward,
            params.entity_supported_inferences,
        ),
        correspondences,
    }
}
