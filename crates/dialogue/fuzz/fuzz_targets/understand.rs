//! Understanding arbitrary bytes, in a context, never panics.
//! Run with `cargo +nightly fuzz run understand` in crates/dialogue/fuzz.
#![no_main]

use std::sync::OnceLock;

use candor_dialogue::{understand, DialogueContext, Lexicon};
use libfuzzer_sys::fuzz_target;

static VOCABULARY: &str = include_str!("../../../../knowledge/pill-sorting/vocabulary.krf");
static LEXICON_TEXT: &str = include_str!("../../../../knowledge/pill-sorting/lexicon.krf");

fn lexicon() -> &'static Lexicon {
    static LEXICON: OnceLock<Lexicon> = OnceLock::new();
    LEXICON.get_or_init(|| Lexicon::from_krf(&[(VOCABULARY, "vocabulary.krf"), (LEXICON_TEXT, "lexicon.krf")]).expect("lexicon loads"))
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let context = DialogueContext::from_krf(
        "(robotSaid \"Try removing a Levodopa from Wednesday.\") (robotTerm (removePill Levodopa 3 1))",
        "<fuzz>",
    )
    .expect("context loads");
    let got = understand(lexicon(), &text, &context);
    assert!(got.term.functor().is_some());
    // The context reader must not panic on the same bytes either.
    let _ = DialogueContext::from_krf(&text, "<fuzz>");
});
