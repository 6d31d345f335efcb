//! SAGE pools of episode cases for one owner (a person, or the population),
//! and MAC/FAC retrieval over them.
//!
//! An owner's cases are partitioned by the preference they showed, one SAGE
//! pool per label: SME pairs distinct numbers as it pairs any entities, so a
//! single pool would merge a case that showed "0 slots before" with one that
//! showed "1 slot before" into one generalization that claims both showed
//! the first. Within a partition SAGE generalizes freely; retrieval runs
//! MAC/FAC over the members of every partition at once.

use std::fmt::Write as _;

use candor_analogy::{Case, Library, MacFacParams, Pool, SageParams, Vocabulary, SKOLEM};
use candor_kb::{read_knowledge, Statement, Symbol, Term};

use crate::episode::Episode;
use crate::error::PrefsError;
use crate::store::PreferenceStore;

/// One SAGE pool: the cases that showed one preference.
#[derive(Clone, Debug)]
struct Partition {
    label: Term,
    pool: Pool,
}

/// A retrieved member's `prefers` inferences, in the probe's entities.
#[derive(Clone, Debug, PartialEq)]
pub struct Reminder {
    /// The generic label of the member's partition.
    pub label: Term,
    /// The member: a SAGE generalization or an example case.
    pub member: String,
    /// How much of the probe the mapping covers: its structural score over
    /// the probe's self-score, in [0, 1]. The member's own evidence and
    /// label, which the probe lacks, do not count against it.
    pub score: f64,
    /// The ground `prefers` candidate inferences.
    pub inferences: Vec<Term>,
}

/// The SAGE pools of one owner.
#[derive(Clone, Debug)]
pub struct OwnerPools {
    owner: String,
    partitions: Vec<Partition>,
    retrieval: Option<(Library, Vec<usize>)>,
}

impl OwnerPools {
    /// Empty pools for `owner` (the name pools are stored under).
    pub fn new(owner: &str) -> OwnerPools {
        OwnerPools {
            owner: owner.to_owned(),
            partitions: Vec::new(),
            retrieval: None,
        }
    }

    /// The owner's name.
    pub fn owner(&self) -> &str {
        &self.owner
    }

    /// How many cases went in, counting each generalization's members.
    pub fn case_count(&self) -> usize {
        self.partitions
            .iter()
            .map(|p| {
                p.pool.examples().len()
                    + p.pool
                        .generalizations()
                        .iter()
                        .map(|g| g.size())
                        .sum::<usize>()
            })
            .sum()
    }

    /// How many members (generalizations and examples) retrieval compares against.
    pub fn member_count(&self) -> usize {
        self.partitions
            .iter()
            .map(|p| p.pool.examples().len() + p.pool.generalizations().len())
            .sum()
    }

    /// Adds an episode's case to the partition of its label.
    pub fn add(
        &mut self,
        episode: &Episode,
        params: &SageParams,
        vocabulary: &Vocabulary,
    ) -> Result<(), PrefsError> {
        let label = episode.generic_label();
        let case = episode.case(vocabulary)?;
        self.add_case(label, case, params, vocabulary)
    }

    /// Adds a case under `label`.
    pub fn add_case(
        &mut self,
        label: Term,
        case: Case,
        params: &SageParams,
        vocabulary: &Vocabulary,
    ) -> Result<(), PrefsError> {
        let at = match self.partitions.iter().position(|p| p.label == label) {
            Some(at) => at,
            None => {
                let name = format!("{}-{}", self.owner, self.partitions.len());
                self.partitions.push(Partition {
                    label,
                    pool: Pool::new(&name, params.clone(), vocabulary.clone()),
                });
                self.partitions.len() - 1
            }
        };
        self.partitions[at].pool.add(case)?;
        self.retrieval = None;
        Ok(())
    }

