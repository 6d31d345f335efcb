//! A [`PreferenceStore`] in one `.krf` file, for the command line and for
//! runs without the agent's database. Every change rewrites the file
//! through a temporary file and a rename, so a crash leaves the old or the
//! new content, never half of one.

use std::path::{Path, PathBuf};

use candor_kb::{read_knowledge, Decimal, Statement, Symbol, Term};

use crate::error::PrefsError;
use crate::record::{PreferenceRecord, Provenance};
use crate::store::{MemoryStore, PreferenceStore, StoredCase};

/// A store kept in a `.krf` file.
#[derive(Debug)]
pub struct FileStore {
    path: PathBuf,
    memory: MemoryStore,
    people: Vec<String>,
    pools: Vec<String>,
}

impl FileStore {
    /// Opens the store at `path`; a missing file is an empty store.
    pub fn open(path: impl AsRef<Path>) -> Result<FileStore, PrefsError> {
        let path = path.as_ref().to_path_buf();
        let mut store = FileStore {
            path: path.clone(),
            memory: MemoryStore::new(),
            people: Vec::new(),
            pools: Vec::new(),
        };
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(store),
            Err(e) => return Err(PrefsError::Store(format!("{}: {e}", path.display()))),
        };
        let origin = path.display().to_string();
        for item in read_knowledge(&text, &origin)? {
            let bad = |why: &str| PrefsError::Stored {
                what: format!("{}", item.location),
                why: why.to_owned(),
            };
            let Statement::Fact(fact) = item.statement else {
                return Err(bad("the store holds facts, not rules"));
            };
            let args = fact.args();
            match (fact.functor().map(Symbol::as_str), args) {
                (Some("preferenceRecord"), [Term::Str(person), ..]) => {
                    let record =
                        record_of(&args[1..]).ok_or_else(|| bad("malformed preference record"))?;
                    store.remember_person(person);
                    store.memory.commit(person, &record)?;
                }
                (Some("storedCase"), [Term::Str(person), Term::Str(name), Term::Str(krf)]) => {
                    store.memory.add_case(&StoredCase {
                        person: person.to_string(),
                        name: name.to_string(),
                        krf: krf.to_string(),
                    })?;
                }
                (Some("forgottenCase"), [Term::Str(name), at]) => {
                    let at = at
                        .as_number()
                        .ok_or_else(|| bad("malformed forgotten case"))?;
                    if !store.memory.forget_case(name, at)? {
                        return Err(bad(&format!("no stored case {name} to forget")));
                    }
                }
                (Some("storedPool"), [Term::Str(name), Term::Str(krf)]) => {
                    store.pools.push(name.to_string());
                    store.memory.save_pool(name, krf)?;
                }
                _ => return Err(bad(&format!("unknown store fact {fact}"))),
            }
        }
        Ok(store)
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The people with preference records, in the order first seen.
    pub fn people(&self) -> &[String] {
        &self.people
    }

    fn remember_person(&mut self, person: &str) {
        if !self.people.iter().any(|p| p == person) {
            self.people.push(person.to_owned());
        }
    }

    fn write(&self) -> Result<(), PrefsError> {
        let mut out = String::from(";; candor-prefs store: preference records, cases and pools\n");
        for person in &self.people {
            for record in self.memory.history(person)? {
                out.push_str(&record_fact(person, &record).to_string());
                out.push('\n');
            }
        }
        for (case, forgotten) in self.memory.all_cases() {
            let fact = Term::app(
                "storedCase",
                [
                    Term::string(&case.person),
                    Term::string(&case.name),
                    Term::string(&case.krf),
                ],
            );
            out.push_str(&fact.to_string());
            out.push('\n');
            if let Some(at) = forgotten {
                let fact = Term::app("forgottenCase", [Term::string(&case.name), number(*at)]);
                out.push_str(&fact.to_string());
                out.push('\n');
            }
        }
        for name in &self.pools {
            if let Some(krf) = self.memory.pool(name)? {
                let fact = Term::app("storedPool", [Term::string(name), Term::string(&krf)]);
                out.push_str(&fact.to_string());
                out.push('\n');
            }
        }
        let fail = |e: std::io::Error| PrefsError::Store(format!("{}: {e}", self.path.display()));
        if let Some(dir) = self.path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(fail)?;
        }
        let temp = self.path.with_extension("krf.tmp");
        std::fs::write(&temp, out).map_err(fail)?;
        std::fs::rename(&temp, &self.path).map_err(fail)
    }
}

impl PreferenceStore for FileStore {
    fn history(&self, person: &str) -> Result<Vec<PreferenceRecord>, PrefsError> {
        self.memory.history(person)
    }

    fn people(&self) -> Result<Vec<String>, PrefsError> {
        Ok(self.people.clone())
    }

    fn commit(&mut self, person: &str, record: &PreferenceRecord) -> Result<(), PrefsError> {
        self.remember_person(person);
        self.memory.commit(person, record)?;
        self.write()
    }

    fn retire(&mut self, person: &str, term: &Term, at: f64) -> Result<bool, PrefsError> {
        let retired = self.memory.retire(person, term, at)?;
        if retired {
            self.write()?;
        }
        Ok(retired)
    }

    fn add_case(&mut self, case: &StoredCase) -> Result<(), PrefsError> {
        self.memory.add_case(case)?;
        self.write()
    }

    fn cases(&self) -> Result<Vec<StoredCase>, PrefsError> {
        self.memory.cases()
    }

    fn forget_case(&mut self, name: &str, at: f64) -> Result<bool, PrefsError> {
        let forgot = self.memory.forget_case(name, at)?;
        if forgot {
            self.write()?;
        }
        Ok(forgot)
    }

