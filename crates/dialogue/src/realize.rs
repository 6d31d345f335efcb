//! Speaking hints: a robot action term and an assistance level become an
//! English sentence by the lexicon's `hintTemplate` facts.

use candor_kb::{Symbol, Term};

use crate::error::DialogueError;
use crate::lexicon::Lexicon;

/// A hint as the robot says it.
#[derive(Clone, Debug, PartialEq)]
pub struct Utterance {
    /// The sentence.
    pub text: String,
    /// The level it was said at, as the lexicon names it (`directive`).
    pub level: Symbol,
    /// The action term it is about, such as `(removePill Levodopa 3 1)`.
    pub focus: Term,
    /// The grid position to point at, as (day, slot), at a level the
    /// lexicon says points (`hintPoints`).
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
/// with grid indexes (or day and slot names), at `level`: a level the
/// lexicon has a `hintTemplate` for, such as `directive`.
pub fn say(lexicon: &Lexicon, term: &Term, level: Symbol) -> Result<Utterance, DialogueError> {
    let action = read_action(lexicon, term)?;
    let template = lexicon
        .hint_templates
        .get(&(level, action.name))
        .ok_or_else(|| DialogueError::Missing {
            what: format!("hintTemplate {} {}", level.as_str(), action.name.as_str()),
        })?;
    let text = template.fill(&|name| match name {
        "med" => Some(lexicon.spoken(action.med)),
        "day" => action.day.map(|d| lexicon.spoken(d)),
        "slot" => action
            .slot
            .and_then(|s| lexicon.slot_phrase.get(&s).cloned()),
        _ => None,
    })?;
    let point = match (action.day, action.slot) {
        (Some(day), Some(slot)) if lexicon.hint_points(level) => Some((day, slot)),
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
                .ok_or_else(|| unspeakable(&lexicon.index_range("days", &lexicon.days)))?,
        ),
        Term::Sym(s) => Some(*s),
        Term::Var(_) => None,
        _ => return Err(unspeakable("the day should be a day's index or its name")),
    };
    let slot = match slot {
        Term::Int(i) => Some(
            lexicon
                .slot(*i)
                .ok_or_else(|| unspeakable(&lexicon.index_range("slots", &lexicon.slots)))?,
        ),
        Term::Sym(s) => Some(*s),
        Term::Var(_) => None,
        _ => return Err(unspeakable("the slot should be a slot's index or its name")),
    };
    Ok(Action {
        name,
        med,
        day,
        slot,
    })
}
