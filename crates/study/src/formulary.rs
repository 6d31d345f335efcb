//! The formulary: real medications with the timing their labelling gives,
//! read from `knowledge/study/formulary.krf`.

use std::collections::BTreeMap;
use std::path::Path;

use crate::error::StudyError;
use crate::facts::read_facts;
use crate::organizer::SLOTS;

/// One medication of the formulary.
#[derive(Clone, Debug, PartialEq)]
pub struct Medication {
    /// Its symbol, as the case file and the agent name it (`Levodopa`).
    pub name: String,
    /// `Medication` or `Vitamin`.
    pub class: String,
    /// How the person names it.
    pub spoken: String,
    /// Pills a day (0 for a medication taken before each activity).
    pub doses_per_day: usize,
    /// Never more pills than this in a day.
    pub max_per_day: usize,
    /// The slots (0 morning .. 3 bedtime) the labelling allows, in slot order.
    pub allowed: Vec<usize>,
    /// The slot a prescriber puts a once-a-day dose in when several are allowed.
    pub default_slot: Option<usize>,
    /// A dose before each physical activity.
    pub before_activity: bool,
    /// Slots before an activity, unless the person says otherwise.
    pub default_slots_before: usize,
    /// Every day's dose in the same slot.
    pub same_time_each_day: bool,
    /// The labelling's words.
    pub timing: String,
    /// The document the facts come from.
    pub source: String,
}

impl Medication {
    /// The slots are fixed by the prescription: one pill in each allowed slot.
    pub fn fixed_slots(&self) -> bool {
        !self.before_activity && self.doses_per_day == self.allowed.len()
    }

    /// A once-a-day medication the labelling allows at several times: the
    /// person's routine picks one.
    pub fn has_time_choice(&self) -> bool {
        !self.before_activity && self.doses_per_day == 1 && self.allowed.len() > 1
    }

    /// The slots the prescription (with the prescriber's default) puts the
    /// daily doses in.
    pub fn prescribed_slots(&self) -> Vec<usize> {
        if self.has_time_choice() {
            vec![self.default_slot.unwrap_or(self.allowed[0])]
        } else {
            self.allowed.clone()
        }
    }
}

/// Every medication of the formulary, by name.
#[derive(Clone, Debug, Default)]
pub struct Formulary {
    /// The medications, by symbol.
    pub medications: BTreeMap<String, Medication>,
}

/// The slot index of a slot name.
pub(crate) fn slot_index(name: &str) -> Option<usize> {
    SLOTS.iter().position(|s| *s == name)
}

impl Formulary {
    /// Reads `formulary.krf`.
    pub fn load(path: &Path) -> Result<Formulary, StudyError> {
        let facts = read_facts(path)?;
        let mut medications: BTreeMap<String, Medication> = BTreeMap::new();
        for fact in facts.iter().filter(|f| f.name() == "formularyMedication") {
            fact.arity(2)?;
            let name = fact.sym(0)?;
            medications.insert(
                name.clone(),
                Medication {
                    name: name.clone(),
                    class: fact.sym(1)?,
                    spoken: name.to_lowercase(),
                    doses_per_day: 0,
                    max_per_day: 0,
                    allowed: Vec::new(),
                    default_slot: None,
                    before_activity: false,
                    default_slots_before: 0,
                    same_time_each_day: false,
                    timing: String::new(),
                    source: fact.source.clone(),
                },
            );
        }
        for fact in &facts {
            if fact.name() == "formularyMedication" {
                continue;
            }
            let name = fact.sym(0)?;
            let Some(med) = medications.get_mut(&name) else {
                return Err(fact.bad(format!(
                    "{name} is not declared with (formularyMedication {name} CLASS) first"
                )));
            };
            let slot = |i| {
                let s = fact.sym(i)?;
                slot_index(&s).ok_or_else(|| {
                    fact.bad(format!(
                        "{s} is not a slot (morning, noon, evening, bedtime)"
                    ))
                })
            };
            match fact.name() {
                "spokenName" => med.spoken = fact.arity(2)?.text(1)?,
                "dosesPerDay" => med.doses_per_day = fact.arity(2)?.count(1)?,
                "maxPerDay" => med.max_per_day = fact.arity(2)?.count(1)?,
                "allowedAt" => {
                    let s = slot(1)?;
                    if !med.allowed.contains(&s) {
                        med.allowed.push(s);
                        med.allowed.sort_unstable();
                    }
                }
                "defaultAt" => med.default_slot = Some(slot(1)?),
                "takenBeforeActivity" => med.before_activity = true,
                "defaultSlotsBeforeActivity" => {
                    med.default_slots_before = fact.arity(2)?.count(1)?
                }
                "sameTimeEachDay" => med.same_time_each_day = true,
                "timing" => med.timing = fact.arity(2)?.text(1)?,
                other => return Err(fact.bad(format!("the formulary has no predicate {other}"))),
            }
        }
        let file = path.display().to_string();
        for med in medications.values() {
            let missing = |what: &str| StudyError::Missing {
                file: file.clone(),
                message: format!("{} has no {what}", med.name),
            };
            if med.max_per_day == 0 {
                return Err(missing("(maxPerDay ...)"));
            }
            if med.allowed.is_empty() {
                return Err(missing("(allowedAt ...) slot"));
            }
            if !med.before_activity {
                if med.doses_per_day == 0 {
                    return Err(missing("(dosesPerDay ...)"));
                }
                if med.doses_per_day > med.allowed.len() {
                    return Err(missing("allowed slot for each daily dose"));
                }
                if med.doses_per_day > 1 && med.doses_per_day != med.allowed.len() {
                    return Err(missing(
                        "fixed slots: a medication taken more than once a day lists exactly its dose slots",
                    ));
                }
                if med.has_time_choice() && med.default_slot.is_none() {
                    return Err(missing("(defaultAt ...) for its once-a-day choice of time"));
                }
            }
            if let Some(d) = med.default_slot {
                if !med.allowed.contains(&d) {
                    return Err(missing("default slot among its allowed slots"));
                }
            }
        }
        if medications.is_empty() {
            return Err(StudyError::Missing {
                file,
                message: "no (formularyMedication ...) facts".into(),
            });
        }
        Ok(Formulary { medications })
    }

    /// The medication named `name`.
    pub fn get(&self, name: &str) -> Option<&Medication> {
        self.medications.get(name)
    }
}
