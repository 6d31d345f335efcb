//! Clarifying what the understander could not settle: a question back for
//! an ambiguous part ("Which medication do you mean: Levodopa or
//! Metformin?") and a plain sentence for a name it does not know ("I don't
//! know a medication called aspirin."), by the lexicon's `clarifyTemplate`
//! and `unknownNameTemplate` facts.

use candor_kb::{Symbol, Term};

use crate::error::DialogueError;
use crate::lexicon::Lexicon;
use crate::roles::either;

/// Says `term`: an `(ambiguous ACT ROLE (anyOf C …) TERM)` as the question
/// of ROLE's `clarifyTemplate`, or an unknown name such as
/// `(unknownMedication "aspirin")` by its predicate's `unknownNameTemplate`.
pub fn clarify(lexicon: &Lexicon, term: &Term) -> Result<String, DialogueError> {
    let unspeakable = |why: &str| DialogueError::Unspeakable {
        term: term.to_string(),
        why: why.to_owned(),
    };
    let functor = term
        .functor()
        .ok_or_else(|| unspeakable("only questions back and unknown names are clarified"))?;
    match (functor.as_str(), term.args()) {
        ("ambiguous", [_, Term::Sym(role), candidates, _]) => {
            let template =
                lexicon
                    .clarify_templates
                    .get(role)
                    .ok_or_else(|| DialogueError::Missing {
                        what: format!("clarifyTemplate {}", role.as_str()),
                    })?;
            let names: Vec<String> = candidates
                .args()
                .iter()
                .filter_map(Term::as_sym)
                .map(|c| lexicon.spoken(c))
                .collect();
            let listed = (!names.is_empty()).then(|| either(&names, &lexicon.clarify_or));
            template.fill(&|name| match name {
                "candidates" => listed.clone(),
                _ => None,
            })
        }
        (_, [Term::Str(words)]) => {
            let template = lexicon
                .unknown_name_templates
                .get(&functor)
                .ok_or_else(|| DialogueError::Missing {
                    what: format!("unknownNameTemplate {}", functor.as_str()),
                })?;
            let words = words.to_string();
            template.fill(&|name| (name == "name").then(|| words.clone()))
        }
        _ => Err(unspeakable(
            "only questions back and unknown names are clarified",
        )),
    }
}

/// True when `term` is one [`clarify`] says: a question back or an unknown name.
pub fn needs_clarifying(lexicon: &Lexicon, term: &Term) -> bool {
    term.functor().is_some_and(|f: Symbol| {
        f.as_str() == "ambiguous" || lexicon.unknown_name_templates.contains_key(&f)
    })
}
