//! `candor run` learns from a correction into the user database, the next
//! week's session infers by analogy, and `candor prefs` shows and forgets.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn candor(args: &[&str], stdin: &str) -> (bool, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_candor"))
        .args(args)
        .current_dir(repo())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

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
