//! The user model: the people, their preferences with provenance and full
//! history, the log of every event and action, analogy cases and SAGE pools
//! as `.krf` text, and the service's access tokens (as argon2 hashes).
//!
//! [`UserStore`] is the one type the rest of Candor uses; where the rows
//! live is a [`UserBackend`]: a SQLite file (the embedded default, WAL mode)
//! or a PostgreSQL database (`postgres://...`), which a care organisation's
//! robots share. Both keep the same schema semantics and migrate themselves.
//!
//! Nothing is ever deleted: a new preference supersedes the old one, which
//! keeps its row with the time it stopped holding. Every write is one
//! committed transaction before the call returns, so an acknowledgement the
//! robot gives after a call survives a crash. A write that finds the
//! database locked waits (a busy timeout) and is retried before it reports
//! [`AgentError::Locked`], so a person's "yes" is not lost to a passing lock.

mod pool;
mod postgres;
mod sqlite;

use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use candor_kb::{read_term, Term};

use crate::error::AgentError;

pub use self::postgres::{schema_url, PostgresBackend};
pub use self::sqlite::SqliteBackend;

/// The schema version both backends migrate to.
pub const SCHEMA_VERSION: i64 = 2;

/// How many times a write that found the database locked is tried in all.
const LOCKED_ATTEMPTS: u32 = 4;

/// The pause before the second try; it doubles for each later one.
const LOCKED_BACKOFF: Duration = Duration::from_millis(50);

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
    /// The name the database keeps: `stated`, `corrected`, `analogy` or `observed`.
    pub fn name(&self) -> &'static str {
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
pub struct PersonId(pub(crate) i64);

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

/// A preference row as a backend reads or writes it: the term as text.
#[derive(Clone, Debug, PartialEq)]
pub struct PreferenceRow {
    /// The row id (ignored when writing).
    pub id: i64,
    /// What a newer preference with the same key replaces ([`preference_key`]).
    pub key: String,
    /// The preference term as text.
    pub term: String,
    /// [`Provenance::name`].
    pub provenance: String,
    /// What shows it, as text.
    pub detail: Option<String>,
    /// The analogy case, for `analogy` rows.
    pub analogy_case: Option<String>,
    /// The analogy score, for `analogy` rows.
    pub analogy_score: Option<f64>,
    /// When it was stated, Unix seconds.
    pub stated_at: f64,
    /// When it was confirmed.
    pub confirmed_at: Option<f64>,
    /// When it stopped holding.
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

impl LogKind {
    /// The name the database keeps: `event` or `action`.
    pub fn name(self) -> &'static str {
        match self {
            LogKind::Event => "event",
            LogKind::Action => "action",
        }
    }
}

/// One line of the log, as a backend writes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogLine<'a> {
    /// The person's id.
    pub person: i64,
    /// The session.
    pub session: &'a str,
    /// When it was logged, Unix seconds.
    pub at: f64,
    /// The event's or action's session time.
    pub t: Option<f64>,
    /// Event or action.
    pub kind: LogKind,
    /// The JSON line.
    pub body: &'a str,
}

/// One session of a person, as the log shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct SessionSummary {
    /// The session's id.
    pub id: String,
    /// When its first line was logged, Unix seconds.
    pub first_at: f64,
    /// When its last line was logged.
    pub last_at: f64,
    /// How many events it logged.
    pub events: i64,
    /// How many actions it logged.
    pub actions: i64,
}

/// An access token of the service, as stored: its hash, never the token.
#[derive(Clone, Debug, PartialEq)]
pub struct TokenRow {
    /// The token's id (also written in the token itself).
    pub id: i64,
    /// `robot`, `caregiver` or `admin`.
    pub role: String,
    /// The argon2 hash of the token's secret, in PHC string form.
    pub hash: String,
    /// The people it is assigned to, by name.
    pub people: Vec<String>,
    /// When it was created.
    pub created: f64,
    /// When it was revoked, if it was.
    pub revoked: Option<f64>,
}

