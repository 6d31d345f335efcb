//! "Why?" after a hint, for every kind of constraint a hint can rest on: the
//! person hears plain English naming the medication and a reason, and the
//! trace names where each fact came from.

mod common;

use std::path::PathBuf;

use candor_agent::{Action, Session, SessionConfig};

fn case(name: &str) -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/explanations"
    ))
    .join(name)
}

/// The robot hints on a hesitation, then the person asks "Why?": the hint
/// and the explanation's text and trace.
fn hint_then_why(name: &str) -> (String, String, Vec<(String, String)>) {
    let dir = tempfile::tempdir().unwrap();
    let config = SessionConfig {
        case: case(name),
        db: Some(dir.path().join("users.db")),
        person: "user".into(),
    };
    let mut session = Session::open(&common::mind(), &config).unwrap();
    let hinted = session.handle_line(r#"{"t": 10.0, "event": "hesitated", "seconds": 8}"#, 1);
    let hint = hinted
        .iter()
        .find_map(|a| match a {
            Action::Say { text, .. } => Some(text.clone()),
            _ => None,
        })
        .unwrap_or_else(|| panic!("{name}: no hint, got {hinted:?}"));
    let asked = session.handle_line(r#"{"t": 12.0, "event": "said", "text": "Why?"}"#, 2);
    let [Action::Explain { text, trace, .. }] = asked.as_slice() else {
        panic!("{name}: expected one explanation, got {asked:?}")
    };
    (hint, text.clone(), trace.clone())
}

/// Plain English: no predicate or term, no variable, no internal error.
fn assert_plain(name: &str, text: &str) {
    let chars: Vec<char> = text.chars().collect();
    let term = chars
        .windows(2)
        .any(|w| w[0] == '(' && w[1].is_alphabetic());
    assert!(!term, "{name}: a term in {text:?}");
    assert!(!text.contains('?'), "{name}: a variable in {text:?}");
    assert!(
        !text.contains("can't justify"),
        "{name}: unexplained: {text:?}"
    );
}

fn check(name: &str, med: &str, reason: &str) {
    let (hint, text, trace) = hint_then_why(name);
    assert_plain(name, &text);
    assert!(text.contains(med), "{name}: {text:?} does not name {med}");
    assert!(
        text.contains(reason),
        "{name}: {text:?} does not say {reason:?}"
    );
    assert!(!trace.is_empty(), "{name}: empty trace after {hint:?}");
    for (fact, label) in &trace {
        assert!(!label.is_empty(), "{name}: {fact} has no source");
    }
    let given = trace
        .iter()
        .any(|(_, label)| label.starts_with("Given") || label == "calendar");
    assert!(given, "{name}: nothing given in {trace:?}");
}

/// Each kind of constraint a hint rests on: the case, the medication the
/// explanation must name, and words of the reason it must give.
const KINDS: [(&str, &str, &str); 6] = [
    ("time-of-day.krf", "Lisinopril", "taken in the morning"),
    ("preferred-time.krf", "Metformin", "Metformin is taken"),
    ("with-food.krf", "Metformin", "taken with food"),
    ("doses-per-day.krf", "Metformin", "Metformin is taken"),
    ("extra-pill.krf", "Lisinopril", "is extra"),
    (
        "misplaced-pill.krf",
        "Lisinopril",
        "Sunday already has its doses",
    ),
];

#[test]
fn every_kind_of_hint_is_explained_in_plain_words_with_sources() {
    for (name, med, reason) in KINDS {
        check(name, med, reason);
    }
}

#[test]
fn the_extra_pill_hint_says_to_take_one_out() {
    let (hint, _, _) = hint_then_why("extra-pill.krf");
    assert_eq!(
        hint,
        "There is an extra Lisinopril on Sunday; take one out."
    );
}
