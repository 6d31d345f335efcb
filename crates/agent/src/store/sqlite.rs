//! The user model in one SQLite file (WAL mode), the embedded default.
//!
//! A candor database carries its identity in the header: `application_id`
//! is [`APPLICATION_ID`] and `user_version` the schema version. Opening
//! reads both before anything is written, so another application's SQLite
//! file is refused as it was found, and a file from before the identity
//! (tables `people` and `preferences`, no id) is adopted and migrated.

use std::path::{Path, PathBuf};
use std::time::Duration;

use rusqlite::{params, Connection, ErrorCode, OpenFlags, OptionalExtension};

use super::{LogLine, PreferenceRow, SessionSummary, TokenRow, UserBackend, SCHEMA_VERSION};
use crate::error::AgentError;

/// `PRAGMA application_id` of a candor user database: "Cand" in ASCII.
pub const APPLICATION_ID: i64 = 0x4361_6E64;

/// How long one statement waits for another program's lock before it
/// reports the database busy (the store then retries).
const LOCK_WAIT: Duration = Duration::from_millis(250);

/// The first bytes of every SQLite database file.
pub(crate) const SQLITE_HEADER: &[u8] = b"SQLite format 3\0";

/// Version 1: the user model as it was before the service.
const SCHEMA_V1: &str = r#"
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
    created   REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS pools (
    id      INTEGER PRIMARY KEY,
    name    TEXT NOT NULL UNIQUE,
    krf     TEXT NOT NULL,
    updated REAL NOT NULL
);
"#;

/// Version 2: the service's tokens, and the log found by person and session.
const SCHEMA_V2: &str = r#"
CREATE TABLE IF NOT EXISTS tokens (
    id      INTEGER PRIMARY KEY,
    role    TEXT NOT NULL CHECK (role IN ('robot', 'caregiver', 'admin')),
    hash    TEXT NOT NULL,
    created REAL NOT NULL,
    revoked REAL
);
CREATE TABLE IF NOT EXISTS token_people (
    token  INTEGER NOT NULL REFERENCES tokens(id),
    person TEXT NOT NULL,
    PRIMARY KEY (token, person)
);
CREATE INDEX IF NOT EXISTS log_by_session ON log (person, session, id);
"#;

/// The user model in a SQLite file.
#[derive(Debug)]
pub struct SqliteBackend {
    conn: Connection,
    path: PathBuf,
}

