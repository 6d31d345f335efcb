//! The user model on disk: one SQLite file (WAL mode) with the people, their
//! preferences with provenance and full history, the log of every event and
//! action, and room for analogy cases and SAGE pools as `.krf` text.
//!
//! Nothing is ever deleted: a new preference supersedes the old one, which
//! keeps its row with the time it stopped holding. Every write is one
//! committed transaction before the call returns, so an acknowledgement the
//! robot gives after a call survives a crash.

use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use candor_kb::{read_term, Term};
use rusqlite::{params, Connection, ErrorCode, OpenFlags, OptionalExtension};

use crate::error::AgentError;

/// How long a write waits for another program's lock before giving up.
const LOCK_WAIT: Duration = Duration::from_millis(200);

/// The first bytes of every SQLite database file.
const SQLITE_HEADER: &[u8] = b"SQLite format 3\0";

const SCHEMA: &str = r#"
CREATE TABLE IF NOT EXISTS people (
    id      INTEGER PRIMARY KEY,
    name    TEXT NOT NULL UNIQUE,
    created REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS preferences (
    id            INTEGER PRIMARY KEY,
    person        INTEGER NOT NULL REFERENCES people(id),
    key           TEXT NOT NULL,
    term          TEXT NOT NULL,
    provenance    TEXT NOT NULL CHECK (provenance IN ('stated', 'corrected', 'analogy', 'observed')),
    detail        TEXT,
    analogy_case  TEXT,
    analogy_score REAL,
    stated_at     REAL NOT NULL,
    confirmed_at  REAL,
    superseded_at REAL,
    superseded_by INTEGER REFERENCES preferences(id)
);
CREATE INDEX IF NOT EXISTS preferences_current ON preferences (person, key, superseded_at);
CREATE TRIGGER IF NOT EXISTS preferences_are_never_deleted BEFORE DELETE ON preferences
BEGIN SELECT RAISE(ABORT, 'preferences are never deleted; supersede them'); END;
CREATE TABLE IF NOT EXISTS log (
    id      INTEGER PRIMARY KEY,
    person  INTEGER REFERENCES people(id),
    session TEXT NOT NULL,
    at      REAL NOT NULL,
    t       REAL,
    kind    TEXT NOT NULL CHECK (kind IN ('event', 'action')),
    body    TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS cases (
    id        INTEGER PRIMARY KEY,
    person    INTEGER REFERENCES people(id),
    name      TEXT NOT NULL,
    krf       TEXT NOT NULL,
    created   REAL NOT NULL,
    forgotten REAL
);
CREATE TABLE IF NOT EXISTS pools (
    id      INTEGER PRIMARY KEY,
    name    TEXT NOT NULL UNIQUE,
    krf     TEXT NOT NULL,
    updated REAL NOT NULL
);
"#;

/// Where a preference came from.
#[derive(Clone, Debug, PartialEq)]
pub enum Provenance {
    /// The person said it.
    Stated,
    /// The person corrected the robot, and the preference follows from the correction.
    Corrected,
    /// Inferred by analogy with a stored case, with the match score.
    Analogy {
        /// The case it came from.
        case: String,
        /// The structural evaluation score of the match.
        score: f64,
    },
    /// Read off the person's placements.
    Observed,
}

impl Provenance {
    fn name(&self) -> &'static str {
        match self {
            Provenance::Stated => "stated",
            Provenance::Corrected => "corrected",
            Provenance::Analogy { .. } => "analogy",
            Provenance::Observed => "observed",
        }
    }
}

/// A person in the database.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PersonId(i64);

/// A preference row: the term and where and when it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct StoredPreference {
    /// The row id.
    pub id: i64,
    /// The preference, such as `(prefers user (sortOrder byDay))`.
    pub term: Term,
    /// Where it came from.
    pub provenance: Provenance,
    /// What shows it: the words said, the correction, or the placements, as text.
    pub detail: Option<String>,
    /// When it was stated or inferred, in Unix seconds.
    pub stated_at: f64,
    /// When the person confirmed it, if they did.
    pub confirmed_at: Option<f64>,
    /// When a later preference replaced it, if one did.
    pub superseded_at: Option<f64>,
}

/// Whether a log row is something the person did or something the robot did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogKind {
    /// An event from perception.
    Event,
    /// An action of the robot.
    Action,
}

