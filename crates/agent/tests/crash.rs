//! A writer killed with SIGKILL in the middle of a stream of updates loses
//! none it acknowledged: the test runs itself as the writer (the child role
//! is chosen by an environment variable), kills it, reopens the database and
//! looks for every acknowledged preference.

mod common;

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

use candor_agent::store::{Provenance, UserStore};
use candor_kb::read_term;

const CHILD_DB: &str = "CANDOR_CRASH_TEST_DB";
const UPDATES: usize = 100_000;

/// Runs this test binary's `test` as the child writer (told the database by
/// the environment variable `role`), reads the updates it acknowledges, and
/// kills it with SIGKILL after `count` of them. Returns them in order.
fn acknowledged_before_sigkill(
    test: &str,
    role: &str,
    path: &std::path::Path,
    count: usize,
) -> Vec<usize> {
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args([test, "--exact", "--nocapture", "--test-threads=1"])
        .env(role, path)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let stdout = child.stdout.take().unwrap();
    let mut acknowledged = Vec::new();
    for line in BufReader::new(stdout).lines() {
        let Ok(line) = line else { break };
        // The test harness may print its own words before the first one on a line.
        if let Some(n) = line.find("ack ").map(|at| &line[at + 4..]) {
            acknowledged.push(n.parse::<usize>().unwrap());
            if acknowledged.len() == count {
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
    acknowledged
}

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
    let acknowledged = acknowledged_before_sigkill(
        "every_acknowledged_update_survives_sigkill",
        CHILD_DB,
        &path,
        60,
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

const CHILD_SESSION_DB: &str = "CANDOR_CRASH_TEST_SESSION_DB";

/// The two preferences the session child states and confirms in turn.
const SLOTS: [&str; 2] = ["noon", "bedtime"];

/// Plays "I prefer to take Vitamin D SLOT" and "yes" again and again through
/// a session, printing `ack N` for each acknowledgement the robot speaks.
fn confirm_until_killed(path: &str) {
    let config = candor_agent::SessionConfig {
        case: common::scenario("medication-knowledge/vitamin-d-at-bedtime.krf"),
        db: Some(path.into()),
        person: "user".into(),
    };
    let mut session = candor_agent::Session::open(&common::mind(), &config).unwrap();
    for n in 0..UPDATES {
        let slot = SLOTS[n % 2];
        let say = |text: &str| {
            serde_json::json!({"t": n as f64, "event": "said", "text": text}).to_string()
        };
        session.handle_line(&say(&format!("I prefer to take Vitamin D at {slot}")), 1);
        let actions = session.handle_line(&say("yes"), 2);
        let acknowledged = actions.iter().any(|a| {
            matches!(a, candor_agent::Action::Say { text, .. } if text == "Okay, I'll remember that.")
        });
        if acknowledged {
            println!("ack {n}");
        }
    }
}

#[test]
fn every_preference_the_robot_acknowledged_survives_sigkill() {
    if let Ok(path) = std::env::var(CHILD_SESSION_DB) {
        confirm_until_killed(&path);
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("users.db");
    let acknowledged = acknowledged_before_sigkill(
        "every_preference_the_robot_acknowledged_survives_sigkill",
        CHILD_SESSION_DB,
        &path,
        25,
    );
    assert_eq!(acknowledged, (0..25).collect::<Vec<_>>());

    let mut store = UserStore::open(&path).unwrap();
    let user = store.person("user").unwrap();
    let history: Vec<String> = store
        .history(user)
        .unwrap()
        .iter()
        .map(|p| p.term.to_string())
        .collect();
    assert!(
        history.len() >= acknowledged.len(),
        "only {} of {} acknowledged preferences stored",
        history.len(),
        acknowledged.len()
    );
    for (n, stored) in acknowledged.iter().zip(&history) {
        assert_eq!(
            *stored,
            format!("(prefers user (takenAt VitaminD {}))", SLOTS[n % 2])
        );
    }
}