impl SqliteBackend {
    /// Opens the database at `path`; `create` allows making a new file.
    /// Nothing is written to a file that is not a candor database.
    pub fn open(path: &Path, create: bool) -> Result<SqliteBackend, AgentError> {
        let shown = path.display().to_string();
        check_header(path)?;
        if !create && !path.exists() {
            return Err(AgentError::Io {
                path: shown,
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "no user database here (nothing was created)",
                ),
            });
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| AgentError::Io {
                path: dir.display().to_string(),
                source,
            })?;
        }
        let mut flags = OpenFlags::SQLITE_OPEN_READ_WRITE | OpenFlags::SQLITE_OPEN_NO_MUTEX;
        if create {
            flags |= OpenFlags::SQLITE_OPEN_CREATE;
        }
        let conn = Connection::open_with_flags(path, flags).map_err(|e| classify(&shown, e))?;
        let backend = SqliteBackend {
            conn,
            path: path.to_path_buf(),
        };
        backend.check_identity()?;
        backend.prepare().map_err(|e| classify(&shown, e))?;
        Ok(backend)
    }

    /// The connection, for tests that look under the hood.
    pub fn connection(&self) -> &Connection {
        &self.conn
    }

    fn fail(&self, e: rusqlite::Error) -> AgentError {
        classify(&self.path.display().to_string(), e)
    }

    fn corrupt(&self, why: String) -> AgentError {
        AgentError::Corrupt {
            path: self.path.display().to_string(),
            why,
        }
    }

    /// Reads the file's identity and refuses anything that is not an empty
    /// file, a candor database of this or an older version, or a candor
    /// database from before the identity.
    fn check_identity(&self) -> Result<(), AgentError> {
        self.conn
            .busy_timeout(LOCK_WAIT)
            .map_err(|e| self.fail(e))?;
        // Reading the schema first finds a damaged file before anything is written.
        let check: String = self
            .conn
            .query_row("PRAGMA quick_check", [], |r| r.get(0))
            .map_err(|e| self.fail(e))?;
        if check != "ok" {
            return Err(self.corrupt(check));
        }
        let read = |sql: &str| -> Result<i64, AgentError> {
            self.conn
                .query_row(sql, [], |r| r.get(0))
                .map_err(|e| self.fail(e))
        };
        let application_id = read("PRAGMA application_id")?;
        let version = read("PRAGMA user_version")?;
        let tables: Vec<String> = {
            let mut stmt = self
                .conn
                .prepare("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name")
                .map_err(|e| self.fail(e))?;
            let names = stmt.query_map([], |r| r.get(0)).map_err(|e| self.fail(e))?;
            names
                .collect::<rusqlite::Result<_>>()
                .map_err(|e| self.fail(e))?
        };
        match application_id {
            APPLICATION_ID if version > SCHEMA_VERSION => Err(self.corrupt(format!(
                "its schema is version {version}, made by a newer candor; this one knows up to {SCHEMA_VERSION}"
            ))),
            APPLICATION_ID => Ok(()),
            0 if tables.is_empty() => Ok(()),
            0 if tables.iter().any(|t| t == "people")
                && tables.iter().any(|t| t == "preferences") =>
            {
                Ok(())
            }
            0 => Err(self.corrupt(format!(
                "another application's database: it has tables {} and no candor application_id",
                tables.join(", ")
            ))),
            other => Err(self.corrupt(format!(
                "another application's database: its application_id is {other:#x}, candor's is {APPLICATION_ID:#x}"
            ))),
        }
    }

    fn prepare(&self) -> rusqlite::Result<()> {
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
            .execute_batch("PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;")?;
        let version: i64 = self
            .conn
            .query_row("PRAGMA user_version", [], |r| r.get(0))?;
        if version == SCHEMA_VERSION {
            return Ok(());
        }
        self.conn.execute_batch("BEGIN IMMEDIATE")?;
        let migrated = self.migrate();
        match migrated {
            Ok(()) => self.conn.execute_batch("COMMIT"),
            Err(e) => {
                let _ = self.conn.execute_batch("ROLLBACK");
                Err(e)
            }
        }
    }

    /// Brings the schema to [`SCHEMA_VERSION`] inside the caller's transaction.
    fn migrate(&self) -> rusqlite::Result<()> {
        self.conn.execute_batch(SCHEMA_V1)?;
        self.add_forgotten_column()?;
        self.conn.execute_batch(SCHEMA_V2)?;
        self.conn.execute_batch(&format!(
            "PRAGMA application_id = {APPLICATION_ID}; PRAGMA user_version = {SCHEMA_VERSION};"
        ))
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

    fn insert_row(tx: &Connection, person: i64, row: &PreferenceRow) -> rusqlite::Result<i64> {
        tx.execute(
            "INSERT INTO preferences (person, key, term, provenance, detail, analogy_case, analogy_score, stated_at, confirmed_at, superseded_at)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)",
            params![
                person,
                row.key,
                row.term,
                row.provenance,
                row.detail,
                row.analogy_case,
                row.analogy_score,
                row.stated_at,
                row.confirmed_at,
                row.superseded_at
            ],
        )?;
        Ok(tx.last_insert_rowid())
    }

    fn token_people(&self, id: i64) -> rusqlite::Result<Vec<String>> {
        let mut stmt = self
            .conn
            .prepare("SELECT person FROM token_people WHERE token = ?1 ORDER BY person")?;
        let rows = stmt.query_map([id], |r| r.get(0))?;
        rows.collect()
    }

    fn token_rows(&self, filter: Option<i64>) -> rusqlite::Result<Vec<TokenRow>> {
        let mut stmt = self.conn.prepare(
            "SELECT id, role, hash, created, revoked FROM tokens
             WHERE ?1 IS NULL OR id = ?1 ORDER BY id",
        )?;
        let rows = stmt.query_map([filter], |r| {
            Ok(TokenRow {
                id: r.get(0)?,
                role: r.get(1)?,
                hash: r.get(2)?,
                people: Vec::new(),
                created: r.get(3)?,
                revoked: r.get(4)?,
            })
        })?;
        let mut tokens = rows.collect::<rusqlite::Result<Vec<_>>>()?;
        for token in &mut tokens {
            token.people = self.token_people(token.id)?;
        }
        Ok(tokens)
    }
}

