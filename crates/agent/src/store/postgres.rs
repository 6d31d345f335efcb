//! The user model in a PostgreSQL database, for a care organisation whose
//! robots share one user model and one population pool for analogy.
//!
//! The tables and their meaning are the SQLite backend's; the schema's
//! identity is the table `candor_schema` holding its version. A database
//! (its current schema) with other tables and no `candor_schema` is
//! another application's and is refused before anything is written.
//! Migrations run under an advisory lock, so several servers starting at
//! once migrate once.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use postgres::error::SqlState;

use super::pool::{pool_for, Pool, Pooled};
use super::{LogLine, PreferenceRow, SessionSummary, TokenRow, UserBackend, SCHEMA_VERSION};
use crate::error::AgentError;

/// The advisory lock key migrations hold: "Cand" in ASCII.
const MIGRATION_LOCK: i64 = 0x4361_6E64;

/// Each version's step, applied in order from the database's version.
const MIGRATIONS: [(i64, &str); 2] = [
    (
        1,
        r#"
CREATE TABLE people (
    id      BIGSERIAL PRIMARY KEY,
    name    TEXT NOT NULL UNIQUE,
    created DOUBLE PRECISION NOT NULL
);
CREATE TABLE preferences (
    id            BIGSERIAL PRIMARY KEY,
    person        BIGINT NOT NULL REFERENCES people(id),
    key           TEXT NOT NULL,
    term          TEXT NOT NULL,
    provenance    TEXT NOT NULL CHECK (provenance IN ('stated', 'corrected', 'analogy', 'observed')),
    detail        TEXT,
    analogy_case  TEXT,
    analogy_score DOUBLE PRECISION,
    stated_at     DOUBLE PRECISION NOT NULL,
    confirmed_at  DOUBLE PRECISION,
    superseded_at DOUBLE PRECISION,
    superseded_by BIGINT REFERENCES preferences(id)
);
CREATE INDEX preferences_current ON preferences (person, key, superseded_at);
CREATE FUNCTION candor_preferences_are_never_deleted() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN RAISE EXCEPTION 'preferences are never deleted; supersede them'; END $$;
CREATE TRIGGER preferences_are_never_deleted BEFORE DELETE ON preferences
    FOR EACH ROW EXECUTE FUNCTION candor_preferences_are_never_deleted();
CREATE TRIGGER preferences_are_never_truncated BEFORE TRUNCATE ON preferences
    FOR EACH STATEMENT EXECUTE FUNCTION candor_preferences_are_never_deleted();
CREATE TABLE log (
    id      BIGSERIAL PRIMARY KEY,
    person  BIGINT REFERENCES people(id),
    session TEXT NOT NULL,
    at      DOUBLE PRECISION NOT NULL,
    t       DOUBLE PRECISION,
    kind    TEXT NOT NULL CHECK (kind IN ('event', 'action')),
    body    TEXT NOT NULL
);
CREATE TABLE cases (
    id        BIGSERIAL PRIMARY KEY,
    person    BIGINT REFERENCES people(id),
    name      TEXT NOT NULL,
    krf       TEXT NOT NULL,
    created   DOUBLE PRECISION NOT NULL,
    forgotten DOUBLE PRECISION
);
CREATE TABLE pools (
    id      BIGSERIAL PRIMARY KEY,
    name    TEXT NOT NULL UNIQUE,
    krf     TEXT NOT NULL,
    updated DOUBLE PRECISION NOT NULL
);
"#,
    ),
    (
        2,
        r#"
CREATE TABLE tokens (
    id      BIGSERIAL PRIMARY KEY,
    role    TEXT NOT NULL CHECK (role IN ('robot', 'caregiver', 'admin')),
    hash    TEXT NOT NULL,
    created DOUBLE PRECISION NOT NULL,
    revoked DOUBLE PRECISION
);
CREATE TABLE token_people (
    token  BIGINT NOT NULL REFERENCES tokens(id),
    person TEXT NOT NULL,
    PRIMARY KEY (token, person)
);
CREATE INDEX log_by_session ON log (person, session, id);
"#,
    ),
];

/// The user model in a PostgreSQL database.
pub struct PostgresBackend {
    pool: Arc<Pool>,
    /// The URL without its password, for messages.
    shown: PathBuf,
}

