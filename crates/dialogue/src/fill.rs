//! Filling a rule's term: what each role of the grammar is in one
//! utterance and its dialogue context, and the term a rule makes of them.

use candor_kb::{Symbol, Term};

use crate::context::{DialogueContext, Focus};
use crate::grammar::{Condition, Role, Rule};
use crate::lexicon::{Lexicon, Meaning};
use crate::reading::{Reading, Unit};
use crate::understand::{Act, Mentions};

/// What a role is in an utterance.
#[derive(Clone, Debug, PartialEq)]
enum Value {
    /// Said, or given by the focus.
    Known(Term),
    /// Neither said nor in focus: the term has a variable there.
    Absent,
    /// A word the lexicon does not know, said where the role goes:
    /// the term to emit instead, such as `(unknownMedication "aspirin")`.
    Unknown(Term),
    /// Several candidates, or "it" with nothing in focus.
    Ambiguous(Vec<Symbol>),
}

/// One utterance with everything it is understood against.
pub(crate) struct Scene<'l, 'a> {
    pub lexicon: &'l Lexicon,
    pub reading: &'a Reading,
    pub m: &'a Mentions,
    pub focus: &'a Focus,
    pub context: &'a DialogueContext,
    /// The medications named, worked out once: every rule asks.
    pub named: Vec<Symbol>,
    /// The correction part of each unit, worked out when first asked.
    pub parts: std::cell::OnceCell<Vec<usize>>,
}

/// A term being built, with the first unknown name or ambiguity met.
#[derive(Default)]
struct Building {
    unknown: Option<Term>,
    ambiguous: Option<(Role, Vec<Symbol>)>,
}

impl Scene<'_, '_> {
    /// True when all of the rule's conditions hold.
    pub fn holds(&self, rule: &Rule) -> bool {
        rule.conditions.iter().all(|c| self.condition(c))
    }

    fn condition(&self, condition: &Condition) -> bool {
        match condition {
            Condition::Cue(c) => self.m.has(*c),
            Condition::AnyCue(cs) => cs.iter().any(|c| self.m.has(*c)),
            Condition::Mentioned(role) => self.mentioned(*role),
            Condition::Any(inner) => inner.iter().any(|c| self.condition(c)),
            Condition::AboutFocusMed => match (self.focus.med, self.named.as_slice()) {
                (Some(focus), [named, ..]) => *named == focus,
                _ => true,
            },
            Condition::FocusSlotDiffers => {
                self.focus.slot.is_some()
                    && self
                        .m
                        .slots
                        .iter()
                        .any(|(s, _)| Some(*s) != self.focus.slot)
            }
        }
    }

    /// True when the utterance itself gives the role (a name the lexicon
    /// does not know counts: it is then reported, not ignored).
    fn mentioned(&self, role: Role) -> bool {
        let m = self.m;
        match role {
            Role::Med | Role::NamedMed => {
                !self.named.is_empty() || self.unknown_name("med").is_some()
            }
            Role::Day | Role::SaidDay | Role::RefusedDay | Role::WishDay | Role::DayIndex => {
                !m.days.is_empty() || self.unknown_name("day").is_some()
            }
            Role::Slot | Role::RefusedSlot | Role::WishSlot | Role::SlotIndex => {
                !m.slots.is_empty() || self.unknown_name("slot").is_some()
            }
            Role::Time => !m.times.is_empty(),
            Role::Activity | Role::Event => {
                !m.activities.is_empty() || self.unknown_name("activity").is_some()
            }
            Role::Distance => !m.distances.is_empty(),
            Role::Order => !m.orders.is_empty(),
            Role::Anaphor => m.anaphor,
            Role::Placement => self.mentioned(Role::Day) || self.mentioned(Role::Slot),
            Role::First | Role::AskedSlot | Role::LastTerm => self.value(role) != Value::Absent,
        }
    }

