//! Speaking hints: a robot action term and an assistance level become an
//! English sentence by the lexicon's `hintTemplate` facts.

use std::fmt;

use candor_kb::{Symbol, Term};

use crate::error::DialogueError;
use crate::lexicon::Lexicon;

/// How much the robot's hint gives away, least to most.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Level {
    /// Encouragement only: "You're doing well. Keep going."
    Supportive,
    /// A question that points at the problem: "Is anything missing on Wednesday?"
    NonDirective,
    /// What to do: "Try placing a Levodopa pill in the morning on Wednesday."
    Directive,
    /// The directive with "here" and a point at the grid position.
    Gesture,
}

/// Every level, least to most.
pub const ALL_LEVELS: [Level; 4] = [
    Level::Supportive,
    Level::NonDirective,
    Level::Directive,
    Level::Gesture,
];

impl Level {
    /// The level's name in the lexicon: `supportive`, `nonDirective`, `directive`, `gesture`.
    pub fn name(self) -> &'static str {
        match self {
            Level::Supportive => "supportive",
            Level::NonDirective => "nonDirective",
            Level::Directive => "directive",
            Level::Gesture => "gesture",
        }
    }

    /// The level named `name`; `non-directive` and `non_directive` are accepted too.
    pub fn from_name(name: &str) -> Option<Level> {
        let folded: String = name
            .chars()
            .filter(|c| c.is_alphanumeric())
            .flat_map(char::to_lowercase)
            .collect();
        ALL_LEVELS
            .into_iter()
            .find(|l| l.name().to_lowercase() == folded)
    }
}

impl fmt::Display for Level {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A hint as the robot says it.
#[derive(Clone, Debug, PartialEq)]
pub struct Utterance {
    /// The sentence.
    pub text: String,
    /// The level it was said at.
    pub level: Level,
    /// The action term it is about, such as `(removePill Levodopa 3 1)`.
    pub focus: Term,
    /// The grid position to point at, as (day, slot), for a gesture.
    pub point: Option<(Symbol, Symbol)>,
}

/// A grid action: what, which medication, which day and slot.
struct Action {
    name: Symbol,
    med: Symbol,
    day: Option<Symbol>,
    slot: Option<Symbol>,
}

/// Says `term`, an `(addPill MED DAY SLOT)` or `(removePill MED DAY SLOT)`
/// with grid indexes (or day and slot names), at `level`.
pub fn say(lexicon: &Lexicon, term: &Term, level: Level) -> Result<Utterance, DialogueError> {
    let action = read_action(lexicon, term)?;
    let level_sym = Symbol::new(level.name());
    let template = lexicon
        .hint_templates
        .get(&(level_sym, action.name))
        .ok_or_else(|| DialogueError::Missing {
            what: format!("hintTemplate {} {}", level.name(), action.name.as_str()),
        })?;
    let text = template.fill(&|name| match name {
        "med" => Some(lexicon.spoken(action.med)),
        "day" => action.day.map(|d| lexicon.spoken(d)),
        "slot" => action
            .slot
            .and_then(|s| lexicon.slot_phrase.get(&s).cloned()),
        _ => None,
    })?;
    let point = match (level, action.day, action.slot) {
        (Level::Gesture, Some(day), Some(slot)) => Some((day, slot)),
        _ => None,
    };
    Ok(Utterance {
        text,
        level,
        focus: term.clone(),
        point,
    })
}

fn read_action(lexicon: &Lexicon, term: &Term) -> Result<Action, DialogueError> {
    let unspeakable = |why: &str| DialogueError::Unspeakable {
        term: term.to_string(),
        why: why.to_owned(),
    };
    let name = term
        .functor()
        .ok_or_else(|| unspeakable("a hint is about an action such as (addPill Levodopa 3 0)"))?;
    let [med, day, slot] = term.args() else {
        return Err(unspeakable("an action has a medication, a day and a slot"));
    };
    let med = med
        .as_sym()
        .ok_or_else(|| unspeakable("the medication should be a name"))?;
    let day = match day {
        Term::Int(i) => Some(
            lexicon
                .day(*i)
                .ok_or_else(|| unspeakable("days are 0 (Sunday) to 6"))?,
        ),
        Term::Sym(s) => Some(*s),
        Term::Var(_) => None,
        _ => {
            return Err(unspeakable(
                "the day should be an index 0 to 6 or a day's name",
            ))
        }
    };
    let slot = match slot {
        Term::Int(i) => Some(
            lexicon
                .slot(*i)
                .ok_or_else(|| unspeakable("slots are 0 (morning) to 3"))?,
        ),
        Term::Sym(s) => Some(*s),
        Term::Var(_) => None,
        _ => {
            return Err(unspeakable(
                "the slot should be an index 0 to 3 or a slot's name",
            ))
        }
    };
    Ok(Action {
        name,
        med,
        day,
        slot,
    })
}
