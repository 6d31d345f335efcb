//! The Preference Reasoner's storage (candor-prefs' `PreferenceStore`) over
//! the user database: its records are preference rows, its cases and pools
//! the database's cases and pools.

use candor_kb::{read_term, read_terms, Term};
use candor_prefs::{
    PreferenceRecord, PreferenceStore, PrefsError, Provenance as Given, StoredCase,
};

use crate::error::AgentError;
use crate::store::{Provenance, StoredPreference, UserStore};

fn store_error(e: AgentError) -> PrefsError {
    PrefsError::Store(e.to_string())
}

/// A record as a row: the kind of provenance, and what shows it as text.
fn to_row(record: &PreferenceRecord) -> StoredPreference {
    let (provenance, detail) = match &record.provenance {
        Given::Stated { said } => (Provenance::Stated, Some(said.clone())),
        Given::Corrected { correction } => (Provenance::Corrected, Some(correction.to_string())),
        Given::Analogy { case, score } => (
            Provenance::Analogy {
                case: case.clone(),
                score: *score,
            },
            None,
        ),
        Given::Observed { placements } => (
            Provenance::Observed,
            Some(
                placements
                    .iter()
                    .map(Term::to_string)
                    .collect::<Vec<_>>()
                    .join(" "),
            ),
        ),
    };
    StoredPreference {
        id: 0,
        term: record.term.clone(),
        provenance,
        detail,
        stated_at: record.at,
        confirmed_at: record.confirmed_at,
        superseded_at: record.retired_at,
    }
}

fn to_record(row: StoredPreference) -> Result<PreferenceRecord, PrefsError> {
    let detail = row.detail.unwrap_or_default();
    let origin = format!("preference {}", row.id);
    let provenance = match row.provenance {
        Provenance::Stated => Given::Stated { said: detail },
        // Rows the session stored before the reasoner kept corrections carry
        // no correction term; they read as a correction of unknown detail.
        Provenance::Corrected if detail.trim().is_empty() => Given::Corrected {
            correction: Term::app("correction", []),
        },
        Provenance::Corrected => Given::Corrected {
            correction: read_term(&detail, &origin).map_err(candor_kb::KbError::from)?,
        },
        Provenance::Analogy { case, score } => Given::Analogy { case, score },
        Provenance::Observed => Given::Observed {
            placements: read_terms(&detail, &origin)
                .map_err(candor_kb::KbError::from)?
                .into_iter()
                .map(|s| s.term)
                .collect(),
        },
    };
    Ok(PreferenceRecord {
        term: row.term,
        provenance,
        at: row.stated_at,
        confirmed_at: row.confirmed_at,
        retired_at: row.superseded_at,
    })
}

impl PreferenceStore for UserStore {
    fn people(&self) -> Result<Vec<String>, PrefsError> {
        UserStore::people(self).map_err(store_error)
    }

    fn history(&self, person: &str) -> Result<Vec<PreferenceRecord>, PrefsError> {
        let Some(id) = self.find_person(person).map_err(store_error)? else {
            return Ok(Vec::new());
        };
        UserStore::history(self, id)
            .map_err(store_error)?
            .into_iter()
            .map(to_record)
            .collect()
    }

    fn commit(&mut self, person: &str, record: &PreferenceRecord) -> Result<(), PrefsError> {
        let id = self.person(person).map_err(store_error)?;
        self.append_preference(id, &to_row(record))
            .map_err(store_error)
    }

    fn retire(&mut self, person: &str, term: &Term, at: f64) -> Result<bool, PrefsError> {
        let Some(id) = self.find_person(person).map_err(store_error)? else {
            return Ok(false);
        };
        self.retire_preference(id, term, at).map_err(store_error)
    }

    fn add_case(&mut self, case: &StoredCase) -> Result<(), PrefsError> {
        let id = self.person(&case.person).map_err(store_error)?;
        UserStore::add_case(self, Some(id), &case.name, &case.krf).map_err(store_error)
    }

    fn cases(&self) -> Result<Vec<StoredCase>, PrefsError> {
        Ok(UserStore::cases(self)
            .map_err(store_error)?
            .into_iter()
            .map(|(person, name, krf)| StoredCase {
                person: person.unwrap_or_default(),
                name,
                krf,
            })
            .collect())
    }

    fn forget_case(&mut self, name: &str, at: f64) -> Result<bool, PrefsError> {
        UserStore::forget_case(self, name, at).map_err(store_error)
    }

    fn save_pool(&mut self, name: &str, krf: &str) -> Result<(), PrefsError> {
        UserStore::save_pool(self, name, krf).map_err(store_error)
    }

    fn pool(&self, name: &str) -> Result<Option<String>, PrefsError> {
        UserStore::pool(self, name).map_err(store_error)
    }
}

#[cfg(test)]
mod tests {
    use candor_prefs::{MemoryStore, PrefsKnowledge, Reasoner, Statement};

    use super::*;

    fn term(text: &str) -> Term {
        read_term(text, "<test>").unwrap()
    }

    #[test]
    fn the_preference_reasoner_keeps_its_records_in_the_user_database() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("users.db");
        let knowledge = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");
        let monday = 1_765_152_000.0;
        let by_day = term("(prefers user (sortOrder byDay))");
        let by_med = term("(prefers user (sortOrder byMedication))");
        let mut reasoner = Reasoner::new(
            PrefsKnowledge::load_dir(knowledge).unwrap(),
            UserStore::open(&path).unwrap(),
        );
        reasoner
            .state("ann", by_day.clone(), "one day at a time", monday)
            .unwrap();
        let asked = reasoner
            .state("ann", by_med, "pill by pill", monday)
            .unwrap();
        assert!(matches!(asked, Statement::Ask(_)), "{asked:?}");
        drop(reasoner);

        // The same answers come from a reasoner over a fresh store in memory
        // filled from the database, and the database keeps what was said.
        let store = UserStore::open(&path).unwrap();
        let records = PreferenceStore::history(&store, "ann").unwrap();
        assert_eq!(records[0].term, by_day);
        assert_eq!(
            records[0].provenance,
            Given::Stated {
                said: "one day at a time".into()
            }
        );
        let mut memory = MemoryStore::new();
        for record in &records {
            memory.commit("ann", record).unwrap();
        }
        let from_memory = Reasoner::new(PrefsKnowledge::load_dir(knowledge).unwrap(), memory);
        let from_disk = Reasoner::new(PrefsKnowledge::load_dir(knowledge).unwrap(), store);
        assert_eq!(
            from_disk.explain("ann", &by_day, monday).unwrap().text,
            from_memory.explain("ann", &by_day, monday).unwrap().text
        );
    }
}
