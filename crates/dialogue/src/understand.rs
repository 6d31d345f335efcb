//! Understanding: an utterance and its dialogue context become a dialogue
//! act with a term. The words and the grammar both come from the lexicon
//! (`word` facts and `understandRule` facts); this module is the machinery
//! that tries the rules in order and fills their terms (see the `roles`
//! of the `fill` module), asks back when a part is ambiguous and takes the
//! answer to such a question.
//!
//! Besides the acts' terms of the crate documentation, an [`Act::Unknown`]
//! understanding may carry one of these terms, which the caller answers
//! instead of "I didn't understand":
//! - `(unknownMedication "aspirin")`, `(unknownDay "funday")`,
//!   `(unknownSlot "teatime")`, `(unknownActivity "pickleball")`: a word the
//!   lexicon does not know, said where a medication, day, time of day or
//!   activity goes (by the lexicon's `unknownNameAfter`/`unknownNameBefore`
//!   facts). The focus is never put in its place.
//! - `(ambiguous ACT ROLE (anyOf CANDIDATE …) TERM)`: what the person said
//!   would be ACT with TERM, but ROLE (`med`) has several candidates, or
//!   "it" was said with nothing in focus (then the candidates are the
//!   medications on the grid, possibly none). TERM has `?ROLE` open. Said
//!   back with [`crate::clarify`] ("Which medication do you mean: Levodopa
//!   or Metformin?") and put in the context with `after_saying`, the next
//!   utterance may answer it: a candidate's name ("Levodopa"), or an
//!   ordinal ("the first one") gives ACT with TERM completed.

use std::fmt;

use candor_kb::{Symbol, Term};

use crate::context::DialogueContext;
use crate::fill::Scene;
use crate::grammar::Rule;
use crate::lexicon::{Lexicon, Meaning};
use crate::reading::{read, Unit};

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
    /// The lexicon's `understandRule` that gave the act, `None` when
    /// nothing matched or the utterance answered a question back.
    pub rule: Option<Symbol>,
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
pub(crate) struct Mentions {
    pub meds: Vec<(Symbol, usize)>,
    pub colours: Vec<Symbol>,
    pub shapes: Vec<Symbol>,
    pub days: Vec<(Symbol, usize)>,
    pub slots: Vec<(Symbol, usize)>,
    pub times: Vec<(crate::reading::ClockTime, usize)>,
    pub activities: Vec<Symbol>,
    pub distances: Vec<i64>,
    pub orders: Vec<Symbol>,
    pub ordinals: Vec<i64>,
    pub anaphor: bool,
    /// Cues with the index of the unit they are in.
    pub cues: Vec<(Symbol, usize)>,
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
                    Meaning::Ordinal(n) => m.ordinals.push(n),
                    Meaning::Anaphor => m.anaphor = true,
                    Meaning::Cue(c) => m.cues.push((c, i)),
                    _ => {}
                }
            }
        }
        m
    }

    pub fn has(&self, cue: Symbol) -> bool {
        self.cues.iter().any(|(c, _)| *c == cue)
    }

    /// The index of the unit the cue is first said in.
    pub fn first(&self, cue: Symbol) -> Option<usize> {
        self.cues.iter().find(|(c, _)| *c == cue).map(|(_, i)| *i)
    }

    /// The medications named outright or by colour and shape.
    pub fn named_meds(&self, lexicon: &Lexicon) -> Vec<Symbol> {
        let mut meds: Vec<Symbol> = Vec::new();
        for (med, _) in &self.meds {
            if !meds.contains(med) {
                meds.push(*med);
            }
        }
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
        meds
    }
}

