//! Episodes and situations as cases in predicate calculus (AToM).
//!
//! A situation is what a week holds: medications with their one-place
//! constraints, such as `(takenBeforeActivity Levodopa)`, and activities on
//! the calendar. An episode is one thing the person did or said in a
//! situation, labelled with the preference it showed. Cases name their
//! entities generically (`pill1`, `activity1`), so that structure maps
//! across medications and activities; the episode keeps which real names
//! they stood for.

use std::fmt::Write as _;
use std::sync::Arc;

use candor_analogy::{Case, Vocabulary};
use candor_kb::{read_knowledge, read_term, Context, Statement, Symbol, Term};
use rustc_hash::FxHashMap;

use crate::error::PrefsError;
use crate::knowledge::PrefsKnowledge;
use crate::record::preference_parts;

/// The generic entity a case gives the episode's medication.
pub const CASE_PILL: &str = "pill1";
/// The generic entity a case gives the episode's activity.
pub const CASE_ACTIVITY: &str = "activity1";

/// The predicates of what a person did or said and of the label: a probe
/// of a new situation never has them, so retrieval's content vectors leave
/// them out and compare situations alone.
pub const EVIDENCE_PREDICATES: [&str; 4] = ["placedSlotsBefore", "correction", "said", "prefers"];

/// The constraint of a medication whose place is measured from an activity:
/// only its corrections show a distance before activity, and only for it
/// can analogy infer one.
const TAKEN_BEFORE_ACTIVITY: &str = "takenBeforeActivity";

/// A medication of the week with its one-place constraints.
#[derive(Clone, Debug, PartialEq)]
pub struct Medication {
    /// Its name, such as `Levodopa`.
    pub name: Symbol,
    /// The predicates of its one-place facts, such as `takenBeforeActivity`.
    pub constraints: Vec<Symbol>,
}

impl Medication {
    /// Whether its place is measured from an activity.
    pub fn taken_before_activity(&self) -> bool {
        self.constraints
            .iter()
            .any(|c| c.as_str() == TAKEN_BEFORE_ACTIVITY)
    }
}

/// An activity on the calendar.
#[derive(Clone, Debug, PartialEq)]
pub struct Activity {
    /// The event, such as `appt`.
    pub name: Symbol,
    /// Its kind, such as `PhysicalTherapy`.
    pub kind: Symbol,
    /// The day it falls on.
    pub day: Symbol,
    /// The organizer slot it falls in.
    pub slot: Symbol,
}

/// What a week holds: medications and activities.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Situation {
    /// The medications (not vitamins or supplements).
    pub medications: Vec<Medication>,
    /// The physical activities, in the order the kb gives them.
    pub activities: Vec<Activity>,
}

impl Situation {
    /// Reads a situation from a context that holds the week's facts and the
    /// domain rules (`activityAt` places activities in slots).
    pub fn from_context(kb: &Context) -> Result<Situation, PrefsError> {
        let mut medications = Vec::new();
        let facts = kb.facts();
        for answer in kb.query(&read_term("(isa ?m Medication)", "<situation>")?)? {
            let Some(name) = answer.binding("m").and_then(Term::as_sym) else {
                continue;
            };
            if medications.iter().any(|m: &Medication| m.name == name) {
                continue;
            }
            let mut constraints: Vec<Symbol> = facts
                .iter()
                .filter(|f| f.args() == [Term::Sym(name)])
                .filter_map(Term::functor)
                .collect();
            constraints.sort_unstable_by(|a, b| a.as_str().cmp(b.as_str()));
            constraints.dedup();
            medications.push(Medication { name, constraints });
        }
        let mut activities = Vec::new();
        let goal = read_term(
            "(and (activityAt ?a ?d ?s) (isa ?a ?k) (different ?k PhysicalActivity))",
            "<situation>",
        )?;
        for answer in kb.query(&goal)? {
            let get = |v: &str| answer.binding(v).and_then(Term::as_sym);
            let (Some(name), Some(kind), Some(day), Some(slot)) =
                (get("a"), get("k"), get("d"), get("s"))
            else {
                continue;
            };
            if !activities.iter().any(|a: &Activity| a.name == name) {
                activities.push(Activity {
                    name,
                    kind,
                    day,
                    slot,
                });
            }
        }
        Ok(Situation {
            medications,
            activities,
        })
    }

