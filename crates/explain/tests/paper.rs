//! The paper's proof of concept: "Why?" after "Try removing a Levodopa from Wednesday."

mod common;

use candor_explain::Outcome;
use common::*;

#[test]
fn the_papers_trace_justification_and_triples() {
    let explainer = explainer();
    let answers = explainer
        .explain(
            &state8(),
            &term("(onDate Levodopa Wednesday)"),
            &paper_plan(),
            3,
        )
        .unwrap();
    assert_eq!(answers.len(), 1);
    let Outcome::Justified(explanations) = &answers[0].outcome else {
        panic!("not justified: {:?}", answers[0]);
    };
    let best = &explanations[0];
    let trace = best.trace.to_string();
    println!("{trace}");
    for line in [
        "[(IsA Levodopa pill), 'Given']",
        "[(IsA Wednesday weekday), 'ConceptNet']",
        "[(prefers user (before pill activity)), 'Given preference']",
        "[(IsA appt activity), 'Given knowledge']",
        "[(atTime appt \"1pm\"), 'calendar']",
        "[(onDay appt Wednesday), 'calendar']",
        "[(atTime appt afternoon), 'Rule fired']",
    ] {
        assert!(
            trace.lines().any(|l| l == line),
            "{line} missing from\n{trace}"
        );
    }
    let justification: Vec<String> = best.justification.iter().map(|t| t.to_string()).collect();
    assert_eq!(
        justification,
        ["(onDay pill Wednesday)", "(beforeTime pill afternoon)"]
    );
    let mut triples: Vec<String> = best.triples.iter().map(|t| t.to_string()).collect();
    triples.sort();
    let mut expected = vec![
        "(prefers user (before pill activity))",
        "(IsA appt activity)",
        "(atTime appt \"1pm\")",
        "(onDay appt Wednesday)",
        "(IsA \"1pm\" afternoon)",
    ];
    expected.sort();
    assert_eq!(triples, expected);
    println!("{}", best.english);
}

#[test]
fn the_intro_dialogue_for_preference_one() {
    // "Try placing a Levodopa pill in the morning on Wednesday." "Why?"
    let answers = explainer()
        .explain(
            &case("scenarios/paper/intro-before1.krf"),
            &term("(inSlot Levodopa Wednesday morning)"),
            &candor_explain::PlanContext::new(),
            1,
        )
        .unwrap();
    assert_eq!(
        answers[0].english,
        "Levodopa needs to be taken before any physical activity, and you have a physical therapy \
         appointment at 1pm on Wednesday. Since you prefer to take it a few hours before activity, \
         you should take it in the morning."
    );
}

#[test]
fn the_intro_dialogue_for_preference_zero() {
    let answers = explainer()
        .explain(
            &case("scenarios/paper/intro-before0.krf"),
            &term("(inSlot Levodopa Wednesday noon)"),
            &candor_explain::PlanContext::new(),
            1,
        )
        .unwrap();
    assert_eq!(
        answers[0].english,
        "Levodopa needs to be taken before any physical activity, and you have a physical therapy \
         appointment at 1pm on Wednesday. Since you prefer to take it immediately before activity, \
         you should take it in the afternoon."
    );
}
