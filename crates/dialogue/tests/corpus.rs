//! The utterance corpus: every line's utterance, understood in its context,
//! gives the line's act and term.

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

#[test]
fn every_corpus_utterance_gives_its_act_and_term() {
    let lexicon = lexicon();
    let text = std::fs::read_to_string(data("corpus.tsv")).expect("corpus.tsv is readable");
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
            panic!("corpus.tsv:{}: expected 4 tab-separated fields", number + 1);
        };
        let context = contexts.entry(context_name.to_owned()).or_insert_with(|| {
            let path = data(&format!("contexts/{context_name}.krf"));
            let text = std::fs::read_to_string(&path).expect("context file is readable");
            DialogueContext::from_krf(&text, &path.display().to_string()).expect("context loads")
        });
        let got = understand(&lexicon, utterance, context);
        let want_act = Act::from_name(act).expect("the corpus names a known act");
        acts_seen.push(want_act);
        if got.act != want_act || got.term.to_string() != term {
            failures.push(format!(
                "corpus.tsv:{}: {utterance:?} in {context_name}: want {act} {term}, got {} {}",
                number + 1,
                got.act,
                got.term
            ));
        }
        count += 1;
    }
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
