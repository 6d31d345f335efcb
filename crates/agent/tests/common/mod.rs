//! What the integration tests share: paths to the real knowledge and
//! scenarios, and sessions over them with the components of this build.

#![allow(dead_code)]

use std::path::PathBuf;

use candor_agent::{Hooks, Session, SessionConfig};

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

/// A session on the scenario `case` with this build's components and the database `db`.
pub fn session(case: &str, db: Option<PathBuf>) -> Session {
    let config = SessionConfig {
        knowledge_dir: knowledge(),
        case: scenario(case),
        db,
        person: "user".into(),
    };
    Session::open(&config, Hooks::available(&knowledge()).unwrap()).unwrap()
}
