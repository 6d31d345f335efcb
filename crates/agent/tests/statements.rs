//! Learning from a stated preference: the person says how they take
//! Levodopa and confirms it, and the next week, with another medication and
//! another activity, the robot places it by analogy instead of asking how
//! long before.

mod common;

use std::path::{Path, PathBuf};

use candor_agent::learning::Learning;
use candor_agent::Action;
use candor_kb::{read_term, Term};
use candor_prefs::PrefsKnowledge;
use common::{knowledge, session};

fn term(text: &str) -> Term {
    read_term(text, "<test>").unwrap()
}

fn said(t: f64, text: &str) -> String {
    format!(r#"{{"t": {t:.1}, "event": "said", "text": "{text}"}}"#)
}

fn texts(actions: &[Action]) -> Vec<String> {
    actions
        .iter()
        .filter_map(|a| match a {
            Action::Say { text, .. } | Action::Confirm { text, .. } | Action::Ask { text, .. } => {
                Some(text.clone())
            }
            _ => None,
        })
        .collect()
}

/// The Preference Reasoner the session opens on `db` for the person "user".
fn learning(db: &Path) -> Learning {
    Learning::open(PrefsKnowledge::load_dir(knowledge()).unwrap(), db, "user").unwrap()
}

/// A new user database in a folder of its own, named by `tag` and this process.
fn empty_database(tag: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let db = dir.join("users.db");
    let _ = std::fs::remove_file(&db);
    (dir, db)
}

#[test]
fn a_stated_preference_carries_over_to_a_new_week_by_analogy() {
    let (dir, db) = empty_database("candor-statements");
    let stated = term("(prefers user (medicationBeforeActivityBy Levodopa 0))");
    let ropinirole = term("(prefers user (medicationBeforeActivityBy Ropinirole 0))");

    // Week 1: no preference for Levodopa; the person states one and confirms it.
    let mut week1 = session(
        "stated-preference/levodopa-right-before.krf",
        Some(db.clone()),
    );
    let asked = week1.handle_line(&said(10.0, "I take Levodopa right before my therapy."), 1);
    assert!(
        asked
            .iter()
            .any(|a| matches!(a, Action::Confirm { term, .. } if term == &stated.to_string())),
        "{asked:?}"
    );
    let kept = week1.handle_line(&said(13.0, "yes"), 2);
    assert!(week1.kb().contains(&stated), "{kept:?}");
    drop(week1);

    // Week 2: Ropinirole before a Friday 6pm dance class, nothing stated for it.
    let mut week2 = session("analogy/new-week.krf", Some(db.clone()));
    let labels: Vec<String> = week2
        .kb()
        .supports(&ropinirole)
        .iter()
        .map(|s| s.label().to_string())
        .collect();
    assert_eq!(labels, ["Inferred by analogy"], "not inferred");
    let raw = week2.handle_line(r#"{"t": 30.0, "event": "hesitated", "seconds": 16}"#, 1);
    let hints = texts(&raw);
    assert!(
        hints.contains(&"Try placing a Ropinirole pill in the evening on Friday.".to_string()),
        "{hints:?}"
    );
    assert!(
        !hints.iter().any(|t| t.contains("How long before")),
        "{hints:?}"
    );
    // "Why?" rests the hint on the preference drawn by analogy.
    let why = week2.handle_line(&said(35.0, "Why?"), 2);
    assert!(
        why.iter().any(|a| matches!(a, Action::Explain { trace, .. }
            if trace.iter().any(|(_, source)| source == "Inferred by analogy"))),
        "{why:?}"
    );

    // Without the statement, the same week asks how long before instead.
    let fresh = dir.join("fresh.db");
    let _ = std::fs::remove_file(&fresh);
    let mut control = session("analogy/new-week.krf", Some(fresh));
    assert!(!control.kb().contains(&ropinirole));
    let asked =
        texts(&control.handle_line(r#"{"t": 30.0, "event": "hesitated", "seconds": 16}"#, 1));
    assert!(
        !asked.contains(&"Try placing a Ropinirole pill in the evening on Friday.".to_string()),
        "{asked:?}"
    );
    assert!(
        asked.iter().any(|t| t.starts_with("How long before")),
        "{asked:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_preference_no_case_can_carry_is_not_learned() {
    let (dir, db) = empty_database("candor-statements-none");
    let week1 = session(
        "stated-preference/levodopa-right-before.krf",
        Some(db.clone()),
    );
    let mut learning = learning(&db);
    assert!(!learning
        .learn_statement(week1.kb(), &term("(prefers user (sortOrder byDay))"))
        .unwrap());
    assert!(learning
        .learn_statement(week1.kb(), &term("(medicationBeforeActivityBy Levodopa 0)"))
        .is_err());
    let _ = std::fs::remove_dir_all(&dir);
}
