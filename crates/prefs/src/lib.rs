//! candor-prefs: the Preference Reasoner. It keeps each person's
//! `(prefers user X)` preferences with their provenance (stated,
//! corrected, confirmed, observed, or inferred by analogy with the case
//! cited), asks which holds when two stated preferences contradict each
//! other, reads the sorting order off the first placements, and infers
//! preferences for new situations by analogy (the Analogical Theory of
//! Mind): every episode becomes a case in SAGE pools (one per person plus a
//! population pool), and MAC/FAC retrieval over them turns a probe of the
//! new situation into `prefers` candidate inferences with scores.
//! Forgetting a preference also forgets the cases that showed it and
//! retires what analogy inferred from them; nothing is deleted, only
//! taken out of use.
//!
//! It owns none of the words or thresholds: contradiction
//! (`exclusivePreference`), the confidence threshold, the sorting-order
//! evidence and every template are facts of
//! `knowledge/pill-sorting/preferences.krf` and the lexicon. It does not own
//! storage (the agent implements [`PreferenceStore`] over its user-model
//! database), matching (candor-analogy) or planning (candor-htn).
//!
//! ```
//! use candor_prefs::{MemoryStore, PrefsKnowledge, Reasoner, Statement};
//! use candor_kb::read_term;
//! let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");
//! let mut reasoner = Reasoner::new(PrefsKnowledge::load_dir(dir).unwrap(), MemoryStore::new());
//! let monday = 1_765_152_000.0; // Monday 8 December 2025, 00:00 UTC
//! let by_day = read_term("(prefers user (sortOrder byDay))", "<doc>").unwrap();
//! reasoner.state("ann", by_day.clone(), "one day at a time", monday).unwrap();
//! let by_med = read_term("(prefers user (sortOrder byMedication))", "<doc>").unwrap();
//! let Statement::Ask(question) = reasoner.state("ann", by_med, "pill by pill", monday).unwrap() else {
//!     panic!("contradiction not noticed")
//! };
//! assert_eq!(question.text, "Which holds: you prefer to sort one day at a time, \
//!     or you prefer to sort one medication at a time?");
//! let why = reasoner.explain("ann", &by_day, monday).unwrap();
//! assert_eq!(why.text, "You told me on Monday that you prefer to sort one day at a time.");
//! ```

#![warn(missing_docs)]

mod episode;
mod error;
mod file_store;
mod knowledge;
mod pools;
mod reasoner;
mod record;
mod sort_order;
mod speech;
mod store;

pub use episode::{
    probe_case, Activity, Episode, EpisodeKind, Medication, Situation, CASE_ACTIVITY, CASE_PILL,
    EVIDENCE_PREDICATES,
};
pub use error::PrefsError;
pub use file_store::FileStore;
pub use knowledge::{PrefsKnowledge, SortOrderSign, DOMAIN_FILES, KNOWLEDGE_ROLE};
pub use pools::{OwnerPools, Reminder};
pub use reasoner::{
    Forgetting, Hypothesis, Question, Reasoner, SourceExplanation, Statement, POPULATION,
};
pub use record::{
    preference_parts, PreferenceParts, PreferenceRecord, Provenance, GIVEN_PREFERENCE,
    INFERRED_BY_ANALOGY, OBSERVED,
};
pub use sort_order::{sort_order_shown, Placement};
pub use speech::{fill, preference_phrase, spoken, weekday, weeks_ago};
pub use store::{MemoryStore, PreferenceStore, StoredCase};
