//! No small surprises at the command line: every event line is its own
//! event, one name for the person, counts that count what is printed.

mod common;

use common::{candor, candor_bytes};

fn db_in(dir: &tempfile::TempDir) -> String {
    dir.path().join("users.db").to_string_lossy().into_owned()
}

/// The JSON actions of `candor run` on the paper's case with `events`.
fn run_json(events: &[u8]) -> Vec<serde_json::Value> {
    let dir = tempfile::tempdir().unwrap();
    let db = db_in(&dir);
    let (ok, out, err) = candor_bytes(
        &["run", "scenarios/paper/state8.krf", "--json", "--db", &db],
        events,
    );
    assert!(ok, "{err}");
    out.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{l}: {e}")))
        .collect()
}

fn errors(actions: &[serde_json::Value]) -> Vec<(u64, String)> {
    actions
        .iter()
        .filter(|a| a["action"] == "error")
        .map(|a| {
            (
                a["line"].as_u64().unwrap_or(0),
                a["message"].as_str().unwrap_or("").to_owned(),
            )
        })
        .collect()
}

const HINT: &str = "{\"t\": 45, \"event\": \"hesitated\", \"seconds\": 8}\n";

#[test]
fn a_line_that_is_not_utf8_is_its_own_error_and_the_session_goes_on() {
    let mut events = b"{\"t\": 2, \"event\": \"said\", \"text\": \"caf".to_vec();
    events.extend_from_slice(&[0xe9, 0x21]);
    events.extend_from_slice(b"\"}\n");
    events.extend_from_slice(HINT.as_bytes());
    let actions = run_json(&events);
    let errors = errors(&actions);
    assert_eq!(errors.len(), 1, "{actions:?}");
    assert_eq!(errors[0].0, 1);
    assert!(errors[0].1.starts_with("not UTF-8 text"), "{}", errors[0].1);
    assert!(
        actions
            .iter()
            .any(|a| a["text"] == "Try removing a Levodopa from Wednesday."),
        "{actions:?}"
    );
}

#[test]
fn absurd_and_backward_times_are_refused_and_do_not_stamp_later_actions() {
    let events = format!(
        "{{\"t\": 1e308, \"event\": \"tick\"}}\n{{\"t\": 30, \"event\": \"tick\"}}\n{{\"t\": 5, \"event\": \"tick\"}}\n{HINT}"
    );
    let actions = run_json(events.as_bytes());
    let errors = errors(&actions);
    assert_eq!(
        errors.iter().map(|e| e.0).collect::<Vec<_>>(),
        [1, 3],
        "{actions:?}"
    );
    assert!(errors[0].1.contains("1e308"), "{}", errors[0].1);
    assert!(
        errors[1].1.contains("before an earlier event's 30 s"),
        "{}",
        errors[1].1
    );
    let hint = actions
        .iter()
        .find(|a| a["action"] == "say")
        .expect("a hint");
    // Stamped with a real event's time, not 1e308.
    assert!(hint["t"].as_f64().is_some_and(|t| t <= 45.0), "{hint}");
}

#[test]
fn an_event_must_be_named_and_each_bad_line_has_one_clean_message() {
    let events = format!(
        "{{\"t\": 1, \"event\": 0, \"med\": \"Levodopa\", \"day\": \"Wednesday\", \"slot\": \"noon\"}}\n{{\"t\": 2, \"event\": \"tick\"\n{HINT}"
    );
    let actions = run_json(events.as_bytes());
    let errors = errors(&actions);
    assert_eq!(errors.len(), 2, "{actions:?}");
    assert_eq!(errors[0].0, 1);
    assert_eq!(
        errors[0].1,
        "\"event\" is 0, not a name: expected one of placed, removed, hesitated, gaze, said, tick"
    );
    assert_eq!(errors[1].0, 2);
    assert!(!errors[1].1.contains("line"), "{}", errors[1].1);
    assert!(errors[1].1.contains("(at column 24)"), "{}", errors[1].1);
    // The readable form names the line once.
    let dir = tempfile::tempdir().unwrap();
    let db = db_in(&dir);
    let (ok, out, err) = candor(
        &["run", "scenarios/paper/state8.krf", "--db", &db],
        "{\"t\": 2, \"event\": \"tick\"\n",
    );
    assert!(ok, "{err}");
    assert_eq!(
        out.trim(),
        "error at event line 1: not JSON: EOF while parsing an object (at column 24)"
    );
}

#[test]
fn every_command_names_the_person_with_person() {
    for command in [
        &["run", "--help"][..],
        &["chat", "--help"],
        &["prefs", "show", "--help"],
        &["prefs", "forget", "--help"],
    ] {
        let (ok, out, err) = candor(command, "");
        assert!(ok, "{err}");
        assert!(out.contains("--person"), "{command:?}: {out}");
        assert!(!out.contains("--user"), "{command:?}: {out}");
    }
    let dir = tempfile::tempdir().unwrap();
    let db = db_in(&dir);
    let (ok, _, err) = candor(
        &[
            "run",
            "scenarios/paper/state8.krf",
            "--person",
            "ann",
            "--db",
            &db,
        ],
        HINT,
    );
    assert!(ok, "{err}");
    for flag in ["--person", "--user"] {
        let (ok, out, err) = candor(&["prefs", "show", flag, "ann", "--db", &db], "");
        assert!(ok, "{flag}: {err}");
        assert!(out.contains("ann"), "{flag}: {out}");
    }
}

#[test]
fn explain_counts_the_facts_it_prints() {
    let (ok, out, err) = candor(
        &[
            "explain",
            "scenarios/paper/state8.krf",
            "--query",
            "(onDate Levodopa Wednesday)",
            "--top",
            "1",
        ],
        "",
    );
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    let header = lines
        .iter()
        .position(|l| l.starts_with("Explanation 1 of"))
        .unwrap_or_else(|| panic!("{out}"));
    let justification = lines
        .iter()
        .position(|l| l.starts_with("Justification:"))
        .unwrap();
    let printed = lines[header + 1..justification].len();
    let number_before = |text: &str, word: &str| -> usize {
        let at = text.find(word).unwrap_or_else(|| panic!("{text}"));
        text[..at]
            .split_whitespace()
            .last()
            .unwrap()
            .parse()
            .unwrap()
    };
    let header = lines[header];
    let chain = number_before(header, " facts in the chain");
    let beside = if header.contains("commonsense facts beside them") {
        number_before(header, " commonsense facts beside them")
    } else {
        0
    };
    assert_eq!(chain + beside, printed, "{out}");
}