/// `url` with any password replaced by `***`.
fn without_password(url: &str) -> String {
    let Some((scheme, rest)) = url.split_once("://") else {
        return url.to_owned();
    };
    let (authority, tail) = match rest.find('/') {
        Some(at) => rest.split_at(at),
        None => (rest, ""),
    };
    match authority.rsplit_once('@') {
        Some((user, host)) => match user.split_once(':') {
            Some((name, _)) => format!("{scheme}://{name}:***@{host}{tail}"),
            None => url.to_owned(),
        },
        None => url.to_owned(),
    }
}

/// Makes the schema `name` in the database at `url` if it is new, and
/// returns the URL whose connections use it: one database can then hold
/// several candor user models apart (a test's, a site's).
pub fn schema_url(url: &str, name: &str) -> Result<String, AgentError> {
    let shown = PathBuf::from(without_password(url));
    let plain = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    if !plain {
        return Err(AgentError::Database {
            path: shown.display().to_string(),
            why: format!("a schema name is lowercase letters, digits and '_', not {name:?}"),
        });
    }
    let mut client =
        postgres::Client::connect(url, postgres::NoTls).map_err(|e| classify(&shown, e))?;
    client
        .batch_execute(&format!("CREATE SCHEMA IF NOT EXISTS {name}"))
        .map_err(|e| classify(&shown, e))?;
    let join = if url.contains('?') { '&' } else { '?' };
    Ok(format!("{url}{join}options=-csearch_path%3D{name}"))
}

impl PostgresBackend {
    /// Connects to the database at `url`, checks it is candor's (or empty),
    /// and migrates it.
    pub fn open(url: &str) -> Result<PostgresBackend, AgentError> {
        let shown = PathBuf::from(without_password(url));
        let pool = pool_for(url).map_err(|e| classify(&shown, e))?;
        let backend = PostgresBackend { pool, shown };
        backend.prepare()?;
        Ok(backend)
    }

    fn fail(&self, e: postgres::Error) -> AgentError {
        classify(&self.shown, e)
    }

    fn conn(&self) -> Result<Pooled, AgentError> {
        self.pool.get().map_err(|e| self.fail(e))
    }

    fn prepare(&self) -> Result<(), AgentError> {
        let mut conn = self.conn()?;
        let version = self.check_identity(&mut conn)?;
        if version == SCHEMA_VERSION {
            return Ok(());
        }
        let mut tx = conn.transaction().map_err(|e| self.fail(e))?;
        tx.execute("SELECT pg_advisory_xact_lock($1)", &[&MIGRATION_LOCK])
            .map_err(|e| self.fail(e))?;
        tx.batch_execute("CREATE TABLE IF NOT EXISTS candor_schema (version BIGINT NOT NULL)")
            .map_err(|e| self.fail(e))?;
        // Read again under the lock: another server may have migrated meanwhile.
        let version: i64 = tx
            .query_opt("SELECT version FROM candor_schema", &[])
            .map_err(|e| self.fail(e))?
            .map(|r| r.get(0))
            .unwrap_or(0);
        for (step, sql) in MIGRATIONS {
            if step > version {
                tx.batch_execute(sql).map_err(|e| self.fail(e))?;
            }
        }
        tx.execute("DELETE FROM candor_schema", &[])
            .map_err(|e| self.fail(e))?;
        tx.execute(
            "INSERT INTO candor_schema (version) VALUES ($1)",
            &[&SCHEMA_VERSION],
        )
        .map_err(|e| self.fail(e))?;
        tx.commit().map_err(|e| self.fail(e))
    }

    /// The schema version, 0 for an empty schema; another application's
    /// tables or a newer candor's schema are refused.
    fn check_identity(&self, conn: &mut Pooled) -> Result<i64, AgentError> {
        let tables: Vec<String> = conn
            .query(
                "SELECT table_name::text FROM information_schema.tables
                 WHERE table_schema = current_schema() ORDER BY table_name",
                &[],
            )
            .map_err(|e| self.fail(e))?
            .iter()
            .map(|r| r.get(0))
            .collect();
        if tables.is_empty() {
            return Ok(0);
        }
        if !tables.iter().any(|t| t == "candor_schema") {
            return Err(AgentError::Corrupt {
                path: self.shown.display().to_string(),
                why: format!(
                    "another application's database: it has tables {} and no candor_schema",
                    tables.join(", ")
                ),
            });
        }
        let version: i64 = conn
            .query_opt("SELECT version FROM candor_schema", &[])
            .map_err(|e| self.fail(e))?
            .map(|r| r.get(0))
            .unwrap_or(0);
        if version > SCHEMA_VERSION {
            return Err(AgentError::Corrupt {
                path: self.shown.display().to_string(),
                why: format!(
                    "its schema is version {version}, made by a newer candor; this one knows up to {SCHEMA_VERSION}"
                ),
            });
        }
        Ok(version)
    }