    /// The medication called `name`.
    pub fn medication(&self, name: Symbol) -> Option<&Medication> {
        self.medications.iter().find(|m| m.name == name)
    }
}

/// What kind of episode showed a preference.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EpisodeKind {
    /// The person corrected where the robot put a pill.
    Correction,
    /// The person said how they take it.
    Statement,
    /// The person placed pills relative to an activity themselves.
    Placement,
}

impl EpisodeKind {
    /// The kind's name in knowledge (`episodePhrase KIND ...`).
    pub fn name(self) -> &'static str {
        match self {
            EpisodeKind::Correction => "correction",
            EpisodeKind::Statement => "statement",
            EpisodeKind::Placement => "placement",
        }
    }

    /// The kind named `name`.
    pub fn from_name(name: &str) -> Option<EpisodeKind> {
        [
            EpisodeKind::Correction,
            EpisodeKind::Statement,
            EpisodeKind::Placement,
        ]
        .into_iter()
        .find(|k| k.name() == name)
    }
}

/// One episode: what the person did or said about a medication and an activity.
#[derive(Clone, Debug, PartialEq)]
pub struct Episode {
    /// The case's name, unique in the store.
    pub name: String,
    /// Whose episode.
    pub person: String,
    /// What kind.
    pub kind: EpisodeKind,
    /// When, in Unix seconds.
    pub at: f64,
    /// The medication.
    pub medication: Medication,
    /// The activity.
    pub activity: Activity,
    /// How many slots before the activity the pill ended up.
    pub slots_before: i64,
    /// For a correction, how many slots before the activity the refused place was.
    pub refused_slots_before: Option<i64>,
    /// The preference it showed, in real names.
    pub preference: Term,
}

impl Episode {
    /// The episode a correction heard by candor-dialogue shows, such as
    /// `(correction (pillAt Levodopa Wednesday morning) (pillAt Levodopa Wednesday noon))`:
    /// the wanted place measured in slots (by the `slotIndex` facts) before
    /// the first activity of that day at or after it. `None` when the
    /// medication is not in the situation, is not taken before activity, or
    /// no activity follows the place.
    pub fn from_correction(
        knowledge: &PrefsKnowledge,
        situation: &Situation,
        correction: &Term,
        (name, person, at): (&str, &str, f64),
    ) -> Result<Option<Episode>, PrefsError> {
        let bad = || PrefsError::NotAPreference {
            term: correction.to_string(),
            why: "a correction is (correction (pillAt MED DAY SLOT) (pillAt MED DAY SLOT))".into(),
        };
        let place = |t: &Term| -> Option<(Symbol, Symbol, i64)> {
            let [med, day, slot] = t.args() else {
                return None;
            };
            if t.functor()?.as_str() != "pillAt" {
                return None;
            }
            let index = knowledge
                .values("slotIndex", std::slice::from_ref(slot))
                .first()?
                .as_number()?;
            Some((med.as_sym()?, day.as_sym()?, index as i64))
        };
        if correction.functor().map(Symbol::as_str) != Some("correction") {
            return Err(bad());
        }
        let [refused, wanted] = correction.args() else {
            return Err(bad());
        };
        let (Some(refused), Some((med, day, wanted))) = (place(refused), place(wanted)) else {
            return Err(bad());
        };
        // A correction of a medication not taken before activity (a time of
        // day) shows no distance: it is no case of this kind.
        let Some(medication) = situation
            .medication(med)
            .filter(|m| m.taken_before_activity())
        else {
            return Ok(None);
        };
        let slot_of = |a: &Activity| {
            knowledge
                .values("slotIndex", &[Term::Sym(a.slot)])
                .first()
                .and_then(Term::as_number)
                .map(|n| n as i64)
        };
        let Some((activity, activity_slot)) = situation
            .activities
            .iter()
            .filter(|a| a.day == day)
            .filter_map(|a| Some((a, slot_of(a)?)))
            .filter(|(_, s)| *s >= wanted)
            .min_by_key(|(_, s)| *s)
        else {
            return Ok(None);
        };
        let slots_before = activity_slot - wanted;
        Ok(Some(Episode {
            name: name.to_owned(),
            person: person.to_owned(),
            kind: EpisodeKind::Correction,
            at,
            medication: medication.clone(),
            activity: activity.clone(),
            slots_before,
            refused_slots_before: (refused.0 == med && refused.1 == day)
                .then_some(activity_slot - refused.2),
            preference: Term::app(
                "prefers",
                [
                    Term::sym("user"),
                    Term::app(
                        "medicationBeforeActivityBy",
                        [Term::Sym(med), Term::Int(slots_before)],
                    ),
                ],
            ),
        }))
    }

