//! Understanding: an utterance and its dialogue context become a dialogue
//! act with a term. The words come from the lexicon; this module holds only
//! the grammar of which act a set of meanings makes.

use std::fmt;

use candor_kb::{Symbol, Term};

use crate::context::{DialogueContext, Focus};
use crate::lexicon::{Lexicon, Meaning};
use crate::reading::{read, Reading, Unit};

/// The kinds of dialogue act.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Act {
    /// "Why?": the term is the query to explain.
    Why,
    /// "Why not at noon?": the term is the alternative to explain against.
    WhyNot,
    /// "No, not in the morning, at noon": `(correction REJECTED WANTED)`.
    Correction,
    /// "I'd rather do one day at a time": `(prefers user …)`.
    StatedPreference,
    /// "I'm stuck": `(requestsHelp user)`.
    HelpRequest,
    /// "Oh, right. Thank you.": `(acknowledges user TERM)`.
    Acknowledge,
    /// "Yes": `(affirms user TERM)`.
    Affirm,
    /// "No, not quite": `(denies user TERM)`.
    Deny,
    /// "I have a dance class Friday at 6pm": `(and FACTS…)`.
    Calendar,
    /// One of the robot's own hints read back: its action term.
    Hint,
    /// Nothing understood: `(unknown "WORD"…)`.
    Unknown,
}

impl Act {
    /// The act's name as printed: `why`, `whyNot`, `statedPreference`, ….
    pub fn name(self) -> &'static str {
        match self {
            Act::Why => "why",
            Act::WhyNot => "whyNot",
            Act::Correction => "correction",
            Act::StatedPreference => "statedPreference",
            Act::HelpRequest => "helpRequest",
            Act::Acknowledge => "acknowledge",
            Act::Affirm => "affirm",
            Act::Deny => "deny",
            Act::Calendar => "calendar",
            Act::Hint => "hint",
            Act::Unknown => "unknown",
        }
    }

    /// The act with the given printed name.
    pub fn from_name(name: &str) -> Option<Act> {
        ALL_ACTS.iter().copied().find(|a| a.name() == name)
    }
}

/// Every act, in the order they are documented.
pub const ALL_ACTS: [Act; 11] = [
    Act::Why,
    Act::WhyNot,
    Act::Correction,
    Act::StatedPreference,
    Act::HelpRequest,
    Act::Acknowledge,
    Act::Affirm,
    Act::Deny,
    Act::Calendar,
    Act::Hint,
    Act::Unknown,
];

impl fmt::Display for Act {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What an utterance was understood to say.
#[derive(Clone, Debug, PartialEq)]
pub struct Understanding {
    /// The dialogue act.
    pub act: Act,
    /// The act's term; parts that neither the words nor the context gave are
    /// variables (`?med`, `?day`, `?slot`).
    pub term: Term,
    /// Words not found in the lexicon.
    pub unknown: Vec<String>,
    /// Misspellings repaired, as (written, read as).
    pub corrections: Vec<(String, String)>,
    /// True when the utterance was too long and only its start was read.
    pub truncated: bool,
}

impl Understanding {
    /// The facts the act states: the conjuncts of a calendar act's term, the
    /// term itself for a stated preference, none otherwise.
    pub fn facts(&self) -> Vec<Term> {
        match self.act {
            Act::Calendar => self.term.args().to_vec(),
            Act::StatedPreference => vec![self.term.clone()],
            _ => Vec::new(),
        }
    }
}

/// The meanings an utterance mentions, with the index of the unit each is in.
#[derive(Default)]
struct Mentions {
    meds: Vec<(Symbol, usize)>,
    colours: Vec<Symbol>,
    shapes: Vec<Symbol>,
    days: Vec<(Symbol, usize)>,
    slots: Vec<(Symbol, usize)>,
    times: Vec<(crate::reading::ClockTime, usize)>,
    activities: Vec<Symbol>,
    distances: Vec<i64>,
    orders: Vec<Symbol>,
    anaphor: bool,
    /// Cues with the index of the unit they are in.
    cues: Vec<(Symbol, usize)>,
}

impl Mentions {
    fn of(units: &[Unit], lexicon: &Lexicon) -> Mentions {
        let mut m = Mentions::default();
        for (i, unit) in units.iter().enumerate() {
            if let Some(t) = unit.time {
                m.times.push((t, i));
                m.slots.push((lexicon.slot_of_hour(t.hour), i));
            }
            for meaning in &unit.meanings {
                match *meaning {
                    Meaning::Med(s) => m.meds.push((s, i)),
                    Meaning::Colour(s) => m.colours.push(s),
                    Meaning::Shape(s) => m.shapes.push(s),
                    Meaning::Day(s) => m.days.push((s, i)),
                    Meaning::Slot(s) => m.slots.push((s, i)),
                    Meaning::Activity(s) => m.activities.push(s),
                    Meaning::Distance(d) => m.distances.push(d),
                    Meaning::Order(s) => m.orders.push(s),
                    Meaning::Anaphor => m.anaphor = true,
                    Meaning::Cue(c) => m.cues.push((c, i)),
                    _ => {}
                }
            }
        }
        m
    }

