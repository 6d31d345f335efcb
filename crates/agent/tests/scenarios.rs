//! Every scenario under `scenarios/` is played and its actions checked: for
//! each `NAME.events.jsonl` there, the case is `NAME.krf` beside it and the
//! expected actions are `NAME.expected.jsonl`, one JSON object a line, in
//! order. An expected object matches an action that has every one of its
//! fields with the same value (fields it leaves out are not checked); an
//! expected `traceLabels` list must all appear among the action's trace
//! labels.
//!
//! Each scenario is its own person in the user database, named after it
//! (`paper/state8` is `paper-state8`), as README's commands name them: a
//! preference one scenario teaches is then never in force in another.
//!
//! Two more forms (scenarios/README.md):
//! - `NAME.expected-problems.txt` beside a case: every line `candor check`
//!   prints for it (`NAME.krf:LINE:COL: error: ...`, paths from
//!   `scenarios/`), exactly. A case with errors has no events: the test
//!   checks that no session opens on it.
//! - `NAME.follows` naming another scenario of the same folder: a later week
//!   of the same person. That scenario (and what it follows) is played
//!   first, as the same person in the same user database.
//!
//! - `NAME.after` listing other scenarios, one a line from `scenarios/`:
//!   other people's weeks, played first (each as its own person) into the
//!   same user database, so the population's analogy cases are theirs.
//!
//! `scenarios/KNOWN-FAILING` lists scenarios whose expected actions say what
//! the robot SHOULD do but does not yet, one name a line (`why/extra-pill`).
//! The test fails when a listed scenario passes (take it off the list) or an
//! unlisted one fails.

mod common;

use std::path::{Path, PathBuf};

use candor_agent::{check_case, AgentError, Session, SessionConfig};
use serde_json::Value;

/// Suffix of a scenario's events.
const EVENTS: &str = ".events.jsonl";
/// Suffix of a case's expected `candor check` lines.
const PROBLEMS: &str = ".expected-problems.txt";