    /// The episode a stated or confirmed preference shows, such as
    /// `(prefers user (medicationBeforeActivityBy Levodopa 0))` said in a week
    /// with a physical therapy: the medication around the week's first
    /// activity (the one a new week's probe is matched with), the stated
    /// whole-number distance as its slots before. `None` when the preference
    /// is not about a medication of the situation and a distance, or the week
    /// has no activity: a case is a medication around an activity, so such a
    /// preference has nothing to carry over by analogy.
    pub fn from_statement(
        situation: &Situation,
        preference: &Term,
        (name, person, at): (&str, &str, f64),
    ) -> Result<Option<Episode>, PrefsError> {
        let parts = preference_parts(preference)?;
        let [medication, Term::Int(slots_before)] = parts.args else {
            return Ok(None);
        };
        let Some(medication) = medication.as_sym().and_then(|m| situation.medication(m)) else {
            return Ok(None);
        };
        let Some(activity) = situation.activities.first() else {
            return Ok(None);
        };
        Ok(Some(Episode {
            name: name.to_owned(),
            person: person.to_owned(),
            kind: EpisodeKind::Statement,
            at,
            medication: medication.clone(),
            activity: activity.clone(),
            slots_before: *slots_before,
            refused_slots_before: None,
            preference: preference.clone(),
        }))
    }

    /// The substitution from real names to the case's generic entities.
    fn generic(&self) -> FxHashMap<Term, Term> {
        let mut map = FxHashMap::default();
        map.insert(Term::Sym(self.medication.name), Term::sym(CASE_PILL));
        map.insert(Term::Sym(self.activity.name), Term::sym(CASE_ACTIVITY));
        map
    }

    /// The preference with generic entities: the label every case of its SAGE partition shares.
    pub fn generic_label(&self) -> Term {
        substitute(&self.preference, &self.generic())
    }

    /// The case's facts: the context, what the person did or said, and the label.
    pub fn case_facts(&self) -> Vec<Term> {
        let pill = Term::sym(CASE_PILL);
        let activity = Term::sym(CASE_ACTIVITY);
        let mut facts = context_facts(&pill, &self.medication, &activity, self.activity.kind);
        let placed = |n: i64| {
            Term::app(
                "placedSlotsBefore",
                [pill.clone(), activity.clone(), Term::Int(n)],
            )
        };
        match self.kind {
            EpisodeKind::Placement => facts.push(placed(self.slots_before)),
            EpisodeKind::Correction => {
                let refused = self.refused_slots_before.unwrap_or(self.slots_before);
                facts.push(Term::app(
                    "correction",
                    [placed(refused), placed(self.slots_before)],
                ));
            }
            // What was said, not the label itself: a label nested in another
            // fact is no root of the case, and SME carries only roots over
            // as candidate inferences, so the new week would learn nothing.
            EpisodeKind::Statement => facts.push(Term::app(
                "said",
                [Term::sym("user"), placed(self.slots_before)],
            )),
        }
        facts.push(self.generic_label());
        facts
    }

