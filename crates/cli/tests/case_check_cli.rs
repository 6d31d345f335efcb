//! `candor check`, and the same check stopping `run`, `chat` and `plan` on a
//! case with errors, run as a user runs them.

mod common;

use common::candor;

/// A case file with one mistake, as the repository-relative path the command reads.
fn mistake(name: &str) -> String {
    format!("crates/agent/tests/data/case-mistakes/{name}")
}

/// `candor check` on `name`: (success, standard error).
fn check(name: &str) -> (bool, String) {
    let (ok, _, err) = candor(&["check", &mistake(name)], "");
    (ok, err)
}

#[test]
fn check_names_each_error_at_its_file_line_and_column() {
    for (name, at, says) in [
        (
            "lowercase-predicate.krf",
            9,
            "takenat is not a predicate the knowledge knows (did you mean takenAt?)",
        ),
        (
            "short-day.krf",
            19,
            "Tues is not a day of the week (did you mean Tuesday?)",
        ),
        (
            "capital-slot.krf",
            9,
            "Morning is not a time of day of the organizer (did you mean morning?)",
        ),
        ("bad-clock-time.krf", 20, "\"13pm\" is not a clock time"),
    ] {
        let (ok, err) = check(name);
        assert!(!ok, "{name} checked clean: {err}");
        let line = format!("{}:{at}:1: error: ", mistake(name));
        assert!(err.contains(&line), "{name}: no {line:?} in {err}");
        assert!(err.contains(says), "{name}: no {says:?} in {err}");
    }
}

#[test]
fn check_prints_warnings_and_passes() {
    let (ok, err) = check("unknown-activity.krf");
    assert!(ok, "{err}");
    assert!(
        err.contains(&format!(
            "{}:16:1: warning: pt: Physiotherapy",
            mistake("unknown-activity.krf")
        )),
        "{err}"
    );
    let (ok, err) = check("no-time-of-day.krf");
    assert!(ok, "{err}");
    assert!(
        err.contains("warning: Lisinopril: no rule can place it"),
        "{err}"
    );
    let (ok, err) = check("right.krf");
    assert!(ok && err.is_empty(), "{err}");
}

#[test]
fn run_stops_on_a_case_error_before_any_session() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let (ok, out, err) = candor(
        &[
            "run",
            &mistake("short-day.krf"),
            "--db",
            db.to_str().unwrap(),
        ],
        "",
    );
    assert!(!ok, "{out}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains(&format!("{}:19:1: error:", mistake("short-day.krf"))),
        "{err}"
    );
    assert!(!db.exists(), "a session was opened on a wrong case");
}

#[test]
fn run_goes_on_after_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let (ok, _, err) = candor(
        &[
            "run",
            &mistake("unknown-activity.krf"),
            "--db",
            db.to_str().unwrap(),
        ],
        "",
    );
    assert!(ok, "{err}");
    assert!(err.contains("warning: pt: Physiotherapy"), "{err}");
}

#[test]
fn chat_stops_on_a_bad_clock_time() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let (ok, _, err) = candor(
        &[
            "chat",
            &mistake("bad-clock-time.krf"),
            "--db",
            db.to_str().unwrap(),
        ],
        "",
    );
    assert!(!ok);
    assert!(
        err.contains(&format!("{}:20:1: error:", mistake("bad-clock-time.krf"))),
        "{err}"
    );
}

#[test]
fn plan_stops_on_an_unknown_predicate() {
    let (ok, out, err) = candor(
        &[
            "plan",
            "knowledge/pill-sorting",
            &mistake("lowercase-predicate.krf"),
        ],
        "",
    );
    assert!(!ok, "{out}");
    assert!(
        err.contains(&format!(
            "{}:9:1: error:",
            mistake("lowercase-predicate.krf")
        )),
        "{err}"
    );
}