    fn insert_row(
        tx: &mut impl postgres::GenericClient,
        person: i64,
        row: &PreferenceRow,
    ) -> Result<i64, postgres::Error> {
        tx.query_one(
            "INSERT INTO preferences (person, key, term, provenance, detail, analogy_case, analogy_score, stated_at, confirmed_at, superseded_at)
             VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10) RETURNING id",
            &[
                &person,
                &row.key,
                &row.term,
                &row.provenance,
                &row.detail,
                &row.analogy_case,
                &row.analogy_score,
                &row.stated_at,
                &row.confirmed_at,
                &row.superseded_at,
            ],
        )
        .map(|r| r.get(0))
    }

    fn token_rows(&self, filter: Option<i64>) -> Result<Vec<TokenRow>, AgentError> {
        let mut conn = self.conn()?;
        let rows = conn
            .query(
                "SELECT t.id, t.role, t.hash, t.created, t.revoked,
                        coalesce(array_agg(p.person ORDER BY p.person) FILTER (WHERE p.person IS NOT NULL), '{}')
                 FROM tokens t LEFT JOIN token_people p ON p.token = t.id
                 WHERE $1::bigint IS NULL OR t.id = $1
                 GROUP BY t.id ORDER BY t.id",
                &[&filter],
            )
            .map_err(|e| self.fail(e))?;
        Ok(rows
            .iter()
            .map(|r| TokenRow {
                id: r.get(0),
                role: r.get(1),
                hash: r.get(2),
                created: r.get(3),
                revoked: r.get(4),
                people: r.get(5),
            })
            .collect())
    }
}

impl UserBackend for PostgresBackend {
    fn location(&self) -> &Path {
        &self.shown
    }

    fn find_person(&self, name: &str) -> Result<Option<i64>, AgentError> {
        let mut conn = self.conn()?;
        conn.query_opt("SELECT id FROM people WHERE name = $1", &[&name])
            .map(|r| r.map(|r| r.get(0)))
            .map_err(|e| self.fail(e))
    }

    fn add_person(&mut self, name: &str, at: f64) -> Result<i64, AgentError> {
        let mut conn = self.conn()?;
        conn.execute(
            "INSERT INTO people (name, created) VALUES ($1, $2) ON CONFLICT (name) DO NOTHING",
            &[&name, &at],
        )
        .map_err(|e| self.fail(e))?;
        conn.query_one("SELECT id FROM people WHERE name = $1", &[&name])
            .map(|r| r.get(0))
            .map_err(|e| self.fail(e))
    }

    fn people(&self) -> Result<Vec<String>, AgentError> {
        let mut conn = self.conn()?;
        conn.query("SELECT name FROM people ORDER BY id", &[])
            .map(|rows| rows.iter().map(|r| r.get(0)).collect())
            .map_err(|e| self.fail(e))
    }

    fn insert_superseding(&mut self, person: i64, row: &PreferenceRow) -> Result<i64, AgentError> {
        let mut conn = self.conn()?;
        let written = (|| -> Result<i64, postgres::Error> {
            let mut tx = conn.transaction()?;
            // One writer per person at a time, so two robots' corrections
            // cannot both stay current.
            tx.execute("SELECT id FROM people WHERE id = $1 FOR UPDATE", &[&person])?;
            let id = Self::insert_row(&mut tx, person, row)?;
            tx.execute(
                "UPDATE preferences SET superseded_at = $1, superseded_by = $2
                 WHERE person = $3 AND key = $4 AND superseded_at IS NULL AND id <> $2",
                &[&row.stated_at, &id, &person, &row.key],
            )?;
            tx.commit()?;
            Ok(id)
        })();
        written.map_err(|e| self.fail(e))
    }

    fn append_preference(&mut self, person: i64, row: &PreferenceRow) -> Result<(), AgentError> {
        let mut conn = self.conn()?;
        Self::insert_row(&mut *conn, person, row)
            .map(drop)
            .map_err(|e| self.fail(e))
    }

