//! candor-analogy: analogical matching, retrieval and generalization.
//!
//! It owns the Structure-Mapping Engine ([`match_cases`]), MAC/FAC retrieval
//! from a case library ([`Library`]) and SAGE generalization pools
//! ([`Pool`]), with readers for SME's description groups (`.dgr`) and
//! vocabularies (`.vcb`) and for cases written as `.krf` facts.
//!
//! The Structure-Mapping Engine follows SME v4 (Forbus et al. 2017) step by
//! step and reproduces SME v4's own outputs on its example cases (see
//! `tests/sme_v4_outputs.rs`); [`explain_match`] says how each mapping was
//! merged. Numbers and strings stand for themselves: as arguments they align
//! only with an equal number or string, never with another entity, so no
//! mapping puts 3 in correspondence with 4 and inferences carry numbers
//! unchanged.
//!
//! It does not own what the cases mean: the Preference Reasoner builds cases
//! from the user's facts and decides what to do with the inferences.
//!
//! ```
//! use candor_analogy::{match_cases, Case, SmeParams, Vocabulary};
//! use candor_kb::read_terms;
//! let v = Vocabulary::default();
//! let facts = |t: &str| read_terms(t, "<doc>").unwrap().into_iter().map(|s| s.term).collect::<Vec<_>>();
//! let base = Case::from_facts("solar", &facts("(attracts sun planet) (revolve planet sun) (cause (attracts sun planet) (revolve planet sun))"), &v).unwrap();
//! let target = Case::from_facts("atom", &facts("(attracts nucleus electron) (revolve electron nucleus)"), &v).unwrap();
//! let m = match_cases(&base, &target, &SmeParams::default());
//! let best = m.best().unwrap();
//! assert_eq!(best.candidate_inferences[0].to_string(),
//!            "(cause (attracts nucleus electron) (revolve electron nucleus))");
//! ```

#![warn(missing_docs)]

mod case;
mod dgr;
mod error;
mod lisp;
mod macfac;
mod sage;
mod sme;
mod synthetic;
mod vocabulary;

pub use case::{Case, ItemId};
pub use dgr::{parse_dgr, read_dgr};
pub use error::AnalogyError;
pub use macfac::{ContentVector, Library, MacFacParams, Reminding, Retrieval};
pub use sage::{Assimilation, Generalization, Pool, SageParams};
pub use sme::{explain_match, match_cases, self_score, Mapping, Match, SmeParams, SKOLEM};
pub use synthetic::{synthetic_pair, SyntheticPair};
pub use vocabulary::{PredicateInfo, PredicateKind, Vocabulary};