/// Where the user model's rows live. Each method is one committed
/// transaction; errors name the database.
pub trait UserBackend: Send {
    /// Where the database is, for messages (a PostgreSQL URL without its password).
    fn location(&self) -> &Path;
    /// The id of the person named `name`, if known.
    fn find_person(&self, name: &str) -> Result<Option<i64>, AgentError>;
    /// Adds the person named `name` (known ones are left as they are) and returns their id.
    fn add_person(&mut self, name: &str, at: f64) -> Result<i64, AgentError>;
    /// Everyone, in the order first seen.
    fn people(&self) -> Result<Vec<String>, AgentError>;
    /// Inserts `row` and marks the person's other current rows with its key superseded by it.
    fn insert_superseding(&mut self, person: i64, row: &PreferenceRow) -> Result<i64, AgentError>;
    /// Inserts `row` as it is.
    fn append_preference(&mut self, person: i64, row: &PreferenceRow) -> Result<(), AgentError>;
    /// Marks the person's current rows with this term as superseded at `at`; how many changed.
    fn retire_preference(&mut self, person: i64, term: &str, at: f64) -> Result<usize, AgentError>;
    /// The person's rows, oldest first; with `current`, only those not superseded.
    fn preference_rows(&self, person: i64, current: bool)
        -> Result<Vec<PreferenceRow>, AgentError>;
    /// Appends one log line.
    fn log(&mut self, line: &LogLine<'_>) -> Result<(), AgentError>;
    /// Every log line in order, as (kind, body); with `filter`, only one person's
    /// (and one session's) lines.
    fn log_lines(
        &self,
        filter: Option<(i64, Option<&str>)>,
    ) -> Result<Vec<(String, String)>, AgentError>;
    /// The person's sessions, by first line.
    fn sessions(&self, person: i64) -> Result<Vec<SessionSummary>, AgentError>;
    /// Stores an analogy case.
    fn add_case(
        &mut self,
        person: Option<i64>,
        name: &str,
        krf: &str,
        at: f64,
    ) -> Result<(), AgentError>;
    /// Cases in use as (person's name, name, krf), oldest first.
    fn cases(&self) -> Result<Vec<(Option<String>, String, String)>, AgentError>;
    /// Marks a case forgotten; how many changed.
    fn forget_case(&mut self, name: &str, at: f64) -> Result<usize, AgentError>;
    /// Stores or replaces a pool.
    fn save_pool(&mut self, name: &str, krf: &str, at: f64) -> Result<(), AgentError>;
    /// A pool's text.
    fn pool(&self, name: &str) -> Result<Option<String>, AgentError>;
    /// Stores a token's hash with its role and people; returns its id.
    fn add_token(
        &mut self,
        role: &str,
        hash: &str,
        people: &[String],
        at: f64,
    ) -> Result<i64, AgentError>;
    /// Sets the hash of token `id` (the hash covers the id, so it is set after the insert).
    fn set_token_hash(&mut self, id: i64, hash: &str) -> Result<(), AgentError>;
    /// The token `id`, revoked or not.
    fn token(&self, id: i64) -> Result<Option<TokenRow>, AgentError>;
    /// Every token, oldest first.
    fn tokens(&self) -> Result<Vec<TokenRow>, AgentError>;
    /// Revokes token `id`; false when there is no such token in force.
    fn revoke_token(&mut self, id: i64, at: f64) -> Result<bool, AgentError>;
}

/// The open user database.
pub struct UserStore {
    backend: Box<dyn UserBackend>,
}

impl std::fmt::Debug for UserStore {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("UserStore")
            .field("location", &self.backend.location())
            .finish()
    }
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

/// Whether `location` names a PostgreSQL database rather than a file.
pub fn is_postgres_url(location: &Path) -> bool {
    location
        .to_str()
        .is_some_and(|s| s.starts_with("postgres://") || s.starts_with("postgresql://"))
}

pub(crate) fn now() -> f64 {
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

/// Runs `write` until it does not find the database locked, up to
/// [`LOCKED_ATTEMPTS`] times with a doubling pause.
fn retry_locked<T>(mut write: impl FnMut() -> Result<T, AgentError>) -> Result<T, AgentError> {
    let mut pause = LOCKED_BACKOFF;
    let mut attempt = 1;
    loop {
        match write() {
            Err(AgentError::Locked { .. }) if attempt < LOCKED_ATTEMPTS => {
                std::thread::sleep(pause);
                pause *= 2;
                attempt += 1;
            }
            other => return other,
        }
    }
}

fn row_of(
    term: &Term,
    provenance: &Provenance,
    detail: Option<String>,
    stated_at: f64,
    confirmed_at: Option<f64>,
    superseded_at: Option<f64>,
) -> PreferenceRow {
    let (analogy_case, analogy_score) = match provenance {
        Provenance::Analogy { case, score } => (Some(case.clone()), Some(*score)),
        _ => (None, None),
    };
    PreferenceRow {
        id: 0,
        key: preference_key(term),
        term: term.to_string(),
        provenance: provenance.name().into(),
        detail,
        analogy_case,
        analogy_score,
        stated_at,
        confirmed_at,
        superseded_at,
    }
}

impl UserStore {
    /// Opens (creating if need be) the user database at `location`: a file
    /// path, or a `postgres://` URL. A file that is not a candor database
    /// (another application's SQLite file, a damaged one), a database made
    /// by a newer candor, or one another program has locked is an error,
    /// and nothing in it is changed.
    pub fn open(location: impl AsRef<Path>) -> Result<UserStore, AgentError> {
        let location = location.as_ref();
        let backend: Box<dyn UserBackend> = if is_postgres_url(location) {
            Box::new(PostgresBackend::open(&location.to_string_lossy())?)
        } else {
            Box::new(retry_locked(|| SqliteBackend::open(location, true))?)
        };
        Ok(UserStore { backend })
    }

    /// Opens the user database at `location` only if it exists: for
    /// commands that only read, which must never create one.
    pub fn open_existing(location: impl AsRef<Path>) -> Result<UserStore, AgentError> {
        let location = location.as_ref();
        if is_postgres_url(location) {
            return UserStore::open(location);
        }
        Ok(UserStore {
            backend: Box::new(retry_locked(|| SqliteBackend::open(location, false))?),
        })
    }

    /// A store over any backend.
    pub fn with_backend(backend: Box<dyn UserBackend>) -> UserStore {
        UserStore { backend }
    }

    /// The database: a file, or a PostgreSQL URL without its password.
    pub fn path(&self) -> &Path {
        self.backend.location()
    }

    /// The person named `name`, added if new.
    pub fn person(&mut self, name: &str) -> Result<PersonId, AgentError> {
        if let Some(id) = self.backend.find_person(name)? {
            return Ok(PersonId(id));
        }
        let at = now();
        retry_locked(|| self.backend.add_person(name, at)).map(PersonId)
    }

    /// Stores `preference` for `person`, superseding the current one with the
    /// same key; committed (synchronously, durable) when this returns.
    /// `confirmed` says the person has said yes to it. Returns the new row's id.
    pub fn commit_preference(
        &mut self,
        person: PersonId,
        preference: &Term,
        provenance: &Provenance,
        confirmed: bool,
    ) -> Result<i64, AgentError> {
        let at = now();
        let row = row_of(
            preference,
            provenance,
            None,
            at,
            confirmed.then_some(at),
            None,
        );
        retry_locked(|| self.backend.insert_superseding(person.0, &row))
    }

    /// Everyone the database knows, in the order they were first seen.
    pub fn people(&self) -> Result<Vec<String>, AgentError> {
        self.backend.people()
    }

    /// The person named `name`, if the database knows them.
    pub fn find_person(&self, name: &str) -> Result<Option<PersonId>, AgentError> {
        Ok(self.backend.find_person(name)?.map(PersonId))
    }

    /// Appends `row` as it is, superseding nothing; committed when this returns.
    pub fn append_preference(
        &mut self,
        person: PersonId,
        row: &StoredPreference,
    ) -> Result<(), AgentError> {
        let row = row_of(
            &row.term,
            &row.provenance,
            row.detail.clone(),
            row.stated_at,
            row.confirmed_at,
            row.superseded_at,
        );
        retry_locked(|| self.backend.append_preference(person.0, &row))
    }

    /// Marks the person's current `term` as no longer holding from `at`;
    /// false when it did not hold.
    pub fn retire_preference(
        &mut self,
        person: PersonId,
        term: &Term,
        at: f64,
    ) -> Result<bool, AgentError> {
        let text = term.to_string();
        retry_locked(|| self.backend.retire_preference(person.0, &text, at)).map(|n| n > 0)
    }

    /// The person's preferences that hold now, oldest first.
    pub fn preferences(&self, person: PersonId) -> Result<Vec<StoredPreference>, AgentError> {
        let rows = self.backend.preference_rows(person.0, true)?;
        self.parse_rows(rows)
    }

    /// Every preference the person ever had, superseded ones included, oldest first.
    pub fn history(&self, person: PersonId) -> Result<Vec<StoredPreference>, AgentError> {
        let rows = self.backend.preference_rows(person.0, false)?;
        self.parse_rows(rows)
    }

    fn parse_rows(&self, rows: Vec<PreferenceRow>) -> Result<Vec<StoredPreference>, AgentError> {
        let location = self.path().display().to_string();
        rows.into_iter()
            .map(|row| {
                let origin = format!("{location} preference {}", row.id);
                let term = read_term(&row.term, &origin).map_err(candor_kb::KbError::from)?;
                let provenance =
                    match (row.provenance.as_str(), row.analogy_case, row.analogy_score) {
                        ("stated", _, _) => Provenance::Stated,
                        ("corrected", _, _) => Provenance::Corrected,
                        ("analogy", Some(case), Some(score)) => Provenance::Analogy { case, score },
                        ("observed", _, _) => Provenance::Observed,
                        (other, _, _) => {
                            return Err(AgentError::Corrupt {
                                path: location.clone(),
                                why: format!(
                                    "preference {} has provenance {other:?} without its case",
                                    row.id
                                ),
                            })
                        }
                    };
                Ok(StoredPreference {
                    id: row.id,
                    term,
                    provenance,
                    detail: row.detail,
                    stated_at: row.stated_at,
                    confirmed_at: row.confirmed_at,
                    superseded_at: row.superseded_at,
                })
            })
            .collect()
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
        let line = LogLine {
            person: person.0,
            session,
            at: now(),
            t,
            kind,
            body,
        };
        retry_locked(|| self.backend.log(&line))
    }

    /// Every logged line, in order, as (kind, JSON line): `event` or `action`.
    pub fn all_log(&self) -> Result<Vec<(String, String)>, AgentError> {
        self.backend.log_lines(None)
    }

    /// The person's sessions as the log shows them, oldest first.
    pub fn sessions(&self, person: PersonId) -> Result<Vec<SessionSummary>, AgentError> {
        self.backend.sessions(person.0)
    }

    /// One session's logged lines, in order, as (kind, JSON line); only the
    /// person's own: another person's session gives nothing.
    pub fn session_log(
        &self,
        person: PersonId,
        session: &str,
    ) -> Result<Vec<(String, String)>, AgentError> {
        self.backend.log_lines(Some((person.0, Some(session))))
    }

    /// Stores an analogy case as `.krf` text.
    pub fn add_case(
        &mut self,
        person: Option<PersonId>,
        name: &str,
        krf: &str,
    ) -> Result<(), AgentError> {
        let at = now();
        retry_locked(|| self.backend.add_case(person.map(|p| p.0), name, krf, at))
    }

    /// Every case in use as (person's name if any, case name, `.krf` text),
    /// oldest first; forgotten ones stay in the table but are left out.
    pub fn cases(&self) -> Result<Vec<(Option<String>, String, String)>, AgentError> {
        self.backend.cases()
    }

    /// Marks the case `name` forgotten at `at`; false when no case in use has that name.
    pub fn forget_case(&mut self, name: &str, at: f64) -> Result<bool, AgentError> {
        retry_locked(|| self.backend.forget_case(name, at)).map(|n| n > 0)
    }

    /// Stores (or replaces) a SAGE generalization pool as `.krf` text.
    pub fn save_pool(&mut self, name: &str, krf: &str) -> Result<(), AgentError> {
        let at = now();
        retry_locked(|| self.backend.save_pool(name, krf, at))
    }

    /// The pool named `name` as `.krf` text, if stored.
    pub fn pool(&self, name: &str) -> Result<Option<String>, AgentError> {
        self.backend.pool(name)
    }

    /// Stores a new token: `hash_of(id)` gives the hash of the token made
    /// with the new row's id. Returns the id.
    pub fn add_token(
        &mut self,
        role: &str,
        people: &[String],
        hash_of: impl FnOnce(i64) -> String,
    ) -> Result<i64, AgentError> {
        let at = now();
        let id = retry_locked(|| self.backend.add_token(role, "", people, at))?;
        let hash = hash_of(id);
        retry_locked(|| self.backend.set_token_hash(id, &hash))?;
        Ok(id)
    }

    /// The token `id`, revoked or not.
    pub fn token(&self, id: i64) -> Result<Option<TokenRow>, AgentError> {
        self.backend.token(id)
    }

    /// Every token, oldest first.
    pub fn tokens(&self) -> Result<Vec<TokenRow>, AgentError> {
        self.backend.tokens()
    }

    /// Revokes token `id`; false when no token in force has that id.
    pub fn revoke_token(&mut self, id: i64) -> Result<bool, AgentError> {
        let at = now();
        retry_locked(|| self.backend.revoke_token(id, at))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn term(text: &str) -> Term {
        read_term(text, "<test>").unwrap()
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

    #[test]
    fn only_postgres_urls_go_to_postgres() {
        assert!(is_postgres_url(Path::new("postgres://u@localhost/candor")));
        assert!(is_postgres_url(Path::new("postgresql://localhost/candor")));
        assert!(!is_postgres_url(Path::new("users.db")));
        assert!(!is_postgres_url(Path::new("./postgres/users.db")));
    }
}
