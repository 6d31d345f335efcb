//! Input the person might give that the corpus does not: random text, very
//! long text, and broken lexicon and context files.

use std::path::Path;

use candor_dialogue::{understand, Act, DialogueContext, DialogueError, Lexicon, MAX_TOKENS};
use proptest::prelude::*;

fn lexicon_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting")
}

fn lexicon() -> &'static Lexicon {
    static LEXICON: std::sync::OnceLock<Lexicon> = std::sync::OnceLock::new();
    LEXICON.get_or_init(|| Lexicon::load_knowledge_dir(lexicon_path()).expect("the lexicon loads"))
}

fn context() -> DialogueContext {
    DialogueContext::from_krf(
        "(robotSaid \"Try removing a Levodopa from Wednesday.\") (robotTerm (removePill Levodopa 3 1))",
        "<test>",
    )
    .unwrap()
}

proptest! {
    #[test]
    fn random_text_never_panics(text in any::<String>()) {
        let got = understand(lexicon(), &text, &context());
        prop_assert!(got.term.functor().is_some());
    }

    #[test]
    fn random_words_and_lexicon_words_never_panic(
        words in proptest::collection::vec(
            prop_oneof![
                Just("why".to_string()), Just("not".to_string()), Just("at".to_string()),
                Just("eight".to_string()), Just("pm".to_string()), Just("in".to_string()),
                Just("the".to_string()), Just("evening".to_string()), Just("12:30".to_string()),
                Just("no".to_string()), Just("it".to_string()), Just("dance".to_string()),
                Just(",".to_string()), Just("forty".to_string()), Just("five".to_string()),
                "[a-z:0-9']{0,12}",
            ],
            0..40,
        )
    ) {
        let text = words.join(" ");
        let _ = understand(lexicon(), &text, &context());
    }
}

#[test]
fn very_long_input_is_read_up_to_the_limit() {
    let long = "why not at noon ".repeat(10_000);
    let got = understand(lexicon(), &long, &context());
    assert_eq!(got.act, Act::WhyNot);
    assert!(got.truncated);
    let short = "why not at noon ".repeat(MAX_TOKENS / 4 - 1);
    assert!(!understand(lexicon(), &short, &context()).truncated);
    let one_word = "x".repeat(1_000_000);
    assert_eq!(
        understand(lexicon(), &one_word, &context()).act,
        Act::Unknown
    );
}

#[test]
fn misspellings_are_repaired_and_reported() {
    let got = understand(lexicon(), "why not on thrusday?", &context());
    assert_eq!(got.term.to_string(), "(onDate Levodopa Thursday)");
    assert_eq!(
        got.corrections,
        vec![("thrusday".to_string(), "thursday".to_string())]
    );
}

#[test]
fn unknown_names_the_words_not_understood() {
    let got = understand(lexicon(), "the zorbly quux", &DialogueContext::new());
    assert_eq!(got.act, Act::Unknown);
    assert_eq!(got.term.to_string(), "(unknown \"zorbly\" \"quux\")");
}

#[test]
fn broken_lexicon_facts_are_named_with_their_file() {
    let err = Lexicon::from_krf(&[("(word \"why\" (cue))", "bad.krf")]).unwrap_err();
    assert!(matches!(err, DialogueError::BadLexicon { .. }), "{err}");
    assert!(err.to_string().contains("bad.krf"), "{err}");
    let err = Lexicon::from_krf(&[("(word \"why\" (cue why)", "bad.krf")]).unwrap_err();
    assert!(err.to_string().contains("bad.krf:1"), "{err}");
    let err = Lexicon::from_krf(&[("(word \"why\" (cue why))", "small.krf")]).unwrap_err();
    assert!(err.to_string().contains("dayIndex"), "{err}");
}

#[test]
fn broken_context_facts_are_named_with_their_line() {
    let err = DialogueContext::from_krf("\n(robotSaid 3)", "ctx.krf").unwrap_err();
    assert!(err.to_string().contains("ctx.krf:2"), "{err}");
}

#[test]
fn after_a_confirmation_it_refers_to_the_preferences_medication() {
    let ctx = DialogueContext::new().after_saying(
        "So you prefer to take Levodopa right before an activity?",
        candor_kb::read_term(
            "(prefers user (medicationBeforeActivityBy Levodopa 0))",
            "<t>",
        )
        .unwrap(),
    );
    let got = understand(lexicon(), "why not on Friday?", &ctx);
    assert_eq!(got.term.to_string(), "(onDate Levodopa Friday)");
}

#[test]
fn the_lexicon_file_alone_finds_its_vocabulary_beside_it() {
    let alone = Lexicon::load_file(lexicon_path().join("lexicon.krf")).expect("lexicon.krf loads");
    let got = understand(&alone, "why not at noon?", &context());
    assert_eq!(got.term.to_string(), "(inSlot Levodopa Wednesday noon)");
}