impl UserBackend for SqliteBackend {
    fn location(&self) -> &Path {
        &self.path
    }

    fn find_person(&self, name: &str) -> Result<Option<i64>, AgentError> {
        self.conn
            .query_row("SELECT id FROM people WHERE name = ?1", [name], |r| {
                r.get(0)
            })
            .optional()
            .map_err(|e| self.fail(e))
    }

    fn add_person(&mut self, name: &str, at: f64) -> Result<i64, AgentError> {
        self.conn
            .execute(
                "INSERT INTO people (name, created) VALUES (?1, ?2) ON CONFLICT(name) DO NOTHING",
                params![name, at],
            )
            .map_err(|e| self.fail(e))?;
        self.find_person(name)?
            .ok_or_else(|| self.corrupt(format!("person {name:?} vanished as it was added")))
    }

    fn people(&self) -> Result<Vec<String>, AgentError> {
        let mut stmt = self
            .conn
            .prepare("SELECT name FROM people ORDER BY id")
            .map_err(|e| self.fail(e))?;
        let rows = stmt.query_map([], |r| r.get(0)).map_err(|e| self.fail(e))?;
        rows.collect::<rusqlite::Result<Vec<String>>>()
            .map_err(|e| self.fail(e))
    }

    fn insert_superseding(&mut self, person: i64, row: &PreferenceRow) -> Result<i64, AgentError> {
        let path = self.path.display().to_string();
        let written = (|| -> rusqlite::Result<i64> {
            self.conn.execute_batch("PRAGMA synchronous=FULL")?;
            let tx = self.conn.transaction()?;
            let id = Self::insert_row(&tx, person, row)?;
            tx.execute(
                "UPDATE preferences SET superseded_at = ?1, superseded_by = ?2
                 WHERE person = ?3 AND key = ?4 AND superseded_at IS NULL AND id <> ?2",
                params![row.stated_at, id, person, row.key],
            )?;
            tx.commit()?;
            Ok(id)
        })();
        let relaxed = self.conn.execute_batch("PRAGMA synchronous=NORMAL");
        let id = written.map_err(|e| classify(&path, e))?;
        relaxed.map_err(|e| classify(&path, e))?;
        Ok(id)
    }

    fn append_preference(&mut self, person: i64, row: &PreferenceRow) -> Result<(), AgentError> {
        Self::insert_row(&self.conn, person, row)
            .map(drop)
            .map_err(|e| self.fail(e))
    }

    fn retire_preference(&mut self, person: i64, term: &str, at: f64) -> Result<usize, AgentError> {
        self.conn
            .execute(
                "UPDATE preferences SET superseded_at = ?1
                 WHERE person = ?2 AND term = ?3 AND superseded_at IS NULL",
                params![at, person, term],
            )
            .map_err(|e| self.fail(e))
    }

