//! The utterance corpus and the everyday paraphrases: every line's
//! utterance, understood in its context, gives the line's act and term.

use std::collections::HashMap;
use std::path::Path;

use candor_dialogue::{understand, Act, DialogueContext, Lexicon, ALL_ACTS};

fn data(path: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(path)
}

fn lexicon() -> Lexicon {
    Lexicon::load_knowledge_dir(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting"),
    )
    .expect("the lexicon loads")
}

/// Understands every line of `file` (CONTEXT, UTTERANCE, ACT, TERM) and
/// returns the number of lines, the acts they expect and the failures.
fn check(lexicon: &Lexicon, file: &str) -> (usize, Vec<Act>, Vec<String>) {
    let text = std::fs::read_to_string(data(file)).expect("the utterance file is readable");
    let mut contexts: HashMap<String, DialogueContext> = HashMap::new();
    let mut failures = Vec::new();
    let mut acts_seen = Vec::new();
    let mut count = 0;
    for (number, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split('\t').collect();
        let [context_name, utterance, act, term] = fields[..] else {
            panic!("{file}:{}: expected 4 tab-separated fields", number + 1);
        };
        let context = contexts.entry(context_name.to_owned()).or_insert_with(|| {
            let path = data(&format!("contexts/{context_name}.krf"));
            let text = std::fs::read_to_string(&path).expect("context file is readable");
            DialogueContext::from_krf(&text, &path.display().to_string()).expect("context loads")
        });
        let got = understand(lexicon, utterance, context);
        let want_act = Act::from_name(act).expect("the file names a known act");
        acts_seen.push(want_act);
        if got.act != want_act || got.term.to_string() != term {
            failures.push(format!(
                "{file}:{}: {utterance:?} in {context_name}: want {act} {term}, got {} {}",
                number + 1,
                got.act,
                got.term
            ));
        }
        count += 1;
    }
    (count, acts_seen, failures)
}

#[test]
fn every_corpus_utterance_gives_its_act_and_term() {
    let (count, acts_seen, failures) = check(&lexicon(), "corpus.tsv");
    assert!(
        count >= 200,
        "the corpus has {count} utterances, fewer than 200"
    );
    for act in ALL_ACTS {
        assert!(
            acts_seen.contains(&act),
            "the corpus has no {act} utterance"
        );
    }
    assert!(
        failures.is_empty(),
        "{} of {count} failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The paraphrases the study drives the understander with, and more in the
/// same spirit: everyday wording, not the lexicon's own phrases.
#[test]
fn everyday_paraphrases_give_their_act_and_term() {
    let (count, _, failures) = check(&lexicon(), "paraphrases.tsv");
    assert!(count >= 60, "{count} paraphrases, fewer than 60");
    assert!(
        failures.is_empty(),
        "{} of {count} failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