/// Every scenario under `dir`, by its name: the path without its suffix.
/// A scenario has events, expected problems, or both.
fn scenario_names(dir: &Path, out: &mut Vec<String>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let text = path.to_string_lossy().into_owned();
        if path.is_dir() {
            scenario_names(&path, out);
        } else if let Some(name) = text
            .strip_suffix(EVENTS)
            .or_else(|| text.strip_suffix(PROBLEMS))
        {
            if !out.iter().any(|n| n == name) {
                out.push(name.to_string());
            }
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

/// A scenario's name from `scenarios/`: `paper/state8`.
fn short(name: &str) -> String {
    let root = common::scenario("").to_string_lossy().into_owned();
    name.strip_prefix(&root)
        .unwrap_or(name)
        .trim_start_matches(['/', '\\'])
        .replace('\\', "/")
}

/// The person a scenario is in the user database: its path under
/// `scenarios/` with `-` for `/`, such as `paper-state8`.
fn person_of(name: &str) -> String {
    short(name).replace('/', "-")
}

/// The weeks a scenario is the last of: itself after every scenario it
/// follows, earliest first.
fn weeks_of(name: &str) -> Result<Vec<String>, String> {
    let mut weeks = vec![name.to_string()];
    while let Ok(before) = std::fs::read_to_string(format!("{}.follows", weeks[0])) {
        let dir = Path::new(&weeks[0]).parent().unwrap();
        let earlier = dir.join(before.trim()).to_string_lossy().into_owned();
        if weeks.contains(&earlier) || !Path::new(&format!("{earlier}{EVENTS}")).exists() {
            return Err(format!(
                "{}: follows {:?}, no scenario or a loop",
                short(name),
                before.trim()
            ));
        }
        weeks.insert(0, earlier);
    }
    Ok(weeks)
}

fn read_expected(name: &str) -> Result<Vec<Value>, String> {
    let path = format!("{name}.expected.jsonl");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| serde_json::from_str(l).map_err(|e| format!("{path}: {e}")))
        .collect()
}

/// The case's `candor check` lines against its `.expected-problems.txt`,
/// and, when the case has errors, that no session opens on it.
fn check_problems(name: &str) -> Result<(), String> {
    let expected_path = format!("{name}{PROBLEMS}");
    let Ok(expected) = std::fs::read_to_string(&expected_path) else {
        return Ok(());
    };
    let case = PathBuf::from(format!("{name}.krf"));
    let report = check_case(&common::mind(), &case).map_err(|e| e.to_string())?;
    let root = format!(
        "{}/",
        common::scenario("").to_string_lossy().trim_end_matches('/')
    );
    let got: Vec<String> = report
        .lines()
        .iter()
        .map(|l| l.replace(&root, ""))
        .collect();
    let want: Vec<&str> = expected.lines().filter(|l| !l.trim().is_empty()).collect();
    if got != want {
        return Err(format!(
            "{}: `candor check` says\n{}\nexpected\n{}",
            short(name),
            got.join("\n"),
            want.join("\n")
        ));
    }
    let has_events = Path::new(&format!("{name}{EVENTS}")).exists();
    if !report.is_ok() {
        let dir = tempfile::tempdir().unwrap();
        let config = SessionConfig {
            case,
            db: Some(dir.path().join("users.db")),
            person: person_of(name),
        };
        match Session::open(&common::mind(), &config) {
            Err(AgentError::Case(_)) if !has_events => {}
            Err(AgentError::Case(_)) => {
                return Err(format!("{}: a case with errors has events", short(name)))
            }
            Err(other) => return Err(format!("{}: {other}", short(name))),
            Ok(_) => return Err(format!("{}: a session opened on errors", short(name))),
        }
    }
    Ok(())
}

/// Plays the scenario `name` (after the weeks it follows, as one person in
/// one database) and checks its actions.
fn play(name: &str) -> Result<(), String> {
    check_problems(name)?;
    if !Path::new(&format!("{name}{EVENTS}")).exists() {
        return Ok(());
    }
    let weeks = weeks_of(name)?;
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    for other in others_before(name)? {
        play_unchecked(&other, &db)?;
    }
    let person = person_of(&weeks[0]);
    for week in &weeks {
        let expected = read_expected(week)?;
        let config = SessionConfig {
            case: PathBuf::from(format!("{week}.krf")),
            db: Some(db.clone()),
            person: person.clone(),
        };
        let mut session =
            Session::open(&common::mind(), &config).map_err(|e| format!("{}: {e}", short(week)))?;
        let mut actual = Vec::new();
        let events = std::fs::read_to_string(format!("{week}{EVENTS}")).unwrap();
        for (i, line) in events.lines().enumerate() {
            for action in session.handle_line(line, i + 1) {
                actual.push(serde_json::to_value(&action).unwrap());
            }
        }
        let shown = actual
            .iter()
            .map(Value::to_string)
            .collect::<Vec<_>>()
            .join("\n");
        let label = short(week);
        if actual.len() != expected.len() {
            return Err(format!(
                "{label}: {} actions, expected {}:\n{shown}",
                actual.len(),
                expected.len()
            ));
        }
        for (i, (want, got)) in expected.iter().zip(&actual).enumerate() {
            matches(want, got).map_err(|why| {
                format!("{label}: action {} should have {why}; got\n{shown}", i + 1)
            })?;
        }
    }
    Ok(())
}

/// The scenarios `NAME.after` lists, one a line from `scenarios/`: other
/// people's weeks played first into the same user database.
fn others_before(name: &str) -> Result<Vec<String>, String> {
    let Ok(text) = std::fs::read_to_string(format!("{name}.after")) else {
        return Ok(Vec::new());
    };
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(|l| {
            let other = common::scenario(l).to_string_lossy().into_owned();
            if Path::new(&format!("{other}{EVENTS}")).exists() {
                Ok(other)
            } else {
                Err(format!(
                    "{}: after {l:?}, which is no scenario",
                    short(name)
                ))
            }
        })
        .collect()
}

/// Plays another person's scenario into `db`, as that person, without
/// checking its actions (its own run checks them).
fn play_unchecked(name: &str, db: &Path) -> Result<(), String> {
    let config = SessionConfig {
        case: PathBuf::from(format!("{name}.krf")),
        db: Some(db.to_path_buf()),
        person: person_of(name),
    };
    let mut session =
        Session::open(&common::mind(), &config).map_err(|e| format!("{}: {e}", short(name)))?;
    let events = std::fs::read_to_string(format!("{name}{EVENTS}")).unwrap();
    for (i, line) in events.lines().enumerate() {
        session.handle_line(line, i + 1);
    }
    Ok(())
}

/// The scenarios `scenarios/KNOWN-FAILING` lists: `#` starts a comment.
fn known_failing() -> Vec<String> {
    std::fs::read_to_string(common::scenario("KNOWN-FAILING"))
        .unwrap_or_default()
        .lines()
        .map(|l| l.split('#').next().unwrap_or("").trim().to_string())
        .filter(|l| !l.is_empty())
        .collect()
}

#[test]
fn every_scenario_gives_its_expected_actions() {
    let mut names = Vec::new();
    scenario_names(&common::scenario(""), &mut names);
    names.sort();
    let shorts: Vec<String> = names.iter().map(|n| short(n)).collect();
    for required in [
        "paper/state8",
        "paper/intro-before1",
        "paper/intro-before0",
        "food/metformin-with-meals",
        "by-day/one-day-at-a-time",
        "correction/levodopa-closer",
        "stated-preference/day-by-day",
        "calendar/therapy-moved",
        "bad-input/unknown-things",
    ] {
        assert!(
            shorts.iter().any(|n| n == required),
            "scenario {required} is missing"
        );
    }
    let known = known_failing();
    for listed in &known {
        assert!(
            shorts.contains(listed),
            "KNOWN-FAILING lists {listed}, which is no scenario"
        );
    }
    // Planning a long week recurses once per step; the `candor` command runs
    // on the main thread's 8 MiB stack, more than a test thread's default.
    let outcomes: Vec<(String, Option<String>)> = names
        .iter()
        .map(|name| {
            let owned = name.clone();
            let failure = std::thread::Builder::new()
                .stack_size(8 << 20)
                .spawn(move || play(&owned).err())
                .unwrap()
                .join()
                .unwrap();
            (short(name), failure)
        })
        .collect();
    let mut wrong = Vec::new();
    for (name, failure) in &outcomes {
        match (known.contains(name), failure) {
            (false, Some(why)) => wrong.push(why.clone()),
            (true, None) => wrong.push(format!(
                "{name} now passes: take it off scenarios/KNOWN-FAILING"
            )),
            (true, Some(why)) => eprintln!("known failing: {why}\n"),
            (false, None) => {}
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n\n"));
}
