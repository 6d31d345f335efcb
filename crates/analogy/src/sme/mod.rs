//! The Structure-Mapping Engine (Falkenhainer, Forbus and Gentner 1989;
//! SME v4, Forbus et al. 2017): match hypotheses, structural consistency,
//! kernels, trickle-down evaluation, greedy merge and candidate inferences,
//! following SME v4 step by step so that it reports what SME v4 reports.
//!
//! What SME v4 does, and so this does:
//! - identical predicates are paired only when their argument counts agree;
//!   each expression hypothesis also pairs its predicates (a functor
//!   hypothesis, counted and checked for one-to-one-ness like any other);
//! - an argument pair that cannot align makes a hypothesis incomplete, and
//!   its non-commutative parents with it;
//! - a commutative hypothesis keeps every argument pairing open; the merge
//!   settles them ([`merge`]);
//! - every complete, consistent hypothesis without such a parent roots a
//!   kernel, entity pairs included (those score nothing);
//! - while merging, a hypothesis scores its local score plus the
//!   trickle-down factor times its parents' scores, best parents first and
//!   one per base and per target item; the greedy cutoff applies to those
//!   scores, after which each mapping kept is rescored counting only
//!   trickle-down from within itself (so a second mapping may end far below
//!   the best);
//! - self-scores count a parent once per argument position, so an entity that
//!   is an argument twice, as in `(divide-between smith valley1 smith johnson)`,
//!   inherits twice.
//!
//! Numbers and strings stand for themselves: as arguments they align only
//! with an equal number or string, never with another entity, so a mapping
//! never puts 3 in correspondence with 4 and inferences carry them unchanged.

mod hypotheses;
mod inference;
mod lists;
mod merge;
mod params;

use candor_kb::Term;

use crate::case::{Case, ItemId, ItemKind, Terms};
use hypotheses::{Hypotheses, MhKind};
use inference::Carrier;
use merge::{Namer, Trace};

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
    run(base, target, params, &mut Trace::default())
}

/// Like [`match_cases`], with a line-by-line account of the kernels and of
/// every merge step, so that a mapping can be traced without a debugger.
pub fn explain_match(base: &Case, target: &Case, params: &SmeParams) -> (Match, Vec<String>) {
    let mut trace = Trace {
        enabled: true,
        lines: Vec::new(),
    };
    let m = run(base, target, params, &mut trace);
    (m, trace.lines)
}

fn run(base: &Case, target: &Case, params: &SmeParams, trace: &mut Trace) -> Match {
    let hyps = Hypotheses::build(base, target, params);
    let namer = Namer {
        base,
        target,
        hyps: &hyps,
    };
    trace.note(|| {
        format!(
            "{} match hypotheses ({} complete and consistent)",
            hyps.count(),
            (0..hyps.count() as u32)
                .filter(|&m| !hyps.losing(m))
                .count()
        )
    });
    let kernels = merge::kernels(&hyps, trace, &namer);
    let merged = merge::greedy_merge(&hyps, &kernels, base, params, trace, &namer);
    // SME v4 rescores the mappings it kept, each counting only its own contributions.
    let mut rescored: Vec<(merge::Gmap, f64)> = merged
        .into_iter()
        .map(|g| {
            let score = merge::rescore(&hyps, &g, params);
            (g, score)
        })
        .collect();
    rescored.sort_by(|a, b| b.1.total_cmp(&a.1));
    for (g, score) in &rescored {
        trace.note(|| {
            format!(
                "mapping: merge-time score {:.6}, rescored {score:.6}, {} hypotheses",
                g.score,
                g.members.len()
            )
        });
    }
    let base_self_score = self_score(base, params);
    let target_self_score = self_score(target, params);
    let denominator = base_self_score + target_self_score;
    let (mut base_terms, mut target_terms) = (Terms::new(base), Terms::new(target));
    let mappings = rescored
        .into_iter()
        .map(|(g, score)| {
            let mut mapping = describe(
                (&mut base_terms, &mut target_terms),
                &hyps,
                &g.members,
                score,
                params,
            );
            mapping.normalized = if denominator > 0.0 {
                (2.0 * score / denominator).min(1.0)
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
    (base_terms, target_terms): (&mut Terms, &mut Terms),
    hyps: &Hypotheses,
    members: &[u32],
    score: f64,
    params: &SmeParams,
) -> Mapping {
    let (base, target) = (base_terms.case, target_terms.case);
    let mut forward = vec![NONE; base.items.len()];
    let mut backward = vec![NONE; target.items.len()];
    let mut in_mapping = vec![false; hyps.mhs.len()];
    for &m in members {
        in_mapping[m as usize] = true;
    }
    let mut correspondences = Vec::with_capacity(members.len());
    let mut entity_pairs = Vec::new();
    let mut roots = Vec::new();
    for &m in members {
        let mh = &hyps.mhs[m as usize];
        if mh.kind == MhKind::Functor {
            continue;
        }
        forward[mh.base as usize] = mh.target;
        backward[mh.target as usize] = mh.base;
        correspondences.push((mh.base, mh.target));
        match mh.kind {
            MhKind::Entity => entity_pairs.push((mh.base, mh.target)),
            _ => {
                if !hyps.parents.get(m).iter().any(|&p| in_mapping[p as usize]) {
                    roots.push((mh.base, mh.target));
                }
            }
        }
    }
    entity_pairs.sort_unstable();
    roots.sort_unstable();
    let mut terms = |pairs: &[(ItemId, ItemId)]| -> Vec<(Term, Term)> {
        pairs
            .iter()
            .map(|&(b, t)| (base_terms.term(b), target_terms.term(t)))
            .collect()
    };
    let entity_pairs = terms(&entity_pairs);
    let root_pairs = terms(&roots);
    let supported = params.entity_supported_inferences;
    let mut forward_carrier = Carrier::new(base, target_terms, &forward, supported);
    let candidate_inferences = forward_carrier.candidate_inferences();
    let fact_inferences = forward_carrier.fact_inferences();
    let reverse_inferences =
        Carrier::new(target, base_terms, &backward, supported).candidate_inferences();
    Mapping {
        score,
        normalized: 0.0,
        hypothesis_count: members.len(),
        root_count: roots.len(),
        entity_pairs,
        root_pairs,
        candidate_inferences,
        fact_inferences,
        reverse_inferences,
        correspondences,
    }
}