    /// The episode as a case for SME and SAGE.
    pub fn case(&self, vocabulary: &Vocabulary) -> Result<Case, PrefsError> {
        Ok(Case::from_facts(
            &self.name,
            &self.case_facts(),
            vocabulary,
        )?)
    }

    /// The episode as `.krf` text that [`Episode::parse_krf`] reads back.
    pub fn to_krf(&self) -> String {
        let name = Term::string(&self.name);
        let mut out = String::new();
        let _ = writeln!(
            out,
            "(episode {name} {} {} {})",
            self.kind.name(),
            self.at.round() as i64,
            Term::string(&self.person)
        );
        let constraints = Term::list(self.medication.constraints.iter().map(|c| Term::Sym(*c)));
        let _ = writeln!(
            out,
            "(episodeMedication {name} {} {constraints})",
            self.medication.name
        );
        let a = &self.activity;
        let _ = writeln!(
            out,
            "(episodeActivity {name} {} {} {} {})",
            a.name, a.kind, a.day, a.slot
        );
        let refused = self
            .refused_slots_before
            .map_or(Term::list([]), |n| Term::list([Term::Int(n)]));
        let _ = writeln!(
            out,
            "(episodeSlotsBefore {name} {} {refused})",
            self.slots_before
        );
        let _ = writeln!(out, "(episodePreference {name} {})", self.preference);
        out
    }

    /// Reads an episode written by [`Episode::to_krf`]; `origin` names it in errors.
    pub fn parse_krf(text: &str, origin: &str) -> Result<Episode, PrefsError> {
        let bad = |why: &str| PrefsError::Stored {
            what: format!("case {origin}"),
            why: why.to_owned(),
        };
        let mut fields: FxHashMap<&'static str, Vec<Term>> = FxHashMap::default();
        for item in read_knowledge(text, origin)? {
            let Statement::Fact(fact) = item.statement else {
                return Err(bad("a case holds facts, not rules"));
            };
            for key in [
                "episode",
                "episodeMedication",
                "episodeActivity",
                "episodeSlotsBefore",
                "episodePreference",
            ] {
                if fact.functor().map(Symbol::as_str) == Some(key) {
                    fields.insert(key, fact.args().to_vec());
                }
            }
        }
        let get = |key: &str, n: usize| -> Result<&[Term], PrefsError> {
            fields
                .get(key)
                .map(Vec::as_slice)
                .filter(|a| a.len() == n)
                .ok_or_else(|| bad(&format!("no ({key} ...) fact with {n} arguments")))
        };
        let sym =
            |t: &Term, what: &str| t.as_sym().ok_or_else(|| bad(&format!("{what} is a name")));
        let string = |t: &Term, what: &str| match t {
            Term::Str(s) => Ok(s.to_string()),
            _ => Err(bad(&format!("{what} is a string"))),
        };
        let head = get("episode", 4)?;
        let kind = sym(&head[1], "the kind")
            .and_then(|k| EpisodeKind::from_name(k.as_str()).ok_or_else(|| bad("unknown kind")))?;
        let at = head[2]
            .as_number()
            .ok_or_else(|| bad("the time is a number"))?;
        let med = get("episodeMedication", 3)?;
        let constraints = med[2]
            .items()
            .ok_or_else(|| bad("the constraints are a list"))?
            .iter()
            .map(|c| sym(c, "a constraint"))
            .collect::<Result<Vec<_>, _>>()?;
        let act = get("episodeActivity", 5)?;
        let slots = get("episodeSlotsBefore", 3)?;
        let int = |t: &Term| match t {
            Term::Int(n) => Ok(*n),
            _ => Err(bad("slots before is a whole number")),
        };
        let refused = match slots[2].items() {
            Some([]) => None,
            Some([n]) => Some(int(n)?),
            _ => return Err(bad("the refused distance is () or (N)")),
        };
        Ok(Episode {
            name: string(&head[0], "the name")?,
            person: string(&head[3], "the person")?,
            kind,
            at,
            medication: Medication {
                name: sym(&med[1], "the medication")?,
                constraints,
            },
            activity: Activity {
                name: sym(&act[1], "the activity")?,
                kind: sym(&act[2], "the activity kind")?,
                day: sym(&act[3], "the day")?,
                slot: sym(&act[4], "the slot")?,
            },
            slots_before: int(&slots[1])?,
            refused_slots_before: refused,
            preference: get("episodePreference", 2)?[1].clone(),
        })
    }
}

