//! The dialogue context: what the robot last said, the term it said, the
//! pill the person last handled and the grid, against which "that pill",
//! "it" and a bare "Why?" are resolved.
//!
//! # The focus contract
//!
//! "it", "that pill", "that one" and a bare "Why?" are about the focus,
//! which is, in this order:
//! 1. the pill the person just placed or removed, when the caller has said
//!    so with [`DialogueContext::after_handling`] since the robot last spoke;
//! 2. what the robot's last term is about ([`DialogueContext::after_saying`]),
//!    by the `argumentRoles` of its predicate;
//! 3. the last pill of [`DialogueContext::grid`] (the order they were placed in).
//!
//! When "it" is said and none of these gives a medication, the understander
//! does not guess: it asks back, `(ambiguous ACT med (anyOf …) TERM)`, with
//! the medications on the grid as candidates (see [`crate::understand`]).

use candor_kb::{read_terms, KbError, Symbol, Term};

use crate::error::DialogueError;
use crate::lexicon::{Lexicon, Meaning};
use crate::reading::read;

/// A pill on the grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Placement {
    /// The medication.
    pub med: Symbol,
    /// The day, such as `Wednesday`.
    pub day: Symbol,
    /// The slot, such as `noon`.
    pub slot: Symbol,
}

/// What the person's words are understood against.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DialogueContext {
    /// The robot's last utterance.
    pub last_utterance: Option<String>,
    /// The term of the robot's last utterance, such as `(removePill Levodopa 3 1)`.
    pub last_term: Option<Term>,
    /// The pills on the grid, in the order they were placed.
    pub grid: Vec<Placement>,
    /// The pill the person placed or removed last, when that happened
    /// after the robot last spoke: the focus of "it" and "that pill".
    pub last_handled: Option<Placement>,
}

/// The medication, day and slot a context is about; each may be unknown.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Focus {
    /// The medication.
    pub med: Option<Symbol>,
    /// The day.
    pub day: Option<Symbol>,
    /// The slot.
    pub slot: Option<Symbol>,
    /// True when the robot's last utterance named a time of day.
    pub slot_said: bool,
}

impl DialogueContext {
    /// An empty context: nothing said yet, an empty grid.
    pub fn new() -> DialogueContext {
        DialogueContext::default()
    }

    /// The context after the robot said `text` meaning `term`: its words
    /// are now the focus, before any pill handled earlier.
    pub fn after_saying(mut self, text: &str, term: Term) -> DialogueContext {
        self.last_utterance = Some(text.to_owned());
        self.last_term = Some(term);
        self.last_handled = None;
        self
    }

    /// The context after the person placed or removed `pill`: it is now the
    /// focus of "it", "that pill" and a bare "Why?", before the robot's last
    /// words (which still give "yes" and "thanks" their object).
    pub fn after_handling(mut self, pill: Placement) -> DialogueContext {
        self.last_handled = Some(pill);
        self
    }

    /// Reads a context from `.krf` text: `(robotSaid "TEXT")`,
    /// `(robotTerm TERM)`, `(pillAt MED DAY SLOT)` and `(personHandled MED
    /// DAY SLOT)` (the pill just placed or removed) facts; `origin` names
    /// the text in errors. The robot's term may have variables
    /// (`(robotTerm (ambiguous … (takenAt ?med bedtime)))`).
    pub fn from_krf(text: &str, origin: &str) -> Result<DialogueContext, DialogueError> {
        let mut ctx = DialogueContext::new();
        // Terms, not knowledge: what the robot said may have open parts,
        // such as the ?med of a question back.
        for item in read_terms(text, origin).map_err(KbError::from)? {
            let fact = item.term;
            let bad = |why: &str| DialogueError::BadContext {
                origin: format!("{}:{}", origin, item.location.line),
                fact: fact.to_string(),
                why: why.to_owned(),
            };
            match (fact.functor().map(Symbol::as_str), fact.args()) {
                (Some("robotSaid"), [Term::Str(s)]) => ctx.last_utterance = Some(s.to_string()),
                (Some("robotSaid"), _) => return Err(bad("robotSaid takes one string")),
                (Some("robotTerm"), [term]) => ctx.last_term = Some(term.clone()),
                (Some("robotTerm"), _) => return Err(bad("robotTerm takes one term")),
                (Some("pillAt"), [Term::Sym(med), Term::Sym(day), Term::Sym(slot)]) => {
                    ctx.grid.push(Placement {
                        med: *med,
                        day: *day,
                        slot: *slot,
                    })
                }
                (Some("pillAt"), _) => {
                    return Err(bad("pillAt takes a medication, a day and a slot"))
                }
                (Some("personHandled"), [Term::Sym(med), Term::Sym(day), Term::Sym(slot)]) => {
                    ctx.last_handled = Some(Placement {
                        med: *med,
                        day: *day,
                        slot: *slot,
                    })
                }
                (Some("personHandled"), _) => {
                    return Err(bad("personHandled takes a medication, a day and a slot"))
                }
                _ => {}
            }
        }
        Ok(ctx)
    }

    /// What the robot's last term is about, with indexes read as day and slot
    /// names; when the robot has said nothing, the last pill placed.
    pub fn focus(&self, lexicon: &Lexicon) -> Focus {
        if let Some(pill) = self.last_handled {
            // The person's own action is more recent than anything said.
            return Focus {
                med: Some(pill.med),
                day: Some(pill.day),
                slot: Some(pill.slot),
                slot_said: true,
            };
        }
        let Some(term) = &self.last_term else {
            return self
                .grid
                .last()
                .map(|p| Focus {
                    med: Some(p.med),
                    day: Some(p.day),
                    slot: Some(p.slot),
                    slot_said: false,
                })
                .unwrap_or_default();
        };
        let (med, day, slot) = about(lexicon, term);
        let slot_said = self.last_utterance.as_deref().is_some_and(|said| {
            read(lexicon, said).units.iter().any(|u| {
                u.time.is_some() || u.meanings.iter().any(|m| matches!(m, Meaning::Slot(_)))
            })
        });
        Focus {
            med,
            day,
            slot,
            slot_said,
        }
    }
}

/// The medication, day and slot a term of the robot's is about, by the
/// `argumentRoles` of its predicate (an action, a placement, a
/// medication's slot); for a term without roles, such as a preference or a
/// correction, what the last of its inner terms that names any is about.
fn about(lexicon: &Lexicon, term: &Term) -> (Option<Symbol>, Option<Symbol>, Option<Symbol>) {
    let args = term.args();
    let Some(roles) = term.functor().and_then(|f| lexicon.argument_roles.get(&f)) else {
        return args
            .iter()
            .rev()
            .filter(|inner| inner.functor().is_some())
            .map(|inner| about(lexicon, inner))
            .find(|found| *found != (None, None, None))
            .unwrap_or_default();
    };
    let at = |role: &str| {
        roles
            .iter()
            .position(|r| r.as_str() == role)
            .and_then(|i| args.get(i))
    };
    let med = at("med").and_then(Term::as_sym);
    let day = at("day").and_then(|t| match t {
        Term::Int(n) => lexicon.day(*n),
        Term::Sym(s) => Some(*s),
        _ => None,
    });
    let slot = at("slot").and_then(|t| match t {
        Term::Int(n) => lexicon.slot(*n),
        Term::Sym(s) => Some(*s),
        _ => None,
    });
    (med, day, slot)
}
