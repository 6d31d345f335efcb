//! Confirmation questions: a preference the robot heard or inferred, or a
//! correction it understood, asked back to the person by the lexicon's
//! `confirmTemplate` facts ("So you prefer to take Levodopa right before an
//! activity?"). The person's "yes" or "no" then reads as `affirm` or `deny`
//! of the same term.

use candor_kb::{Symbol, Term};

use crate::error::DialogueError;
use crate::lexicon::Lexicon;
use crate::roles::{fill_by_roles, Register};

/// Asks back `term`: a `(prefers user (PRED …))` by PRED's `confirmTemplate`,
/// or a `(correction REJECTED (pillAt MED DAY SLOT))` by the `correction`
/// template; the arguments are said by their `argumentRoles`.
pub fn confirm(lexicon: &Lexicon, term: &Term) -> Result<String, DialogueError> {
    let unspeakable = |why: &str| DialogueError::Unspeakable {
        term: term.to_string(),
        why: why.to_owned(),
    };
    // A correction is asked with its own template, its wanted placement's roles.
    let (kind, said) = match (term.functor().map(Symbol::as_str), term.args()) {
        (Some("prefers"), [_, what]) => (
            what.functor()
                .ok_or_else(|| unspeakable("a preference is a term such as (sortOrder byDay)"))?,
            what,
        ),
        (Some("correction"), [_, wanted]) => (Symbol::new("correction"), wanted),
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
    let pred = said.functor().ok_or_else(|| {
        unspeakable("a correction wants a placement such as (pillAt MED DAY SLOT)")
    })?;
    let text = fill_by_roles(lexicon, template, pred, said.args(), Register::Conversation)
        .ok_or_else(|| {
            unspeakable(&format!(
                "the lexicon cannot say its arguments by the argumentRoles of {}",
                pred.as_str()
            ))
        })??;
    Ok(text)
}
