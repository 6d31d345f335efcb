//! Random case pairs for measuring SME at scale: a base case over 12
//! relations (six between entities, six between expressions) and a target
//! that is a renamed copy with a share of its relations changed.

use candor_kb::Term;

use crate::case::Case;
use crate::error::AnalogyError;
use crate::vocabulary::Vocabulary;

/// A base case, its noisy renamed copy, and which entity became which.
#[derive(Clone, Debug)]
pub struct SyntheticPair {
    /// The base case.
    pub base: Case,
    /// The target: the base with entities renamed and some relations changed.
    pub target: Case,
    /// Each base entity with its name in the target.
    pub renaming: Vec<(Term, Term)>,
}

/// A small deterministic generator (SplitMix64), so runs repeat exactly.
struct Random(u64);

impl Random {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const FIRST_ORDER: [&str; 6] = ["r0", "r1", "r2", "r3", "r4", "r5"];
const HIGHER_ORDER: [&str; 6] = ["h0", "h1", "h2", "h3", "h4", "h5"];

/// A base of `facts` facts (every expression counts, nested ones too) and a
/// target with `noise` (0 to 1) of its expressions given another relation.
pub fn synthetic_pair(facts: usize, noise: f64, seed: u64) -> Result<SyntheticPair, AnalogyError> {
    let mut random = Random(seed);
    let entity_count = (facts / 8).max(4);
    // Higher-order relations need at least one expression to stand on.
    let first_order = (facts / 2).max(1);
    // Each expression: (relation index, argument indexes); entities are arguments
    // of first-order relations, earlier expressions of higher-order ones.
    let mut expressions: Vec<(usize, [usize; 2])> = Vec::with_capacity(facts);
    let mut seen = rustc_hash::FxHashSet::default();
    while expressions.len() < facts {
        let higher = expressions.len() >= first_order;
        let relation = random.below(6) + if higher { 6 } else { 0 };
        let pool = if higher {
            expressions.len()
        } else {
            entity_count
        };
        let a = random.below(pool);
        let mut b = random.below(pool);
        if pool > 1 {
            while b == a {
                b = random.below(pool);
            }
        }
        if seen.insert((relation, a, b)) {
            expressions.push((relation, [a, b]));
        }
    }
    let noisy: Vec<bool> = (0..facts)
        .map(|_| (random.next() as f64 / u64::MAX as f64) < noise)
        .collect();
    let relation_name = |r: usize| {
        if r < 6 {
            FIRST_ORDER[r]
        } else {
            HIGHER_ORDER[r - 6]
        }
    };
    let build = |entity: &dyn Fn(usize) -> Term, changed: &dyn Fn(usize) -> usize| -> Vec<Term> {
        let mut terms: Vec<Term> = Vec::with_capacity(facts);
        for (at, &(relation, [a, b])) in expressions.iter().enumerate() {
            let args = if relation < 6 {
                [entity(a), entity(b)]
            } else {
                [terms[a].clone(), terms[b].clone()]
            };
            terms.push(Term::app(relation_name(changed(at)), args));
        }
        terms
    };
    let base_terms = build(&|e| Term::sym(&format!("e{e}")), &|at| expressions[at].0);
    let target_terms = build(&|e| Term::sym(&format!("t{e}")), &|at| {
        let relation = expressions[at].0;
        if noisy[at] {
            let order = if relation < 6 { 0 } else { 6 };
            order + (relation - order + 1 + (at % 5)) % 6
        } else {
            relation
        }
    });
    let vocabulary = Vocabulary::default();
    let base = Case::from_facts("synthetic-base", &base_terms, &vocabulary)?;
    // The target lists its facts in another order, so that nothing lines up by position.
    let mut order: Vec<usize> = (0..target_terms.len()).collect();
    for i in (1..order.len()).rev() {
        order.swap(i, random.below(i + 1));
    }
    let target = Case::from_facts(
        "synthetic-target",
        order.iter().map(|&i| &target_terms[i]),
        &vocabulary,
    )?;
    let used: rustc_hash::FxHashSet<Term> = base.entities().into_iter().collect();
    let renaming = (0..entity_count)
        .map(|e| (Term::sym(&format!("e{e}")), Term::sym(&format!("t{e}"))))
        .filter(|(b, _)| used.contains(b))
        .collect();
    Ok(SyntheticPair {
        base,
        target,
        renaming,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{match_cases, SmeParams};

    #[test]
    fn tiny_sizes_work() {
        for facts in 0..12 {
            let pair = synthetic_pair(facts, 0.5, 1).unwrap();
            assert_eq!(pair.base.fact_count(), facts);
        }
    }

    #[test]
    fn makes_the_asked_number_of_facts_and_recovers_the_renaming() {
        let pair = synthetic_pair(129, 0.1, 7).unwrap();
        assert_eq!(pair.base.fact_count(), 129);
        let m = match_cases(&pair.base, &pair.target, &SmeParams::default());
        let pairs = &m.best().unwrap().entity_pairs;
        for expected in &pair.renaming {
            assert!(pairs.contains(expected), "{expected:?} not recovered");
        }
    }
}
