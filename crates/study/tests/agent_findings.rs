//! What the study found wrong in the agent, each as the smallest case and
//! events that show it, played through the session as `candor run` plays
//! them. Each test states the behaviour the agent owes.

use std::path::{Path, PathBuf};

use candor_agent::{Action, Event};
use candor_study::agent::Mind;

fn findings() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/findings")
}

/// Plays a finding's events; returns each event with the actions it got.
fn play(name: &str) -> Vec<(Event, Vec<Action>)> {
    let knowledge = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting");
    let mind = Mind::new(&knowledge).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.sqlite");
    let case = findings().join(format!("{name}.krf"));
    let mut week = mind.open(&case, Some(&db), "finding").unwrap();
    let events = std::fs::read_to_string(findings().join(format!("{name}.events.jsonl"))).unwrap();
    events
        .lines()
        .map(|line| {
            let event: Event = serde_json::from_str(line).unwrap();
            let actions = week.handle(&event);
            (event, actions)
        })
        .collect()
}

#[test]
fn a_dose_in_the_slot_of_an_activity_too_early_for_the_distance_is_not_taken_out() {
    for (event, actions) in play("too-early-activity") {
        for action in &actions {
            if let Action::Say {
                focus: Some(focus), ..
            } = action
            {
                assert_ne!(
                    focus, "(removePill Levodopa 1 0)",
                    "after {event:?} the robot takes out Monday's only dose before the therapy"
                );
            }
        }
    }
}

#[test]
fn a_request_for_help_is_answered_while_the_week_is_not_sorted() {
    let played = play("silent-help");
    let (event, actions) = played.last().unwrap();
    assert!(
        !actions.is_empty(),
        "the robot said nothing to {event:?} with Wednesday's Atorvastatin missing"
    );
}
