//! Every scenario under `scenarios/` is played and its actions checked: for
//! each `NAME.events.jsonl` there, the case is `NAME.krf` beside it and the
//! expected actions are `NAME.expected.jsonl`, one JSON object a line, in
//! order. An expected object matches an action that has every one of its
//! fields with the same value (fields it leaves out are not checked); an
//! expected `traceLabels` list must all appear among the action's trace
//! labels.

mod common;

use std::path::{Path, PathBuf};

use candor_agent::{Session, SessionConfig};
use serde_json::Value;

fn scenario_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            scenario_files(&path, out);
        } else if path.to_string_lossy().ends_with(".events.jsonl") {
            out.push(path);
        }
    }
}

fn matches(expected: &Value, actual: &Value) -> Result<(), String> {
    let (Value::Object(want), Value::Object(got)) = (expected, actual) else {
        return Err("not an object".into());
    };
    for (key, value) in want {
        if key == "traceLabels" {
            let labels: Vec<&str> = got
                .get("trace")
                .and_then(Value::as_array)
                .map(|t| {
                    t.iter()
                        .filter_map(|p| p.get(1).and_then(Value::as_str))
                        .collect()
                })
                .unwrap_or_default();
            for label in value
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(Value::as_str)
            {
                if !labels.contains(&label) {
                    return Err(format!("trace label {label:?}"));
                }
            }
        } else if got.get(key) != Some(value) {
            return Err(format!("{key} = {value}"));
        }
    }
    Ok(())
}

fn play(events: &Path) -> Result<(), String> {
    let name = events
        .to_string_lossy()
        .trim_end_matches(".events.jsonl")
        .to_string();
    let case = PathBuf::from(format!("{name}.krf"));
    let expected_path = PathBuf::from(format!("{name}.expected.jsonl"));
    let expected_text = std::fs::read_to_string(&expected_path)
        .map_err(|e| format!("{}: {e}", expected_path.display()))?;
    let expected: Vec<Value> = expected_text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let config = SessionConfig {
        case,
        db: Some(dir.path().join("users.db")),
        person: "user".into(),
    };
    let mut session = Session::open(&common::mind(), &config).map_err(|e| e.to_string())?;
    let mut actual = Vec::new();
    for (i, line) in std::fs::read_to_string(events).unwrap().lines().enumerate() {
        for action in session.handle_line(line, i + 1) {
            actual.push(serde_json::to_value(&action).unwrap());
        }
    }
    let shown = actual
        .iter()
        .map(Value::to_string)
        .collect::<Vec<_>>()
        .join("\n");
    if actual.len() != expected.len() {
        return Err(format!(
            "{name}: {} actions, expected {}:\n{shown}",
            actual.len(),
            expected.len()
        ));
    }
    for (i, (want, got)) in expected.iter().zip(&actual).enumerate() {
        matches(want, got)
            .map_err(|why| format!("{name}: action {} should have {why}; got\n{shown}", i + 1))?;
    }
    Ok(())
}

#[test]
fn every_scenario_gives_its_expected_actions() {
    let mut files = Vec::new();
    scenario_files(&common::scenario(""), &mut files);
    files.sort();
    let names: Vec<String> = files
        .iter()
        .map(|f| {
            f.strip_prefix(common::scenario(""))
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    for required in [
        "paper/state8.events.jsonl",
        "paper/intro-before1.events.jsonl",
        "paper/intro-before0.events.jsonl",
        "food/metformin-with-meals.events.jsonl",
        "by-day/one-day-at-a-time.events.jsonl",
        "correction/levodopa-closer.events.jsonl",
        "stated-preference/day-by-day.events.jsonl",
        "calendar/therapy-moved.events.jsonl",
        "bad-input/unknown-things.events.jsonl",
    ] {
        assert!(
            names.iter().any(|n| n == required),
            "scenario {required} is missing"
        );
    }
    // Planning a long week recurses once per step; the `candor` command runs
    // on the main thread's 8 MiB stack, more than a test thread's default.
    let failures: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let f = f.clone();
            std::thread::Builder::new()
                .stack_size(8 << 20)
                .spawn(move || play(&f).err())
                .unwrap()
                .join()
                .unwrap()
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
