//! The paper's beforeActivity query on the bundled pill-sorting knowledge.

use std::path::Path;

use candor_kb::{read_term, Context, Step};

fn paper_kb() -> Context {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut kb = Context::new();
    for file in [
        "knowledge/pill-sorting/vocabulary.krf",
        "knowledge/pill-sorting/medication-rules.krf",
        "scenarios/paper/state8.krf",
    ] {
        kb.load_file(root.join(file)).unwrap();
    }
    kb
}

#[test]
fn before_activity_gives_wednesday_morning_and_friday_evening() {
    let kb = paper_kb();
    let goal = read_term("(beforeActivity ?pill ?day ?slot ?activity)", "<test>").unwrap();
    let answers = kb.query(&goal).unwrap();
    let mut found: Vec<String> = answers
        .iter()
        .map(|a| {
            ["pill", "day", "slot", "activity"]
                .map(|v| a.binding(v).unwrap().to_string())
                .join(" ")
        })
        .collect();
    found.sort();
    assert_eq!(
        found,
        [
            "Levodopa Friday evening class",
            "Levodopa Wednesday morning appt"
        ]
    );
    for answer in &answers {
        let trace = answer.proofs[0].trace();
        let day = answer.binding("day").unwrap().to_string();
        let activity = answer.binding("activity").unwrap().to_string();
        assert!(
            trace.contains(&format!("(onDay {activity} {day})"), "calendar"),
            "{trace}"
        );
        assert!(
            trace.contains(
                "(prefers user (medicationBeforeActivityBy Levodopa 1))",
                "Given preference"
            ),
            "{trace}"
        );
        assert!(matches!(answer.proofs[0].step, Step::Rule { .. }));
    }
}

#[test]
fn a_different_preference_in_a_child_context_moves_the_slot() {
    let parent = std::sync::Arc::new(paper_kb());
    let mut what_if = Context::child(&parent);
    let old = read_term(
        "(prefers user (medicationBeforeActivityBy Levodopa 1))",
        "<t>",
    )
    .unwrap();
    assert!(what_if.retract(&old));
    what_if
        .load_str(
            "(source \"Given preference\") (prefers user (medicationBeforeActivityBy Levodopa 0))",
            "<what-if>",
        )
        .unwrap();
    let goal = read_term("(beforeActivity Levodopa Wednesday ?slot appt)", "<t>").unwrap();
    let slots: Vec<String> = what_if
        .query(&goal)
        .unwrap()
        .iter()
        .map(|a| a.binding("slot").unwrap().to_string())
        .collect();
    assert_eq!(slots, ["noon"]);
    // The parent is untouched.
    let slots: Vec<String> = parent
        .query(&goal)
        .unwrap()
        .iter()
        .map(|a| a.binding("slot").unwrap().to_string())
        .collect();
    assert_eq!(slots, ["morning"]);
}
