//! The user model's test suite, run against both backends: SQLite always,
//! PostgreSQL when `CANDOR_TEST_POSTGRES` names a server (`.ci/run` starts
//! one and runs these with `--ignored`). Without it the PostgreSQL tests are
//! listed as ignored, and run by hand they fail saying what is missing.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

use candor_agent::store::{LogKind, Provenance, UserStore};
use candor_agent::AgentError;
use candor_kb::{read_term, Term};
use candor_prefs::{PreferenceRecord, PreferenceStore, Provenance as Given};

/// The environment variable naming the PostgreSQL server for these tests.
const POSTGRES_URL: &str = "CANDOR_TEST_POSTGRES";

fn term(text: &str) -> Term {
    read_term(text, "<test>").unwrap()
}

/// One fresh database, reopened as often as a test likes.
struct Db {
    location: String,
    _dir: Option<tempfile::TempDir>,
}

impl Db {
    fn sqlite() -> Db {
        let dir = tempfile::tempdir().unwrap();
        Db {
            location: dir.path().join("users.db").display().to_string(),
            _dir: Some(dir),
        }
    }

    /// A new schema of its own in the test server: tests do not see each
    /// other's rows.
    fn postgres() -> Db {
        let url = std::env::var(POSTGRES_URL).unwrap_or_else(|_| {
            panic!("{POSTGRES_URL} is not set: give it a postgres:// URL (the CI starts a server)")
        });
        let schema = format!(
            "t{}_{}",
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .unwrap()
                .as_nanos()
        );
        Db {
            location: candor_agent::store::schema_url(&url, &schema).unwrap(),
            _dir: None,
        }
    }

    fn open(&self) -> UserStore {
        UserStore::open(&self.location).unwrap()
    }
}

