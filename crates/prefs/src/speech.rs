//! Saying preferences, questions and where a preference came from, by the
//! template facts of `preferences.krf` and the lexicon's phrases; the
//! template language is candor-dialogue's.

use candor_dialogue::Template;
use candor_kb::{Symbol, Term};

use crate::error::PrefsError;
use crate::knowledge::PrefsKnowledge;
use crate::record::preference_parts;

const SECONDS_PER_DAY: f64 = 86_400.0;
/// 1 January 1970, day 0 of Unix time, was a Thursday (index 4 from Sunday).
const EPOCH_WEEKDAY: i64 = 4;

/// Fills the template `(pred KIND "TEXT")` with `values`.
pub fn fill(
    knowledge: &PrefsKnowledge,
    pred: &str,
    kind: &str,
    values: &[(&str, String)],
) -> Result<String, PrefsError> {
    let what = format!("({pred} {kind} ...)");
    let text = knowledge
        .text(pred, &[Term::sym(kind)])
        .ok_or_else(|| PrefsError::Knowledge {
            what: format!("no {what} template"),
        })?;
    let template =
        Template::parse(&text, &what).map_err(|why| PrefsError::Knowledge { what: why })?;
    template
        .fill(&|name| {
            values
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| v.clone())
        })
        .map_err(|e| PrefsError::Speech {
            what,
            why: e.to_string(),
        })
}

/// How a term is spoken: its `spoken` form, a string's text, or its printed form.
pub fn spoken(knowledge: &PrefsKnowledge, term: &Term) -> String {
    match term {
        Term::Str(s) => s.to_string(),
        _ => knowledge
            .text("spoken", std::slice::from_ref(term))
            .unwrap_or_else(|| term.to_string()),
    }
}

/// A preference as it reads after "you prefer to", such as "take Levodopa immediately before activity".
pub fn preference_phrase(
    knowledge: &PrefsKnowledge,
    preference: &Term,
) -> Result<String, PrefsError> {
    let parts = preference_parts(preference)?;
    let pred = Term::Sym(parts.pred);
    let text = knowledge
        .text("preferencePhrase", std::slice::from_ref(&pred))
        .ok_or_else(|| PrefsError::Knowledge {
            what: format!("no (preferencePhrase {} \"TEXT\") fact", parts.pred),
        })?;
    let template = Template::parse(&text, parts.pred.as_str())
        .map_err(|why| PrefsError::Knowledge { what: why })?;
    let argument = |name: &str| -> Option<String> {
        let position: usize = name.parse().ok()?;
        let value = parts.args.get(position.checked_sub(1)?)?;
        let table = knowledge
            .values(
                "argumentPhrase",
                &[pred.clone(), Term::Int(position as i64)],
            )
            .into_iter()
            .find_map(|t| t.as_sym());
        table
            .and_then(|t: Symbol| knowledge.text(t.as_str(), std::slice::from_ref(value)))
            .or_else(|| Some(spoken(knowledge, value)))
    };
    template.fill(&argument).map_err(|e| PrefsError::Speech {
        what: preference.to_string(),
        why: e.to_string(),
    })
}

/// The spoken weekday of a Unix time, by the lexicon's `dayIndex` and `spoken` facts.
pub fn weekday(knowledge: &PrefsKnowledge, at: f64) -> Result<String, PrefsError> {
    let days = (at / SECONDS_PER_DAY).floor() as i64;
    let index = (days + EPOCH_WEEKDAY).rem_euclid(7);
    let day = knowledge
        .subject("dayIndex", &Term::Int(index))
        .ok_or_else(|| PrefsError::Knowledge {
            what: format!("no (dayIndex DAY {index}) fact"),
        })?;
    Ok(spoken(knowledge, &day))
}

/// How long ago `then` was, seen from `now`, by the `weeksAgoPhrase` facts.
pub fn weeks_ago(knowledge: &PrefsKnowledge, then: f64, now: f64) -> Result<String, PrefsError> {
    let weeks = ((now - then) / (7.0 * SECONDS_PER_DAY)).floor().max(0.0);
    let phrases = knowledge.numbered_texts("weeksAgoPhrase");
    phrases
        .iter()
        .rev()
        .find(|(n, _)| *n <= weeks)
        .or_else(|| phrases.first())
        .map(|(_, p)| p.clone())
        .ok_or_else(|| PrefsError::Knowledge {
            what: "no (weeksAgoPhrase N \"TEXT\") fact".into(),
        })
}
