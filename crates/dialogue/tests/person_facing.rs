//! Person-facing text: for every kind of term the understander emits that
//! the dialogue layer speaks (hints read back, preferences and corrections
//! asked back, the conclusions a "why" asks about, questions back and
//! unknown names), whatever it realizes never shows a predicate, a
//! variable, a placeholder or an internal error.

use std::path::Path;

use candor_dialogue::{clarify, confirm, explain, say, term_kinds, Act, Lexicon, TermKind};
use candor_kb::{Symbol, Term};
use proptest::prelude::*;

fn lexicon() -> Lexicon {
    Lexicon::load_knowledge_dir(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting"),
    )
    .expect("the lexicon loads")
}

/// Why `text` could not be said to a person, if it could not.
fn unfit(text: &str) -> Option<String> {
    if text.trim().is_empty() {
        return Some("it is empty".into());
    }
    if let Some(c) = text.chars().find(|c| "(){}[]<>".contains(*c)) {
        return Some(format!("it has {c:?}"));
    }
    let chars: Vec<char> = text.chars().collect();
    if chars
        .windows(2)
        .any(|w| w[0] == '?' && (w[1].is_alphanumeric() || w[1] == '_'))
    {
        return Some("it has a variable".into());
    }
    for word in text.split(|c: char| !c.is_alphanumeric()) {
        let mut letters = word.chars();
        let camel =
            letters.next().is_some_and(char::is_lowercase) && letters.any(char::is_uppercase);
        if camel {
            return Some(format!("it has the predicate-like word {word:?}"));
        }
    }
    let lower = text.to_lowercase();
    for internal in [
        "error",
        "no fact",
        "no proof",
        "invalid",
        "cannot say",
        "lexicon",
    ] {
        if lower.contains(internal) {
            return Some(format!("it has {internal:?}"));
        }
    }
    None
}

/// The parts a generated term is made of.
#[derive(Clone, Debug)]
struct Parts {
    med: usize,
    other_med: usize,
    day: i64,
    other_day: i64,
    slot: i64,
    other_slot: i64,
    distance: i64,
    candidates: usize,
    /// Which parts are left open as variables, one bit each.
    open: u8,
    word: String,
}

fn parts() -> impl Strategy<Value = Parts> {
    (
        (0usize..16, 0usize..16, 0i64..7, 0i64..7),
        (0i64..4, 0i64..4, 0i64..4, 0usize..5, any::<u8>()),
        "[a-z]{2,12}( [a-z]{2,8})?",
    )
        .prop_map(
            |(
                (med, other_med, day, other_day),
                (slot, other_slot, distance, candidates, open),
                word,
            )| Parts {
                med,
                other_med,
                day,
                other_day,
                slot,
                other_slot,
                distance,
                candidates,
                open,
                word,
            },
        )
}

/// The terms of `kind` the dialogue layer realizes, built from `p`, each
/// with the text it realizes (or `None` when the realizer declines, which
/// is an error the caller handles, not words said). Kinds it does not
/// speak give nothing: the agent says those with its own speech facts.
fn realize(lexicon: &Lexicon, kind: &TermKind, p: &Parts) -> Vec<(Term, Option<String>)> {
    let meds = lexicon.meds_looking(None, None);
    let med = Term::Sym(meds[p.med % meds.len()]);
    let other_med = Term::Sym(meds[p.other_med % meds.len()]);
    let day = Term::Sym(lexicon.day(p.day).unwrap());
    let other_day = Term::Sym(lexicon.day(p.other_day).unwrap());
    let slot = Term::Sym(lexicon.slot(p.slot).unwrap());
    let other_slot = Term::Sym(lexicon.slot(p.other_slot).unwrap());
    let open = |bit: u8, term: Term, var: &str| {
        if p.open & (1 << bit) != 0 {
            Term::var(var)
        } else {
            term
        }
    };
    let first = kind.predicates.first().map(|s| s.as_str()).unwrap_or("");
    let prefers = |what: Term| Term::app("prefers", [Term::sym("user"), what]);
    let asked_back = |term: Term| {
        let text = confirm(lexicon, &term).ok();
        vec![(term, text)]
    };
    match (kind.act, first) {
        (Act::Hint, "addPill" | "removePill") => {
            let term = Term::app(
                first,
                [
                    open(0, med, "med"),
                    open(1, Term::Int(p.day), "day"),
                    open(2, Term::Int(p.slot), "slot"),
                ],
            );
            lexicon
                .hint_levels()
                .iter()
                .map(|level| {
                    (
                        term.clone(),
                        say(lexicon, &term, *level).ok().map(|u| u.text),
                    )
                })
                .collect()
        }
        (Act::StatedPreference, "prefers") => {
            let inner = kind.predicates[1].as_str();
            let what = match inner {
                "takenAt" => Term::app(inner, [med, slot]),
                "medicationBeforeActivityBy" => Term::app(inner, [med, Term::Int(p.distance)]),
                "sortOrder" => Term::app(
                    inner,
                    [Term::sym(if p.open & 1 == 0 {
                        "byDay"
                    } else {
                        "byMedication"
                    })],
                ),
                "sortFirst" => Term::app(
                    inner,
                    [match p.open % 3 {
                        0 => med,
                        1 => day,
                        _ => Term::app("anyOf", [med, other_med]),
                    }],
                ),
                other => panic!("a preference kind this test does not know: {other}"),
            };
            asked_back(prefers(what))
        }
        (Act::Correction, "correction") => asked_back(Term::app(
            "correction",
            [
                Term::app("pillAt", [med.clone(), day, slot]),
                Term::app(
                    "pillAt",
                    [med, open(0, other_day, "day"), open(1, other_slot, "slot")],
                ),
            ],
        )),
        (Act::Why | Act::WhyNot, "inSlot" | "onDate") => {
            let term = if first == "inSlot" {
                Term::app(first, [med, day, slot])
            } else {
                Term::app(first, [med, day])
            };
            let text = explain(lexicon, &[], &term).ok().map(|e| e.text);
            vec![(term, text)]
        }
        (Act::Unknown, "ambiguous") => {
            let roles = [
                (
                    "med",
                    meds.iter().map(|m| Term::Sym(*m)).collect::<Vec<_>>(),
                ),
                (
                    "day",
                    (0..7).map(|d| Term::Sym(lexicon.day(d).unwrap())).collect(),
                ),
                (
                    "slot",
                    (0..4)
                        .map(|s| Term::Sym(lexicon.slot(s).unwrap()))
                        .collect(),
                ),
            ];
            roles
                .into_iter()
                .map(|(role, all)| {
                    let candidates = all.into_iter().take(p.candidates);
                    let term = Term::app(
                        "ambiguous",
                        [
                            Term::sym("statedPreference"),
                            Term::sym(role),
                            Term::app("anyOf", candidates),
                            prefers(Term::app("takenAt", [Term::var("med"), Term::sym("noon")])),
                        ],
                    );
                    let text = clarify(lexicon, &term).ok();
                    (term, text)
                })
                .collect()
        }
        (Act::Unknown, name) if name.starts_with("unknown") && name != "unknown" => {
            let term = Term::app(name, [Term::string(&p.word)]);
            let text = clarify(lexicon, &term).ok();
            vec![(term, text)]
        }
        // Said by the agent (agent-speech.krf) or not said at all.
        (
            Act::Calendar
            | Act::HelpRequest
            | Act::Acknowledge
            | Act::Affirm
            | Act::Deny
            | Act::Unknown
            | Act::Hint,
            _,
        ) => Vec::new(),
        (act, name) => panic!("a kind this test does not realize: {act} {name}"),
    }
}