    fn preference_rows(
        &self,
        person: i64,
        current: bool,
    ) -> Result<Vec<PreferenceRow>, AgentError> {
        let filter = if current {
            "AND superseded_at IS NULL"
        } else {
            ""
        };
        let sql = format!(
            "SELECT id, key, term, provenance, detail, analogy_case, analogy_score, stated_at, confirmed_at, superseded_at
             FROM preferences WHERE person = ?1 {filter} ORDER BY id"
        );
        let mut stmt = self.conn.prepare(&sql).map_err(|e| self.fail(e))?;
        let rows = stmt
            .query_map([person], |r| {
                Ok(PreferenceRow {
                    id: r.get(0)?,
                    key: r.get(1)?,
                    term: r.get(2)?,
                    provenance: r.get(3)?,
                    detail: r.get(4)?,
                    analogy_case: r.get(5)?,
                    analogy_score: r.get(6)?,
                    stated_at: r.get(7)?,
                    confirmed_at: r.get(8)?,
                    superseded_at: r.get(9)?,
                })
            })
            .map_err(|e| self.fail(e))?;
        rows.collect::<rusqlite::Result<Vec<_>>>()
            .map_err(|e| self.fail(e))
    }

    fn log(&mut self, line: &LogLine<'_>) -> Result<(), AgentError> {
        self.conn
            .execute(
                "INSERT INTO log (person, session, at, t, kind, body) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
                params![
                    line.person,
                    line.session,
                    line.at,
                    line.t,
                    line.kind.name(),
                    line.body
                ],
            )
            .map(drop)
            .map_err(|e| self.fail(e))
    }

    fn log_lines(
        &self,
        filter: Option<(i64, Option<&str>)>,
    ) -> Result<Vec<(String, String)>, AgentError> {
        let (person, session) = match filter {
            Some((p, s)) => (Some(p), s),
            None => (None, None),
        };
        let mut stmt = self
            .conn
            .prepare(
                "SELECT kind, body FROM log
                 WHERE (?1 IS NULL OR person = ?1) AND (?2 IS NULL OR session = ?2)
                 ORDER BY id",
            )
            .map_err(|e| self.fail(e))?;
        let rows = stmt
            .query_map(params![person, session], |r| Ok((r.get(0)?, r.get(1)?)))
            .map_err(|e| self.fail(e))?;
        rows.collect::<rusqlite::Result<Vec<_>>>()
            .map_err(|e| self.fail(e))
    }

    fn sessions(&self, person: i64) -> Result<Vec<SessionSummary>, AgentError> {
        let mut stmt = self
            .conn
            .prepare(
                "SELECT session, min(at), max(at),
                        sum(kind = 'event'), sum(kind = 'action')
                 FROM log WHERE person = ?1 GROUP BY session ORDER BY min(id)",
            )
            .map_err(|e| self.fail(e))?;
        let rows = stmt
            .query_map([person], |r| {
                Ok(SessionSummary {
                    id: r.get(0)?,
                    first_at: r.get(1)?,
                    last_at: r.get(2)?,
                    events: r.get(3)?,
                    actions: r.get(4)?,
                })
            })
            .map_err(|e| self.fail(e))?;
        rows.collect::<rusqlite::Result<Vec<_>>>()
            .map_err(|e| self.fail(e))
    }

    fn add_case(
        &mut self,
        person: Option<i64>,
        name: &str,
        krf: &str,
        at: f64,
    ) -> Result<(), AgentError> {
        self.conn
            .execute(
                "INSERT INTO cases (person, name, krf, created) VALUES (?1, ?2, ?3, ?4)",
                params![person, name, krf, at],
            )
            .map(drop)
            .map_err(|e| self.fail(e))
    }