    fn retire_preference(&mut self, person: i64, term: &str, at: f64) -> Result<usize, AgentError> {
        let mut conn = self.conn()?;
        conn.execute(
            "UPDATE preferences SET superseded_at = $1
             WHERE person = $2 AND term = $3 AND superseded_at IS NULL",
            &[&at, &person, &term],
        )
        .map(|n| n as usize)
        .map_err(|e| self.fail(e))
    }

    fn preference_rows(
        &self,
        person: i64,
        current: bool,
    ) -> Result<Vec<PreferenceRow>, AgentError> {
        let mut conn = self.conn()?;
        conn.query(
            "SELECT id, key, term, provenance, detail, analogy_case, analogy_score, stated_at, confirmed_at, superseded_at
             FROM preferences WHERE person = $1 AND (NOT $2 OR superseded_at IS NULL) ORDER BY id",
            &[&person, &current],
        )
        .map(|rows| {
            rows.iter()
                .map(|r| PreferenceRow {
                    id: r.get(0),
                    key: r.get(1),
                    term: r.get(2),
                    provenance: r.get(3),
                    detail: r.get(4),
                    analogy_case: r.get(5),
                    analogy_score: r.get(6),
                    stated_at: r.get(7),
                    confirmed_at: r.get(8),
                    superseded_at: r.get(9),
                })
                .collect()
        })
        .map_err(|e| self.fail(e))
    }

    fn log(&mut self, line: &LogLine<'_>) -> Result<(), AgentError> {
        let mut conn = self.conn()?;
        let write = |conn: &mut Pooled| -> Result<(), postgres::Error> {
            let mut tx = conn.transaction()?;
            // A log line acknowledges nothing to the person, so its commit
            // need not wait for the disk (a crash may lose the last fraction
            // of a second of log, never a preference): waiting for a flush
            // per line made the log the service's bottleneck on PostgreSQL.
            tx.batch_execute("SET LOCAL synchronous_commit TO OFF")?;
            tx.execute(
                "INSERT INTO log (person, session, at, t, kind, body) VALUES ($1, $2, $3, $4, $5, $6)",
                &[
                    &line.person,
                    &line.session,
                    &line.at,
                    &line.t,
                    &line.kind.name(),
                    &line.body,
                ],
            )?;
            tx.commit()
        };
        write(&mut conn).map_err(|e| self.fail(e))
    }

    fn log_lines(
        &self,
        filter: Option<(i64, Option<&str>)>,
    ) -> Result<Vec<(String, String)>, AgentError> {
        let (person, session) = match filter {
            Some((p, s)) => (Some(p), s),
            None => (None, None),
        };
        let mut conn = self.conn()?;
        conn.query(
            "SELECT kind, body FROM log
             WHERE ($1::bigint IS NULL OR person = $1) AND ($2::text IS NULL OR session = $2)
             ORDER BY id",
            &[&person, &session],
        )
        .map(|rows| rows.iter().map(|r| (r.get(0), r.get(1))).collect())
        .map_err(|e| self.fail(e))
    }

    fn sessions(&self, person: i64) -> Result<Vec<SessionSummary>, AgentError> {
        let mut conn = self.conn()?;
        conn.query(
            "SELECT session, min(at), max(at),
                    count(*) FILTER (WHERE kind = 'event'), count(*) FILTER (WHERE kind = 'action')
             FROM log WHERE person = $1 GROUP BY session ORDER BY min(id)",
            &[&person],
        )
        .map(|rows| {
            rows.iter()
                .map(|r| SessionSummary {
                    id: r.get(0),
                    first_at: r.get(1),
                    last_at: r.get(2),
                    events: r.get(3),
                    actions: r.get(4),
                })
                .collect()
        })
        .map_err(|e| self.fail(e))
    }

    fn add_case(
        &mut self,
        person: Option<i64>,
        name: &str,
        krf: &str,
        at: f64,
    ) -> Result<(), AgentError> {
        let mut conn = self.conn()?;
        conn.execute(
            "INSERT INTO cases (person, name, krf, created) VALUES ($1, $2, $3, $4)",
            &[&person, &name, &krf, &at],
        )
        .map(drop)
        .map_err(|e| self.fail(e))
    }

