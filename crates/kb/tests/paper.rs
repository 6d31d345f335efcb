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

#[test]
fn forward_chaining_leaves_rules_that_need_a_callers_bindings_to_backward_chaining() {
    let mut kb = paper_kb();
    let report = kb.derive().unwrap();
    assert!(
        report
            .backward_only
            .iter()
            .any(|r| r.contains("medication-rules.krf:8") && r.contains("(slotOfHour ?hour ?slot)")),
        "{:?}",
        report.backward_only
    );
    // What could run forward did: the activities' slots are stored facts now.
    let slot = read_term("(activityAt appt Wednesday noon)", "<t>").unwrap();
    assert!(kb.find(&slot).is_some());
    let rule = kb
        .rules()
        .into_iter()
        .find(|r| r.pred().name.as_str() == "beforeActivity")
        .unwrap();
    assert_eq!(
        rule.microtheory.map(|m| m.as_str()),
        Some("PillSortingRules")
    );
}

#[test]
fn clock_hours_of_parts_of_the_day_simply_fail() {
    let kb = paper_kb();
    let goal = read_term("(clockHour afternoon ?h)", "<t>").unwrap();
    assert!(kb.query(&goal).unwrap().is_empty());
}

#[test]
fn why_not_follows_the_rule_that_got_furthest() {
    let mut kb = paper_kb();
    kb.load_str("(<- (onDate ?pill ?day) (pillAt ?pill ?day ?slot))\n(<- (onDate ?pill ?day) (beforeActivity ?pill ?day ?slot ?activity) (pillAt ?pill ?day ?slot))", "<why-not>").unwrap();
    let goal = read_term("(onDate Levodopa Friday)", "<t>").unwrap();
    let why = kb.why_not(&goal).unwrap().unwrap();
    assert_eq!(why.failed.to_string(), "(pillAt Levodopa Friday evening)");
}