    fn cases(&self) -> Result<Vec<(Option<String>, String, String)>, AgentError> {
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

    fn forget_case(&mut self, name: &str, at: f64) -> Result<usize, AgentError> {
        self.conn
            .execute(
                "UPDATE cases SET forgotten = ?2 WHERE name = ?1 AND forgotten IS NULL",
                params![name, at],
            )
            .map_err(|e| self.fail(e))
    }

    fn save_pool(&mut self, name: &str, krf: &str, at: f64) -> Result<(), AgentError> {
        self.conn
            .execute(
                "INSERT INTO pools (name, krf, updated) VALUES (?1, ?2, ?3)
                 ON CONFLICT(name) DO UPDATE SET krf = excluded.krf, updated = excluded.updated",
                params![name, krf, at],
            )
            .map(drop)
            .map_err(|e| self.fail(e))
    }

    fn pool(&self, name: &str) -> Result<Option<String>, AgentError> {
        self.conn
            .query_row("SELECT krf FROM pools WHERE name = ?1", [name], |r| {
                r.get(0)
            })
            .optional()
            .map_err(|e| self.fail(e))
    }

    fn add_token(
        &mut self,
        role: &str,
        hash: &str,
        people: &[String],
        at: f64,
    ) -> Result<i64, AgentError> {
        let path = self.path.display().to_string();
        let written = (|| -> rusqlite::Result<i64> {
            let tx = self.conn.transaction()?;
            tx.execute(
                "INSERT INTO tokens (role, hash, created) VALUES (?1, ?2, ?3)",
                params![role, hash, at],
            )?;
            let id = tx.last_insert_rowid();
            for person in people {
                tx.execute(
                    "INSERT OR IGNORE INTO token_people (token, person) VALUES (?1, ?2)",
                    params![id, person],
                )?;
            }
            tx.commit()?;
            Ok(id)
        })();
        written.map_err(|e| classify(&path, e))
    }

    fn set_token_hash(&mut self, id: i64, hash: &str) -> Result<(), AgentError> {
        self.conn
            .execute(
                "UPDATE tokens SET hash = ?2 WHERE id = ?1",
                params![id, hash],
            )
            .map(drop)
            .map_err(|e| self.fail(e))
    }

    fn token(&self, id: i64) -> Result<Option<TokenRow>, AgentError> {
        self.token_rows(Some(id))
            .map(|rows| rows.into_iter().next())
            .map_err(|e| self.fail(e))
    }

    fn tokens(&self) -> Result<Vec<TokenRow>, AgentError> {
        self.token_rows(None).map_err(|e| self.fail(e))
    }

    fn revoke_token(&mut self, id: i64, at: f64) -> Result<bool, AgentError> {
        self.conn
            .execute(
                "UPDATE tokens SET revoked = ?2 WHERE id = ?1 AND revoked IS NULL",
                params![id, at],
            )
            .map(|n| n > 0)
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
    use candor_kb::{read_term, Term};

    use super::*;
    use crate::store::{Provenance, UserStore};

    fn term(text: &str) -> Term {
        read_term(text, "<test>").unwrap()
    }

    fn sqlite(store: &Path) -> Connection {
        Connection::open(store).unwrap()
    }

    #[test]
    fn the_database_is_in_wal_mode_and_preference_commits_put_synchronous_back() {
        let dir = tempfile::tempdir().unwrap();
        let mut backend = SqliteBackend::open(&dir.path().join("u.db"), true).unwrap();
        let mode: String = backend
            .conn
            .query_row("PRAGMA journal_mode", [], |r| r.get(0))
            .unwrap();
        assert_eq!(mode, "wal");
        let sync = |b: &SqliteBackend| -> i64 {
            b.conn
                .query_row("PRAGMA synchronous", [], |r| r.get(0))
                .unwrap()
        };
        assert_eq!(sync(&backend), 1);
        let person = backend.add_person("user", 1.0).unwrap();
        let row = super::super::row_of(
            &term("(prefers user (sortOrder byDay))"),
            &Provenance::Stated,
            None,
            1.0,
            Some(1.0),
            None,
        );
        backend.insert_superseding(person, &row).unwrap();
        assert_eq!(sync(&backend), 1);
    }

    #[test]
    fn a_new_database_carries_candor_s_identity() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("u.db");
        drop(UserStore::open(&path).unwrap());
        let conn = sqlite(&path);
        let id: i64 = conn
            .query_row("PRAGMA application_id", [], |r| r.get(0))
            .unwrap();
        let version: i64 = conn
            .query_row("PRAGMA user_version", [], |r| r.get(0))
            .unwrap();
        assert_eq!((id, version), (APPLICATION_ID, SCHEMA_VERSION));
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
        }
    }