/// The open user database.
#[derive(Debug)]
pub struct UserStore {
    conn: Connection,
    path: PathBuf,
}

/// The default database file: `$XDG_DATA_HOME/candor/users.db`, else
/// `~/.local/share/candor/users.db`; `None` when neither is set.
pub fn default_path() -> Option<PathBuf> {
    let data = std::env::var_os("XDG_DATA_HOME")
        .filter(|d| !d.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")))?;
    Some(data.join("candor").join("users.db"))
}

fn now() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

/// The part of a preference a newer one replaces: the preference's name and
/// every argument but the last, so `(medicationBeforeActivityBy Levodopa 0)`
/// replaces `(medicationBeforeActivityBy Levodopa 1)`.
pub fn preference_key(term: &Term) -> String {
    let inner = match (term.functor().map(|f| f.as_str()), term.args()) {
        (Some("prefers"), [_, inner]) => inner,
        _ => term,
    };
    let items = inner.items().unwrap_or_default();
    match items.len() {
        0 => inner.to_string(),
        1 => items[0].to_string(),
        n => items[..n - 1]
            .iter()
            .map(Term::to_string)
            .collect::<Vec<_>>()
            .join(" "),
    }
}

impl UserStore {
    /// Opens (creating if need be) the database at `path`. A file that is not
    /// a SQLite database, a damaged one, or one another program has locked is
    /// an error, and the file is left as it was.
    pub fn open(path: impl AsRef<Path>) -> Result<UserStore, AgentError> {
        let path = path.as_ref().to_path_buf();
        let shown = path.display().to_string();
        check_header(&path)?;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| AgentError::Io {
                path: dir.display().to_string(),
                source,
            })?;
        }
        let flags = OpenFlags::SQLITE_OPEN_READ_WRITE
            | OpenFlags::SQLITE_OPEN_CREATE
            | OpenFlags::SQLITE_OPEN_NO_MUTEX;
        let conn = Connection::open_with_flags(&path, flags).map_err(|e| classify(&shown, e))?;
        let store = UserStore { conn, path };
        store.prepare().map_err(|e| classify(&shown, e))?;
        Ok(store)
    }

    fn prepare(&self) -> rusqlite::Result<()> {
        self.conn.busy_timeout(LOCK_WAIT)?;
        // Reading the schema first finds a damaged file before anything is written.
        let check: String = self
            .conn
            .query_row("PRAGMA quick_check", [], |r| r.get(0))?;
        if check != "ok" {
            return Err(rusqlite::Error::SqliteFailure(
                rusqlite::ffi::Error::new(rusqlite::ffi::SQLITE_CORRUPT),
                Some(check),
            ));
        }
        let mode: String = self
            .conn
            .query_row("PRAGMA journal_mode=WAL", [], |r| r.get(0))?;
        if !mode.eq_ignore_ascii_case("wal") {
            return Err(rusqlite::Error::SqliteFailure(
                rusqlite::ffi::Error::new(rusqlite::ffi::SQLITE_CANTOPEN),
                Some(format!("journal mode is {mode}, not WAL")),
            ));
        }
        // NORMAL in WAL mode: a commit survives the process being killed;
        // preference commits switch to FULL so they also survive power loss.
        self.conn
            .execute_batch("PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON; BEGIN IMMEDIATE;")?;
        let created = self
            .conn
            .execute_batch(SCHEMA)
            .and_then(|()| self.add_forgotten_column());
        match created {
            Ok(()) => self.conn.execute_batch("COMMIT"),
            Err(e) => {
                let _ = self.conn.execute_batch("ROLLBACK");
                Err(e)
            }
        }
    }

    /// A database made before cases could be forgotten gains the column;
    /// its cases are all in use.
    fn add_forgotten_column(&self) -> rusqlite::Result<()> {
        let has_it: bool = self.conn.query_row(
            "SELECT count(*) FROM pragma_table_info('cases') WHERE name = 'forgotten'",
            [],
            |r| r.get::<_, i64>(0).map(|n| n > 0),
        )?;
        if has_it {
            return Ok(());
        }
        self.conn
            .execute_batch("ALTER TABLE cases ADD COLUMN forgotten REAL")
    }

    /// The database file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn fail(&self, e: rusqlite::Error) -> AgentError {
        classify(&self.path.display().to_string(), e)
    }

    /// The person named `name`, added if new.
    pub fn person(&mut self, name: &str) -> Result<PersonId, AgentError> {
        let found: Option<i64> = self
            .conn
            .query_row("SELECT id FROM people WHERE name = ?1", [name], |r| {
                r.get(0)
            })
            .optional()
            .map_err(|e| self.fail(e))?;
        if let Some(id) = found {
            return Ok(PersonId(id));
        }
        self.conn
            .execute(
                "INSERT INTO people (name, created) VALUES (?1, ?2)",
                params![name, now()],
            )
            .map_err(|e| self.fail(e))?;
        Ok(PersonId(self.conn.last_insert_rowid()))
    }

    /// Stores `preference` for `person`, superseding the current one with the
    /// same key; committed when this returns. `confirmed` says the person has
    /// said yes to it. Returns the new row's id.
    pub fn commit_preference(
        &mut self,
        person: PersonId,
        preference: &Term,
        provenance: &Provenance,
        confirmed: bool,
    ) -> Result<i64, AgentError> {
        let path = self.path.display().to_string();
        self.conn
            .execute_batch("PRAGMA synchronous=FULL")
            .map_err(|e| classify(&path, e))?;
        let committed = self.insert_preference(person, preference, provenance, confirmed);
        let relaxed = self.conn.execute_batch("PRAGMA synchronous=NORMAL");
        let id = committed.map_err(|e| classify(&path, e))?;
        relaxed.map_err(|e| classify(&path, e))?;
        Ok(id)
    }

    fn insert_preference(
        &mut self,
        person: PersonId,
        preference: &Term,
        provenance: &Provenance,
        confirmed: bool,
    ) -> rusqlite::Result<i64> {
        let at = now();
        let key = preference_key(preference);
        let (case, score) = match provenance {
            Provenance::Analogy { case, score } => (Some(case.as_str()), Some(*score)),
            _ => (None, None),
        };
        let tx = self.conn.transaction()?;
        tx.execute(
            "INSERT INTO preferences (person, key, term, provenance, analogy_case, analogy_score, stated_at, confirmed_at)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
            params![
                person.0,
                key,
                preference.to_string(),
                provenance.name(),
                case,
                score,
                at,
                confirmed.then_some(at)
            ],
        )?;
        let id = tx.last_insert_rowid();
        tx.execute(
            "UPDATE preferences SET superseded_at = ?1, superseded_by = ?2
             WHERE person = ?3 AND key = ?4 AND superseded_at IS NULL AND id <> ?2",
            params![at, id, person.0, key],
        )?;
        tx.commit()?;
        Ok(id)
    }

    /// Everyone the database knows, in the order they were first seen.
    pub fn people(&self) -> Result<Vec<String>, AgentError> {
        let mut stmt = self
            .conn
            .prepare("SELECT name FROM people ORDER BY id")
            .map_err(|e| self.fail(e))?;
        let rows = stmt.query_map([], |r| r.get(0)).map_err(|e| self.fail(e))?;
        rows.collect::<rusqlite::Result<Vec<String>>>()
            .map_err(|e| self.fail(e))
    }

    /// The person named `name`, if the database knows them.
    pub fn find_person(&self, name: &str) -> Result<Option<PersonId>, AgentError> {
        self.conn
            .query_row("SELECT id FROM people WHERE name = ?1", [name], |r| {
                r.get(0)
            })
            .optional()
            .map(|id| id.map(PersonId))
            .map_err(|e| self.fail(e))
    }

    /// Appends `row` as it is, superseding nothing; committed when this returns.
    pub fn append_preference(
        &mut self,
        person: PersonId,
        row: &StoredPreference,
    ) -> Result<(), AgentError> {
        let (case, score) = match &row.provenance {
            Provenance::Analogy { case, score } => (Some(case.as_str()), Some(*score)),
            _ => (None, None),
        };
        self.conn
            .execute(
                "INSERT INTO preferences (person, key, term, provenance, detail, analogy_case, analogy_score, stated_at, confirmed_at, superseded_at)
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)",
                params![
                    person.0,
                    preference_key(&row.term),
                    row.term.to_string(),
                    row.provenance.name(),
                    row.detail,
                    case,
                    score,
                    row.stated_at,
                    row.confirmed_at,
                    row.superseded_at
                ],
            )
            .map_err(|e| self.fail(e))?;
        Ok(())
    }

    /// Marks the person's current `term` as no longer holding from `at`;
    /// false when it did not hold.
    pub fn retire_preference(
        &mut self,
        person: PersonId,
        term: &Term,
        at: f64,
    ) -> Result<bool, AgentError> {
        let changed = self
            .conn
            .execute(
                "UPDATE preferences SET superseded_at = ?1
                 WHERE person = ?2 AND term = ?3 AND superseded_at IS NULL",
                params![at, person.0, term.to_string()],
            )
            .map_err(|e| self.fail(e))?;
        Ok(changed > 0)
    }

    /// The person's preferences that hold now, oldest first.
    pub fn preferences(&self, person: PersonId) -> Result<Vec<StoredPreference>, AgentError> {
        self.select_preferences(person, "AND superseded_at IS NULL")
    }

    /// Every preference the person ever had, superseded ones included, oldest first.
    pub fn history(&self, person: PersonId) -> Result<Vec<StoredPreference>, AgentError> {
        self.select_preferences(person, "")
    }

    fn select_preferences(
        &self,
        person: PersonId,
        filter: &str,
    ) -> Result<Vec<StoredPreference>, AgentError> {
        let sql = format!(
            "SELECT id, term, provenance, analogy_case, analogy_score, stated_at, confirmed_at, superseded_at, detail
             FROM preferences WHERE person = ?1 {filter} ORDER BY id"
        );
        let mut stmt = self.conn.prepare(&sql).map_err(|e| self.fail(e))?;
        let rows = stmt
            .query_map([person.0], |r| {
                Ok((
                    r.get::<_, i64>(0)?,
                    r.get::<_, String>(1)?,
                    r.get::<_, String>(2)?,
                    r.get::<_, Option<String>>(3)?,
                    r.get::<_, Option<f64>>(4)?,
                    r.get::<_, f64>(5)?,
                    r.get::<_, Option<f64>>(6)?,
                    r.get::<_, Option<f64>>(7)?,
                    r.get::<_, Option<String>>(8)?,
                ))
            })
            .map_err(|e| self.fail(e))?;
        let mut out = Vec::new();
        for row in rows {
            let (id, text, provenance, case, score, stated_at, confirmed_at, superseded_at, detail) =
                row.map_err(|e| self.fail(e))?;
            let origin = format!("{} preference {id}", self.path.display());
            let term = read_term(&text, &origin).map_err(candor_kb::KbError::from)?;
            let provenance = match (provenance.as_str(), case, score) {
                ("stated", _, _) => Provenance::Stated,
                ("corrected", _, _) => Provenance::Corrected,
                ("analogy", Some(case), Some(score)) => Provenance::Analogy { case, score },
                ("observed", _, _) => Provenance::Observed,
                (other, _, _) => {
                    return Err(AgentError::Corrupt {
                        path: self.path.display().to_string(),
                        why: format!("preference {id} has provenance {other:?} without its case"),
                    })
                }
            };
            out.push(StoredPreference {
                id,
                term,
                provenance,
                detail,
                stated_at,
                confirmed_at,
                superseded_at,
            });
        }
        Ok(out)
    }

    /// Appends one event or action, as its JSON line, to the log; committed when this returns.
    pub fn log(
        &mut self,
        person: PersonId,
        session: &str,
        t: Option<f64>,
        kind: LogKind,
        body: &str,
    ) -> Result<(), AgentError> {
        let kind = match kind {
            LogKind::Event => "event",
            LogKind::Action => "action",
        };
        self.conn
            .execute(
                "INSERT INTO log (person, session, at, t, kind, body) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
                params![person.0, session, now(), t, kind, body],
            )
            .map_err(|e| self.fail(e))?;
        Ok(())
    }

    /// Every logged line, in order, as (kind, JSON line): `event` or `action`.
    pub fn all_log(&self) -> Result<Vec<(String, String)>, AgentError> {
        let mut stmt = self
            .conn
            .prepare("SELECT kind, body FROM log ORDER BY id")
            .map_err(|e| self.fail(e))?;
        let rows = stmt
            .query_map([], |r| Ok((r.get(0)?, r.get(1)?)))
            .map_err(|e| self.fail(e))?;
        rows.collect::<rusqlite::Result<Vec<_>>>()
            .map_err(|e| self.fail(e))
    }

    /// Stores an analogy case as `.krf` text.
    pub fn add_case(
        &mut self,
        person: Option<PersonId>,
        name: &str,
        krf: &str,
    ) -> Result<(), AgentError> {
        self.conn
            .execute(
                "INSERT INTO cases (person, name, krf, created) VALUES (?1, ?2, ?3, ?4)",
                params![person.map(|p| p.0), name, krf, now()],
            )
            .map_err(|e| self.fail(e))?;
        Ok(())
    }

    /// Every case in use as (person's name if any, case name, `.krf` text),
    /// oldest first; forgotten ones stay in the table but are left out.
    pub fn cases(&self) -> Result<Vec<(Option<String>, String, String)>, AgentError> {
        let mut stmt = self
            .conn
            .prepare(
                "SELECT people.name, cases.name, cases.krf FROM cases
                 LEFT JOIN people ON people.id = cases.person
                 WHERE cases.forgotten IS NULL ORDER BY cases.id",
            )
            .map_err(|e| self.fail(e))?;
        let rows = stmt
            .query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)))
            .map_err(|e| self.fail(e))?;
        rows.collect::<rusqlite::Result<Vec<_>>>()
            .map_err(|e| self.fail(e))
    }

    /// Marks the case `name` forgotten at `at`; false when no case in use has that name.
    pub fn forget_case(&mut self, name: &str, at: f64) -> Result<bool, AgentError> {
        let changed = self
            .conn
            .execute(
                "UPDATE cases SET forgotten = ?2 WHERE name = ?1 AND forgotten IS NULL",
                params![name, at],
            )
            .map_err(|e| self.fail(e))?;
        Ok(changed > 0)
    }

    /// Stores (or replaces) a SAGE generalization pool as `.krf` text.
    pub fn save_pool(&mut self, name: &str, krf: &str) -> Result<(), AgentError> {
        self.conn
            .execute(
                "INSERT INTO pools (name, krf, updated) VALUES (?1, ?2, ?3)
                 ON CONFLICT(name) DO UPDATE SET krf = excluded.krf, updated = excluded.updated",
                params![name, krf, now()],
            )
            .map_err(|e| self.fail(e))?;
        Ok(())
    }

    /// The pool named `name` as `.krf` text, if stored.
    pub fn pool(&self, name: &str) -> Result<Option<String>, AgentError> {
        self.conn
            .query_row("SELECT krf FROM pools WHERE name = ?1", [name], |r| {
                r.get(0)
            })
            .optional()
            .map_err(|e| self.fail(e))
    }
}

