//! The understander's contract with the rest of Candor: [`term_kinds`]
//! lists every kind of term it can emit, every predicate in them is one
//! the knowledge knows, and what it really emits (over the corpus and the
//! paraphrases) is always one of the listed kinds.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use candor_dialogue::{term_kinds, understand, Act, DialogueContext, Lexicon, ALL_ACTS};
use candor_kb::{read_terms, Symbol, Term};

fn knowledge_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting")
}

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(path)
}

fn lexicon() -> Lexicon {
    Lexicon::load_knowledge_dir(knowledge_dir()).expect("the lexicon loads")
}

/// Every functor of `term` and its subterms.
fn functors(term: &Term, out: &mut HashSet<Symbol>) {
    if let Some(f) = term.functor() {
        out.insert(f);
    }
    for arg in term.args() {
        functors(arg, out);
    }
}

/// The predicates the knowledge files know: every functor in a fact or
/// rule, and every predicate a declaration names (`dialogueTerm`,
/// `argumentRoles`, `confirmTemplate`, `unknownNameTerm` …) — except in the
/// understander's own rules, which must not vouch for themselves.
fn known_predicates() -> HashSet<Symbol> {
    let declaring = [
        "dialogueTerm",
        "argumentRoles",
        "confirmTemplate",
        "preferenceTemplate",
        "explanationTemplate",
        "conclusionTemplate",
    ];
    let mut known = HashSet::new();
    let mut files: Vec<PathBuf> = std::fs::read_dir(knowledge_dir())
        .expect("the knowledge folder is readable")
        .map(|e| e.expect("a folder entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "krf"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "the knowledge folder has {files:?}");
    for file in files {
        let text = std::fs::read_to_string(&file).expect("a knowledge file is readable");
        for item in read_terms(&text, &file.display().to_string()).expect("the file reads") {
            let term = item.term;
            let head = term.functor().map(Symbol::as_str);
            if head == Some("understandRule") {
                continue;
            }
            if head.is_some_and(|h| declaring.contains(&h)) {
                if let Some(declared) = term.args().first().and_then(Term::as_sym) {
                    known.insert(declared);
                }
            }
            if head == Some("unknownNameTerm") {
                if let Some(pred) = term.args().get(1).and_then(Term::as_sym) {
                    known.insert(pred);
                }
            }
            functors(&term, &mut known);
        }
    }
    known
}

#[test]
fn every_predicate_the_understander_can_emit_exists_in_the_knowledge() {
    let lexicon = lexicon();
    let known = known_predicates();
    let kinds = term_kinds(&lexicon);
    let mut missing = Vec::new();
    for kind in &kinds {
        assert!(!kind.predicates.is_empty(), "{kind:?} has no predicate");
        for p in &kind.predicates {
            if !known.contains(p) {
                missing.push(format!("{} (rule {:?})", p.as_str(), kind.rule));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "predicates the understander emits that no knowledge file knows: {missing:?}"
    );
    for act in ALL_ACTS {
        assert!(
            kinds.iter().any(|k| k.act == act),
            "no term kind has the act {act}"
        );
    }
}

/// The calendar vocabulary is the one the medication rules read: a clock
/// time and a day, never a slot.
#[test]
fn calendar_statements_use_only_clock_times_and_days() {
    let lexicon = lexicon();
    let calendar: HashSet<&str> = term_kinds(&lexicon)
        .iter()
        .filter(|k| k.act == Act::Calendar)
        .flat_map(|k| k.predicates.clone())
        .map(Symbol::as_str)
        .collect();
    assert_eq!(
        calendar,
        HashSet::from(["and", "isa", "onDay", "atTime"]),
        "calendar predicates"
    );
    let medication_rules =
        std::fs::read_to_string(knowledge_dir().join("medication-rules.krf")).unwrap();
    for pred in ["atTime", "onDay"] {
        assert!(
            medication_rules.contains(&format!("({pred} ")),
            "medication-rules.krf reads {pred}"
        );
    }
}

/// What the understander emits over every utterance file is one of the
/// kinds it lists: the act has that kind and every predicate of the term
/// (but the robot's own term a reply carries) is among the kind's.
#[test]
fn every_term_emitted_is_one_of_the_listed_kinds() {
    let lexicon = lexicon();
    let kinds = term_kinds(&lexicon);
    let mut by_act: HashMap<Act, Vec<HashSet<Symbol>>> = HashMap::new();
    for kind in &kinds {
        by_act
            .entry(kind.act)
            .or_default()
            .push(kind.predicates.iter().copied().collect());
    }
    let mut checked = 0;
    for file in ["corpus.tsv", "paraphrases.tsv"] {
        let text = std::fs::read_to_string(data(file)).unwrap();
        let mut contexts: HashMap<String, DialogueContext> = HashMap::new();
        for line in text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.is_empty())
        {
            let fields: Vec<&str> = line.split('\t').collect();
            let context = contexts.entry(fields[0].to_owned()).or_insert_with(|| {
                let path = data(&format!("contexts/{}.krf", fields[0]));
                let text = std::fs::read_to_string(&path).unwrap();
                DialogueContext::from_krf(&text, &path.display().to_string()).unwrap()
            });
            let got = understand(&lexicon, fields[1], context);
            let fits = |act: Act, term: &Term| {
                let mut used = HashSet::new();
                let replies = [Act::Acknowledge, Act::Affirm, Act::Deny];
                if replies.contains(&act) {
                    used.extend(term.functor());
                } else {
                    functors(term, &mut used);
                }
                by_act
                    .get(&act)
                    .is_some_and(|sets| sets.iter().any(|s| used.is_subset(s)))
            };
            // A question back wraps the term of the act it would be.
            let ok = match (got.term.functor().map(Symbol::as_str), got.term.args()) {
                (Some("ambiguous"), [act, _, candidates, inner]) => {
                    let act = Act::from_name(act.as_sym().unwrap().as_str()).unwrap();
                    let outer = Term::app("ambiguous", [candidates.clone()]);
                    got.act == Act::Unknown && fits(Act::Unknown, &outer) && fits(act, inner)
                }
                _ => fits(got.act, &got.term),
            };
            assert!(
                ok,
                "{file}: {:?} gave {} {}, which no listed kind covers",
                fields[1], got.act, got.term
            );
            checked += 1;
        }
    }
    assert!(checked >= 300, "only {checked} utterances checked");
}

/// A new kind of statement is facts: a rule added to the lexicon is
/// understood and listed, with no change to the code.
#[test]
fn a_new_kind_of_statement_is_a_rule_in_the_lexicon() {
    let dir = knowledge_dir();
    let vocabulary = std::fs::read_to_string(dir.join("vocabulary.krf")).unwrap();
    let mut lexicon_text = std::fs::read_to_string(dir.join("lexicon.krf")).unwrap();
    lexicon_text.push_str(
        "\n(word \"with food\" (cue withFood)) (word \"on an empty stomach\" (cue withFood))\n\
         (understandRule preferWithFood statedPreference 45 (when (cue withFood))\n\
           (prefers user (takenWithFood (fill med))))\n",
    );
    let lexicon = Lexicon::from_krf(&[
        (&vocabulary, "vocabulary.krf"),
        (&lexicon_text, "lexicon.krf"),
    ])
    .expect("the extended lexicon loads");
    let got = understand(
        &lexicon,
        "I like to have my Metformin with food",
        &DialogueContext::new(),
    );
    assert_eq!(got.act, Act::StatedPreference);
    assert_eq!(
        got.term.to_string(),
        "(prefers user (takenWithFood Metformin))"
    );
    assert!(term_kinds(&lexicon)
        .iter()
        .any(|k| k.rule.map(Symbol::as_str) == Some("preferWithFood")));
}

/// A malformed rule is an error naming the file and the fact, not a panic
/// or a rule silently ignored.
#[test]
fn a_malformed_rule_is_an_error_that_names_it() {
    let dir = knowledge_dir();
    let vocabulary = std::fs::read_to_string(dir.join("vocabulary.krf")).unwrap();
    let lexicon_text = std::fs::read_to_string(dir.join("lexicon.krf")).unwrap();
    for (rule, why) in [
        (
            "(understandRule bad why 1 (when (cue why)) (onDate (fill medication)))",
            "medication is not a role",
        ),
        (
            "(understandRule bad wonder 1 (when (cue why)) (onDate (fill med)))",
            "wonder is not an act",
        ),
        (
            "(understandRule bad why 1 (if (cue why)) (onDate (fill med)))",
            "(when CONDITION",
        ),
        (
            "(understandRule bad why 1 (when (sounds why)) (onDate (fill med)))",
            "is not a condition",
        ),
        (
            "(understandRule bad why first (when (cue why)) (onDate (fill med)))",
            "priority",
        ),
    ] {
        let text = format!("{lexicon_text}\n{rule}\n");
        let err = Lexicon::from_krf(&[(&vocabulary, "vocabulary.krf"), (&text, "lexicon.krf")])
            .expect_err(rule)
            .to_string();
        assert!(
            err.contains("lexicon.krf") && err.contains("understandRule bad") && err.contains(why),
            "{rule}: {err}"
        );
    }
}
