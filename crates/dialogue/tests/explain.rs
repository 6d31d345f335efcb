//! Explanations from their facts: the paper's sentences.

use std::path::Path;

use candor_dialogue::{explain, Lexicon};
use candor_kb::{read_term, Term};

fn lexicon() -> Lexicon {
    Lexicon::load_knowledge_dir(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting"),
    )
    .expect("the lexicon loads")
}

fn terms(texts: &[&str]) -> Vec<Term> {
    texts
        .iter()
        .map(|t| read_term(t, "<test>").unwrap())
        .collect()
}

fn papers_facts(distance: i64) -> Vec<Term> {
    let preference = format!("(prefers user (medicationBeforeActivityBy Levodopa {distance}))");
    terms(&[
        "(takenBeforeActivity Levodopa)",
        "(isa appt PhysicalTherapy)",
        "(atTime appt \"1pm\")",
        "(onDay appt Wednesday)",
        &preference,
    ])
}

#[test]
fn the_papers_explanation_is_said_word_for_word() {
    let lexicon = lexicon();
    let conclusion = read_term("(inSlot Levodopa Wednesday morning)", "<test>").unwrap();
    let said = explain(&lexicon, &papers_facts(1), &conclusion).unwrap();
    assert_eq!(
        said.text,
        "Levodopa needs to be taken before any physical activity, and you have a physical therapy \
         appointment at 1pm on Wednesday. Since you prefer to take it a few hours before activity, \
         you should take it in the morning."
    );
    assert_eq!(said.spoken.len(), 5);
    assert!(said.unspoken.is_empty());
}

#[test]
fn distances_read_from_the_lexicon() {
    let lexicon = lexicon();
    let noon = read_term("(addPill Levodopa 3 1)", "<test>").unwrap();
    let said = explain(&lexicon, &papers_facts(0), &noon).unwrap();
    assert!(
        said.text.ends_with("Since you prefer to take it immediately before activity, you should take it in the afternoon."),
        "{}",
        said.text
    );
    let morning = read_term("(inSlot Levodopa Wednesday morning)", "<test>").unwrap();
    for far in [2, 5] {
        let said = explain(&lexicon, &papers_facts(far), &morning).unwrap();
        assert!(said.text.contains("well before activity"), "{}", said.text);
    }
}

#[test]
fn facts_without_a_template_are_returned_unspoken() {
    let lexicon = lexicon();
    let mut facts = papers_facts(1);
    facts.extend(terms(&[
        "(genls PhysicalTherapy PhysicalActivity)",
        "(IsA Wednesday weekday)",
    ]));
    let conclusion = read_term("(inSlot Levodopa Wednesday morning)", "<test>").unwrap();
    let said = explain(&lexicon, &facts, &conclusion).unwrap();
    assert_eq!(
        said.unspoken,
        terms(&[
            "(genls PhysicalTherapy PhysicalActivity)",
            "(IsA Wednesday weekday)"
        ])
    );
}

#[test]
fn an_explanation_without_reasons_or_preferences_still_reads() {
    let lexicon = lexicon();
    let conclusion = read_term("(takenAt VitaminD morning)", "<test>").unwrap();
    let only = explain(
        &lexicon,
        &terms(&["(prefers user (takenAt VitaminD morning))"]),
        &conclusion,
    )
    .unwrap();
    assert_eq!(
        only.text,
        "Since you prefer to take it in the morning, you should take it in the morning."
    );
    let reason = explain(
        &lexicon,
        &terms(&["(takenAt VitaminD morning)"]),
        &conclusion,
    )
    .unwrap();
    assert_eq!(
        reason.text,
        "Vitamin D is taken in the morning, so you should take it in the morning."
    );
    assert!(explain(&lexicon, &[], &read_term("(nonsense)", "<t>").unwrap()).is_err());
}
