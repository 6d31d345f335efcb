//! Understanding arbitrary bytes, in a context, never panics, and what the
//! robot would say back to a name it does not know or a question it must
//! ask can always be said.
//! Run with `cargo +nightly fuzz run understand` in crates/dialogue/fuzz.
#![no_main]

use std::sync::OnceLock;

use candor_dialogue::{clarify, needs_clarifying, understand, DialogueContext, Lexicon};
use libfuzzer_sys::fuzz_target;

static VOCABULARY: &str = include_str!("../../../../knowledge/pill-sorting/vocabulary.krf");
static LEXICON_TEXT: &str = include_str!("../../../../knowledge/pill-sorting/lexicon.krf");

fn lexicon() -> &'static Lexicon {
    static LEXICON: OnceLock<Lexicon> = OnceLock::new();
    LEXICON.get_or_init(|| Lexicon::from_krf(&[(VOCABULARY, "vocabulary.krf"), (LEXICON_TEXT, "lexicon.krf")]).expect("lexicon loads"))
}

/// After a hint, and after a question back that the bytes may answer.
const CONTEXTS: [&str; 2] = [
    "(robotSaid \"Try removing a Levodopa from Wednesday.\") (robotTerm (removePill Levodopa 3 1))",
    "(robotSaid \"Which medication do you mean: Levodopa or Metformin?\") \
     (robotTerm (ambiguous statedPreference med (anyOf Levodopa Metformin) (prefers user (takenAt ?med bedtime))))",
];

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    for krf in CONTEXTS {
        let context = DialogueContext::from_krf(krf, "<fuzz>").expect("context loads");
        let got = understand(lexicon(), &text, &context);
        assert!(got.term.functor().is_some());
        if needs_clarifying(lexicon(), &got.term) {
            clarify(lexicon(), &got.term).expect("a question back or unknown name can be said");
        }
    }
    // The context reader must not panic on the same bytes either.
    let _ = DialogueContext::from_krf(&text, "<fuzz>");
});
