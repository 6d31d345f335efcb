//! A session over the real knowledge, the paper's case, the real planner and
//! Hint Engine, and a real user database.

mod common;

use candor_agent::store::UserStore;
use candor_agent::{Action, Session};
use candor_kb::read_term;

fn said(session: &mut Session, t: f64, text: &str) -> Vec<Action> {
    session.handle_line(
        &serde_json::json!({"t": t, "event": "said", "text": text}).to_string(),
        1,
    )
}

fn texts(actions: &[Action]) -> Vec<String> {
    actions
        .iter()
        .map(|a| match a {
            Action::Say { text, .. }
            | Action::Confirm { text, .. }
            | Action::Ask { text, .. }
            | Action::Explain { text, .. } => text.clone(),
            Action::Error { message, .. } => format!("error: {message}"),
            Action::Point { point, .. } => format!("point {} {}", point.day, point.slot),
        })
        .collect()
}

#[test]
fn the_proof_of_concept_hint_is_directive_and_removes_the_wednesday_levodopa() {
    let mut session = common::session("paper/state8.krf", None);
    let actions = session.handle_line(r#"{"t": 45.0, "event": "hesitated", "seconds": 8}"#, 1);
    let [Action::Say {
        text, level, focus, ..
    }] = actions.as_slice()
    else {
        panic!("expected one hint, got {actions:?}")
    };
    assert_eq!(text, "Try removing a Levodopa from Wednesday.");
    assert_eq!(level.as_deref(), Some("directive"));
    assert_eq!(focus.as_deref(), Some("(removePill Levodopa 3 1)"));
    // The same hint is not repeated at every tick.
    assert!(session
        .handle_line(r#"{"t": 46.0, "event": "tick"}"#, 2)
        .is_empty());
}

#[test]
fn a_confirmed_correction_is_stored_first_then_used_for_the_next_hint() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let mut session = common::session("paper/state8.krf", Some(db.clone()));
    let confirm = said(
        &mut session,
        10.0,
        "I like to take my Levodopa right before exercise.",
    );
    let [Action::Confirm { text, term, .. }] = confirm.as_slice() else {
        panic!("expected a confirmation, got {confirm:?}")
    };
    assert_eq!(
        text,
        "So you prefer to take Levodopa right before an activity?"
    );
    assert_eq!(
        term,
        "(prefers user (medicationBeforeActivityBy Levodopa 0))"
    );

    let yes = said(&mut session, 12.0, "yes");
    assert_eq!(texts(&yes)[0], "Okay, I'll remember that.");
    let new = read_term(
        "(prefers user (medicationBeforeActivityBy Levodopa 0))",
        "<t>",
    )
    .unwrap();
    let old = read_term(
        "(prefers user (medicationBeforeActivityBy Levodopa 1))",
        "<t>",
    )
    .unwrap();
    assert!(session.kb().contains(&new) && !session.kb().contains(&old));
    let labels: Vec<String> = session
        .kb()
        .supports(&new)
        .iter()
        .map(|s| s.label().to_string())
        .collect();
    assert_eq!(labels, ["Given preference"]);

    assert_eq!(common::stored_preferences(&db), [new.to_string()]);

    // With Levodopa right before the activity the Wednesday noon pill stays,
    // and the next step is Friday at bedtime.
    let help = said(&mut session, 20.0, "I'm stuck");
    let hint = help.iter().find_map(|a| match a {
        Action::Say {
            focus: Some(f),
            text,
            ..
        } => Some((f.clone(), text.clone())),
        _ => None,
    });
    assert_eq!(
        hint,
        Some((
            "(addPill Levodopa 5 3)".to_string(),
            "Try placing a Levodopa pill at bedtime on Friday.".to_string()
        ))
    );
    drop(session);

    // A new session for the same person starts from the stored preference.
    let again = common::session("paper/state8.krf", Some(db));
    assert!(again.kb().contains(&new) && !again.kb().contains(&old));
}

#[test]
fn a_refused_confirmation_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let mut session = common::session("paper/state8.krf", Some(db.clone()));
    said(&mut session, 1.0, "I'd rather do one day at a time.");
    let no = said(&mut session, 2.0, "no");
    assert_eq!(texts(&no), ["Okay, I'll leave it as it was."]);
    let order = read_term("(prefers user (sortOrder byMedication))", "<t>").unwrap();
    assert!(session.kb().contains(&order));
    let mut store = UserStore::open(&db).unwrap();
    let user = store.person("user").unwrap();
    assert!(store.history(user).unwrap().is_empty());
}

