//! How a fact's arguments are said. The lexicon's `argumentRoles` facts
//! name what each argument of a predicate is, `(argumentRoles takenAt (med
//! slot))`, and a template says each role by its placeholder, `{med} is
//! taken {slot}`. So a new kind of fact is spoken by writing its roles and
//! a template, with no code.
//!
//! A role is said from the lexicon's tables: `med`, `day` and `what` by
//! their spoken names, `slot` by a slot phrase, `distance` by the distance
//! phrases and `order` by the sorting-order phrases; any other role as the
//! value is written (a number, a time).

use candor_kb::{Symbol, Term};

use crate::error::DialogueError;
use crate::lexicon::Lexicon;
use crate::template::Template;

/// Where a value is said, which picks between the lexicon's phrasings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Register {
    /// In an explanation: "in the afternoon", "a few hours before".
    Explanation,
    /// In a question back to the person: "at noon", "right before".
    Conversation,
}

/// The words for `value` in `role`, or None when the lexicon cannot say it.
pub(crate) fn role_words(
    lexicon: &Lexicon,
    role: &str,
    value: &Term,
    register: Register,
) -> Option<String> {
    match role {
        "med" | "what" => match value.functor().map(Symbol::as_str) {
            // (anyOf A B): "A or B", as the understander gives for "the green pills".
            Some("anyOf") => {
                let names: Option<Vec<String>> = value
                    .args()
                    .iter()
                    .map(|a| a.as_sym().map(|s| lexicon.spoken(s)))
                    .collect();
                names
                    .filter(|n| !n.is_empty())
                    .map(|n| either(&n, &lexicon.clarify_or))
            }
            _ => value.as_sym().map(|s| lexicon.spoken(s)),
        },
        "day" => match value {
            Term::Int(i) => lexicon.day(*i).map(|d| lexicon.spoken(d)),
            Term::Sym(s) => Some(lexicon.spoken(*s)),
            _ => None,
        },
        "slot" => {
            let slot = match value {
                Term::Int(i) => lexicon.slot(*i)?,
                Term::Sym(s) => *s,
                _ => return None,
            };
            let spoken = match register {
                Register::Explanation => lexicon.explanation_slot_phrase.get(&slot),
                Register::Conversation => None,
            };
            spoken.or_else(|| lexicon.slot_phrase.get(&slot)).cloned()
        }
        "distance" => match (value, register) {
            (Term::Int(n), Register::Explanation) => lexicon.distance_words(*n),
            (Term::Int(n), Register::Conversation) => lexicon.confirm_distance_words(*n),
            _ => None,
        }
        .map(str::to_owned),
        "order" => value
            .as_sym()
            .and_then(|o| lexicon.order_phrase.get(&o).cloned()),
        // Other roles (a number, a clock time) as written; never a variable or a term.
        _ => match value {
            Term::Str(s) => Some(s.to_string()),
            Term::Int(_) | Term::Dec(_) => Some(value.to_string()),
            _ => None,
        },
    }
}

/// "A", "A or B", "A, B or C", with the lexicon's word for "or".
pub(crate) fn either(names: &[String], or: &str) -> String {
    match names {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} {or} {last}", init.join(", ")),
    }
}

/// `template` filled with `args`, the arguments of a `pred` fact, by
/// `pred`'s roles. None when the lexicon gives `pred` no roles, gives a
/// different number of them, or cannot say one of the arguments.
pub(crate) fn fill_by_roles(
    lexicon: &Lexicon,
    template: &Template,
    pred: Symbol,
    args: &[Term],
    register: Register,
) -> Option<Result<String, DialogueError>> {
    let roles = lexicon.argument_roles.get(&pred)?;
    if roles.len() != args.len() {
        return None;
    }
    let words: Vec<(Symbol, String)> = roles
        .iter()
        .zip(args)
        .map(|(role, arg)| role_words(lexicon, role.as_str(), arg, register).map(|w| (*role, w)))
        .collect::<Option<_>>()?;
    Some(template.fill(&|name| {
        words
            .iter()
            .find(|(role, _)| role.as_str() == name)
            .map(|(_, w)| w.clone())
    }))
}
