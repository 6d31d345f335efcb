//! Confirmation questions: a preference the robot heard or inferred, or a
//! correction it understood, asked back to the person by the lexicon's
//! `confirmTemplate` facts ("So you prefer to take Levodopa right before an
//! activity?"). The person's "yes" or "no" then reads as `affirm` or `deny`
//! of the same term.

use candor_kb::{Symbol, Term};

use crate::error::DialogueError;
use crate::lexicon::Lexicon;

/// Asks back `term`: a `(prefers user (medicationBeforeActivityBy MED N))`,
/// `(prefers user (takenAt MED SLOT))`, `(prefers user (sortOrder ORDER))`,
/// `(prefers user (sortFirst MED-OR-DAY))` or a `(correction REJECTED
/// (pillAt MED DAY SLOT))`.
pub fn confirm(lexicon: &Lexicon, term: &Term) -> Result<String, DialogueError> {
    let unspeakable = |why: &str| DialogueError::Unspeakable {
        term: term.to_string(),
        why: why.to_owned(),
    };
    let (kind, args): (Symbol, &[Term]) = match (term.functor().map(Symbol::as_str), term.args()) {
        (Some("prefers"), [_, what]) => (
            what.functor()
                .ok_or_else(|| unspeakable("a preference is a term such as (sortOrder byDay)"))?,
            what.args(),
        ),
        (Some("correction"), [_, wanted]) => (Symbol::new("correction"), wanted.args()),
        _ => {
            return Err(unspeakable(
                "only preferences and corrections are confirmed",
            ))
        }
    };
    let template = lexicon
        .confirm_templates
        .get(&kind)
        .ok_or_else(|| DialogueError::Missing {
            what: format!("confirmTemplate {}", kind.as_str()),
        })?;
    let sym_at = |i: usize| args.get(i).and_then(Term::as_sym);
    let spoken_at = |i: usize| sym_at(i).map(|s| lexicon.spoken(s));
    let text = template.fill(&|name| match (kind.as_str(), name) {
        (_, "med") => spoken_at(0),
        ("medicationBeforeActivityBy", "distance") => match args.get(1) {
            Some(Term::Int(n)) => lexicon.confirm_distance_words(*n).map(str::to_owned),
            _ => None,
        },
        ("takenAt", "slot") => sym_at(1).and_then(|s| lexicon.slot_phrase.get(&s).cloned()),
        ("sortOrder", "order") => sym_at(0).and_then(|o| lexicon.order_phrase.get(&o).cloned()),
        ("sortFirst", "what") => spoken_at(0),
        ("correction", "day") => spoken_at(1),
        ("correction", "slot") => sym_at(2).and_then(|s| lexicon.slot_phrase.get(&s).cloned()),
        _ => None,
    })?;
    Ok(text)
}
