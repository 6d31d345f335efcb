//! `candor study`, run as a user runs it: a tiny study, then a replay of one
//! of its weeks.

mod common;

use common::candor;

#[test]
fn study_writes_its_outputs_and_replay_reproduces_a_row() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let out_arg = out.to_str().unwrap();
    let (ok, stdout, err) = candor(
        &[
            "study",
            "--people",
            "3",
            "--weeks",
            "2",
            "--seed",
            "11",
            "--arms",
            "candor,oracle",
            "--out",
            out_arg,
        ],
        "",
    );
    assert!(ok, "{err}");
    assert!(stdout.contains("people-weeks per second"), "{stdout}");
    // The study names its own user databases, one per person, under --out;
    // `common::candor` runs it with an empty HOME and fails if it writes there.
    let databases = common::files_under(&out.join("users"));
    assert!(
        databases
            .iter()
            .any(|p| p.extension().is_some_and(|e| e == "sqlite")),
        "no user database under {}: {databases:?}",
        out.display()
    );
    for name in [
        "results.csv",
        "summary.json",
        "report.html",
        "hint-level.svg",
        "hint-level.png",
    ] {
        assert!(out.join(name).is_file(), "{name} missing");
    }
    let (ok, stdout, err) = candor(
        &["study", "--replay", out_arg, "1", "2", "--arm", "oracle"],
        "",
    );
    assert!(ok, "{err}");
    assert!(stdout.contains("person> "), "{stdout}");
    assert!(
        stdout.contains("the replay reproduces the study's row"),
        "{stdout}"
    );
    let (ok, _, err) = candor(&["study", "--replay", out_arg, "9", "1"], "");
    assert!(!ok && err.contains("person 9 is not in the study"), "{err}");
}