    fn cases(&self) -> Result<Vec<(Option<String>, String, String)>, AgentError> {
        let mut conn = self.conn()?;
        conn.query(
            "SELECT people.name, cases.name, cases.krf FROM cases
             LEFT JOIN people ON people.id = cases.person
             WHERE cases.forgotten IS NULL ORDER BY cases.id",
            &[],
        )
        .map(|rows| {
            rows.iter()
                .map(|r| (r.get(0), r.get(1), r.get(2)))
                .collect()
        })
        .map_err(|e| self.fail(e))
    }

    fn forget_case(&mut self, name: &str, at: f64) -> Result<usize, AgentError> {
        let mut conn = self.conn()?;
        conn.execute(
            "UPDATE cases SET forgotten = $2 WHERE name = $1 AND forgotten IS NULL",
            &[&name, &at],
        )
        .map(|n| n as usize)
        .map_err(|e| self.fail(e))
    }

    fn save_pool(&mut self, name: &str, krf: &str, at: f64) -> Result<(), AgentError> {
        let mut conn = self.conn()?;
        conn.execute(
            "INSERT INTO pools (name, krf, updated) VALUES ($1, $2, $3)
             ON CONFLICT (name) DO UPDATE SET krf = excluded.krf, updated = excluded.updated",
            &[&name, &krf, &at],
        )
        .map(drop)
        .map_err(|e| self.fail(e))
    }

    fn pool(&self, name: &str) -> Result<Option<String>, AgentError> {
        let mut conn = self.conn()?;
        conn.query_opt("SELECT krf FROM pools WHERE name = $1", &[&name])
            .map(|r| r.map(|r| r.get(0)))
            .map_err(|e| self.fail(e))
    }

    fn add_token(
        &mut self,
        role: &str,
        hash: &str,
        people: &[String],
        at: f64,
    ) -> Result<i64, AgentError> {
        let mut conn = self.conn()?;
        let written = (|| -> Result<i64, postgres::Error> {
            let mut tx = conn.transaction()?;
            let id: i64 = tx
                .query_one(
                    "INSERT INTO tokens (role, hash, created) VALUES ($1, $2, $3) RETURNING id",
                    &[&role, &hash, &at],
                )?
                .get(0);
            for person in people {
                tx.execute(
                    "INSERT INTO token_people (token, person) VALUES ($1, $2) ON CONFLICT DO NOTHING",
                    &[&id, person],
                )?;
            }
            tx.commit()?;
            Ok(id)
        })();
        written.map_err(|e| self.fail(e))
    }

    fn set_token_hash(&mut self, id: i64, hash: &str) -> Result<(), AgentError> {
        let mut conn = self.conn()?;
        conn.execute("UPDATE tokens SET hash = $2 WHERE id = $1", &[&id, &hash])
            .map(drop)
            .map_err(|e| self.fail(e))
    }

    fn token(&self, id: i64) -> Result<Option<TokenRow>, AgentError> {
        self.token_rows(Some(id))
            .map(|rows| rows.into_iter().next())
    }

    fn tokens(&self) -> Result<Vec<TokenRow>, AgentError> {
        self.token_rows(None)
    }

    fn revoke_token(&mut self, id: i64, at: f64) -> Result<bool, AgentError> {
        let mut conn = self.conn()?;
        conn.execute(
            "UPDATE tokens SET revoked = $2 WHERE id = $1 AND revoked IS NULL",
            &[&id, &at],
        )
        .map(|n| n > 0)
        .map_err(|e| self.fail(e))
    }
}

fn classify(shown: &Path, e: postgres::Error) -> AgentError {
    let path = shown.display().to_string();
    let locked = e.code().is_some_and(|c| {
        [
            SqlState::LOCK_NOT_AVAILABLE,
            SqlState::T_R_SERIALIZATION_FAILURE,
            SqlState::T_R_DEADLOCK_DETECTED,
        ]
        .contains(c)
    });
    if locked {
        AgentError::Locked { path }
    } else {
        AgentError::Database {
            path,
            why: match e.as_db_error() {
                Some(db) => db.message().to_owned(),
                None => e.to_string(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_never_show_the_password() {
        assert_eq!(
            without_password("postgres://ann:s3cret@db.local:5432/candor"),
            "postgres://ann:***@db.local:5432/candor"
        );
        assert_eq!(
            without_password("postgres://ann@localhost/candor"),
            "postgres://ann@localhost/candor"
        );
    }
}
