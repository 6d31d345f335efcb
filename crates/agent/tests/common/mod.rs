//! What the integration tests share: paths to the real knowledge and
//! scenarios, and sessions over them with the components of this build.

#![allow(dead_code)]

use std::path::PathBuf;

use std::sync::{Arc, OnceLock};

use candor_agent::{Mind, Session, SessionConfig};

/// The repository's pill-sorting knowledge.
pub fn knowledge() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../knowledge/pill-sorting"
    ))
}

/// A scenario file under `scenarios/`.
pub fn scenario(path: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios")).join(path)
}

/// The mind over the repository's knowledge, loaded once per test binary.
pub fn mind() -> Arc<Mind> {
    static MIND: OnceLock<Arc<Mind>> = OnceLock::new();
    Arc::clone(MIND.get_or_init(|| Mind::load(knowledge()).unwrap()))
}

/// A session on the scenario `case` with the database `db`.
pub fn session(case: &str, db: Option<PathBuf>) -> Session {
    let config = SessionConfig {
        case: scenario(case),
        db,
        person: "user".into(),
    };
    Session::open(&mind(), &config).unwrap()
}

/// The preferences in force for `user` in the user database at `db`, as text.
pub fn stored_preferences(db: &std::path::Path) -> Vec<String> {
    let mut store = candor_agent::store::UserStore::open(db).unwrap();
    let user = store.person("user").unwrap();
    store
        .preferences(user)
        .unwrap()
        .iter()
        .map(|p| p.term.to_string())
        .collect()
}
