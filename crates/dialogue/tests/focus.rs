//! What "it" and "that pill" refer to, names the lexicon does not know, and
//! questions back with their answers: the contract of `DialogueContext`'s
//! focus and of the `ambiguous` term, at the level the agent meets it.

use std::path::Path;

use candor_dialogue::{clarify, say, understand, Act, DialogueContext, Lexicon, Placement};
use candor_kb::{read_term, Symbol};

fn knowledge(file: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../knowledge/pill-sorting")
            .join(file),
    )
    .unwrap()
}

fn lexicon() -> Lexicon {
    Lexicon::from_krf(&[
        (&knowledge("vocabulary.krf"), "vocabulary.krf"),
        (&knowledge("lexicon.krf"), "lexicon.krf"),
    ])
    .expect("the lexicon loads")
}

fn pill(med: &str, day: &str, slot: &str) -> Placement {
    Placement {
        med: Symbol::new(med),
        day: Symbol::new(day),
        slot: Symbol::new(slot),
    }
}

/// The robot hinted at Lisinopril, as the agent says it.
fn after_lisinopril_hint(lexicon: &Lexicon) -> DialogueContext {
    let hint = read_term("(addPill Lisinopril 1 0)", "<test>").unwrap();
    let level = lexicon.hint_level("directive").unwrap();
    let said = say(lexicon, &hint, level).unwrap();
    DialogueContext::new().after_saying(&said.text, hint)
}

fn heard(lexicon: &Lexicon, text: &str, context: &DialogueContext) -> (Act, String) {
    let got = understand(lexicon, text, context);
    (got.act, got.term.to_string())
}

#[test]
fn the_pill_just_handled_is_what_it_means_before_the_robots_last_hint() {
    let lexicon = lexicon();
    let hinted = after_lisinopril_hint(&lexicon);
    let placed = hinted
        .clone()
        .after_handling(pill("Levodopa", "Wednesday", "morning"));
    assert_eq!(
        heard(&lexicon, "Why?", &placed),
        (Act::Why, "(inSlot Levodopa Wednesday morning)".into())
    );
    assert_eq!(
        heard(
            &lexicon,
            "No, I take it a few hours before my therapy",
            &placed
        ),
        (
            Act::StatedPreference,
            "(prefers user (medicationBeforeActivityBy Levodopa 1))".into()
        )
    );
    // "Thanks" still acknowledges what the robot said.
    assert_eq!(
        heard(&lexicon, "thanks", &placed),
        (
            Act::Acknowledge,
            "(acknowledges user (addPill Lisinopril 1 0))".into()
        )
    );
    // Once the robot speaks again, its words are the focus.
    let spoken_again = placed.after_saying(
        "Try placing a Lisinopril pill in the morning on Monday.",
        read_term("(addPill Lisinopril 1 0)", "<test>").unwrap(),
    );
    assert_eq!(
        heard(&lexicon, "Why?", &spoken_again),
        (Act::Why, "(inSlot Lisinopril Monday morning)".into())
    );
}

#[test]
fn an_unknown_medication_is_never_the_one_in_focus() {
    let lexicon = lexicon();
    let hinted = after_lisinopril_hint(&lexicon);
    for (said, term) in [
        (
            "I prefer to take aspirin at bedtime",
            "(unknownMedication \"aspirin\")",
        ),
        (
            "I'd like my paracetamol with lunch",
            "(unknownMedication \"paracetamol\")",
        ),
        (
            "Where does the ibuprofen go?",
            "(unknownMedication \"ibuprofen\")",
        ),
        (
            "I take my blood pressure pill at noon",
            "(unknownMedication \"blood pressure\")",
        ),
    ] {
        let got = understand(&lexicon, said, &hinted);
        assert_eq!(
            (got.act, got.term.to_string()),
            (Act::Unknown, term.to_owned()),
            "{said}"
        );
        let text = clarify(&lexicon, &got.term).unwrap();
        assert!(
            text.starts_with("I don't know a medication called "),
            "{text}"
        );
    }
    // A known one is still understood, whatever the focus.
    assert_eq!(
        heard(&lexicon, "I prefer to take Metformin at bedtime", &hinted),
        (
            Act::StatedPreference,
            "(prefers user (takenAt Metformin bedtime))".into()
        )
    );
}