    /// The term for an unknown word said where a `base` (med, day, slot,
    /// activity) goes, by the lexicon's unknownName facts.
    fn unknown_name(&self, base: &str) -> Option<Term> {
        let lexicon = self.lexicon;
        let role = Symbol::new(base);
        let pred = lexicon.unknown_name_term.get(&role)?;
        let ends_with = |words: &[String], phrase: &[String]| words.ends_with(phrase);
        let starts_with = |words: &[String], phrase: &[String]| words.starts_with(phrase);
        self.reading
            .unknown_names
            .iter()
            .find(|name| {
                lexicon
                    .unknown_after
                    .iter()
                    .any(|(r, p)| *r == role && ends_with(&name.before, p))
                    || lexicon
                        .unknown_before
                        .iter()
                        .any(|(r, p)| *r == role && starts_with(&name.after, p))
            })
            .map(|name| Term::app(pred.as_str(), [Term::string(&name.words)]))
    }

    fn value(&self, role: Role) -> Value {
        let lexicon = self.lexicon;
        let m = self.m;
        let focus = self.focus;
        let known_sym = |s: Symbol| Value::Known(Term::Sym(s));
        let or_unknown = |base: &str, otherwise: Value| match self.unknown_name(base) {
            Some(term) => Value::Unknown(term),
            None => otherwise,
        };
        match role {
            Role::Med => {
                let named = &self.named;
                match named.as_slice() {
                    [one] => known_sym(*one),
                    [] => or_unknown(
                        "med",
                        match focus.med {
                            Some(med) => known_sym(med),
                            None if m.anaphor => Value::Ambiguous(self.grid_meds()),
                            None => Value::Absent,
                        },
                    ),
                    many => Value::Ambiguous(many.to_vec()),
                }
            }
            Role::NamedMed => match self.named.first() {
                Some(med) => known_sym(*med),
                None => or_unknown("med", Value::Absent),
            },
            Role::First => {
                let named = &self.named;
                match named.as_slice() {
                    [one] => known_sym(*one),
                    [] => match m.days.first() {
                        Some((day, _)) => known_sym(*day),
                        None => or_unknown("med", Value::Absent),
                    },
                    many => Value::Known(Term::app("anyOf", many.iter().map(|s| Term::Sym(*s)))),
                }
            }
            Role::Day => match m.days.first() {
                Some((day, _)) => known_sym(*day),
                None => or_unknown("day", focus.day.map_or(Value::Absent, known_sym)),
            },
            Role::SaidDay => match m.days.first() {
                Some((day, _)) => known_sym(*day),
                None => or_unknown("day", Value::Absent),
            },
            Role::Slot => match m.slots.first() {
                Some((slot, _)) => known_sym(*slot),
                None => or_unknown("slot", Value::Absent),
            },
            Role::AskedSlot => match m.slots.first() {
                Some((slot, _)) => known_sym(*slot),
                None => {
                    // A bare "Why?" asks about the time of day the robot spoke of.
                    let nothing_named = m.days.is_empty() && m.meds.is_empty();
                    let spoken = (nothing_named && focus.slot_said)
                        .then_some(focus.slot)
                        .flatten();
                    or_unknown("slot", spoken.map_or(Value::Absent, known_sym))
                }
            },
            Role::Time => match (m.times.first(), m.slots.first()) {
                (Some((time, _)), _) => Value::Known(Term::string(&time.spoken())),
                (None, Some((slot, _))) => lexicon
                    .slot_usual_time
                    .get(slot)
                    .map_or(Value::Absent, |t| Value::Known(Term::string(t))),
                (None, None) => or_unknown("slot", Value::Absent),
            },
            Role::Activity => match m.activities.first() {
                Some(activity) => known_sym(*activity),
                None => or_unknown("activity", Value::Absent),
            },
            Role::Event => match self.value(Role::Activity) {
                Value::Known(Term::Sym(activity)) => {
                    known_sym(event_name(activity, m.days.first().map(|(d, _)| *d)))
                }
                other => other,
            },
            Role::Distance => m
                .distances
                .first()
                .map_or(Value::Absent, |d| Value::Known(Term::Int(*d))),
            Role::Order => m.orders.first().map_or(Value::Absent, |o| known_sym(*o)),
            Role::RefusedDay | Role::RefusedSlot | Role::WishDay | Role::WishSlot => {
                let base = role.base();
                let said = if base == "day" { &m.days } else { &m.slots };
                if said.is_empty() {
                    if let Some(term) = self.unknown_name(base) {
                        return Value::Unknown(term);
                    }
                }
                self.correction_part(role).map_or(Value::Absent, known_sym)
            }
            Role::DayIndex => m
                .days
                .first()
                .and_then(|(d, _)| lexicon.day_index(*d))
                .map_or(Value::Absent, |i| Value::Known(Term::Int(i))),
            Role::SlotIndex => m
                .slots
                .first()
                .and_then(|(s, _)| lexicon.slot_index(*s))
                .map_or(Value::Absent, |i| Value::Known(Term::Int(i))),
            Role::LastTerm => self
                .context
                .last_term
                .clone()
                .map_or(Value::Absent, Value::Known),
            Role::Anaphor | Role::Placement => {
                if self.mentioned(role) {
                    Value::Known(Term::sym(role.variable()))
                } else {
                    Value::Absent
                }
            }
        }
    }

