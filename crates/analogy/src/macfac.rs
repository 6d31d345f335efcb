//! MAC/FAC retrieval (Forbus, Gentner and Law 1995): a cheap content-vector
//! stage (MAC) picks candidates from a case library, and SME (FAC) picks the
//! remindings among them.

use candor_kb::Symbol;
use rustc_hash::{FxHashMap, FxHashSet};

use crate::case::{Case, ItemKind};
use crate::sme::{match_cases, Match, SmeParams};
use crate::vocabulary::PredicateKind;

/// The parameters of a retrieval.
#[derive(Clone, Debug)]
pub struct MacFacParams {
    /// Predicates too common to tell cases apart; logical connectives are always left out too.
    pub ubiquitous: Vec<Symbol>,
    /// MAC keeps the best content match and those within this fraction of it.
    pub mac_window: f64,
    /// At most this many MAC candidates go on to FAC.
    pub mac_limit: usize,
    /// FAC keeps the best structural match and those within this fraction of it.
    pub fac_window: f64,
    /// The parameters SME runs with in the FAC stage.
    pub sme: SmeParams,
}

impl Default for MacFacParams {
    fn default() -> Self {
        MacFacParams {
            ubiquitous: Vec::new(),
            mac_window: 0.1,
            mac_limit: 10,
            fac_window: 0.1,
            sme: SmeParams::default(),
        }
    }
}

/// A case's content vector: how often each predicate occurs, scaled to unit length.
#[derive(Clone, Debug, Default)]
pub struct ContentVector {
    entries: Vec<(Symbol, f64)>,
}

impl ContentVector {
    /// The content vector of `case`, leaving out logical connectives and `ubiquitous` predicates.
    pub fn of(case: &Case, ubiquitous: &[Symbol]) -> ContentVector {
        let skip: FxHashSet<Symbol> = ubiquitous.iter().copied().collect();
        let mut counts: FxHashMap<Symbol, f64> = FxHashMap::default();
        for item in &case.items {
            if let ItemKind::Expr { functor, .. } = item.kind {
                if item.info.kind != PredicateKind::Logical && !skip.contains(&functor) {
                    *counts.entry(functor).or_default() += 1.0;
                }
            }
        }
        let norm = counts.values().map(|c| c * c).sum::<f64>().sqrt();
        let mut entries: Vec<(Symbol, f64)> = counts
            .into_iter()
            .map(|(s, c)| (s, if norm > 0.0 { c / norm } else { 0.0 }))
            .collect();
        entries.sort_unstable_by_key(|e| e.0);
        ContentVector { entries }
    }

    /// The dot product of two content vectors (their cosine, as both have unit length).
    pub fn dot(&self, other: &ContentVector) -> f64 {
        let (mut i, mut j, mut sum) = (0, 0, 0.0);
        while i < self.entries.len() && j < other.entries.len() {
            match self.entries[i].0.cmp(&other.entries[j].0) {
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
                std::cmp::Ordering::Equal => {
                    sum += self.entries[i].1 * other.entries[j].1;
                    i += 1;
                    j += 1;
                }
            }
        }
        sum
    }
}

/// A case library with each case's content vector computed once.
#[derive(Clone, Debug, Default)]
pub struct Library {
    cases: Vec<Case>,
    vectors: Vec<ContentVector>,
    ubiquitous: Vec<Symbol>,
}

/// A case the probe reminded of, with how well it matched.
#[derive(Clone, Debug)]
pub struct Reminding {
    /// The case's index in the library.
    pub case: usize,
    /// Its content-vector similarity with the probe.
    pub mac_score: f64,
    /// SME's match of the case (base) with the probe (target).
    pub comparison: Match,
}

/// What a retrieval found.
#[derive(Clone, Debug, Default)]
pub struct Retrieval {
    /// The MAC candidates (library index and content similarity), best first.
    pub candidates: Vec<(usize, f64)>,
    /// The FAC remindings, best first.
    pub remindings: Vec<Reminding>,
}

