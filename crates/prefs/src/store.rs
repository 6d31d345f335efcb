//! Where preferences, cases and pools are kept: the [`PreferenceStore`]
//! trait the agent implements over its user-model database, and an
//! in-memory store for tests and one-off runs.

use candor_kb::Term;
use rustc_hash::FxHashMap;

use crate::error::PrefsError;
use crate::record::PreferenceRecord;

/// A stored analogy case: whose it is, its name and its `.krf` text.
#[derive(Clone, Debug, PartialEq)]
pub struct StoredCase {
    /// The person whose episode it was.
    pub person: String,
    /// The case's name.
    pub name: String,
    /// The episode as `.krf` text (see [`crate::Episode::to_krf`]).
    pub krf: String,
}

/// Storage for preference records (never deleted: retired), cases (never
/// deleted: forgotten) and SAGE pools as `.krf` text.
pub trait PreferenceStore {
    /// Every record of `person`, oldest first, retired ones included.
    fn history(&self, person: &str) -> Result<Vec<PreferenceRecord>, PrefsError>;
    /// The people with preference records, in the order first seen.
    fn people(&self) -> Result<Vec<String>, PrefsError>;
    /// Appends a record.
    fn commit(&mut self, person: &str, record: &PreferenceRecord) -> Result<(), PrefsError>;
    /// Retires the current record of `person` for `term` at `at`; false when none holds.
    fn retire(&mut self, person: &str, term: &Term, at: f64) -> Result<bool, PrefsError>;
    /// Stores a case.
    fn add_case(&mut self, case: &StoredCase) -> Result<(), PrefsError>;
    /// Every case in use (not forgotten), oldest first.
    fn cases(&self) -> Result<Vec<StoredCase>, PrefsError>;
    /// Marks the case `name` forgotten at `at`: kept for the record, but no
    /// longer given by `cases`; false when no case in use has that name.
    fn forget_case(&mut self, name: &str, at: f64) -> Result<bool, PrefsError>;
    /// Stores (or replaces) a pool's `.krf` text.
    fn save_pool(&mut self, name: &str, krf: &str) -> Result<(), PrefsError>;
    /// The pool named `name`, if stored.
    fn pool(&self, name: &str) -> Result<Option<String>, PrefsError>;
}

/// A store in memory.
#[derive(Clone, Debug, Default)]
pub struct MemoryStore {
    records: FxHashMap<String, Vec<PreferenceRecord>>,
    /// The keys of `records`, in the order first seen.
    people: Vec<String>,
    /// Each case with when it was forgotten, if it was.
    cases: Vec<(StoredCase, Option<f64>)>,
    pools: FxHashMap<String, String>,
}

impl MemoryStore {
    /// An empty store.
    pub fn new() -> MemoryStore {
        MemoryStore::default()
    }

    /// Every case ever stored, oldest first, with when it was forgotten.
    pub fn all_cases(&self) -> &[(StoredCase, Option<f64>)] {
        &self.cases
    }
}

impl PreferenceStore for MemoryStore {
    fn history(&self, person: &str) -> Result<Vec<PreferenceRecord>, PrefsError> {
        Ok(self.records.get(person).cloned().unwrap_or_default())
    }

    fn people(&self) -> Result<Vec<String>, PrefsError> {
        Ok(self.people.clone())
    }

    fn commit(&mut self, person: &str, record: &PreferenceRecord) -> Result<(), PrefsError> {
        if !self.records.contains_key(person) {
            self.people.push(person.to_owned());
        }
        self.records
            .entry(person.to_owned())
            .or_default()
            .push(record.clone());
        Ok(())
    }

    fn retire(&mut self, person: &str, term: &Term, at: f64) -> Result<bool, PrefsError> {
        let Some(records) = self.records.get_mut(person) else {
            return Ok(false);
        };
        let mut retired = false;
        for record in records
            .iter_mut()
            .filter(|r| r.is_current() && &r.term == term)
        {
            record.retired_at = Some(at);
            retired = true;
        }
        Ok(retired)
    }

    fn add_case(&mut self, case: &StoredCase) -> Result<(), PrefsError> {
        self.cases.push((case.clone(), None));
        Ok(())
    }

    fn cases(&self) -> Result<Vec<StoredCase>, PrefsError> {
        Ok(self
            .cases
            .iter()
            .filter(|(_, forgotten)| forgotten.is_none())
            .map(|(case, _)| case.clone())
            .collect())
    }

    fn forget_case(&mut self, name: &str, at: f64) -> Result<bool, PrefsError> {
        let mut forgot = false;
        for (_, forgotten) in self
            .cases
            .iter_mut()
            .filter(|(case, forgotten)| case.name == name && forgotten.is_none())
        {
            *forgotten = Some(at);
            forgot = true;
        }
        Ok(forgot)
    }

    fn save_pool(&mut self, name: &str, krf: &str) -> Result<(), PrefsError> {
        self.pools.insert(name.to_owned(), krf.to_owned());
        Ok(())
    }

    fn pool(&self, name: &str) -> Result<Option<String>, PrefsError> {
        Ok(self.pools.get(name).cloned())
    }
}