/// A non-empty file that does not start as a SQLite file does is refused
/// before SQLite sees it.
fn check_header(path: &Path) -> Result<(), AgentError> {
    use std::io::Read;
    let Ok(mut file) = std::fs::File::open(path) else {
        return Ok(());
    };
    let mut head = Vec::with_capacity(SQLITE_HEADER.len());
    let read = file
        .by_ref()
        .take(SQLITE_HEADER.len() as u64)
        .read_to_end(&mut head);
    match read {
        Ok(0) => Ok(()),
        Ok(_) if head == SQLITE_HEADER => Ok(()),
        Ok(_) => Err(AgentError::Corrupt {
            path: path.display().to_string(),
            why: "the file does not start with the SQLite header".into(),
        }),
        Err(source) => Err(AgentError::Io {
            path: path.display().to_string(),
            source,
        }),
    }
}

fn classify(path: &str, e: rusqlite::Error) -> AgentError {
    let code = match &e {
        rusqlite::Error::SqliteFailure(f, _) => Some(f.code),
        _ => None,
    };
    match code {
        Some(ErrorCode::DatabaseBusy | ErrorCode::DatabaseLocked) => AgentError::Locked {
            path: path.to_owned(),
        },
        Some(ErrorCode::NotADatabase | ErrorCode::DatabaseCorrupt) => AgentError::Corrupt {
            path: path.to_owned(),
            why: e.to_string(),
        },
        _ => AgentError::Database {
            path: path.to_owned(),
            why: e.to_string(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn term(text: &str) -> Term {
        read_term(text, "<test>").unwrap()
    }

    #[test]
    fn a_new_preference_supersedes_the_old_and_history_keeps_both() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("users.db");
        let mut store = UserStore::open(&path).unwrap();
        let user = store.person("user").unwrap();
        let old = term("(prefers user (medicationBeforeActivityBy Levodopa 1))");
        let new = term("(prefers user (medicationBeforeActivityBy Levodopa 0))");
        let order = term("(prefers user (sortOrder byDay))");
        store
            .commit_preference(user, &old, &Provenance::Stated, true)
            .unwrap();
        store
            .commit_preference(user, &order, &Provenance::Stated, true)
            .unwrap();
        store
            .commit_preference(user, &new, &Provenance::Corrected, true)
            .unwrap();
        drop(store);

        let store = UserStore::open(&path).unwrap();
        let now: Vec<String> = store
            .preferences(user)
            .unwrap()
            .iter()
            .map(|p| p.term.to_string())
            .collect();
        assert_eq!(now, [order.to_string(), new.to_string()]);
        let history = store.history(user).unwrap();
        assert_eq!(history.len(), 3);
        assert_eq!(history[0].term, old);
        assert!(history[0].superseded_at.is_some());
        assert_eq!(history[2].provenance, Provenance::Corrected);
        assert!(history[2].confirmed_at.is_some());
    }

    #[test]
    fn preferences_cannot_be_deleted() {
        let dir = tempfile::tempdir().unwrap();
        let mut store = UserStore::open(dir.path().join("u.db")).unwrap();
        let user = store.person("user").unwrap();
        store
            .commit_preference(
                user,
                &term("(prefers user (sortOrder byDay))"),
                &Provenance::Analogy {
                    case: "caseA".into(),
                    score: 0.8,
                },
                false,
            )
            .unwrap();
        assert!(store.conn.execute("DELETE FROM preferences", []).is_err());
        let kept = store.preferences(user).unwrap();
        assert_eq!(
            kept[0].provenance,
            Provenance::Analogy {
                case: "caseA".into(),
                score: 0.8
            }
        );
        assert_eq!(kept[0].confirmed_at, None);
    }

    #[test]
    fn the_database_is_in_wal_mode() {
        let dir = tempfile::tempdir().unwrap();
        let store = UserStore::open(dir.path().join("u.db")).unwrap();
        let mode: String = store
            .conn
            .query_row("PRAGMA journal_mode", [], |r| r.get(0))
            .unwrap();
        assert_eq!(mode, "wal");
        // The log is written at NORMAL (durable when the process dies);
        // preference commits raise it to FULL and put it back.
        let sync = |store: &UserStore| -> i64 {
            store
                .conn
                .query_row("PRAGMA synchronous", [], |r| r.get(0))
                .unwrap()
        };
        assert_eq!(sync(&store), 1);
        let mut store = store;
        let user = store.person("user").unwrap();
        let term = read_term("(prefers user (sortOrder byDay))", "<t>").unwrap();
        store
            .commit_preference(user, &term, &Provenance::Stated, true)
            .unwrap();
        assert_eq!(sync(&store), 1);
    }

    #[test]
    fn a_corrupt_file_is_refused_and_left_as_it_was() {
        let dir = tempfile::tempdir().unwrap();
        for (name, bytes) in [
            ("notes.db", b"these are my notes, not a database\n".to_vec()),
            ("damaged.db", {
                let mut b = SQLITE_HEADER.to_vec();
                b.extend(std::iter::repeat_n(0xA5u8, 8192));
                b
            }),
        ] {
            let path = dir.path().join(name);
            std::fs::write(&path, &bytes).unwrap();
            let error = UserStore::open(&path).expect_err("must refuse");
            assert!(matches!(error, AgentError::Corrupt { .. }), "{error}");
            assert!(error.to_string().contains(name), "{error}");
            assert_eq!(std::fs::read(&path).unwrap(), bytes, "{name} was changed");
            assert!(
                !dir.path().join(format!("{name}-wal")).exists() || {
                    std::fs::read(dir.path().join(format!("{name}-wal")))
                        .unwrap()
                        .is_empty()
                }
            );
        }
    }

    #[test]
    fn a_locked_database_is_a_clear_error_and_nothing_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("users.db");
        let mut store = UserStore::open(&path).unwrap();
        let user = store.person("user").unwrap();
        let before = term("(prefers user (sortOrder byMedication))");
        store
            .commit_preference(user, &before, &Provenance::Stated, true)
            .unwrap();

        let other = Connection::open(&path).unwrap();
        other.execute_batch("BEGIN EXCLUSIVE").unwrap();
        let error = store
            .commit_preference(
                user,
                &term("(prefers user (sortOrder byDay))"),
                &Provenance::Stated,
                true,
            )
            .expect_err("must fail while locked");
        assert!(matches!(error, AgentError::Locked { .. }), "{error}");
        assert!(error.to_string().contains("locked"), "{error}");
        let opening = UserStore::open(&path).expect_err("open must fail too");
        assert!(matches!(opening, AgentError::Locked { .. }), "{opening}");
        other.execute_batch("ROLLBACK").unwrap();

        let kept: Vec<Term> = store
            .history(user)
            .unwrap()
            .into_iter()
            .map(|p| p.term)
            .collect();
        assert_eq!(kept, [before]);
    }

    #[test]
    fn cases_and_pools_keep_their_krf_text() {
        let dir = tempfile::tempdir().unwrap();
        let mut store = UserStore::open(dir.path().join("u.db")).unwrap();
        store
            .add_case(None, "state8", "(caseName state8)\n(isa user Patient)")
            .unwrap();
        store.save_pool("prefs", "(pool a)").unwrap();
        store.save_pool("prefs", "(pool b)").unwrap();
        assert_eq!(
            store.cases().unwrap(),
            [(
                None,
                "state8".to_string(),
                "(caseName state8)\n(isa user Patient)".to_string()
            )]
        );
        assert_eq!(store.pool("prefs").unwrap().as_deref(), Some("(pool b)"));
        assert_eq!(store.pool("none").unwrap(), None);
    }

    #[test]
    fn people_come_back_in_the_order_first_seen() {
        let dir = tempfile::tempdir().unwrap();
        let mut store = UserStore::open(dir.path().join("u.db")).unwrap();
        for name in ["bob", "ann", "bob"] {
            store.person(name).unwrap();
        }
        assert_eq!(store.people().unwrap(), ["bob", "ann"]);
    }

    #[test]
    fn a_forgotten_case_stays_in_the_table_but_out_of_use() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("u.db");
        let mut store = UserStore::open(&path).unwrap();
        store.add_case(None, "a", "(caseName a)").unwrap();
        store.add_case(None, "b", "(caseName b)").unwrap();
        assert!(store.forget_case("a", 5.0).unwrap());
        assert!(!store.forget_case("a", 6.0).unwrap());
        drop(store);
        let store = UserStore::open(&path).unwrap();
        let names: Vec<String> = store.cases().unwrap().into_iter().map(|c| c.1).collect();
        assert_eq!(names, ["b"]);
        let kept: i64 = store
            .conn
            .query_row(
                "SELECT count(*) FROM cases WHERE forgotten = 5.0",
                [],
                |r| r.get(0),
            )
            .unwrap();
        assert_eq!(kept, 1);
    }

    #[test]
    fn a_database_from_before_forgetting_gains_the_column_and_keeps_its_cases() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("old.db");
        let old = Connection::open(&path).unwrap();
        old.execute_batch(
            "PRAGMA journal_mode=WAL;
             CREATE TABLE people (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, created REAL NOT NULL);
             CREATE TABLE cases (id INTEGER PRIMARY KEY, person INTEGER REFERENCES people(id),
                                 name TEXT NOT NULL, krf TEXT NOT NULL, created REAL NOT NULL);
             INSERT INTO cases (person, name, krf, created) VALUES (NULL, 'old', '(caseName old)', 1.0);",
        )
        .unwrap();
        drop(old);
        let mut store = UserStore::open(&path).unwrap();
        assert_eq!(store.cases().unwrap().len(), 1);
        assert!(store.forget_case("old", 2.0).unwrap());
        assert!(store.cases().unwrap().is_empty());
    }

    #[test]
    fn the_key_is_everything_but_the_last_argument() {
        assert_eq!(
            preference_key(&term(
                "(prefers user (medicationBeforeActivityBy Levodopa 0))"
            )),
            "medicationBeforeActivityBy Levodopa"
        );
        assert_eq!(
            preference_key(&term("(prefers user (sortOrder byDay))")),
            "sortOrder"
        );
    }
}
