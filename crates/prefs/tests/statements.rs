//! Stated, contradicting, confirmed and corrected preferences, and how their
//! sources are explained.

use candor_kb::{read_term, Term};
use candor_prefs::{
    MemoryStore, PreferenceStore, PrefsKnowledge, Provenance, Reasoner, Statement, GIVEN_PREFERENCE,
};

const DOMAIN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");
/// Monday 8 December 2025, 09:00 UTC.
const MONDAY: f64 = 1_765_184_400.0;
const DAY: f64 = 86_400.0;

fn term(text: &str) -> Term {
    read_term(text, "<test>").unwrap()
}

fn reasoner() -> Reasoner<MemoryStore> {
    Reasoner::new(
        PrefsKnowledge::load_dir(DOMAIN).unwrap(),
        MemoryStore::new(),
    )
}

#[test]
fn two_stated_distances_for_one_medication_make_a_question() {
    let mut r = reasoner();
    let right_before = term("(prefers user (medicationBeforeActivityBy Levodopa 0))");
    let hours_before = term("(prefers user (medicationBeforeActivityBy Levodopa 1))");
    r.state("ann", right_before.clone(), "right before exercise", MONDAY)
        .unwrap();
    let outcome = r
        .state(
            "ann",
            hours_before.clone(),
            "a few hours before",
            MONDAY + DAY,
        )
        .unwrap();
    let Statement::Ask(question) = outcome else {
        panic!("no question: {outcome:?}")
    };
    assert_eq!(
        question.text,
        "Which holds: you prefer to take Levodopa immediately before activity, \
         or you prefer to take Levodopa a few hours before activity?"
    );
    assert_eq!(
        question.options,
        [right_before.clone(), hours_before.clone()]
    );
    // Nothing changed until the person answers.
    let held: Vec<Term> = r
        .preferences("ann")
        .unwrap()
        .into_iter()
        .map(|p| p.term)
        .collect();
    assert_eq!(held, std::slice::from_ref(&right_before));

    // The answer: the second holds.
    let overrode = r
        .confirm("ann", hours_before.clone(), MONDAY + 2.0 * DAY)
        .unwrap();
    assert_eq!(overrode, std::slice::from_ref(&right_before));
    let why = r.explain("ann", &hours_before, MONDAY + 2.0 * DAY).unwrap();
    assert_eq!(
        why.text,
        "You confirmed on Wednesday that you prefer to take Levodopa a few hours before activity."
    );
    assert_eq!(why.label, GIVEN_PREFERENCE);
    // The overridden one stays in the history, retired.
    let history = r.store().history("ann").unwrap();
    assert!(history
        .iter()
        .any(|p| p.term == right_before && p.retired_at.is_some()));
}

#[test]
fn different_medications_do_not_contradict() {
    let mut r = reasoner();
    r.state(
        "ann",
        term("(prefers user (medicationBeforeActivityBy Levodopa 0))"),
        "",
        MONDAY,
    )
    .unwrap();
    let outcome = r
        .state(
            "ann",
            term("(prefers user (medicationBeforeActivityBy Ropinirole 1))"),
            "",
            MONDAY,
        )
        .unwrap();
    assert_eq!(outcome, Statement::Recorded { overrode: vec![] });
    assert_eq!(r.preferences("ann").unwrap().len(), 2);
}

#[test]
fn a_stated_preference_is_explained_by_the_weekday_it_was_said() {
    let mut r = reasoner();
    let p = term("(prefers user (medicationBeforeActivityBy Levodopa 0))");
    r.state(
        "ann",
        p.clone(),
        "I like to take my Levodopa right before exercise",
        MONDAY,
    )
    .unwrap();
    let why = r.explain("ann", &p, MONDAY + 3.0 * DAY).unwrap();
    assert_eq!(
        why.text,
        "You told me on Monday that you prefer to take Levodopa immediately before activity."
    );
    let record = &r.preferences("ann").unwrap()[0];
    assert_eq!(
        record.provenance,
        Provenance::Stated {
            said: "I like to take my Levodopa right before exercise".into()
        }
    );
}

#[test]
fn what_is_not_a_preference_is_refused_with_its_reason() {
    let mut r = reasoner();
    let err = r
        .state("ann", term("(isa Levodopa Medication)"), "", MONDAY)
        .unwrap_err();
    assert!(
        err.to_string().contains("does not start with prefers"),
        "{err}"
    );
    let err = r
        .explain("ann", &term("(prefers user (sortOrder byDay))"), MONDAY)
        .unwrap_err();
    assert!(
        err.to_string().contains("holds no such preference"),
        "{err}"
    );
}

#[test]
fn what_the_person_says_is_understood_then_weighed_against_what_they_said_before() {
    use candor_dialogue::{understand, DialogueContext, Lexicon};
    let lexicon = Lexicon::load_file(format!("{DOMAIN}/lexicon.krf")).unwrap();
    let heard = |text: &str| understand(&lexicon, text, &DialogueContext::new()).term;
    let mut r = reasoner();
    let first = "I like to take my Levodopa right before exercise.";
    let outcome = r.state("ann", heard(first), first, MONDAY).unwrap();
    assert_eq!(outcome, Statement::Recorded { overrode: vec![] });
    let second = "I prefer to take Levodopa well before exercise.";
    let Statement::Ask(question) = r.state("ann", heard(second), second, MONDAY).unwrap() else {
        panic!("no question")
    };
    assert_eq!(
        question.text,
        "Which holds: you prefer to take Levodopa immediately before activity, \
         or you prefer to take Levodopa well before activity?"
    );
}
