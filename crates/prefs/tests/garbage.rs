//! Whatever text or terms come in, the reasoner answers with a value or an
//! error, never a panic.

use candor_kb::read_term;
use candor_prefs::{Episode, FileStore, MemoryStore, PrefsKnowledge, Reasoner};
use proptest::prelude::*;

const DOMAIN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn stored_episodes_of_any_text_never_panic(text in "[()a-zA-Z0-9 \"\\-.]{0,120}") {
        let _ = Episode::parse_krf(&text, "<random>");
    }

    #[test]
    fn a_store_file_of_any_text_never_panics(text in "[()a-zA-Z0-9 \"\\-.]{0,120}") {
        let dir = std::env::temp_dir().join(format!("candor-prefs-garbage-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("store.krf");
        std::fs::write(&path, &text).unwrap();
        let _ = FileStore::open(&path);
    }

    #[test]
    fn any_stated_term_is_recorded_asked_about_or_refused(
        pred in "(sortOrder|medicationBeforeActivityBy|takenAt|made|up)",
        args in proptest::collection::vec("(Levodopa|0|1|-3|byDay|\"x\"|2\\.5|\\(a b\\))", 0..4),
        who in "(user|bob)",
    ) {
        let text = format!("(prefers {who} ({pred} {}))", args.join(" "));
        let term = read_term(&text, "<random>").unwrap();
        let mut reasoner = Reasoner::new(PrefsKnowledge::load_dir(DOMAIN).unwrap(), MemoryStore::new());
        if reasoner.state("ann", term.clone(), "", 0.0).is_ok() {
            let _ = reasoner.state("ann", term.clone(), "", 1.0);
            let _ = reasoner.explain("ann", &term, 2.0);
        }
    }
}