    fn has(&self, cue: &str) -> bool {
        self.cues.iter().any(|(c, _)| c.as_str() == cue)
    }

    fn first(&self, cue: &str) -> Option<usize> {
        self.cues
            .iter()
            .find(|(c, _)| c.as_str() == cue)
            .map(|(_, i)| *i)
    }

    fn placement(&self) -> bool {
        !self.days.is_empty() || !self.slots.is_empty()
    }

    /// The medications named outright or by colour and shape.
    fn named_meds(&self, lexicon: &Lexicon) -> Vec<Symbol> {
        let mut meds: Vec<Symbol> = self.meds.iter().map(|(m, _)| *m).collect();
        if meds.is_empty() && (!self.colours.is_empty() || !self.shapes.is_empty()) {
            let colour = self.colours.first().copied();
            let shape = self.shapes.first().copied();
            // When colour and shape together fit nothing, the colour is the surer cue.
            meds = lexicon.meds_looking(colour, shape);
            if meds.is_empty() && colour.is_some() {
                meds = lexicon.meds_looking(colour, None);
            }
            if meds.is_empty() {
                meds = lexicon.meds_looking(None, shape);
            }
        }
        meds.dedup();
        meds
    }
}

/// Understands `text` said in `context`.
pub fn understand(lexicon: &Lexicon, text: &str, context: &DialogueContext) -> Understanding {
    let reading = read(lexicon, text);
    let mentions = Mentions::of(&reading.units, lexicon);
    let focus = context.focus(lexicon);
    let (act, term) = classify(lexicon, &reading, &mentions, &focus, context);
    Understanding {
        act,
        term,
        unknown: reading.unknown,
        corrections: reading.corrections,
        truncated: reading.truncated,
    }
}

fn classify(
    lexicon: &Lexicon,
    reading: &Reading,
    m: &Mentions,
    focus: &Focus,
    context: &DialogueContext,
) -> (Act, Term) {
    let med = || resolved_med(lexicon, m, focus);
    if let Some(term) = hint_term(lexicon, m) {
        return (Act::Hint, term);
    }
    if m.has("whyNot") {
        return (Act::WhyNot, query(lexicon, m, focus, false));
    }
    if m.has("why") {
        return (Act::Why, query(lexicon, m, focus, true));
    }
    if m.has("help") {
        let term = match m.named_meds(lexicon).first() {
            Some(med) => app("requestsHelp", [sym("user"), Term::Sym(*med)]),
            None => app("requestsHelp", [sym("user")]),
        };
        return (Act::HelpRequest, term);
    }
    if let Some(&distance) = m.distances.first() {
        let pref = app("medicationBeforeActivityBy", [med(), Term::Int(distance)]);
        return (Act::StatedPreference, prefers(pref));
    }
    if let Some(&order) = m.orders.first() {
        return (
            Act::StatedPreference,
            prefers(app("sortOrder", [Term::Sym(order)])),
        );
    }
    if m.has("start") {
        if let Some(first) = sort_first(lexicon, m) {
            return (Act::StatedPreference, prefers(app("sortFirst", [first])));
        }
    }
    if let Some(&activity) = m.activities.first() {
        if !m.days.is_empty() || !m.times.is_empty() {
            return (Act::Calendar, calendar(m, activity));
        }
    }
    let negated = m.has("negation") || m.has("move");
    let wants_other = (m.has("want") || m.has("prefer"))
        && m.anaphor
        && focus.slot.is_some()
        && m.slots.iter().any(|(s, _)| Some(*s) != focus.slot);
    if m.placement() && (negated || wants_other) {
        return (Act::Correction, correction(lexicon, reading, m, focus));
    }
    if (m.has("prefer") || m.has("want")) && !m.slots.is_empty() {
        let pref = app("takenAt", [med(), Term::Sym(m.slots[0].0)]);
        return (Act::StatedPreference, prefers(pref));
    }
    let reply = [
        ("acknowledge", Act::Acknowledge, "acknowledges"),
        ("affirm", Act::Affirm, "affirms"),
        ("deny", Act::Deny, "denies"),
    ]
    .into_iter()
    .filter_map(|(cue, act, pred)| m.first(cue).map(|at| (at, act, pred)))
    .min_by_key(|(at, _, _)| *at);
    if let Some((_, act, pred)) = reply {
        let term = match &context.last_term {
            Some(said) => app(pred, [sym("user"), said.clone()]),
            None => app(pred, [sym("user")]),
        };
        return (act, term);
    }
    let words = reading.unknown.iter().map(|w| Term::string(w));
    (Act::Unknown, app("unknown", words))
}

/// The robot's own hints, read back into their action terms.
fn hint_term(lexicon: &Lexicon, m: &Mentions) -> Option<Term> {
    let day = m.days.first().and_then(|(d, _)| lexicon.day_index(*d));
    let slot = m.slots.first().and_then(|(s, _)| lexicon.slot_index(*s));
    let index = |i: Option<i64>, var: &str| i.map(Term::Int).unwrap_or_else(|| Term::var(var));
    let med = m
        .named_meds(lexicon)
        .first()
        .map(|s| Term::Sym(*s))
        .unwrap_or_else(|| Term::var("med"));
    let action = |name: &str, med: Term| app(name, [med, index(day, "day"), index(slot, "slot")]);
    if m.has("tryAdd") {
        Some(action("addPill", med))
    } else if m.has("tryRemove") {
        Some(action("removePill", med))
    } else if m.has("missing") {
        Some(action("addPill", Term::var("med")))
    } else if m.has("extra") {
        Some(action("removePill", Term::var("med")))
    } else if m.has("keepGoing") {
        Some(app("encourage", [sym("user")]))
    } else {
        None
    }
}

/// The query a why or why-not asks: `(inSlot MED DAY SLOT)` when it is about
/// a time of day, `(onDate MED DAY)` otherwise.
fn query(lexicon: &Lexicon, m: &Mentions, focus: &Focus, bare_uses_said: bool) -> Term {
    let med = resolved_med(lexicon, m, focus);
    let day = m.days.first().map(|(d, _)| *d).or(focus.day);
    let said_slot = m.slots.first().map(|(s, _)| *s);
    let nothing_named = m.days.is_empty() && m.meds.is_empty() && said_slot.is_none();
    let slot = said_slot.or_else(|| {
        (bare_uses_said && nothing_named && focus.slot_said)
            .then_some(focus.slot)
            .flatten()
    });
    let day = or_var(day, "day");
    match slot {
        Some(slot) => app("inSlot", [med, day, Term::Sym(slot)]),
        None => app("onDate", [med, day]),
    }
}

fn resolved_med(lexicon: &Lexicon, m: &Mentions, focus: &Focus) -> Term {
    or_var(m.named_meds(lexicon).first().copied().or(focus.med), "med")
}

fn sort_first(lexicon: &Lexicon, m: &Mentions) -> Option<Term> {
    let meds = m.named_meds(lexicon);
    match meds.as_slice() {
        [one] => Some(Term::Sym(*one)),
        [] => m.days.first().map(|(d, _)| Term::Sym(*d)),
        many => Some(app("anyOf", many.iter().map(|s| Term::Sym(*s)))),
    }
}

fn calendar(m: &Mentions, activity: Symbol) -> Term {
    let day = m.days.first().map(|(d, _)| *d);
    let mut name = String::new();
    let kind = activity.as_str();
    let mut chars = kind.chars();
    if let Some(c) = chars.next() {
        name.extend(c.to_lowercase());
        name.push_str(chars.as_str());
    }
    if let Some(day) = day {
        name.push_str(day.as_str());
    }
    let event = Term::sym(&name);
    let mut facts = vec![app("isa", [event.clone(), Term::Sym(activity)])];
    if let Some(day) = day {
        facts.push(app("onDay", [event.clone(), Term::Sym(day)]));
    }
    match m.times.first() {
        Some((time, _)) => facts.push(app("atTime", [event, Term::string(&time.spoken())])),
        None => {
            if let Some((slot, _)) = m.slots.first() {
                facts.push(app("atSlot", [event, Term::Sym(*slot)]));
            }
        }
    }
    app("and", facts)
}

/// `(correction (pillAt M D S) (pillAt M D S))`: the placement refused and
/// the one wanted. Days and slots in a clause with a negation are refused,
/// the others wanted; what neither names comes from the context.
fn correction(lexicon: &Lexicon, reading: &Reading, m: &Mentions, focus: &Focus) -> Term {
    let parts = clause_parts(&reading.units);
    let negated_parts: Vec<usize> = m
        .cues
        .iter()
        .filter(|(c, _)| c.as_str() == "negation")
        .map(|(_, i)| parts[*i])
        .collect();
    let refused = |unit: &usize| negated_parts.contains(&parts[*unit]);
    let pick = |list: &[(Symbol, usize)], want_refused: bool| {
        list.iter()
            .find(|(_, u)| refused(u) == want_refused)
            .map(|(s, _)| *s)
    };
    let med = resolved_med(lexicon, m, focus);
    let refused_day = pick(&m.days, true);
    let refused_slot = pick(&m.slots, true);
    let wanted_day = pick(&m.days, false);
    let wanted_slot = pick(&m.slots, false);
    let rejected_day = refused_day.or(focus.day);
    let rejected_slot = refused_slot.or(focus.slot);
    // What the person refused and did not replace is left open in the wish.
    let wish_day = wanted_day.or(if refused_day.is_some() {
        None
    } else {
        rejected_day
    });
    let wish_slot = wanted_slot.or(if refused_slot.is_some() {
        None
    } else {
        rejected_slot
    });
    let placement = |day: Option<Symbol>, slot: Option<Symbol>| {
        app(
            "pillAt",
            [med.clone(), or_var(day, "day"), or_var(slot, "slot")],
        )
    };
    app(
        "correction",
        [
            placement(rejected_day, rejected_slot),
            placement(wish_day, wish_slot),
        ],
    )
}

/// For each unit, the part of the utterance it is in: clauses, split again
/// where a wish begins ("… in the morning i want it at noon"), unless the
/// wish is itself negated ("i don't want it").
fn clause_parts(units: &[Unit]) -> Vec<usize> {
    let mut parts = Vec::with_capacity(units.len());
    let mut part = 0;
    let mut clause = units.first().map_or(0, |u| u.clause);
    let mut previous_negation = false;
    for unit in units {
        let cue = |name: &str| {
            unit.meanings
                .iter()
                .any(|m| matches!(m, Meaning::Cue(c) if c.as_str() == name))
        };
        if unit.clause != clause {
            part += 1;
            clause = unit.clause;
        } else if (cue("want") || cue("prefer")) && !previous_negation {
            part += 1;
        }
        parts.push(part);
        if !unit.meanings.iter().all(|m| matches!(m, Meaning::Function)) || unit.time.is_some() {
            previous_negation = cue("negation");
        }
    }
    parts
}

fn or_var(value: Option<Symbol>, var: &str) -> Term {
    value.map(Term::Sym).unwrap_or_else(|| Term::var(var))
}

fn prefers(what: Term) -> Term {
    app("prefers", [sym("user"), what])
}

fn sym(name: &str) -> Term {
    Term::sym(name)
}

fn app(functor: &str, args: impl IntoIterator<Item = Term>) -> Term {
    Term::app(functor, args)
}