#[test]
fn a_calendar_correction_is_confirmed_then_replaces_the_time() {
    let mut session = common::session("paper/state8.krf", None);
    let confirm = said(&mut session, 5.0, "No, my physical therapy is at 3pm.");
    assert_eq!(
        texts(&confirm),
        ["So you have a physical therapy appointment at 3pm on Wednesday?"]
    );
    let yes = said(&mut session, 6.0, "yes");
    assert_eq!(texts(&yes)[0], "Okay, I've changed your calendar.");
    let new = read_term(r#"(atTime appt "3pm")"#, "<t>").unwrap();
    let old = read_term(r#"(atTime appt "1pm")"#, "<t>").unwrap();
    assert!(session.kb().contains(&new) && !session.kb().contains(&old));
    let labels: Vec<String> = session
        .kb()
        .supports(&new)
        .iter()
        .map(|s| s.label().to_string())
        .collect();
    assert_eq!(labels, ["calendar"]);
}

#[test]
fn unknown_medications_and_positions_get_a_clarifying_question() {
    let mut session = common::session("paper/state8.krf", None);
    let cases = [
        (
            r#"{"t":1,"event":"placed","med":"Aspirin","day":"Monday","slot":"noon"}"#,
            "I don't know a medication called Aspirin. Which one do you mean?",
        ),
        (
            r#"{"t":2,"event":"placed","med":"Levodopa","day":"Funday","slot":"noon"}"#,
            "I don't know the day Funday. Which day do you mean?",
        ),
        (
            r#"{"t":3,"event":"removed","med":"levodopa","day":"wed","slot":"brunch"}"#,
            "I don't know the time of day brunch. Is it morning, noon, evening or bedtime?",
        ),
        (
            r#"{"t":4,"event":"removed","med":"VitaminD","day":"Monday","slot":"bedtime"}"#,
            "I don't see a Vitamin D at bedtime on Monday. Which one did you take out?",
        ),
    ];
    for (line, question) in cases {
        let actions = session.handle_line(line, 1);
        assert!(
            matches!(&actions[..], [Action::Ask { text, .. }] if text == question),
            "{line}: {actions:?}"
        );
    }
    assert_eq!(session.grid().pills(), 8);
}

#[test]
fn words_for_medications_days_and_slots_are_understood_in_events() {
    let mut session = common::session("paper/state8.krf", None);
    session.handle_line(
        r#"{"t":1,"event":"placed","med":"levodopa","day":"fri","slot":"evening"}"#,
        1,
    );
    let fact = read_term("(pillAt Levodopa Friday evening)", "<t>").unwrap();
    assert!(session.kb().contains(&fact));
    let labels: Vec<String> = session
        .kb()
        .supports(&fact)
        .iter()
        .map(|s| s.label().to_string())
        .collect();
    assert_eq!(labels, ["Observed"]);
    session.handle_line(
        r#"{"t":2,"event":"removed","med":"Levodopa","day":"Friday","slot":"evening"}"#,
        2,
    );
    assert!(!session.kb().contains(&fact));
}

#[test]
fn a_malformed_line_gets_an_error_naming_it_and_the_session_goes_on() {
    let mut session = common::session("paper/state8.krf", None);
    let bad = session.handle_line("{\"t\": 3, \"event\": ", 7);
    assert!(
        matches!(&bad[..], [Action::Error { line: Some(7), .. }]),
        "{bad:?}"
    );
    let good = session.handle_line(r#"{"t": 45.0, "event": "hesitated", "seconds": 8}"#, 8);
    assert_eq!(texts(&good), ["Try removing a Levodopa from Wednesday."]);
}

#[test]
fn every_event_and_action_is_logged() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let mut session = common::session("paper/state8.krf", Some(db.clone()));
    session.handle_line("garbage", 1);
    session.handle_line(r#"{"t": 45.0, "event": "hesitated", "seconds": 8}"#, 2);
    drop(session);
    let store = UserStore::open(&db).unwrap();
    let conn_log = store.cases().unwrap();
    assert!(conn_log.is_empty());
    let logged = store.all_log().unwrap();
    let kinds: Vec<&str> = logged.iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(kinds, ["event", "action", "event", "action"]);
    assert_eq!(logged[0].1, "garbage");
    assert!(logged[3]
        .1
        .contains("Try removing a Levodopa from Wednesday."));
}

#[test]
fn the_planner_gives_the_papers_plan_and_alternative() {
    let mut session = common::session("paper/state8.krf", None);
    let main = session.plan().unwrap().plan.to_term("planFor");
    assert_eq!(
        main.to_string(),
        "(planFor state8 ((preference beforeActivity 1)) ((removePill Levodopa 3 1) (addPill Levodopa 3 0) (addPill Levodopa 5 2)))"
    );
    let full = session.plans_with_alternatives().unwrap();
    assert_eq!(full.main.to_term("planFor"), main);
    let alternatives: Vec<(String, String)> = full
        .alternatives
        .iter()
        .map(|a| {
            (
                a.to_term("alternativePlanFor").to_string(),
                a.deciding.as_ref().unwrap().to_string(),
            )
        })
        .collect();
    assert_eq!(
        alternatives,
        [(
            "(alternativePlanFor state8 ((preference beforeActivity 0)) ((addPill Levodopa 5 3)))"
                .to_string(),
            "(prefers user (medicationBeforeActivityBy Levodopa 0))".to_string()
        )]
    );
    assert_eq!(
        full.main
            .deciding
            .as_ref()
            .map(|d| d.to_string())
            .as_deref(),
        Some("(prefers user (medicationBeforeActivityBy Levodopa 1))")
    );
}

#[test]
fn a_confirmed_time_of_day_moves_the_dose_within_the_prescription() {
    let mut session = common::session("medication-knowledge/vitamin-d-at-bedtime.krf", None);
    said(
        &mut session,
        1.0,
        "No, I prefer to take Vitamin D at bedtime.",
    );
    said(&mut session, 2.0, "yes");
    let preference = read_term("(prefers user (takenAt VitaminD bedtime))", "<t>").unwrap();
    let labels: Vec<String> = session
        .kb()
        .supports(&preference)
        .iter()
        .map(|s| s.label().to_string())
        .collect();
    assert_eq!(labels, ["Given preference"]);
    // The prescription's own time stays known; the schedule follows the
    // person, one dose a day as prescribed.
    let prescribed = read_term("(takenAt VitaminD morning)", "<t>").unwrap();
    assert!(session.kb().contains(&prescribed));
    let goal = read_term("(scheduledAt VitaminD ?slot)", "<t>").unwrap();
    let scheduled: Vec<String> = session
        .kb()
        .query(&goal)
        .unwrap()
        .iter()
        .filter_map(|a| a.binding("slot").map(|t| t.to_string()))
        .collect();
    assert_eq!(scheduled, ["bedtime"]);
    let plan = session.plan().expect("a plan");
    assert!(
        plan.steps
            .contains(&read_term("(removePill VitaminD 0 0)", "<t>").unwrap()),
        "{:?}",
        plan.steps
    );
}

#[test]
fn help_that_keeps_failing_ends_in_a_demonstration_that_points_at_the_step() {
    let mut session = common::session("paper/state8.krf", None);
    let script = [
        r#"{"t": 20.0, "event": "hesitated", "seconds": 30}"#,
        r#"{"t": 40.0, "event": "hesitated", "seconds": 40}"#,
        r#"{"t": 60.0, "event": "said", "text": "I am stuck, show me"}"#,
    ];
    let mut hints = Vec::new();
    for (n, line) in script.iter().enumerate() {
        for action in session.handle_line(line, n + 1) {
            if let Action::Say {
                level, point, text, ..
            } = action
            {
                hints.push((level.unwrap_or_default(), point, text));
            }
        }
    }
    let levels: Vec<&str> = hints.iter().map(|h| h.0.as_str()).collect();
    assert_eq!(levels.last(), Some(&"demonstration"), "{hints:?}");
    // The assistance model's top level is spoken from the lexicon's own
    // demonstration templates, and points where the step is.
    let (_, point, text) = hints.last().unwrap();
    assert_eq!(
        text,
        "Try removing a Levodopa from here, at noon on Wednesday."
    );
    let point = point.as_ref().expect("a demonstration points");
    assert_eq!(
        (point.day.as_str(), point.slot.as_str()),
        ("Wednesday", "noon")
    );
}

#[test]
fn a_medication_the_robot_does_not_know_is_named_back_not_replaced_by_the_focus() {
    let mut session = common::session("paper/state8.krf", None);
    let heard = said(&mut session, 1.0, "I prefer to take aspirin at bedtime");
    let heard = texts(&heard);
    assert!(
        heard.iter().any(|t| t.contains("aspirin"))
            && !heard.iter().any(|t| t.contains("Levodopa")),
        "{heard:?}"
    );
    // Nothing was put to the person to confirm, so "yes" changes nothing.
    assert!(texts(&said(&mut session, 2.0, "yes")).is_empty());
}

#[test]
fn a_preferred_time_the_prescription_does_not_allow_is_refused_with_its_reason() {
    let mut session = common::session("food/metformin-with-meals.krf", None);
    let heard = texts(&said(
        &mut session,
        1.0,
        "I prefer to take Metformin at bedtime",
    ));
    assert_eq!(
        heard,
        ["Metformin is prescribed in the evening, so I'll keep it there rather than at bedtime."]
    );
    assert!(texts(&said(&mut session, 2.0, "yes")).is_empty());
}

#[test]
fn a_yes_the_database_cannot_store_yet_keeps_the_question_and_counts_once_it_can() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let mut session = common::session("paper/state8.krf", Some(db.clone()));
    let confirm = said(
        &mut session,
        10.0,
        "I like to take my Levodopa right before exercise.",
    );
    assert!(
        matches!(confirm.as_slice(), [Action::Confirm { .. }]),
        "{confirm:?}"
    );
    let preference = read_term(
        "(prefers user (medicationBeforeActivityBy Levodopa 0))",
        "<t>",
    )
    .unwrap();

    // Another program holds the database for longer than the store waits.
    let other = rusqlite::Connection::open(&db).unwrap();
    other.execute_batch("BEGIN EXCLUSIVE").unwrap();
    let locked = said(&mut session, 12.0, "yes");
    let message = locked
        .iter()
        .find_map(|a| match a {
            Action::Error { message, .. } => Some(message.clone()),
            _ => None,
        })
        .unwrap_or_else(|| panic!("expected an error, got {locked:?}"));
    assert!(message.contains("locked"), "{message}");
    assert!(
        !texts(&locked).iter().any(|t| t.contains("remember")),
        "nothing stored, so nothing promised: {locked:?}"
    );
    assert!(!session.kb().contains(&preference));
    other.execute_batch("ROLLBACK").unwrap();
    drop(other);

    // The question still stands: the next "yes" stores it.
    let yes = said(&mut session, 14.0, "yes");
    assert_eq!(texts(&yes)[0], "Okay, I'll remember that.");
    assert!(session.kb().contains(&preference));
    assert_eq!(common::stored_preferences(&db), [preference.to_string()]);
}