/// The facts of a medication taken around an activity, with the given entity names.
fn context_facts(pill: &Term, medication: &Medication, activity: &Term, kind: Symbol) -> Vec<Term> {
    let mut facts = vec![
        Term::app("isa", [Term::sym("user"), Term::sym("Patient")]),
        Term::app("isa", [pill.clone(), Term::sym("Medication")]),
    ];
    facts.extend(
        medication
            .constraints
            .iter()
            .map(|c| Term::list([Term::Sym(*c), pill.clone()])),
    );
    facts.push(Term::app(
        "isa",
        [activity.clone(), Term::sym("PhysicalActivity")],
    ));
    facts.push(Term::app(
        "activityKind",
        [activity.clone(), Term::Sym(kind)],
    ));
    facts.push(Term::app(
        "scheduledAround",
        [pill.clone(), activity.clone()],
    ));
    facts
}

/// The probe for `medication` in a new situation: its context with `activity`, in real names.
pub fn probe_case(
    medication: &Medication,
    activity: &Activity,
    vocabulary: &Vocabulary,
) -> Result<Case, PrefsError> {
    let facts = context_facts(
        &Term::Sym(medication.name),
        medication,
        &Term::Sym(activity.name),
        activity.kind,
    );
    Ok(Case::from_facts(
        &format!("probe-{}", medication.name),
        &facts,
        vocabulary,
    )?)
}

/// `term` with every sub-term found in `map` replaced.
pub(crate) fn substitute(term: &Term, map: &FxHashMap<Term, Term>) -> Term {
    if let Some(to) = map.get(term) {
        return to.clone();
    }
    match term {
        Term::List(items) => Term::List(
            items
                .iter()
                .map(|t| substitute(t, map))
                .collect::<Arc<[Term]>>(),
        ),
        other => other.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn levodopa_correction() -> Episode {
        Episode::parse_krf(
            include_str!("../../../scenarios/correction/levodopa-right-before.episode"),
            "levodopa-right-before.episode",
        )
        .unwrap()
    }

    #[test]
    fn a_case_names_its_entities_generically_and_carries_its_label() {
        let facts: Vec<String> = levodopa_correction()
            .case_facts()
            .iter()
            .map(Term::to_string)
            .collect();
        assert!(facts.contains(&"(takenBeforeActivity pill1)".to_string()));
        assert!(facts.contains(
            &"(correction (placedSlotsBefore pill1 activity1 1) (placedSlotsBefore pill1 activity1 0))"
                .to_string()
        ));
        assert_eq!(
            facts.last().unwrap(),
            "(prefers user (medicationBeforeActivityBy pill1 0))"
        );
        assert!(!facts.iter().any(|f| f.contains("Levodopa")));
    }

    #[test]
    fn episodes_survive_krf() {
        let e = levodopa_correction();
        let back = Episode::parse_krf(&e.to_krf(), "t").unwrap();
        assert_eq!(back, e);
        let err = Episode::parse_krf("(episode \"x\" dream 1 \"ann\")", "t").unwrap_err();
        assert!(err.to_string().contains("unknown kind"), "{err}");
    }
}