    /// The medications on the grid, once each, in the order placed: the
    /// candidates for "it" when nothing is in focus.
    fn grid_meds(&self) -> Vec<Symbol> {
        let mut meds = Vec::new();
        for pill in &self.context.grid {
            if !meds.contains(&pill.med) {
                meds.push(pill.med);
            }
        }
        meds
    }

    /// The act and term `rule` makes of this utterance: its own, or an
    /// unknown name, or a question back when a role is ambiguous.
    pub fn build(&self, rule: &Rule) -> (Act, Term) {
        let mut building = Building::default();
        let term = self.instantiate(&rule.template, &mut building).0;
        if let Some(unknown) = building.unknown {
            return (Act::Unknown, unknown);
        }
        if let Some((role, candidates)) = building.ambiguous {
            let question = Term::app(
                "ambiguous",
                [
                    Term::sym(rule.act.name()),
                    Term::sym(role.variable()),
                    Term::app("anyOf", candidates.into_iter().map(Term::Sym)),
                    term,
                ],
            );
            return (Act::Unknown, question);
        }
        (rule.act, term)
    }

    /// The template with its roles filled; the flag is true when a role in
    /// it had no value (so that an enclosing `optional` leaves it out).
    fn instantiate(&self, template: &Term, building: &mut Building) -> (Term, bool) {
        let role_of = |t: &Term| {
            t.args()
                .first()
                .and_then(Term::as_sym)
                .and_then(|s| Role::from_name(s.as_str()))
        };
        match template.functor().map(Symbol::as_str) {
            Some("open") => {
                let role = role_of(template).unwrap_or(Role::Med);
                return (Term::var(role.variable()), false);
            }
            Some("fill") => {
                let role = role_of(template).unwrap_or(Role::Med);
                let var = Term::var(role.variable());
                return match self.value(role) {
                    Value::Known(term) => (term, false),
                    Value::Absent => (var, true),
                    Value::Unknown(term) => {
                        building.unknown.get_or_insert(term);
                        (var, false)
                    }
                    Value::Ambiguous(candidates) => {
                        building.ambiguous.get_or_insert((role, candidates));
                        (var, false)
                    }
                };
            }
            _ => {}
        }
        let Term::List(items) = template else {
            return (template.clone(), false);
        };
        let mut out = Vec::with_capacity(items.len());
        let mut absent = false;
        for item in items.iter() {
            if item.functor().map(Symbol::as_str) == Some("optional") {
                let mut inner = Building::default();
                let filled: Vec<(Term, bool)> = item
                    .args()
                    .iter()
                    .map(|a| self.instantiate(a, &mut inner))
                    .collect();
                if filled.iter().all(|(_, missing)| !missing) {
                    out.extend(filled.into_iter().map(|(t, _)| t));
                }
                // An unknown name is reported even where it would be left out.
                if let Some(unknown) = inner.unknown {
                    building.unknown.get_or_insert(unknown);
                }
                if let Some(ambiguous) = inner.ambiguous {
                    building.ambiguous.get_or_insert(ambiguous);
                }
                continue;
            }
            let (term, missing) = self.instantiate(item, building);
            absent |= missing;
            out.push(term);
        }
        (Term::List(out.into()), absent)
    }

