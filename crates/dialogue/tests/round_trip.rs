//! Round trips: every hint template realized for a term, then understood,
//! gives back the term (with variables where the sentence does not say a part).

use std::path::Path;

use candor_dialogue::{say, understand, Act, DialogueContext, Lexicon};
use candor_kb::{Symbol, Term};

fn lexicon() -> Lexicon {
    Lexicon::load_knowledge_dir(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting"),
    )
    .expect("the lexicon loads")
}

/// True when `pattern` equals `term` where it is not a variable.
fn matches(pattern: &Term, term: &Term) -> bool {
    match (pattern, term) {
        (Term::Var(_), _) => true,
        (Term::List(p), Term::List(t)) => {
            p.len() == t.len() && p.iter().zip(t.iter()).all(|(p, t)| matches(p, t))
        }
        (p, t) => p == t,
    }
}

fn actions() -> Vec<Term> {
    let mut out = Vec::new();
    for name in ["addPill", "removePill"] {
        for med in [
            "Levodopa",
            "VitaminD",
            "Metformin",
            "Lisinopril",
            "Omeprazole",
            "Amlodipine",
        ] {
            for day in 0..7 {
                for slot in 0..4 {
                    out.push(Term::app(
                        name,
                        [Term::sym(med), Term::Int(day), Term::Int(slot)],
                    ));
                }
            }
        }
    }
    out
}

#[test]
fn every_hint_template_reads_back_into_its_term() {
    let lexicon = lexicon();
    let none = DialogueContext::new();
    let levels = lexicon.hint_levels().to_vec();
    assert!(levels.len() >= 4, "{levels:?}");
    for level in levels {
        for term in actions() {
            let said = say(&lexicon, &term, level).expect("every action can be said");
            let back = understand(&lexicon, &said.text, &none);
            assert_eq!(back.act, Act::Hint, "{:?} read as {}", said.text, back.act);
            if level.as_str() == "supportive" {
                assert_eq!(back.term.to_string(), "(encourage user)");
                continue;
            }
            assert!(
                matches(&back.term, &term),
                "{level} {term}: {:?} read back as {}",
                said.text,
                back.term
            );
            let says_everything = lexicon.hint_points(level)
                || (level.as_str() == "directive"
                    && term.functor().map(|f| f.as_str()) == Some("addPill"));
            if says_everything {
                assert_eq!(back.term, term, "{level}: {:?}", said.text);
            }
        }
    }
}

#[test]
fn the_papers_hints_are_said_as_in_the_paper() {
    let lexicon = lexicon();
    let add = Term::app(
        "addPill",
        [Term::sym("Levodopa"), Term::Int(3), Term::Int(0)],
    );
    let remove = Term::app(
        "removePill",
        [Term::sym("Levodopa"), Term::Int(3), Term::Int(1)],
    );
    let text = |term: &Term, level| say(&lexicon, term, level).unwrap().text;
    assert_eq!(
        text(&add, Symbol::new("directive")),
        "Try placing a Levodopa pill in the morning on Wednesday."
    );
    assert_eq!(
        text(&remove, Symbol::new("directive")),
        "Try removing a Levodopa from Wednesday."
    );
    assert_eq!(
        text(&add, Symbol::new("supportive")),
        "You're doing well. Keep going."
    );
    assert_eq!(
        text(&add, Symbol::new("nonDirective")),
        "Is anything missing on Wednesday?"
    );
    let gesture = say(&lexicon, &add, Symbol::new("gesture")).unwrap();
    assert!(gesture.text.contains("here"), "{}", gesture.text);
    assert_eq!(
        gesture.point.map(|(d, s)| (d.as_str(), s.as_str())),
        Some(("Wednesday", "morning"))
    );
}

#[test]
fn why_after_the_papers_hint_asks_the_papers_query() {
    let lexicon = lexicon();
    let remove = Term::app(
        "removePill",
        [Term::sym("Levodopa"), Term::Int(3), Term::Int(1)],
    );
    let said = say(&lexicon, &remove, Symbol::new("directive")).unwrap();
    let context = DialogueContext::new().after_saying(&said.text, remove);
    let why = understand(&lexicon, "Why?", &context);
    assert_eq!(why.act, Act::Why);
    assert_eq!(why.term.to_string(), "(onDate Levodopa Wednesday)");
}

#[test]
fn terms_that_are_not_actions_are_refused_with_a_reason() {
    let lexicon = lexicon();
    for bad in [
        "(addPill Levodopa 9 0)",
        "(addPill Levodopa 3 7)",
        "(addPill Levodopa 3)",
        "Levodopa",
        "(dance Levodopa 3 0)",
    ] {
        let term = candor_kb::read_term(bad, "<test>").unwrap();
        let err = say(&lexicon, &term, Symbol::new("directive")).expect_err(bad);
        assert!(!err.to_string().is_empty());
    }
}

#[test]
fn confirmations_ask_back_and_yes_affirms_the_same_term() {
    let lexicon = lexicon();
    let cases = [
        (
            "(prefers user (medicationBeforeActivityBy Levodopa 0))",
            "So you prefer to take Levodopa right before an activity?",
        ),
        (
            "(prefers user (sortOrder byDay))",
            "So you'd like to sort one day at a time?",
        ),
        (
            "(prefers user (sortFirst Amlodipine))",
            "So you'd like to start with Amlodipine?",
        ),
        (
            "(prefers user (takenAt VitaminD morning))",
            "So you prefer to take Vitamin D in the morning?",
        ),
        (
            "(correction (pillAt Levodopa Wednesday morning) (pillAt Levodopa Wednesday noon))",
            "So you want Levodopa at noon on Wednesday instead?",
        ),
    ];
    for (term, question) in cases {
        let term = candor_kb::read_term(term, "<test>").unwrap();
        let asked = candor_dialogue::confirm(&lexicon, &term).unwrap();
        assert_eq!(asked, question);
        let context = DialogueContext::new().after_saying(&asked, term.clone());
        let yes = understand(&lexicon, "Yes, that's right.", &context);
        assert_eq!(yes.act, Act::Affirm);
        assert_eq!(yes.term, Term::app("affirms", [Term::sym("user"), term]));
    }
    let not_a_preference = candor_kb::read_term("(addPill Levodopa 3 0)", "<test>").unwrap();
    assert!(candor_dialogue::confirm(&lexicon, &not_a_preference).is_err());
}