/// The kinds the dialogue layer must be able to speak, whatever the parts.
fn must_speak(kind: &TermKind) -> bool {
    let first = kind.predicates.first().map(|s| s.as_str()).unwrap_or("");
    matches!(
        (kind.act, first),
        (Act::StatedPreference, _) | (Act::Unknown, "ambiguous")
    ) || (kind.act == Act::Unknown && first.starts_with("unknown") && first != "unknown")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn realizing_any_kind_never_shows_a_predicate_a_variable_or_an_error(p in parts()) {
        let lexicon = lexicon();
        let mut spoken = 0;
        for kind in term_kinds(&lexicon) {
            for (term, text) in realize(&lexicon, &kind, &p) {
                match text {
                    Some(text) => {
                        prop_assert!(unfit(&text).is_none(), "{term} said as {text:?}: {}", unfit(&text).unwrap());
                        spoken += 1;
                    }
                    None => prop_assert!(!must_speak(&kind) || !term.is_ground() && kind.act != Act::StatedPreference,
                        "{term} ({:?}) could not be said", kind.rule.map(Symbol::as_str)),
                }
            }
        }
        prop_assert!(spoken >= 10, "only {spoken} texts realized");
    }
}

#[test]
fn the_check_catches_what_it_should() {
    for bad in [
        "no fact (slotIndex noon 0) is known",
        "So you prefer to take ?med at noon?",
        "you prefer medicationBeforeActivityBy",
        "planner: invalid plan",
        "Which {candidates}?",
    ] {
        assert!(unfit(bad).is_some(), "{bad}");
    }
    assert!(unfit("Which medication do you mean: Levodopa or Metformin?").is_none());
}

#[test]
fn questions_back_and_unknown_names_read_as_plain_english() {
    let lexicon = lexicon();
    let read = |text: &str| candor_kb::read_term(text, "<test>").unwrap();
    for (term, said) in [
        (
            "(ambiguous statedPreference med (anyOf Levodopa Metformin) (prefers user (takenAt ?med bedtime)))",
            "Which medication do you mean: Levodopa or Metformin?",
        ),
        (
            "(ambiguous statedPreference med (anyOf Levodopa VitaminD Metformin) (prefers user (takenAt ?med bedtime)))",
            "Which medication do you mean: Levodopa, Vitamin D or Metformin?",
        ),
        (
            "(ambiguous statedPreference med (anyOf) (prefers user (takenAt ?med bedtime)))",
            "Which medication do you mean?",
        ),
        ("(unknownMedication \"aspirin\")", "I don't know a medication called aspirin."),
        ("(unknownDay \"blursday\")", "I don't know a day called blursday."),
        ("(unknownActivity \"choir practice\")", "I don't know an activity called choir practice."),
    ] {
        assert_eq!(clarify(&lexicon, &read(term)).unwrap(), said);
    }
    let err = clarify(&lexicon, &read("(addPill Levodopa 3 0)")).unwrap_err();
    assert!(err.to_string().contains("only questions back"), "{err}");
}
