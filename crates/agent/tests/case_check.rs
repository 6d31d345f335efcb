//! Case files are checked before a session starts: each mistake that would
//! silently change the advice is reported with its file:line:col.

mod common;

use std::path::PathBuf;

use candor_agent::{check_case, AgentError, CaseProblem, CaseReport};

fn mistake(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/case-mistakes")
        .join(name)
}

fn check(name: &str) -> CaseReport {
    check_case(&common::mind(), &mistake(name)).unwrap()
}

/// The one problem of `list`, which must have exactly one.
fn only(list: &[CaseProblem]) -> &CaseProblem {
    assert_eq!(list.len(), 1, "expected one problem, got {list:#?}");
    &list[0]
}

#[test]
fn the_right_case_has_no_problems() {
    let report = check("right.krf");
    assert_eq!(report, CaseReport::default());
}

#[test]
fn a_lowercase_predicate_is_an_error_with_a_did_you_mean() {
    let report = check("lowercase-predicate.krf");
    let error = only(&report.errors);
    assert_eq!((error.line, error.col), (9, 1));
    assert!(error.file.ends_with("lowercase-predicate.krf"));
    assert_eq!(error.kind, "unknownPredicate");
    assert!(error.message.contains("takenat"), "{}", error.message);
    assert!(
        error.message.contains("did you mean takenAt?"),
        "{}",
        error.message
    );
}

#[test]
fn a_short_day_name_is_an_error_naming_the_day() {
    let report = check("short-day.krf");
    let error = only(&report.errors);
    assert_eq!(
        (error.line, error.col, error.kind.as_str()),
        (19, 1, "unknownDay")
    );
    assert!(
        error.message.contains("Tues is not a day"),
        "{}",
        error.message
    );
    assert!(
        error.message.contains("did you mean Tuesday?"),
        "{}",
        error.message
    );
}

#[test]
fn an_unknown_activity_class_is_a_warning_at_its_isa_fact() {
    let report = check("unknown-activity.krf");
    assert!(report.errors.is_empty(), "{:#?}", report.errors);
    let warning = report
        .warnings
        .iter()
        .find(|w| w.kind == "unknownActivity")
        .unwrap_or_else(|| panic!("no unknownActivity warning in {:#?}", report.warnings));
    assert_eq!((warning.line, warning.col), (16, 1));
    assert!(
        warning.message.contains("Physiotherapy"),
        "{}",
        warning.message
    );
}

#[test]
fn a_capitalised_slot_is_an_error_with_a_did_you_mean() {
    let report = check("capital-slot.krf");
    let error = only(&report.errors);
    assert_eq!(
        (error.line, error.col, error.kind.as_str()),
        (9, 1, "unknownSlot")
    );
    assert!(
        error.message.contains("did you mean morning?"),
        "{}",
        error.message
    );
}

#[test]
fn a_bad_clock_time_is_an_error_at_its_fact() {
    let report = check("bad-clock-time.krf");
    let error = only(&report.errors);
    assert_eq!(
        (error.line, error.col, error.kind.as_str()),
        (20, 1, "badClockTime")
    );
    assert!(error.message.contains("\"13pm\""), "{}", error.message);
}

#[test]
fn a_medication_no_rule_can_place_is_a_warning() {
    let report = check("no-time-of-day.krf");
    assert!(report.errors.is_empty(), "{:#?}", report.errors);
    let warning = only(&report.warnings);
    assert_eq!(warning.kind, "cannotPlace");
    assert!(
        warning.message.starts_with("Lisinopril"),
        "{}",
        warning.message
    );
}

#[test]
fn every_shipped_scenario_checks_without_errors() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut checked = 0;
    let mut failed = Vec::new();
    for folder in std::fs::read_dir(&root).unwrap() {
        let folder = folder.unwrap().path();
        if !folder.is_dir() {
            continue;
        }
        for file in std::fs::read_dir(folder).unwrap() {
            let path = file.unwrap().path();
            // A case with expected problems (scenarios/case-mistakes) is
            // wrong on purpose; the scenario test checks its report.
            let expects_problems = path.with_extension("expected-problems.txt").exists();
            if path.extension().is_some_and(|e| e == "krf") && !expects_problems {
                let report = check_case(&common::mind(), &path).unwrap();
                if !report.errors.is_empty() {
                    failed.push(report.to_string());
                }
                checked += 1;
            }
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
    assert!(checked >= 10, "only {checked} scenarios found");
}

#[test]
fn a_report_with_errors_is_a_typed_error_naming_each_place() {
    let error = check("short-day.krf").into_result().unwrap_err();
    let text = error.to_string();
    let AgentError::Case(report) = error else {
        panic!("not a case error: {text}");
    };
    assert_eq!(report.errors.len(), 1);
    assert!(
        text.contains("short-day.krf:19:1: error: pt: Tues"),
        "{text}"
    );
    let warned = check("no-time-of-day.krf").into_result().unwrap();
    assert_eq!(warned.warnings.len(), 1);
}