    fn save_pool(&mut self, name: &str, krf: &str) -> Result<(), PrefsError> {
        if !self.pools.iter().any(|p| p == name) {
            self.pools.push(name.to_owned());
        }
        self.memory.save_pool(name, krf)?;
        self.write()
    }

    fn pool(&self, name: &str) -> Result<Option<String>, PrefsError> {
        self.memory.pool(name)
    }
}

fn number(x: f64) -> Term {
    if x.fract() == 0.0 && x.abs() < 9.0e15 {
        Term::Int(x as i64)
    } else {
        Decimal::new(x).map_or(Term::Int(x as i64), Term::Dec)
    }
}

fn optional(x: Option<f64>) -> Term {
    Term::list(x.map(number))
}

/// `(preferenceRecord "PERSON" TERM KIND AT (CONFIRMED) (RETIRED) DETAIL)`.
fn record_fact(person: &str, record: &PreferenceRecord) -> Term {
    let detail = match &record.provenance {
        Provenance::Stated { said } => Term::string(said),
        Provenance::Corrected { correction } => correction.clone(),
        Provenance::Analogy { case, score } => Term::list([Term::string(case), number(*score)]),
        Provenance::Observed { placements } => Term::list(placements.iter().cloned()),
    };
    Term::app(
        "preferenceRecord",
        [
            Term::string(person),
            record.term.clone(),
            Term::sym(record.provenance.kind()),
            number(record.at),
            optional(record.confirmed_at),
            optional(record.retired_at),
            detail,
        ],
    )
}

fn record_of(args: &[Term]) -> Option<PreferenceRecord> {
    let [term, kind, at, confirmed, retired, detail] = args else {
        return None;
    };
    let optional = |t: &Term| -> Option<Option<f64>> {
        match t.items()? {
            [] => Some(None),
            [x] => Some(Some(x.as_number()?)),
            _ => None,
        }
    };
    let provenance = match (kind.as_sym()?.as_str(), detail) {
        ("stated", Term::Str(said)) => Provenance::Stated {
            said: said.to_string(),
        },
        ("corrected", correction) => Provenance::Corrected {
            correction: correction.clone(),
        },
        ("analogy", detail) => match detail.items()? {
            [Term::Str(case), score] => Provenance::Analogy {
                case: case.to_string(),
                score: score.as_number()?,
            },
            _ => return None,
        },
        ("observed", detail) => Provenance::Observed {
            placements: detail.items()?.to_vec(),
        },
        _ => return None,
    };
    Some(PreferenceRecord {
        term: term.clone(),
        provenance,
        at: at.as_number()?,
        confirmed_at: optional(confirmed)?,
        retired_at: optional(retired)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use candor_kb::read_term;

    fn temp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("candor-prefs-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir.join("prefs.krf")
    }

    #[test]
    fn everything_stored_comes_back_after_reopening() {
        let path = temp("reopen");
        let mut store = FileStore::open(&path).unwrap();
        let term = read_term("(prefers user (sortOrder byDay))", "t").unwrap();
        let records = [
            PreferenceRecord::new(
                term.clone(),
                Provenance::Stated {
                    said: "one \"day\" at a time".into(),
                },
                10.0,
            ),
            PreferenceRecord::new(
                term.clone(),
                Provenance::Analogy {
                    case: "ann-1".into(),
                    score: 0.75,
                },
                11.5,
            ),
        ];
        for r in &records {
            store.commit("ann", r).unwrap();
        }
        store.retire("ann", &term, 12.0).unwrap();
        store
            .add_case(&StoredCase {
                person: "ann".into(),
                name: "ann-1".into(),
                krf: "(a \"b\")".into(),
            })
            .unwrap();
        store
            .save_pool("prefs-ann", "(casePartition \"x\" y)")
            .unwrap();
        let back = FileStore::open(&path).unwrap();
        assert_eq!(back.history("ann").unwrap(), store.history("ann").unwrap());
        assert!(back
            .history("ann")
            .unwrap()
            .iter()
            .all(|r| r.retired_at == Some(12.0)));
        assert_eq!(back.cases().unwrap(), store.cases().unwrap());
        assert_eq!(
            back.pool("prefs-ann").unwrap().as_deref(),
            Some("(casePartition \"x\" y)")
        );
        assert_eq!(back.people(), ["ann"]);
    }

    #[test]
    fn a_forgotten_case_stays_on_record_but_out_of_use_after_reopening() {
        let path = temp("forgotten");
        let mut store = FileStore::open(&path).unwrap();
        for name in ["ann-1", "ann-2"] {
            store
                .add_case(&StoredCase {
                    person: "ann".into(),
                    name: name.into(),
                    krf: format!("(caseName {name})"),
                })
                .unwrap();
        }
        assert!(store.forget_case("ann-1", 20.0).unwrap());
        assert!(!store.forget_case("ann-1", 21.0).unwrap());
        let back = FileStore::open(&path).unwrap();
        let names = |s: &FileStore| -> Vec<String> {
            s.cases().unwrap().into_iter().map(|c| c.name).collect()
        };
        assert_eq!(names(&back), ["ann-2"]);
        assert_eq!(back.memory.all_cases()[0].1, Some(20.0));
        assert_eq!(back.memory.all_cases().len(), 2);
    }

    #[test]
    fn a_damaged_store_is_an_error_naming_the_place() {
        let path = temp("damaged");
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, "(preferenceRecord \"ann\" oops)\n").unwrap();
        let err = FileStore::open(&path).unwrap_err().to_string();
        assert!(
            err.contains("prefs.krf") && err.contains("malformed"),
            "{err}"
        );
        std::fs::write(&path, "(preferenceRecord \"ann\"").unwrap();
        assert!(FileStore::open(&path).is_err());
    }
}