/// Understands `text` said in `context`.
pub fn understand(lexicon: &Lexicon, text: &str, context: &DialogueContext) -> Understanding {
    let reading = read(lexicon, text);
    let mentions = Mentions::of(&reading.units, lexicon);
    let focus = context.focus(lexicon);
    let scene = Scene {
        lexicon,
        reading: &reading,
        m: &mentions,
        focus: &focus,
        context,
        named: mentions.named_meds(lexicon),
        parts: std::cell::OnceCell::new(),
    };
    let (act, term, rule) = classify(&scene);
    Understanding {
        act,
        term,
        rule,
        unknown: reading.unknown.clone(),
        corrections: reading.corrections.clone(),
        truncated: reading.truncated,
    }
}

/// The act and term of the first rule that holds, an answer to a question
/// the robot asked, or the words not understood; with the rule that gave
/// them, if a rule did.
fn classify(scene: &Scene) -> (Act, Term, Option<Symbol>) {
    let chosen = chosen_rule(scene);
    // A reply, a bare name or "the first one" after a question back answers it.
    let may_answer = chosen.is_none_or(|rule| {
        matches!(
            rule.act,
            Act::Acknowledge | Act::Affirm | Act::Deny | Act::HelpRequest
        )
    });
    if may_answer {
        if let Some((act, term)) = scene.answer() {
            return (act, term, None);
        }
    }
    if let Some(rule) = chosen {
        let (act, term) = scene.build(rule);
        return (act, term, Some(rule.name));
    }
    let words = scene.reading.unknown.iter().map(|w| Term::string(w));
    (Act::Unknown, Term::app("unknown", words), None)
}

/// The rule of lowest priority whose conditions hold; among rules of the
/// same priority, the one whose cue is said first.
fn chosen_rule<'l>(scene: &Scene<'l, '_>) -> Option<&'l Rule> {
    let rules = &scene.lexicon.rules;
    let first_match = rules.iter().position(|r| scene.holds(r))?;
    let priority = rules[first_match].priority;
    rules[first_match..]
        .iter()
        .take_while(|r| r.priority == priority)
        .filter(|r| scene.holds(r))
        .min_by_key(|r| {
            r.cues()
                .iter()
                .filter_map(|c| scene.m.first(*c))
                .min()
                .unwrap_or(usize::MAX)
        })
}

/// One kind of term the understander can emit: the act, the rule that
/// gives it (none for the machinery's own terms) and the predicates in it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TermKind {
    /// The act an understanding of this kind has.
    pub act: Act,
    /// The lexicon's `understandRule` that emits it, or `None` for the
    /// terms the machinery makes itself (`unknown`, `unknownMedication`, …,
    /// `ambiguous`).
    pub rule: Option<Symbol>,
    /// Every predicate the term can contain, outermost first.
    pub predicates: Vec<Symbol>,
}

/// Every kind of term [`understand`] can emit with `lexicon`: one per
/// `understandRule`, the question back (`(ambiguous ACT ROLE (anyOf …)
/// TERM)`, whose TERM is of a rule's kind for ACT, as is its answer), each
/// `unknownNameTerm` and `unknown`. A caller
/// checks it handles each; a contract test checks each predicate is known
/// to the knowledge.
pub fn term_kinds(lexicon: &Lexicon) -> Vec<TermKind> {
    let mut kinds: Vec<TermKind> = lexicon
        .rules
        .iter()
        .map(|rule| TermKind {
            act: rule.act,
            rule: Some(rule.name),
            predicates: rule.predicates(),
        })
        .collect();
    let machinery = |name: &str| TermKind {
        act: Act::Unknown,
        rule: None,
        predicates: vec![Symbol::new(name)],
    };
    let mut ambiguous = machinery("ambiguous");
    ambiguous.predicates.push(Symbol::new("anyOf"));
    kinds.push(ambiguous);
    let mut unknown_names: Vec<Symbol> = lexicon.unknown_name_term.values().copied().collect();
    unknown_names.sort();
    unknown_names.dedup();
    kinds.extend(unknown_names.iter().map(|p| machinery(p.as_str())));
    kinds.push(machinery("unknown"));
    kinds
}