    /// Adds many cases under one label as SAGE examples, without comparing
    /// them with each other (for loading stored examples in bulk).
    pub fn add_examples_krf(
        &mut self,
        label: Term,
        pool_krf: &str,
        params: &SageParams,
        vocabulary: &Vocabulary,
    ) -> Result<(), PrefsError> {
        let mut pool = Pool::parse_krf(
            pool_krf,
            &self.owner,
            params.sme.clone(),
            vocabulary.clone(),
        )?;
        pool.set_params(params.clone());
        self.partitions.push(Partition { label, pool });
        self.retrieval = None;
        Ok(())
    }

    /// MAC/FAC over every member: the remindings' `prefers` inferences, best first.
    pub fn retrieve(&mut self, probe: &Case, params: &MacFacParams) -> Vec<Reminder> {
        let (library, partition_of) = self.retrieval.get_or_insert_with(|| {
            let mut library = Library::new(&params.ubiquitous);
            let mut partition_of = Vec::new();
            for (i, p) in self.partitions.iter().enumerate() {
                for g in p.pool.generalizations() {
                    library.add(g.case().clone());
                    partition_of.push(i);
                }
                for e in p.pool.examples() {
                    library.add(e.clone());
                    partition_of.push(i);
                }
            }
            (library, partition_of)
        });
        let retrieval = library.retrieve(probe, params);
        retrieval
            .remindings
            .iter()
            .filter_map(|r| {
                let mapping = r.comparison.best()?;
                let member = library.case(r.case)?;
                let inferences = mapping
                    .candidate_inferences
                    .iter()
                    .filter(|t| t.functor().map(Symbol::as_str) == Some("prefers"))
                    .filter(|t| !mentions_skolem(t))
                    .cloned()
                    .collect();
                Some(Reminder {
                    label: self.partitions[partition_of[r.case]].label.clone(),
                    member: member.name().to_owned(),
                    score: coverage(mapping.score, r.comparison.target_self_score),
                    inferences,
                })
            })
            .collect()
    }

    /// Saves every partition, and an index of them under the owner's name.
    pub fn save(&self, store: &mut dyn PreferenceStore) -> Result<(), PrefsError> {
        let mut index = String::new();
        for p in &self.partitions {
            let _ = writeln!(
                index,
                "(casePartition {} {})",
                Term::string(p.pool.name()),
                p.label
            );
            store.save_pool(p.pool.name(), &p.pool.to_krf())?;
        }
        store.save_pool(&self.owner, &index)
    }

    /// Loads the pools saved under `owner`, or empty pools when none are.
    pub fn load(
        owner: &str,
        store: &dyn PreferenceStore,
        params: &SageParams,
        vocabulary: &Vocabulary,
    ) -> Result<OwnerPools, PrefsError> {
        let mut pools = OwnerPools::new(owner);
        let Some(index) = store.pool(owner)? else {
            return Ok(pools);
        };
        for item in read_knowledge(&index, owner)? {
            let bad = |why: &str| PrefsError::Stored {
                what: format!("pool index {owner} at {}", item.location),
                why: why.to_owned(),
            };
            let Statement::Fact(fact) = item.statement else {
                return Err(bad("an index holds facts"));
            };
            let [Term::Str(name), label] = fact.args() else {
                return Err(bad("expected (casePartition \"POOL\" LABEL)"));
            };
            let text = store
                .pool(name)?
                .ok_or_else(|| bad(&format!("pool {name} is missing")))?;
            let mut pool = Pool::parse_krf(&text, name, params.sme.clone(), vocabulary.clone())?;
            pool.set_params(params.clone());
            pools.partitions.push(Partition {
                label: label.clone(),
                pool,
            });
        }
        Ok(pools)
    }
}

fn mentions_skolem(term: &Term) -> bool {
    match term {
        Term::Sym(s) => s.as_str() == SKOLEM,
        Term::List(items) => items.iter().any(mentions_skolem),
        _ => false,
    }
}

fn coverage(score: f64, probe_self_score: f64) -> f64 {
    if probe_self_score > 0.0 {
        (score / probe_self_score).clamp(0.0, 1.0)
    } else {
        0.0
    }
}
