//! Speaking explanations: the facts of an explanation and the conclusion
//! they support become English by the lexicon's `explanationTemplate` facts.
//!
//! The Explanation Synthesizer calls [`explain`] with the facts of its chosen
//! chain and the conclusion, for the paper's case
//!
//! ```text
//! facts:      (takenBeforeActivity Levodopa) (isa appt PhysicalTherapy)
//!             (atTime appt "1pm") (onDay appt Wednesday)
//!             (prefers user (medicationBeforeActivityBy Levodopa 1))
//! conclusion: (inSlot Levodopa Wednesday morning)
//! ```
//!
//! and gets "Levodopa needs to be taken before any physical activity, and
//! you have a physical therapy appointment at 1pm on Wednesday. Since you
//! prefer to take it a few hours before activity, you should take it in the
//! morning."
//!
//! Facts it speaks, each by the template of the same name:
//! `(takenBeforeActivity MED)`, `(takenAt MED SLOT)`, `(maxPerDay MED N)`,
//! `(dosesPerDay MED N)`; an event, `(isa EV KIND)` with an `activityNoun`
//! for KIND, together with `(atTime EV "TIME")` and `(onDay EV DAY)`
//! (template `event`); preferences `(prefers user
//! (medicationBeforeActivityBy MED N))` (distance words from
//! `distancePhrase`), `(prefers user (takenAt MED SLOT))` (template
//! `prefersTakenAt`) and `(prefers user (sortOrder ORDER))`. Every other
//! fact comes back in [`Explanation::unspoken`].
//!
//! The conclusion is `(inSlot MED DAY SLOT)`, `(pillAt MED DAY SLOT)`,
//! `(takenAt MED SLOT)` or an `(addPill MED DAY SLOT)` with indexes
//! (template `conclusion`), or a `(removePill MED DAY SLOT)` (template
//! `conclusionRemove`). Reasons are joined with ", and "; the frame
//! templates `withPreference`, `withoutPreference`, `onlyPreference` and
//! `onlyConclusion` put reasons, preferences and conclusion in one sentence.

use candor_kb::{Symbol, Term};

use crate::error::DialogueError;
use crate::lexicon::Lexicon;

/// An explanation in English, with the facts it did and did not put in words.
#[derive(Clone, Debug, PartialEq)]
pub struct Explanation {
    /// The sentences.
    pub text: String,
    /// The facts the text says, in the order given.
    pub spoken: Vec<Term>,
    /// The facts no template speaks, in the order given.
    pub unspoken: Vec<Term>,
}

/// Puts `facts` and the `conclusion` they support into English.
pub fn explain(
    lexicon: &Lexicon,
    facts: &[Term],
    conclusion: &Term,
) -> Result<Explanation, DialogueError> {
    let mut spoken = vec![false; facts.len()];
    let mut reasons = Vec::new();
    let mut preferences = Vec::new();

    for (i, fact) in facts.iter().enumerate() {
        if let Some(text) = medication_reason(lexicon, fact)? {
            reasons.push(text);
            spoken[i] = true;
        }
    }
    for (i, fact) in facts.iter().enumerate() {
        let [event, kind] = fact.args() else { continue };
        if fact.functor().map(Symbol::as_str) != Some("isa") {
            continue;
        }
        let Some(noun) = kind.as_sym().and_then(|k| lexicon.activity_noun.get(&k)) else {
            continue;
        };
        let about = |pred: &str| {
            facts.iter().position(|f| {
                f.functor().map(Symbol::as_str) == Some(pred) && f.args().first() == Some(event)
            })
        };
        let time_at = about("atTime");
        let day_at = about("onDay");
        let text = template(lexicon, "event")?.fill(&|name| match name {
            "activity" => Some(noun.clone()),
            "time" => time_at.and_then(|j| facts[j].args().get(1)).map(words_of),
            "day" => day_at
                .and_then(|j| facts[j].args().get(1))
                .and_then(Term::as_sym)
                .map(|d| lexicon.spoken(d)),
            _ => None,
        })?;
        reasons.push(text);
        for j in [Some(i), time_at, day_at].into_iter().flatten() {
            spoken[j] = true;
        }
    }
    for (i, fact) in facts.iter().enumerate() {
        if let Some(text) = preference(lexicon, fact)? {
            preferences.push(text);
            spoken[i] = true;
        }
    }

    let conclusion_text = conclusion_words(lexicon, conclusion)?;
    let frame = match (reasons.is_empty(), preferences.is_empty()) {
        (false, false) => "withPreference",
        (false, true) => "withoutPreference",
        (true, false) => "onlyPreference",
        (true, true) => "onlyConclusion",
    };
    let reasons_text = join_reasons(&reasons);
    let preferences_text = preferences.join(" and ");
    let text = template(lexicon, frame)?.fill(&|name| match name {
        "reasons" => Some(reasons_text.clone()),
        "preference" => Some(preferences_text.clone()),
        "conclusion" => Some(conclusion_text.clone()),
        _ => None,
    })?;
    let (said, unsaid): (Vec<_>, Vec<_>) = facts.iter().zip(&spoken).partition(|(_, s)| **s);
    Ok(Explanation {
        text: capitalized(&text),
        spoken: said.into_iter().map(|(f, _)| f.clone()).collect(),
        unspoken: unsaid.into_iter().map(|(f, _)| f.clone()).collect(),
    })
}

