//! `candor plan` as a user runs it: options a knowledge folder cannot honour
//! are refused, `--stats` is printed, and limits stop a search that grows
//! for ever with a message naming the limit and the method that grew.

mod common;
use common::candor;

const FOLDER: &str = "knowledge/pill-sorting";
const CASE: &str = "scenarios/paper/state8.krf";

#[test]
fn a_knowledge_folder_refuses_all_check_and_cheapest() {
    for flag in [&["--all", "3"][..], &["--check"], &["--cheapest"]] {
        let mut args = vec!["plan", FOLDER, CASE];
        args.extend_from_slice(flag);
        let (ok, _, err) = candor(&args, "");
        assert!(!ok, "{flag:?} must be refused");
        assert!(
            err.contains(&format!("{} does not apply to a knowledge folder", flag[0])),
            "{err}"
        );
    }
}

#[test]
fn a_knowledge_folder_prints_its_stats() {
    let (ok, out, err) = candor(&["plan", FOLDER, CASE, "--stats"], "");
    assert!(ok, "{err}");
    assert!(out.contains("planFor"), "{out}");
    assert!(err.contains("plan(s) (the case's and"), "{err}");
}

#[test]
fn a_counter_recursing_for_ever_stops_at_the_node_limit_with_a_message() {
    let (ok, _, err) = candor(
        &[
            "plan",
            "crates/htn/tests/data/own/counter.shop",
            "crates/htn/tests/data/own/counter.shop",
            "--node-limit",
            "5000",
        ],
        "",
    );
    assert!(!ok);
    assert!(
        err.contains("no plan within the limits: stopped by the node limit of 5000 search nodes while method `up`"),
        "{err}"
    );
}

#[test]
fn a_case_rule_growing_for_ever_stops_at_the_given_limit_naming_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("growing.krf");
    let paper = std::fs::read_to_string(common::repo().join(CASE)).unwrap();
    let rule = "(<- (maxPerDay ?m ?n) (maxPerDay ?m ?k) (sum ?k 1 ?n))";
    std::fs::write(&case, format!("{paper}\n{rule}\n")).unwrap();
    let line = paper.lines().count() + 2;
    let (ok, out, err) = candor(
        &[
            "plan",
            FOLDER,
            case.to_str().unwrap(),
            "--proof-step-limit",
            "200000",
        ],
        "",
    );
    assert!(!ok, "{out}");
    assert!(
        err.contains("stopped: 200000 steps")
            && err.contains(&format!("maxPerDay at {}:{line}", case.display())),
        "{err}"
    );
}