fn a_new_preference_supersedes_the_old_and_history_keeps_both(db: &Db) {
    let mut store = db.open();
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

    let store = db.open();
    let user = store.find_person("user").unwrap().unwrap();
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

fn an_analogy_keeps_its_case_and_score_and_is_not_confirmed(db: &Db) {
    let mut store = db.open();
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
    let kept = db.open().preferences(user).unwrap();
    assert_eq!(
        kept[0].provenance,
        Provenance::Analogy {
            case: "caseA".into(),
            score: 0.8
        }
    );
    assert_eq!(kept[0].confirmed_at, None);
}

fn people_come_back_in_the_order_first_seen(db: &Db) {
    let mut store = db.open();
    for name in ["bob", "ann", "bob"] {
        store.person(name).unwrap();
    }
    assert_eq!(store.people().unwrap(), ["bob", "ann"]);
    assert_eq!(store.find_person("carol").unwrap(), None);
}

fn cases_and_pools_keep_their_krf_text(db: &Db) {
    let mut store = db.open();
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

fn a_forgotten_case_stays_out_of_use(db: &Db) {
    let mut store = db.open();
    let ann = store.person("ann").unwrap();
    store.add_case(Some(ann), "a", "(caseName a)").unwrap();
    store.add_case(None, "b", "(caseName b)").unwrap();
    assert!(store.forget_case("a", 5.0).unwrap());
    assert!(!store.forget_case("a", 6.0).unwrap());
    let names: Vec<String> = db
        .open()
        .cases()
        .unwrap()
        .into_iter()
        .map(|c| c.1)
        .collect();
    assert_eq!(names, ["b"]);
}

fn the_log_is_kept_per_person_and_session(db: &Db) {
    let mut store = db.open();
    let ann = store.person("ann").unwrap();
    let bob = store.person("bob").unwrap();
    store
        .log(ann, "s1", Some(1.0), LogKind::Event, r#"{"event":"tick"}"#)
        .unwrap();
    store
        .log(ann, "s1", Some(1.0), LogKind::Action, r#"{"action":"say"}"#)
        .unwrap();
    store
        .log(bob, "s2", Some(2.0), LogKind::Event, r#"{"event":"gaze"}"#)
        .unwrap();
    store
        .log(ann, "s3", None, LogKind::Event, r#"{"event":"said"}"#)
        .unwrap();
    let sessions = store.sessions(ann).unwrap();
    let ids: Vec<&str> = sessions.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(ids, ["s1", "s3"]);
    assert_eq!((sessions[0].events, sessions[0].actions), (1, 1));
    assert_eq!(
        store.session_log(ann, "s1").unwrap(),
        [
            ("event".to_string(), r#"{"event":"tick"}"#.to_string()),
            ("action".to_string(), r#"{"action":"say"}"#.to_string())
        ]
    );
    // Another person's session gives nothing, even by its id.
    assert!(store.session_log(ann, "s2").unwrap().is_empty());
    assert_eq!(store.all_log().unwrap().len(), 4);
}

fn tokens_keep_their_hash_role_and_people_and_can_be_revoked(db: &Db) {
    let mut store = db.open();
    let id = store
        .add_token("caregiver", &["ann".into(), "bob".into()], |id| {
            format!("hash-of-{id}")
        })
        .unwrap();
    let token = db.open().token(id).unwrap().unwrap();
    assert_eq!(token.role, "caregiver");
    assert_eq!(token.hash, format!("hash-of-{id}"));
    assert_eq!(token.people, ["ann", "bob"]);
    assert_eq!(token.revoked, None);
    assert!(store.revoke_token(id).unwrap());
    assert!(!store.revoke_token(id).unwrap());
    assert!(store.token(id).unwrap().unwrap().revoked.is_some());
    assert_eq!(store.token(id + 1000).unwrap(), None);
    assert_eq!(store.tokens().unwrap().len(), 1);
}

fn records_keep_their_provenance_and_times(db: &Db) {
    let mut store = db.open();
    let records = [
        PreferenceRecord {
            term: term("(prefers user (medicationBeforeActivityBy Levodopa 0))"),
            provenance: Given::Corrected {
                correction: term(
                    "(correction (pillAt Levodopa Wednesday morning) (pillAt Levodopa Wednesday noon))",
                ),
            },
            at: 10.0,
            confirmed_at: Some(11.0),
            retired_at: None,
        },
        PreferenceRecord {
            term: term("(prefers user (sortOrder byDay))"),
            provenance: Given::Observed {
                placements: vec![
                    term("(placed VitaminD Sunday morning)"),
                    term("(placed Levodopa Sunday noon)"),
                ],
            },
            at: 12.0,
            confirmed_at: None,
            retired_at: Some(13.0),
        },
        PreferenceRecord::new(
            term("(prefers user (takenAt VitaminD bedtime))"),
            Given::Analogy {
                case: "bob-week-2".into(),
                score: 0.75,
            },
            14.0,
        ),
    ];
    for record in &records {
        store.commit("ann", record).unwrap();
    }
    assert_eq!(PreferenceStore::history(&store, "ann").unwrap(), records);
    assert!(store.retire("ann", &records[2].term, 15.0).unwrap());
    assert!(!store.retire("ann", &records[2].term, 16.0).unwrap());
    assert_eq!(
        PreferenceStore::history(&db.open(), "ann").unwrap()[2].retired_at,
        Some(15.0)
    );
    assert!(PreferenceStore::history(&store, "nobody")
        .unwrap()
        .is_empty());
}

/// The child's role: commit preferences to the database this names and say
/// `ack N` after each, until killed.
const CHILD_DB: &str = "CANDOR_USER_MODEL_KILL_DB";

fn preference_number(n: usize) -> Term {
    term(&format!(
        "(prefers user (medicationBeforeActivityBy Med{n} 1))"
    ))
}

/// Not a test on its own: the writer that `no_acknowledged_preference_is_lost_to_kill_9` kills.
#[test]
fn kill_9_child_writer() {
    let Ok(location) = std::env::var(CHILD_DB) else {
        return;
    };
    let mut store = UserStore::open(&location).unwrap();
    let user = store.person("user").unwrap();
    for n in 0..100_000 {
        store
            .commit_preference(user, &preference_number(n), &Provenance::Stated, true)
            .unwrap();
        println!("ack {n}");
    }
}

fn no_acknowledged_preference_is_lost_to_kill_9(db: &Db) {
    db.open();
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args([
            "kill_9_child_writer",
            "--exact",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD_DB, &db.location)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut acknowledged = Vec::new();
    for line in BufReader::new(child.stdout.take().unwrap()).lines() {
        let Ok(line) = line else { break };
        if let Some(n) = line.find("ack ").map(|at| &line[at + 4..]) {
            acknowledged.push(n.parse::<usize>().unwrap());
            if acknowledged.len() == 200 {
                // SAFETY: kill(2) on our own child's pid.
                unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGKILL) };
                break;
            }
        }
    }
    assert!(
        !child.wait().unwrap().success(),
        "the writer must have been killed"
    );
    assert_eq!(acknowledged.len(), 200);
    let store = db.open();
    let user = store.find_person("user").unwrap().unwrap();
    let kept: Vec<String> = store
        .history(user)
        .unwrap()
        .into_iter()
        .map(|p| p.term.to_string())
        .collect();
    for n in acknowledged {
        let wanted = preference_number(n).to_string();
        assert!(kept.contains(&wanted), "acknowledged {wanted} was lost");
    }
}

fn another_application_s_database_is_refused_untouched(db: &Db) {
    // Fill the fresh database as some other program would.
    if db._dir.is_some() {
        let other = rusqlite::Connection::open(&db.location).unwrap();
        other
            .execute_batch("CREATE TABLE invoices (id INTEGER, total REAL); INSERT INTO invoices VALUES (1, 9.5);")
            .unwrap();
    } else {
        let mut other = postgres::Client::connect(&db.location, postgres::NoTls).unwrap();
        other
            .batch_execute("CREATE TABLE invoices (id BIGINT, total DOUBLE PRECISION)")
            .unwrap();
    }
    let error = UserStore::open(&db.location).expect_err("must refuse");
    assert!(matches!(error, AgentError::Corrupt { .. }), "{error}");
    assert!(error.to_string().contains("invoices"), "{error}");
    assert!(error.to_string().contains("another application"), "{error}");
}

fn preferences_cannot_be_deleted(db: &Db) {
    let mut store = db.open();
    let user = store.person("user").unwrap();
    store
        .commit_preference(
            user,
            &term("(prefers user (sortOrder byDay))"),
            &Provenance::Stated,
            true,
        )
        .unwrap();
    let deleted = if db._dir.is_some() {
        let conn = rusqlite::Connection::open(&db.location).unwrap();
        conn.execute("DELETE FROM preferences", [])
            .map(drop)
            .map_err(|e| e.to_string())
    } else {
        let mut conn = postgres::Client::connect(&db.location, postgres::NoTls).unwrap();
        let deleted = conn
            .execute("DELETE FROM preferences", &[])
            .map(drop)
            .map_err(|e| e.to_string());
        let truncated = conn
            .batch_execute("TRUNCATE preferences CASCADE")
            .map_err(|e| e.to_string());
        assert!(truncated.is_err(), "TRUNCATE went through");
        deleted
    };
    assert!(deleted.is_err(), "DELETE went through");
    assert_eq!(db.open().preferences(user).unwrap().len(), 1);
}

macro_rules! on_both_backends {
    ($($case:ident),* $(,)?) => {
        mod on_sqlite {
            $(#[test] fn $case() { super::$case(&super::Db::sqlite()); })*
        }
        mod on_postgres {
            $(
                #[test]
                #[ignore = "needs CANDOR_TEST_POSTGRES=postgres://... (.ci/run starts a server and runs these)"]
                fn $case() { super::$case(&super::Db::postgres()); }
            )*
        }
    };
}

on_both_backends!(
    a_new_preference_supersedes_the_old_and_history_keeps_both,
    an_analogy_keeps_its_case_and_score_and_is_not_confirmed,
    people_come_back_in_the_order_first_seen,
    cases_and_pools_keep_their_krf_text,
    a_forgotten_case_stays_out_of_use,
    the_log_is_kept_per_person_and_session,
    tokens_keep_their_hash_role_and_people_and_can_be_revoked,
    records_keep_their_provenance_and_times,
    no_acknowledged_preference_is_lost_to_kill_9,
    another_application_s_database_is_refused_untouched,
    preferences_cannot_be_deleted,
);