#[test]
fn it_with_nothing_in_focus_is_asked_back_and_the_answer_completes_it() {
    let lexicon = lexicon();
    let mut grid = DialogueContext::new();
    grid.grid = vec![pill("Levodopa", "Monday", "morning")];
    // The grid's last pill is the focus when nothing was said or handled.
    assert_eq!(
        heard(&lexicon, "I take it just before my walk", &grid),
        (
            Act::StatedPreference,
            "(prefers user (medicationBeforeActivityBy Levodopa 0))".into()
        )
    );
    let empty = DialogueContext::new();
    let got = understand(&lexicon, "I take it just before my walk", &empty);
    assert_eq!(got.act, Act::Unknown);
    assert_eq!(
        got.term.to_string(),
        "(ambiguous statedPreference med (anyOf) (prefers user (medicationBeforeActivityBy ?med 0)))"
    );
    let question = clarify(&lexicon, &got.term).unwrap();
    assert_eq!(question, "Which medication do you mean?");
    let asked = DialogueContext::new().after_saying(&question, got.term);
    assert_eq!(
        heard(&lexicon, "The Levodopa, dear", &asked),
        (
            Act::StatedPreference,
            "(prefers user (medicationBeforeActivityBy Levodopa 0))".into()
        )
    );
    // A question the person asks instead is not taken for an answer.
    assert_eq!(heard(&lexicon, "why not at noon?", &asked).0, Act::WhyNot);
}

#[test]
fn a_word_two_medications_share_is_asked_back_with_both() {
    let mut text = knowledge("lexicon.krf");
    text.push_str(
        "\n(spoken Furosemide \"Furosemide\") (colourOf Furosemide white) (shapeOf Furosemide round)\n\
         (word \"furosemide\" (med Furosemide))\n\
         (word \"water pill\" (med Furosemide)) (word \"water pill\" (med Lisinopril))\n",
    );
    let lexicon = Lexicon::from_krf(&[
        (&knowledge("vocabulary.krf"), "vocabulary.krf"),
        (&text, "lexicon.krf"),
    ])
    .unwrap();
    let got = understand(
        &lexicon,
        "I like my water pill in the morning",
        &DialogueContext::new(),
    );
    assert_eq!(got.act, Act::Unknown);
    // The candidates come in the order the lexicon lists the word's meanings.
    assert_eq!(
        got.term.to_string(),
        "(ambiguous statedPreference med (anyOf Furosemide Lisinopril) (prefers user (takenAt ?med morning)))"
    );
    let question = clarify(&lexicon, &got.term).unwrap();
    assert_eq!(
        question,
        "Which medication do you mean: Furosemide or Lisinopril?"
    );
    let asked = DialogueContext::new().after_saying(&question, got.term);
    for (answer, med) in [
        ("Furosemide", "Furosemide"),
        ("the first one", "Furosemide"),
        ("the second one", "Lisinopril"),
        ("the last one", "Lisinopril"),
        ("oh, the pink one", "Lisinopril"),
    ] {
        assert_eq!(
            heard(&lexicon, answer, &asked),
            (
                Act::StatedPreference,
                format!("(prefers user (takenAt {med} morning))")
            ),
            "{answer}"
        );
    }
    // An ordinal past the candidates answers nothing.
    assert_eq!(heard(&lexicon, "the third one", &asked).0, Act::Unknown);
}

#[test]
fn unknown_days_slots_and_activities_are_named() {
    let lexicon = lexicon();
    let hinted = after_lisinopril_hint(&lexicon);
    for (said, term) in [
        ("Put it on Blursday", "(unknownDay \"blursday\")"),
        ("I take it at brunchtime", "(unknownSlot \"brunchtime\")"),
        (
            "I have choir practice on Wednesday at 2pm",
            "(unknownActivity \"choir practice\")",
        ),
        (
            "I've got bowls on Friday at 10am",
            "(unknownActivity \"bowls\")",
        ),
    ] {
        assert_eq!(
            heard(&lexicon, said, &hinted),
            (Act::Unknown, term.to_owned()),
            "{said}"
        );
    }
}
