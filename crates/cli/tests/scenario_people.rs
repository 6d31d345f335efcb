//! README's scenario commands, played one after another as a person trying
//! them would, give each scenario the same actions as when it is played
//! alone: each scenario is its own person in its own database (people who
//! share one share the population's analogy cases), so what one teaches the
//! robot never changes another's answers.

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

/// README's commands grouped by the database they name, in README order.
fn by_database(commands: &[Vec<String>]) -> Vec<(String, Vec<Vec<String>>)> {
    let mut groups: Vec<(String, Vec<Vec<String>>)> = Vec::new();
    for command in commands {
        let db = value_of(command, "--db").to_owned();
        match groups.iter_mut().find(|(d, _)| *d == db) {
            Some((_, group)) => group.push(command.clone()),
            None => groups.push((db, vec![command.clone()])),
        }
    }
    groups
}

#[test]
fn readme_plays_every_shipped_scenario_as_its_own_person_in_its_own_database() {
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
    // A database holds one person: the weeks of one scenario and those it follows.
    let groups = by_database(&commands);
    for (db, group) in &groups {
        let people: BTreeSet<&str> = group.iter().map(|c| value_of(c, "--person")).collect();
        assert_eq!(people.len(), 1, "{db} holds one person: {people:?}");
        assert!(!people.contains("user"));
        let last = value_of(group.last().unwrap(), "--events");
        assert!(db.ends_with(".db"), "{db}");
        assert!(
            last.trim_start_matches("scenarios/")
                .trim_end_matches(".events.jsonl")
                .replace('/', "-")
                == db.rsplit('/').next().unwrap().trim_end_matches(".db"),
            "{db} is named after the scenario it ends with, {last}"
        );
    }
}

#[test]
fn what_one_scenario_teaches_does_not_change_the_next() {
    // README's commands played in order, each into the database it names
    // (moved under one temporary folder), against each database's commands
    // played alone.
    let shared = tempfile::tempdir().unwrap();
    let mut differ = Vec::new();
    for (db, group) in by_database(&readme_scenario_commands()) {
        let file = db.rsplit('/').next().unwrap().to_owned();
        let play = |dir: &std::path::Path| -> Vec<String> {
            group
                .iter()
                .map(|command| {
                    let path = dir.join(&file);
                    let mut args: Vec<&str> = command
                        .iter()
                        .map(String::as_str)
                        .take_while(|a| *a != "--db")
                        .collect();
                    args.extend(["--json", "--db", path.to_str().unwrap()]);
                    let (ok, out, err) = candor(&args, "");
                    assert!(ok, "{command:?}: {err}");
                    assert!(!out.is_empty(), "{command:?} gave no actions");
                    out
                })
                .collect()
        };
        let alone = tempfile::tempdir().unwrap();
        let fresh = play(alone.path());
        let after_the_others = play(shared.path());
        if fresh != after_the_others {
            differ.push(format!(
                "{db}\nalone:\n{fresh:?}\nafter the scenarios before it:\n{after_the_others:?}"
            ));
        }
    }
    assert!(differ.is_empty(), "{}", differ.join("\n\n"));
}
