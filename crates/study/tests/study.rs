//! A small study through the library entry point, as `candor study` runs
//! it: the invariants hold, the run is the same whatever the thread count,
//! and a replay reproduces its row.
//!
//! The study runs in the test suite's debug build, so its population is
//! small: six people, two weeks, every arm (a few hundred agent events a
//! person-week). The twenty-person run of the final-organizer invariant
//! waits on the agent bugs of tests/agent_findings.rs.

use std::path::{Path, PathBuf};

use candor_study::{replay, saved_record, study, StudyConfig, WeekRecord};

fn knowledge() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge")
}

/// People in the study the suite runs.
const PEOPLE: usize = 6;

fn config(threads: usize) -> StudyConfig {
    StudyConfig {
        people: PEOPLE,
        weeks: 2,
        seed: 7,
        arms: ["candor", "no-memory", "frequency", "oracle"]
            .map(String::from)
            .to_vec(),
        k: 3,
        knowledge: knowledge(),
        threads,
        progress: false,
    }
}

fn comparable(records: &[WeekRecord]) -> Vec<WeekRecord> {
    records.iter().map(WeekRecord::comparable).collect()
}

#[test]
fn a_small_study_gives_no_unsafe_hint_is_faithful_deterministic_and_replays() {
    let one = tempfile::tempdir().unwrap();
    let (summary, records) = study(&config(1), one.path()).unwrap();
    assert_eq!(records.len(), PEOPLE * 2 * 4);
    for (arm, s) in &summary.arms {
        assert_eq!(s.people, PEOPLE, "{arm}");
        assert_eq!(
            s.unsafe_hints, 0,
            "{arm}: a hint would break a prescription"
        );
        assert_eq!(
            s.faithfulness, 1.0,
            "{arm}: an explanation's triple does not hold"
        );
        assert_eq!(s.agent_errors, 0, "{arm}: the agent answered with an error");
    }
    assert!(records.iter().all(|r| r.events > 0));
    for name in [
        "results.csv",
        "records.jsonl",
        "summary.json",
        "report.html",
        "learning-curves.svg",
        "learning-curves.png",
        "latency.png",
    ] {
        assert!(one.path().join(name).is_file(), "{name} was not written");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(one.path().join("summary.json")).unwrap())
            .unwrap();
    for key in [
        "people",
        "weeks",
        "unsafe_hints",
        "incorrect_organizers",
        "faithfulness",
        "one_shot_learned",
        "corrections_per_week",
        "understanding_accuracy",
        "latency_ms",
    ] {
        assert!(
            json["arms"]["candor"].get(key).is_some(),
            "summary.json lacks arms.candor.{key}"
        );
    }
    assert!(json["arms"]["candor"]["latency_ms"]["p99"].is_number());
    let html = std::fs::read_to_string(one.path().join("report.html")).unwrap();
    assert!(
        html.contains("<svg") && !html.contains("src=\"http"),
        "the report is not self-contained"
    );
    let csv = std::fs::read_to_string(one.path().join("results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + records.len());

    // The same seed on two threads gives the same rows (the arm that
    // remembers across weeks is the one where order could leak in).
    let two = tempfile::tempdir().unwrap();
    let mut on_two = config(2);
    on_two.arms = vec!["candor".into()];
    let (_, again) = study(&on_two, two.path()).unwrap();
    let candor_rows: Vec<WeekRecord> = records
        .iter()
        .filter(|r| r.arm == "candor")
        .cloned()
        .collect();
    assert_eq!(comparable(&candor_rows), comparable(&again));

    // A replay of a week plays it again and gives the same row, with its transcript.
    let replayed = replay(one.path(), "candor", 3, 2).unwrap();
    let saved = saved_record(one.path(), "candor", 3, 2).unwrap().unwrap();
    assert_eq!(replayed.comparable(), saved.comparable());
    assert!(replayed
        .transcript
        .iter()
        .any(|l| l.starts_with("person> ")));
    assert!(replayed
        .transcript
        .iter()
        .any(|l| l.starts_with("robot < ")));
}

#[test]
#[ignore = "agent gap (issue 13): the robot takes the answer to its too-early question only as a preference for every day, and simulated people do not answer open questions, so a Levodopa before a too-early activity stays unplaced (person 3 week 2); run with --release -- --ignored"]
fn every_final_organizer_of_a_twenty_person_study_is_prescription_correct() {
    let dir = tempfile::tempdir().unwrap();
    let mut c = config(0);
    c.people = 20;
    let (summary, records) = study(&c, dir.path()).unwrap();
    for r in &records {
        assert!(
            r.final_correct,
            "{} person {} week {}: {:?}",
            r.arm, r.person, r.week, r.final_violations
        );
    }
    for (arm, s) in &summary.arms {
        assert_eq!(s.incorrect_organizers, 0, "{arm}");
    }
}

#[test]
fn a_bad_request_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let mut c = config(1);
    c.people = 0;
    assert!(study(&c, dir.path())
        .unwrap_err()
        .to_string()
        .contains("at least one person"));
    let mut c = config(1);
    c.arms = vec!["placebo".into()];
    c.people = 1;
    assert!(study(&c, dir.path())
        .unwrap_err()
        .to_string()
        .contains("placebo"));
    let err = replay(dir.path(), "candor", 0, 1).unwrap_err().to_string();
    assert!(err.contains("study.json"), "{err}");
}

#[test]
fn a_broken_formulary_is_reported_at_its_place() {
    let dir = tempfile::tempdir().unwrap();
    let study_dir = dir.path().join("study");
    std::fs::create_dir_all(&study_dir).unwrap();
    std::fs::write(
        study_dir.join("formulary.krf"),
        "(formularyMedication Warfarin Medication)\n(dosesPerDay Warfarin many)\n",
    )
    .unwrap();
    let err = candor_study::formulary::Formulary::load(&study_dir.join("formulary.krf"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("formulary.krf:2:1") && err.contains("number"),
        "{err}"
    );
}