    #[test]
    fn another_application_s_file_is_refused_before_anything_is_written() {
        let dir = tempfile::tempdir().unwrap();
        for (name, setup) in [
            ("shop.db", "CREATE TABLE invoices (id INTEGER, total REAL); INSERT INTO invoices VALUES (1, 9.5);"),
            ("app.db", "PRAGMA application_id = 1234; CREATE TABLE people (id INTEGER, name TEXT); CREATE TABLE preferences (x);"),
            ("newer.db", "PRAGMA application_id = 1130458724; PRAGMA user_version = 99; CREATE TABLE people (id INTEGER);"),
        ] {
            let path = dir.path().join(name);
            let other = sqlite(&path);
            other.execute_batch(setup).unwrap();
            drop(other);
            let bytes = std::fs::read(&path).unwrap();
            let error = UserStore::open(&path).expect_err("must refuse");
            assert!(matches!(error, AgentError::Corrupt { .. }), "{name}: {error}");
            let text = error.to_string();
            assert!(text.contains(name), "{text}");
            assert!(
                text.contains("another application") || text.contains("newer candor"),
                "{text}"
            );
            assert_eq!(std::fs::read(&path).unwrap(), bytes, "{name} was changed");
            let wal = dir.path().join(format!("{name}-wal"));
            assert!(!wal.exists(), "{name} was switched to WAL");
        }
    }

    #[test]
    fn reading_never_creates_a_database() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("typo.db");
        let error = UserStore::open_existing(&path).expect_err("no such database");
        assert!(error.to_string().contains("typo.db"), "{error}");
        assert!(error.to_string().contains("nothing was created"), "{error}");
        assert!(!path.exists());
        drop(UserStore::open(&path).unwrap());
        assert!(UserStore::open_existing(&path).is_ok());
    }

    #[test]
    fn a_database_locked_for_good_is_a_clear_error_and_nothing_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("users.db");
        let mut store = UserStore::open(&path).unwrap();
        let user = store.person("user").unwrap();
        let before = term("(prefers user (sortOrder byMedication))");
        store
            .commit_preference(user, &before, &Provenance::Stated, true)
            .unwrap();

        let other = sqlite(&path);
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
    fn a_lock_that_passes_does_not_lose_the_person_s_yes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("users.db");
        let mut store = UserStore::open(&path).unwrap();
        let user = store.person("user").unwrap();
        let other = sqlite(&path);
        other.execute_batch("BEGIN EXCLUSIVE").unwrap();
        // Another program holds the lock longer than one busy timeout, then lets go.
        let (locked, held) = std::sync::mpsc::channel();
        let holder = std::thread::spawn(move || {
            locked.send(()).unwrap();
            std::thread::sleep(LOCK_WAIT * 2);
            other.execute_batch("ROLLBACK").unwrap();
        });
        held.recv().unwrap();
        let yes = term("(prefers user (sortOrder byDay))");
        store
            .commit_preference(user, &yes, &Provenance::Stated, true)
            .unwrap();
        holder.join().unwrap();
        assert_eq!(store.preferences(user).unwrap()[0].term, yes);
    }

    #[test]
    fn a_database_from_before_the_identity_is_adopted_and_keeps_its_cases() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("old.db");
        let old = sqlite(&path);
        old.execute_batch(
            "PRAGMA journal_mode=WAL;
             CREATE TABLE people (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, created REAL NOT NULL);
             CREATE TABLE preferences (id INTEGER PRIMARY KEY, person INTEGER NOT NULL, key TEXT NOT NULL,
                 term TEXT NOT NULL, provenance TEXT NOT NULL, detail TEXT, analogy_case TEXT,
                 analogy_score REAL, stated_at REAL NOT NULL, confirmed_at REAL, superseded_at REAL,
                 superseded_by INTEGER);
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
        let version: i64 = sqlite(&path)
            .query_row("PRAGMA user_version", [], |r| r.get(0))
            .unwrap();
        assert_eq!(version, SCHEMA_VERSION);
    }
}
