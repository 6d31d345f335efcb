//! Learning a preference from one correction: the next week, with another
//! medication and another activity, the robot's first hint follows it.

mod common;

use candor_agent::Action;
use candor_kb::read_term;
use common::session;

fn hint_texts(actions: &[Action]) -> Vec<(String, Option<String>)> {
    actions
        .iter()
        .filter_map(|a| match a {
            Action::Say { text, focus, .. } => Some((text.clone(), focus.clone())),
            _ => None,
        })
        .collect()
}

#[test]
fn one_correction_carries_over_to_a_new_week_by_analogy() {
    let dir = std::env::temp_dir().join(format!("candor-learning-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let db = dir.join("users.db");
    let _ = std::fs::remove_file(&db);

    // Week 1: the person corrects the robot about Levodopa before physical therapy.
    let mut week1 = session("correction/levodopa-closer.krf", Some(db.clone()));
    week1.handle_line(r#"{"t": 20.0, "event": "hesitated", "seconds": 16}"#, 1);
    let asked = week1.handle_line(
        r#"{"t": 24.0, "event": "said", "text": "No, don't put that pill in the morning. I want to take it in the afternoon."}"#,
        2,
    );
    assert!(
        asked.iter().any(|a| matches!(a, Action::Confirm { .. })),
        "{asked:?}"
    );
    week1.handle_line(r#"{"t": 27.0, "event": "said", "text": "yes"}"#, 3);
    drop(week1);

    // Week 2: Ropinirole before a Friday 6pm dance class, no stated preference for it.
    let mut week2 = session("analogy/new-week.krf", Some(db.clone()));
    let inferred = read_term(
        "(prefers user (medicationBeforeActivityBy Ropinirole 0))",
        "<t>",
    )
    .unwrap();
    let labels: Vec<String> = week2
        .kb()
        .supports(&inferred)
        .iter()
        .map(|s| s.label().to_string())
        .collect();
    assert_eq!(
        labels,
        ["Inferred by analogy"],
        "the preference was not inferred"
    );
    let actions = week2.handle_line(r#"{"t": 30.0, "event": "hesitated", "seconds": 16}"#, 1);
    let hints = hint_texts(&actions);
    assert!(
        hints.iter().any(|(text, focus)| text
            == "Try placing a Ropinirole pill in the evening on Friday."
            && focus.as_deref() == Some("(addPill Ropinirole 5 2)")),
        "{hints:?}"
    );

    // Without the correction, nothing is inferred and that hint is not given.
    let fresh = dir.join("fresh.db");
    let _ = std::fs::remove_file(&fresh);
    let mut control = session("analogy/new-week.krf", Some(fresh));
    assert!(!control.kb().contains(&inferred));
    let actions = control.handle_line(r#"{"t": 30.0, "event": "hesitated", "seconds": 16}"#, 1);
    assert!(
        !hint_texts(&actions)
            .iter()
            .any(|(_, focus)| focus.as_deref() == Some("(addPill Ropinirole 5 2)")),
        "{actions:?}"
    );
}