impl Library {
    /// An empty library whose content vectors leave out `ubiquitous` predicates.
    pub fn new(ubiquitous: &[Symbol]) -> Library {
        Library {
            ubiquitous: ubiquitous.to_vec(),
            ..Library::default()
        }
    }

    /// Adds a case and returns its index.
    pub fn add(&mut self, case: Case) -> usize {
        self.vectors
            .push(ContentVector::of(&case, &self.ubiquitous));
        self.cases.push(case);
        self.cases.len() - 1
    }

    /// How many cases the library holds.
    pub fn len(&self) -> usize {
        self.cases.len()
    }

    /// True when the library holds no case.
    pub fn is_empty(&self) -> bool {
        self.cases.is_empty()
    }

    /// The case at `index`.
    pub fn case(&self, index: usize) -> Option<&Case> {
        self.cases.get(index)
    }

    /// The cases, in the order they were added.
    pub fn cases(&self) -> &[Case] {
        &self.cases
    }

    /// MAC alone: the cases whose content is closest to the probe's.
    pub fn mac(&self, probe: &Case, params: &MacFacParams) -> Vec<(usize, f64)> {
        let vector = ContentVector::of(probe, &params.ubiquitous);
        let mut scored: Vec<(usize, f64)> = self
            .vectors
            .iter()
            .enumerate()
            .map(|(i, v)| (i, v.dot(&vector)))
            .filter(|&(_, s)| s > 0.0)
            .collect();
        scored.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        if let Some(best) = scored.first().map(|s| s.1) {
            let floor = best * (1.0 - params.mac_window);
            scored.retain(|s| s.1 >= floor);
        }
        scored.truncate(params.mac_limit);
        scored
    }

    /// MAC then FAC: the remindings a probe brings to mind.
    pub fn retrieve(&self, probe: &Case, params: &MacFacParams) -> Retrieval {
        let candidates = self.mac(probe, params);
        let mut remindings: Vec<Reminding> = candidates
            .iter()
            .map(|&(case, mac_score)| Reminding {
                case,
                mac_score,
                comparison: match_cases(&self.cases[case], probe, &params.sme),
            })
            .filter(|r| r.comparison.best().is_some())
            .collect();
        let score = |r: &Reminding| r.comparison.best().map_or(0.0, |m| m.score);
        remindings.sort_by(|a, b| score(b).total_cmp(&score(a)).then(a.case.cmp(&b.case)));
        if let Some(best) = remindings.first().map(score) {
            let floor = best * (1.0 - params.fac_window);
            remindings.retain(|r| score(r) >= floor);
        }
        Retrieval {
            candidates,
            remindings,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic_pair;
    use crate::Vocabulary;
    use candor_kb::read_terms;

    fn case(name: &str, text: &str) -> Case {
        let facts: Vec<_> = read_terms(text, name)
            .unwrap()
            .into_iter()
            .map(|s| s.term)
            .collect();
        Case::from_facts(name, &facts, &Vocabulary::default()).unwrap()
    }

    #[test]
    fn content_vectors_count_predicates() {
        let a = case("a", "(likes ann tea) (likes bob tea) (owns ann cup)");
        let b = case("b", "(likes cy milk)");
        let d = ContentVector::of(&a, &[]).dot(&ContentVector::of(&b, &[]));
        assert!((d - 2.0 / 5f64.sqrt()).abs() < 1e-12);
        let without = ContentVector::of(&a, &[Symbol::new("likes")]);
        assert_eq!(without.dot(&ContentVector::of(&b, &[])), 0.0);
    }

    #[test]
    fn retrieves_the_structurally_best_case_among_thousands() {
        let mut library = Library::new(&[]);
        for seed in 0..2000 {
            library.add(synthetic_pair(12, 0.0, seed).unwrap().base);
        }
        let pair = synthetic_pair(40, 0.0, 99_999).unwrap();
        let wanted = library.add(pair.base.clone());
        let r = library.retrieve(&pair.target, &MacFacParams::default());
        assert_eq!(r.remindings[0].case, wanted);
        assert!(r.candidates.iter().any(|&(c, _)| c == wanted));
    }
}