    /// The answer to the robot's question back, when the robot's last term
    /// is `(ambiguous ACT ROLE (anyOf C …) TERM)` and the utterance names
    /// one of the role or an ordinal of the candidates.
    pub fn answer(&self) -> Option<(Act, Term)> {
        let asked = self.context.last_term.as_ref()?;
        if asked.functor().map(Symbol::as_str) != Some("ambiguous") {
            return None;
        }
        let [act, role, candidates, term] = asked.args() else {
            return None;
        };
        let act = Act::from_name(act.as_sym()?.as_str())?;
        let role = role.as_sym()?;
        let candidates: Vec<Symbol> = candidates.args().iter().filter_map(Term::as_sym).collect();
        let named = match role.as_str() {
            "med" => self.named.first().copied(),
            "day" => self.m.days.first().map(|(d, _)| *d),
            "slot" => self.m.slots.first().map(|(s, _)| *s),
            _ => None,
        };
        let by_ordinal = || {
            let n = *self.m.ordinals.first()?;
            let at = if n < 0 {
                candidates.len().checked_sub(n.unsigned_abs() as usize)?
            } else {
                usize::try_from(n).ok()?.checked_sub(1)?
            };
            candidates.get(at).copied()
        };
        let chosen = named.or_else(by_ordinal)?;
        Some((act, substitute(term, role, &Term::Sym(chosen))))
    }

    /// A correction's refused and wished day or slot. Days and slots in a
    /// clause with a negation are refused, the others wanted; what neither
    /// names comes from the focus, and what was refused and not replaced is
    /// left open in the wish.
    fn correction_part(&self, role: Role) -> Option<Symbol> {
        let m = self.m;
        let lexicon = self.lexicon;
        let parts = self
            .parts
            .get_or_init(|| clause_parts(lexicon, &self.reading.units));
        let negated_parts: Vec<usize> = m
            .cues
            .iter()
            .filter(|(c, _)| lexicon.refusal_cues.contains(c))
            .map(|(_, i)| parts[*i])
            .collect();
        let refused = |unit: &usize| negated_parts.contains(&parts[*unit]);
        let pick = |list: &[(Symbol, usize)], want_refused: bool| {
            list.iter()
                .find(|(_, u)| refused(u) == want_refused)
                .map(|(s, _)| *s)
        };
        let (said, in_focus) = match role.base() {
            "day" => (&m.days, self.focus.day),
            _ => (&m.slots, self.focus.slot),
        };
        let refused_one = pick(said, true);
        let rejected = refused_one.or(in_focus);
        match role {
            Role::RefusedDay | Role::RefusedSlot => rejected,
            _ => pick(said, false).or(if refused_one.is_some() {
                None
            } else {
                rejected
            }),
        }
    }
}

/// `term` with every `?var` replaced by `value`.
fn substitute(term: &Term, var: Symbol, value: &Term) -> Term {
    match term {
        Term::Var(v) if *v == var => value.clone(),
        Term::List(items) => Term::List(items.iter().map(|t| substitute(t, var, value)).collect()),
        other => other.clone(),
    }
}

/// A calendar event's name: the activity kind, lower-cased first, and the day.
fn event_name(activity: Symbol, day: Option<Symbol>) -> Symbol {
    let mut name = String::new();
    let mut chars = activity.as_str().chars();
    if let Some(c) = chars.next() {
        name.extend(c.to_lowercase());
        name.push_str(chars.as_str());
    }
    if let Some(day) = day {
        name.push_str(day.as_str());
    }
    Symbol::new(&name)
}

/// For each unit, the part of the utterance it is in: clauses, split again
/// where a wish begins ("… in the morning i want it at noon"), unless the
/// wish is itself refused ("i don't want it"); the lexicon's `wishCue` and
/// `refusalCue` facts say which cues those are.
fn clause_parts(lexicon: &Lexicon, units: &[Unit]) -> Vec<usize> {
    let mut parts = Vec::with_capacity(units.len());
    let mut part = 0;
    let mut clause = units.first().map_or(0, |u| u.clause);
    let mut previous_refusal = false;
    for unit in units {
        let has = |cues: &[Symbol]| {
            unit.meanings
                .iter()
                .any(|m| matches!(m, Meaning::Cue(c) if cues.contains(c)))
        };
        if unit.clause != clause {
            part += 1;
            clause = unit.clause;
        } else if has(&lexicon.wish_cues) && !previous_refusal {
            part += 1;
        }
        parts.push(part);
        if !unit.meanings.iter().all(|m| matches!(m, Meaning::Function)) || unit.time.is_some() {
            previous_refusal = has(&lexicon.refusal_cues);
        }
    }
    parts
}