fn template<'l>(
    lexicon: &'l Lexicon,
    kind: &str,
) -> Result<&'l crate::template::Template, DialogueError> {
    lexicon
        .explanation_templates
        .get(&Symbol::new(kind))
        .ok_or_else(|| DialogueError::Missing {
            what: format!("explanationTemplate {kind}"),
        })
}

/// A medication fact in words, if there is a template for it.
fn medication_reason(lexicon: &Lexicon, fact: &Term) -> Result<Option<String>, DialogueError> {
    let Some(pred) = fact.functor() else {
        return Ok(None);
    };
    let args = fact.args();
    let Some(med) = args.first().and_then(Term::as_sym) else {
        return Ok(None);
    };
    let filled = match (pred.as_str(), args.get(1)) {
        ("takenBeforeActivity", None) => template(lexicon, "takenBeforeActivity")?
            .fill(&|n| (n == "med").then(|| lexicon.spoken(med)))?,
        ("takenAt", Some(slot)) => {
            let slot = slot_words(lexicon, slot);
            template(lexicon, "takenAt")?.fill(&|n| match n {
                "med" => Some(lexicon.spoken(med)),
                "slot" => slot.clone(),
                _ => None,
            })?
        }
        (kind @ ("maxPerDay" | "dosesPerDay"), Some(Term::Int(n))) => template(lexicon, kind)?
            .fill(&|p| match p {
                "med" => Some(lexicon.spoken(med)),
                "number" => Some(n.to_string()),
                _ => None,
            })?,
        _ => return Ok(None),
    };
    Ok(Some(filled))
}

/// A `(prefers user …)` fact in words.
fn preference(lexicon: &Lexicon, fact: &Term) -> Result<Option<String>, DialogueError> {
    if fact.functor().map(Symbol::as_str) != Some("prefers") {
        return Ok(None);
    }
    let Some(what) = fact.args().get(1) else {
        return Ok(None);
    };
    let args = what.args();
    let filled = match (what.functor().map(Symbol::as_str), args) {
        (Some("medicationBeforeActivityBy"), [_, Term::Int(n)]) => {
            let Some(distance) = lexicon.distance_words(*n) else {
                return Err(DialogueError::Missing {
                    what: "distancePhrase facts".into(),
                });
            };
            template(lexicon, "medicationBeforeActivityBy")?
                .fill(&|p| (p == "distance").then(|| distance.to_owned()))?
        }
        (Some("takenAt"), [_, slot]) => {
            let slot = slot_words(lexicon, slot);
            template(lexicon, "prefersTakenAt")?.fill(&|p| {
                if p == "slot" {
                    slot.clone()
                } else {
                    None
                }
            })?
        }
        (Some("sortOrder"), [Term::Sym(order)]) => {
            let order = lexicon.order_phrase.get(order).cloned();
            template(lexicon, "sortOrder")?.fill(&|p| {
                if p == "order" {
                    order.clone()
                } else {
                    None
                }
            })?
        }
        _ => return Ok(None),
    };
    Ok(Some(filled))
}

fn conclusion_words(lexicon: &Lexicon, conclusion: &Term) -> Result<String, DialogueError> {
    let unspeakable = |why: &str| DialogueError::Unspeakable {
        term: conclusion.to_string(),
        why: why.to_owned(),
    };
    let args = conclusion.args();
    let (kind, day, slot) = match (conclusion.functor().map(Symbol::as_str), args) {
        (Some("inSlot" | "pillAt"), [_, day, slot]) => ("conclusion", Some(day), slot),
        (Some("takenAt"), [_, slot]) => ("conclusion", None, slot),
        (Some("addPill"), [_, day, slot]) => ("conclusion", Some(day), slot),
        (Some("removePill"), [_, day, slot]) => ("conclusionRemove", Some(day), slot),
        _ => {
            return Err(unspeakable(
                "a conclusion is (inSlot MED DAY SLOT), (takenAt MED SLOT), (addPill …) or (removePill …)",
            ))
        }
    };
    let slot = slot_words(lexicon, slot)
        .ok_or_else(|| unspeakable("its slot is not one of the grid's"))?;
    let day = day.and_then(|d| day_words(lexicon, d));
    template(lexicon, kind)?.fill(&|p| match p {
        "slot" => Some(slot.clone()),
        "day" => day.clone(),
        _ => None,
    })
}

/// A slot (name or index) as explanations say it.
fn slot_words(lexicon: &Lexicon, slot: &Term) -> Option<String> {
    let slot = match slot {
        Term::Int(i) => lexicon.slot(*i)?,
        Term::Sym(s) => *s,
        _ => return None,
    };
    lexicon
        .explanation_slot_phrase
        .get(&slot)
        .or_else(|| lexicon.slot_phrase.get(&slot))
        .cloned()
}

fn day_words(lexicon: &Lexicon, day: &Term) -> Option<String> {
    match day {
        Term::Int(i) => lexicon.day(*i).map(|d| lexicon.spoken(d)),
        Term::Sym(s) => Some(lexicon.spoken(*s)),
        _ => None,
    }
}

/// A time or other value as it is said: strings without their quotes.
fn words_of(term: &Term) -> String {
    match term {
        Term::Str(s) => s.to_string(),
        other => other.to_string(),
    }
}

fn join_reasons(reasons: &[String]) -> String {
    match reasons {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{}, and {last}", rest.join(", ")),
    }
}

fn capitalized(text: &str) -> String {
    let mut chars = text.chars();
    match chars.next() {
        Some(first) => first.to_uppercase().chain(chars).collect(),
        None => String::new(),
    }
}
