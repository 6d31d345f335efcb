//! README's scenario commands, played one after another into one user
//! database as a person trying them would, give each scenario the same
//! actions as a fresh database: each scenario is its own person, so what one
//! teaches the robot (the correction stores a preference) never changes
//! another's answers.

mod common;

use std::collections::BTreeSet;

use common::{candor, files_under, repo};

/// README's `candor run scenarios/...` lines, as argument lists.
fn readme_scenario_commands() -> Vec<Vec<String>> {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    readme
        .lines()
        .filter_map(|l| l.strip_prefix("candor run scenarios/"))
        .map(|rest| {
            std::iter::once("run".to_owned())
                .chain(
                    format!("scenarios/{rest}")
                        .split_whitespace()
                        .map(str::to_owned),
                )
                .collect()
        })
        .collect()
}

fn value_of<'a>(command: &'a [String], flag: &str) -> &'a str {
    let at = command
        .iter()
        .position(|a| a == flag)
        .unwrap_or_else(|| panic!("{command:?} has no {flag}"));
    &command[at + 1]
}

#[test]
fn readme_plays_every_shipped_scenario_as_its_own_person() {
    let commands = readme_scenario_commands();
    let scenarios = repo().join("scenarios");
    let shipped: BTreeSet<String> = files_under(&scenarios)
        .iter()
        .filter_map(|p| p.strip_prefix(&scenarios).ok())
        .map(|p| format!("scenarios/{}", p.to_string_lossy()))
        .filter(|p| p.ends_with(".events.jsonl"))
        .collect();
    let in_readme: BTreeSet<String> = commands
        .iter()
        .map(|c| value_of(c, "--events").to_owned())
        .collect();
    assert_eq!(in_readme, shipped, "README's scenario commands");
    let people: BTreeSet<&str> = commands.iter().map(|c| value_of(c, "--person")).collect();
    assert_eq!(people.len(), commands.len(), "one person per scenario");
    assert!(!people.contains("user"));
}

#[test]
fn what_one_scenario_teaches_does_not_change_the_next() {
    let shared = tempfile::tempdir().unwrap();
    let shared_db = shared.path().join("users.db");
    let mut differ = Vec::new();
    for command in readme_scenario_commands() {
        let run = |db: &std::path::Path| {
            let mut args: Vec<&str> = command.iter().map(String::as_str).collect();
            args.extend(["--json", "--db", db.to_str().unwrap()]);
            let (ok, out, err) = candor(&args, "");
            assert!(ok, "{command:?}: {err}");
            out
        };
        let alone = tempfile::tempdir().unwrap();
        let fresh = run(&alone.path().join("users.db"));
        let after_the_others = run(&shared_db);
        assert!(!fresh.is_empty(), "{command:?} gave no actions");
        if fresh != after_the_others {
            differ.push(format!(
                "{command:?}\nalone:\n{fresh}\nafter the scenarios before it:\n{after_the_others}"
            ));
        }
    }
    assert!(differ.is_empty(), "{}", differ.join("\n\n"));
}
