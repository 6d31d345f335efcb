//! `candor run` learns from a correction into the user database, the next
//! week's session infers by analogy, and `candor prefs` shows and forgets.

mod common;

use common::candor;

#[test]
fn a_correction_is_remembered_inferred_from_and_forgotten() {
    let dir = std::env::temp_dir().join(format!("candor-prefs-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let db = dir.join("users.db");
    let _ = std::fs::remove_file(&db);
    let db = db.to_str().unwrap();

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
    let (ok, out, err) = candor(
        &["run", "scenarios/analogy/new-week.krf", "--db", db],
        "{\"t\": 30, \"event\": \"hesitated\", \"seconds\": 16}\n",
    );
    assert!(ok, "{err}");
    assert!(
        out.contains("Try placing a Ropinirole pill in the evening on Friday."),
        "{out}"
    );

    let (ok, out, err) = candor(&["prefs", "show", "--user", "user", "--db", db], "");
    assert!(ok, "{err}");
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

    let (ok, out, err) = candor(
        &[
            "prefs",
            "forget",
            "--user",
            "user",
            "--db",
            db,
            "(prefers user (medicationBeforeActivityBy Ropinirole 0))",
            "--week",
            "scenarios/analogy/new-week.krf",
        ],
        "",
    );
    assert!(ok, "{err}");
    assert!(
        out.contains("withdrawn (beforeActivity Ropinirole Friday evening dance)"),
        "{out}"
    );
    assert!(
        out.contains("re-plan (requiredAt Ropinirole Friday evening)"),
        "{out}"
    );
    let (_, out, _) = candor(&["prefs", "show", "--user", "user", "--db", db], "");
    assert!(!out.contains("Ropinirole"), "{out}");
}

#[test]
fn forgetting_a_correction_forgets_what_the_next_week_learned_from_it() {
    let dir = std::env::temp_dir().join(format!("candor-prefs-cli-forget-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let db = dir.join("users.db");
    let _ = std::fs::remove_file(&db);
    let db = db.to_str().unwrap();
    let week2 = |db: &str| {
        let (ok, out, err) = candor(
            &["run", "scenarios/analogy/new-week.krf", "--db", db],
            "{\"t\": 30, \"event\": \"hesitated\", \"seconds\": 16}\n",
        );
        assert!(ok, "{err}");
        out
    };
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
    let analogy_hint = "Try placing a Ropinirole pill in the evening on Friday.";
    assert!(week2(db).contains(analogy_hint));

    let (ok, out, err) = candor(
        &[
            "prefs",
            "forget",
            "--user",
            "user",
            "--db",
            db,
            "(prefers user (medicationBeforeActivityBy Levodopa 0))",
            "--week",
            "scenarios/analogy/new-week.krf",
        ],
        "",
    );
    assert!(ok, "{err}");
    assert!(out.contains("forgot case user-correction-"), "{out}");
    assert!(
        out.contains("forgot inferred (prefers user (medicationBeforeActivityBy Ropinirole 0))"),
        "{out}"
    );
    assert!(
        out.contains("re-plan (requiredAt Ropinirole Friday evening)"),
        "{out}"
    );
    let (_, out, _) = candor(&["prefs", "show", "--user", "user", "--db", db], "");
    assert!(out.contains("user has no preferences"), "{out}");
    // The next week is as if the correction had never been made.
    let out = week2(db);
    assert!(!out.contains(analogy_hint), "{out}");
    let fresh = dir.join("fresh.db");
    assert_eq!(out, week2(fresh.to_str().unwrap()));
    let _ = std::fs::remove_dir_all(&dir);
}
