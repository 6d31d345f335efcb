//! A writer killed with SIGKILL in the middle of a stream of updates loses
//! none it acknowledged: the test runs itself as the writer (the child role
//! is chosen by an environment variable), kills it, reopens the database and
//! looks for every acknowledged preference.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

use candor_agent::store::{Provenance, UserStore};
use candor_kb::read_term;

const CHILD_DB: &str = "CANDOR_CRASH_TEST_DB";
const UPDATES: usize = 100_000;

/// Commits preference after preference and prints `ack N` after each commit.
fn write_until_killed(path: &str) {
    let mut store = UserStore::open(path).unwrap();
    let user = store.person("user").unwrap();
    for n in 0..UPDATES {
        let term = read_term(
            &format!("(prefers user (crashProbe item{n} {n}))"),
            "<child>",
        )
        .unwrap();
        store
            .commit_preference(user, &term, &Provenance::Stated, true)
            .unwrap();
        println!("ack {n}");
    }
}

#[test]
fn every_acknowledged_update_survives_sigkill() {
    if let Ok(path) = std::env::var(CHILD_DB) {
        write_until_killed(&path);
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("users.db");
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args([
            "every_acknowledged_update_survives_sigkill",
            "--exact",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD_DB, &path)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let stdout = child.stdout.take().unwrap();
    let mut acknowledged = Vec::new();
    for line in BufReader::new(stdout).lines() {
        let Ok(line) = line else { break };
        if let Some(n) = line.strip_prefix("ack ") {
            acknowledged.push(n.parse::<usize>().unwrap());
            if acknowledged.len() == 60 {
                // SAFETY: kill(2) on our own child's pid.
                unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGKILL) };
                break;
            }
        }
    }
    let status = child.wait().unwrap();
    assert!(
        !status.success(),
        "the writer must have been killed, not finished"
    );
    assert_eq!(
        acknowledged.len(),
        60,
        "the writer acknowledged too few updates"
    );

    let mut store = UserStore::open(&path).unwrap();
    let user = store.person("user").unwrap();
    let kept: Vec<String> = store
        .preferences(user)
        .unwrap()
        .iter()
        .map(|p| p.term.to_string())
        .collect();
    for n in acknowledged {
        let want = format!("(prefers user (crashProbe item{n} {n}))");
        assert!(kept.contains(&want), "acknowledged update {n} was lost");
    }
}
