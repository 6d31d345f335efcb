//! `candor run` and `candor chat`, run as a user runs them.

mod common;

use common::candor;

#[test]
fn run_plays_the_proof_of_concept_as_json_lines() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let (ok, out, err) = candor(
        &[
            "run",
            "scenarios/paper/state8.krf",
            "--events",
            "scenarios/paper/state8.events.jsonl",
            "--json",
            "--db",
            db.to_str().unwrap(),
        ],
        "",
    );
    assert!(ok, "{err}");
    let first: serde_json::Value = serde_json::from_str(out.lines().next().unwrap()).unwrap();
    assert_eq!(first["action"], "say");
    assert_eq!(first["text"], "Try removing a Levodopa from Wednesday.");
    assert_eq!(first["level"], "directive");
    assert_eq!(first["focus"], "(removePill Levodopa 3 1)");
    assert!(out.contains(r#""action":"explain""#), "{out}");
    assert!(db.exists());
}

#[test]
fn run_reads_stdin_and_answers_a_malformed_line_without_stopping() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let events = "not json\n{\"t\": 45, \"event\": \"hesitated\", \"seconds\": 8}\n";
    let (ok, out, err) = candor(
        &[
            "run",
            "scenarios/paper/state8.krf",
            "--db",
            db.to_str().unwrap(),
        ],
        events,
    );
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].starts_with("error at event line 1:"), "{out}");
    assert!(
        lines[1].ends_with("robot (directive): Try removing a Levodopa from Wednesday."),
        "{out}"
    );
}

#[test]
fn a_corrupt_user_database_is_one_clear_error_and_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    std::fs::write(&db, "my shopping list\n").unwrap();
    let (ok, out, err) = candor(
        &[
            "run",
            "scenarios/paper/state8.krf",
            "--db",
            db.to_str().unwrap(),
        ],
        "",
    );
    assert!(!ok);
    assert!(out.is_empty());
    assert!(err.starts_with("candor: user database"), "{err}");
    assert!(err.contains("corrupt"), "{err}");
    assert_eq!(std::fs::read_to_string(&db).unwrap(), "my shopping list\n");
}

#[test]
fn chat_redraws_the_organizer_and_replies() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let (ok, out, err) = candor(
        &[
            "chat",
            "scenarios/paper/state8.krf",
            "--db",
            db.to_str().unwrap(),
        ],
        "place levodopa fri evening\nwait 8\nquit\n",
    );
    assert!(ok, "{err}");
    assert!(
        out.contains("noon    |      |      |      |  L   |"),
        "{out}"
    );
    assert!(
        out.contains("evening |      |      |      |      |      |  L   |"),
        "{out}"
    );
    assert!(
        out.contains("Try removing a Levodopa from Wednesday."),
        "{out}"
    );
}

#[test]
fn run_says_which_stored_preferences_override_the_case_file() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let run = |events: &str| {
        candor(
            &[
                "run",
                "scenarios/paper/state8.krf",
                "--db",
                db.to_str().unwrap(),
            ],
            events,
        )
    };
    // A fresh database puts nothing in force, and says nothing about it.
    let (ok, _, err) = run(concat!(
        r#"{"t": 10, "event": "said", "text": "I like to take my Levodopa right before exercise."}"#,
        "\n",
        r#"{"t": 12, "event": "said", "text": "yes"}"#,
        "\n"
    ));
    assert!(ok, "{err}");
    assert!(!err.contains("stored preference"), "{err}");

    let (ok, _, err) = run("");
    assert!(ok, "{err}");
    assert!(
        err.contains("1 stored preference of user in")
            && err.contains("override the case file's")
            && err.contains(
                "(prefers user (medicationBeforeActivityBy Levodopa 0)) [Given preference], \
                 instead of the case's (prefers user (medicationBeforeActivityBy Levodopa 1))"
            ),
        "{err}"
    );
}

#[test]
fn run_on_a_case_whose_rule_grows_stops_at_the_plan_limit_naming_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("growing.krf");
    let paper = std::fs::read_to_string(common::repo().join("scenarios/paper/state8.krf")).unwrap();
    std::fs::write(
        &case,
        format!("{paper}\n(<- (maxPerDay ?m ?n) (maxPerDay ?m ?k) (sum ?k 1 ?n))\n"),
    )
    .unwrap();
    let line = paper.lines().count() + 2;
    let db = dir.path().join("users.db");
    let (ok, out, err) = candor(
        &["run", case.to_str().unwrap(), "--db", db.to_str().unwrap()],
        "",
    );
    assert!(!ok, "{out}");
    assert!(
        err.contains("stopped: 5 s (time limit)")
            && err.contains(&format!("maxPerDay at {}:{line}", case.display())),
        "{err}"
    );
}
