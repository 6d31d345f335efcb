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
//! Facts it speaks: any fact whose predicate has an `explanationTemplate` of
//! its name and `argumentRoles` (see the `roles` module), such as
//! `(takenAt MED SLOT)`; an event, `(isa EV KIND)` with an `activityNoun`
//! for KIND, together with `(atTime EV "TIME")` and `(onDay EV DAY)`
//! (template `event`); and any preference `(prefers user (PRED …))` whose
//! PRED has a `preferenceTemplate` and roles. Every other fact comes back in
//! [`Explanation::unspoken`].
//!
//! The conclusion is any fact whose predicate has a `conclusionTemplate`
//! and roles: `(inSlot MED DAY SLOT)`, `(pillAt MED DAY SLOT)`, `(takenAt
//! MED SLOT)`, or an `(addPill MED DAY SLOT)` or `(removePill MED DAY SLOT)`
//! with indexes, in the bundled lexicon. Reasons are joined with ", and "; the frame
//! templates `withPreference`, `withoutPreference`, `onlyPreference` and
//! `onlyConclusion` put reasons, preferences and conclusion in one sentence.

use candor_kb::{Symbol, Term};

use crate::error::DialogueError;
use crate::lexicon::Lexicon;
use crate::roles::{fill_by_roles, role_words, Register};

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
        if let Some(text) = reason(lexicon, fact)? {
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
            "time" => time_at
                .and_then(|j| facts[j].args().get(1))
                .map(|t| words_of(lexicon, t)),
            "day" => day_at
                .and_then(|j| facts[j].args().get(1))
                .and_then(|d| day_words(lexicon, d)),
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

/// A fact in words: one with an `explanationTemplate` and `argumentRoles`
/// of its predicate's name, such as `(takenAt Levodopa morning)`.
fn reason(lexicon: &Lexicon, fact: &Term) -> Result<Option<String>, DialogueError> {
    let Some(pred) = fact.functor() else {
        return Ok(None);
    };
    let Some(template) = lexicon.explanation_templates.get(&pred) else {
        return Ok(None);
    };
    fill_by_roles(lexicon, template, pred, fact.args(), Register::Explanation).transpose()
}

/// A `(prefers user (PRED …))` fact in words, by PRED's `preferenceTemplate`
/// and `argumentRoles`.
fn preference(lexicon: &Lexicon, fact: &Term) -> Result<Option<String>, DialogueError> {
    let (Some("prefers"), [_, what]) = (fact.functor().map(Symbol::as_str), fact.args()) else {
        return Ok(None);
    };
    let Some(pred) = what.functor() else {
        return Ok(None);
    };
    let Some(template) = lexicon.preference_templates.get(&pred) else {
        return Ok(None);
    };
    fill_by_roles(lexicon, template, pred, what.args(), Register::Explanation).transpose()
}

/// The conclusion in words, by its predicate's `conclusionTemplate` and roles.
fn conclusion_words(lexicon: &Lexicon, conclusion: &Term) -> Result<String, DialogueError> {
    let unspeakable = || DialogueError::Unspeakable {
        term: conclusion.to_string(),
        why: "a conclusion needs a conclusionTemplate and argumentRoles for its predicate, \
              and a medication, day and slot of the grid's, such as (inSlot MED DAY SLOT)"
            .to_owned(),
    };
    let pred = conclusion.functor().ok_or_else(unspeakable)?;
    let template = lexicon
        .conclusion_templates
        .get(&pred)
        .ok_or_else(unspeakable)?;
    fill_by_roles(
        lexicon,
        template,
        pred,
        conclusion.args(),
        Register::Explanation,
    )
    .ok_or_else(unspeakable)?
}

fn day_words(lexicon: &Lexicon, day: &Term) -> Option<String> {
    role_words(lexicon, "day", day, Register::Explanation)
}

/// A time or other value as it is said: strings without their quotes.
fn words_of(lexicon: &Lexicon, term: &Term) -> String {
    role_words(lexicon, "time", term, Register::Explanation).unwrap_or_default()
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
