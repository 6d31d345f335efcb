//! `candor run` learns from a correction into the user database, the next
//! week's session infers by analogy, and `candor prefs` shows and forgets.

mod common;

use common::candor;

/// A folder of its own for one test, and the user database's path in it.
fn fresh_db(test: &str) -> (std::path::PathBuf, String) {
    let dir = std::env::temp_dir().join(format!("candor-prefs-cli-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let db = dir.join("users.db").to_str().unwrap().to_owned();
    (dir, db)
}

/// Week 1: the paper's Levodopa correction, confirmed, learned into `db`.
fn learn_the_correction(db: &str) {
    let (ok, _, err) = candor(
        &[
            "run",
            "scenarios/correction/levodopa-closer.krf",
            "--events",
            "scenarios/correction/levodopa-closer.events.jsonl",
            "--db",
            db,
        ],
        "",
    );
    assert!(ok, "{err}");
}

/// Week 2: a new medication and activity; the person hesitates. What the robot said.
fn new_week(db: &str) -> String {
    let (ok, out, err) = candor(
        &["run", "scenarios/analogy/new-week.krf", "--db", db],
        "{\"t\": 30, \"event\": \"hesitated\", \"seconds\": 16}\n",
    );
    assert!(ok, "{err}");
    out
}

/// `candor prefs forget` of `preference`, over the new week. What it printed.
fn forget(db: &str, preference: &str) -> String {
    let (ok, out, err) = candor(
        &[
            "prefs",
            "forget",
            "--user",
            "user",
            "--db",
            db,
            preference,
            "--week",
            "scenarios/analogy/new-week.krf",
        ],
        "",
    );
    assert!(ok, "{err}");
    out
}

/// What `candor prefs show` prints for the user.
fn show(db: &str) -> String {
    let (ok, out, err) = candor(&["prefs", "show", "--user", "user", "--db", db], "");
    assert!(ok, "{err}");
    out
}

const ANALOGY_HINT: &str = "Try placing a Ropinirole pill in the evening on Friday.";

#[test]
fn a_correction_is_remembered_inferred_from_and_forgotten() {
    let (dir, db) = fresh_db("inferred");
    let db = db.as_str();
    learn_the_correction(db);
    let out = new_week(db);
    assert!(out.contains(ANALOGY_HINT), "{out}");

    let out = show(db);
    assert!(
        out.contains(
            "(prefers user (medicationBeforeActivityBy Levodopa 0)) [Given preference] corrected"
        ),
        "{out}"
    );
    assert!(out.contains("(prefers user (medicationBeforeActivityBy Ropinirole 0)) [Inferred by analogy] analogy"), "{out}");
    assert!(
        out.contains("so I thought you prefer to take Ropinirole immediately before activity."),
        "{out}"
    );

    let out = forget(
        db,
        "(prefers user (medicationBeforeActivityBy Ropinirole 0))",
    );
    assert!(
        out.contains("withdrawn (beforeActivity Ropinirole Friday evening dance)"),
        "{out}"
    );
    assert!(
        out.contains("re-plan (requiredAt Ropinirole Friday evening)"),
        "{out}"
    );
    let out = show(db);
    assert!(!out.contains("Ropinirole"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn forgetting_a_correction_forgets_what_the_next_week_learned_from_it() {
    let (dir, db) = fresh_db("forget");
    let db = db.as_str();
    learn_the_correction(db);
    assert!(new_week(db).contains(ANALOGY_HINT));

    let out = forget(db, "(prefers user (medicationBeforeActivityBy Levodopa 0))");
    assert!(out.contains("forgot case user-correction-"), "{out}");
    assert!(
        out.contains("forgot inferred (prefers user (medicationBeforeActivityBy Ropinirole 0))"),
        "{out}"
    );
    assert!(
        out.contains("re-plan (requiredAt Ropinirole Friday evening)"),
        "{out}"
    );
    let out = show(db);
    assert!(out.contains("user has no preferences"), "{out}");
    // The next week is as if the correction had never been made.
    let out = new_week(db);
    assert!(!out.contains(ANALOGY_HINT), "{out}");
    assert_eq!(out, new_week(dir.join("fresh.db").to_str().unwrap()));
    let _ = std::fs::remove_dir_all(&dir);
}
