//! A simulated person: drawn from a seed, with a prescription from the
//! formulary, a calendar for each week, hidden preferences of the paper's
//! three kinds and a behaviour. The person acts only on what the robot says
//! and on the grid; the hidden preferences reach the agent only through the
//! person's events.

use std::collections::BTreeMap;

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::StudyError;
use crate::formulary::{Formulary, Medication};
use crate::organizer::{Organizer, DAYS, SLOTS};
use crate::population::Population;

/// The random stream of one person: seeded from the study's seed and the
/// person's index (and a stream number), so that a person is the same
/// whatever the thread that runs them.
pub fn person_rng(seed: u64, person: usize, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream((person as u64) << 8 | stream);
    rng
}

/// One activity on the person's calendar.
#[derive(Clone, Debug, PartialEq)]
pub struct Activity {
    /// Its kind (`PhysicalTherapy`).
    pub kind: String,
    /// The day index.
    pub day: usize,
    /// The clock hour it starts.
    pub hour: u32,
    /// The organizer slot of that hour.
    pub slot: usize,
}

/// A preference the person holds and never tells the study.
#[derive(Clone, Debug, PartialEq)]
pub enum Preference {
    /// How many slots before an activity they take a before-activity medication.
    SlotsBefore {
        /// The medication.
        med: String,
        /// Slots before the activity, 0 to 2.
        slots: usize,
    },
    /// The order they sort in: `byMedication` or `byDay`.
    SortOrder(String),
    /// The slot of a once-a-day medication whose labelling allows several.
    TimeOfDay {
        /// The medication.
        med: String,
        /// The slot index.
        slot: usize,
    },
}

impl Preference {
    /// The preference as the agent states it, printed: `(prefers user (...))`.
    pub fn term(&self) -> String {
        match self {
            Preference::SlotsBefore { med, slots } => {
                format!("(prefers user (medicationBeforeActivityBy {med} {slots}))")
            }
            Preference::SortOrder(order) => format!("(prefers user (sortOrder {order}))"),
            Preference::TimeOfDay { med, slot } => {
                format!("(prefers user (takenAt {med} {}))", SLOTS[*slot])
            }
        }
    }

    /// The preference's kind, for the tables.
    pub fn kind(&self) -> &'static str {
        match self {
            Preference::SlotsBefore { .. } => "slotsBefore",
            Preference::SortOrder(_) => "sortOrder",
            Preference::TimeOfDay { .. } => "timeOfDay",
        }
    }
}

/// How a person slips when placing one pill.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slip {
    /// The pill goes where they meant.
    None,
    /// Another slot of the same day.
    WrongSlot,
    /// The same slot of the next day.
    WrongDay,
    /// A second pill in the same compartment.
    ExtraPill,
    /// They skip it.
    Forgotten,
}

/// The person's behaviour: how often they slip, pause, ask, say and correct.
#[derive(Clone, Debug, PartialEq)]
pub struct Behaviour {
    /// Week-1 slip rates: wrong slot, wrong day, extra pill, forgotten pill.
    pub slips: [f64; 4],
    /// Each week's slips are this share of the week before's.
    pub practice: f64,
    /// Chance to pause before a step that depends on the calendar.
    pub hesitates: f64,
    /// How long a pause lasts, in seconds (low, high).
    pub hesitation_seconds: (i64, i64),
    /// Chance to look at the robot during a pause.
    pub looks_at_robot: f64,
    /// Chance to ask "why?" after a hint.
    pub asks_why: f64,
    /// Chance to say each preference before starting.
    pub states_up_front: f64,
    /// Chance to correct the robot when a hint goes against a preference.
    pub corrects: f64,
    /// Chance that a week starts with the first medication already sorted.
    pub starts_partly_filled: f64,
}

/// A simulated person.
#[derive(Clone, Debug)]
pub struct Person {
    /// The person's index in the study.
    pub index: usize,
    /// Their name in the user database.
    pub name: String,
    /// Their prescription, in the order they think of it.
    pub prescription: Vec<Medication>,
    /// Each week's calendar (index 0 is week 1).
    pub calendars: Vec<Vec<Activity>>,
    /// What they prefer; the agent never sees this.
    pub preferences: Vec<Preference>,
    /// Their behaviour.
    pub behaviour: Behaviour,
}

/// A step a person means to take: put one pill of `med` at (`day`, `slot`).
pub type Step = (String, usize, usize);

/// The hour's slot, by the vocabulary's hours (before 11 morning, before 17
/// noon, before 20 evening, else bedtime).
fn slot_of_hour(hour: u32) -> usize {
    match hour {
        0..=10 => 0,
        11..=16 => 1,
        17..=19 => 2,
        _ => 3,
    }
}

fn sym(term: &candor_kb::Term, what: &str) -> Result<String, StudyError> {
    term.as_sym()
        .map(|s| s.as_str().to_owned())
        .ok_or_else(|| StudyError::Usage(format!("population: {what} {term} is not a name")))
}

fn whole(term: &candor_kb::Term, what: &str) -> Result<usize, StudyError> {
    match term {
        candor_kb::Term::Int(n) if *n >= 0 => Ok(*n as usize),
        _ => Err(StudyError::Usage(format!(
            "population: {what} {term} is not a whole number"
        ))),
    }
}

impl Person {
    /// Draws person `index` of a study with `seed`, with `weeks` calendars.
    pub fn draw(
        seed: u64,
        index: usize,
        weeks: usize,
        formulary: &Formulary,
        population: &Population,
    ) -> Result<Person, StudyError> {
        let mut rng = person_rng(seed, index, 0);
        let count = whole(
            population.weights("medicationsPerPerson")?.draw(&mut rng),
            "medicationsPerPerson",
        )?;
        let mut names: Vec<String> = population.cohort_medications.clone();
        let taken: Vec<candor_kb::Term> = names.iter().map(|n| candor_kb::Term::sym(n)).collect();
        let others = population.weights("otherMedication")?.draw_distinct(
            count.saturating_sub(names.len()),
            &taken,
            &mut rng,
        );
        for other in &others {
            names.push(sym(other, "otherMedication")?);
        }
        let mut prescription = Vec::new();
        for name in &names {
            let med = formulary.get(name).ok_or_else(|| {
                StudyError::Usage(format!(
                    "population: {name} is not a medication of the formulary"
                ))
            })?;
            prescription.push(med.clone());
        }
        let mut preferences = Vec::new();
        for med in &prescription {
            if med.before_activity {
                let slots = whole(
                    population.weights("slotsBeforeActivity")?.draw(&mut rng),
                    "slotsBeforeActivity",
                )?;
                preferences.push(Preference::SlotsBefore {
                    med: med.name.clone(),
                    slots,
                });
            }
        }
        let order = sym(population.weights("sortOrder")?.draw(&mut rng), "sortOrder")?;
        preferences.push(Preference::SortOrder(order));
        let own_time = population.rate("prefersOwnTime")?;
        for med in &prescription {
            if med.has_time_choice() && rng.random::<f64>() < own_time {
                let default = med.prescribed_slots()[0];
                let others: Vec<usize> = med
                    .allowed
                    .iter()
                    .copied()
                    .filter(|s| *s != default)
                    .collect();
                let slot = others[rng.random_range(0..others.len())];
                preferences.push(Preference::TimeOfDay {
                    med: med.name.clone(),
                    slot,
                });
            }
        }
        let mut calendars = Vec::new();
        for _ in 0..weeks {
            calendars.push(Self::draw_calendar(population, &mut rng)?);
        }
        let (low, high) = population.range("skillPercent")?;
        let skill = rng.random_range(low..=high) as f64 / 100.0;
        let slip = |name| population.rate(name).map(|p| (p * skill).min(1.0));
        let behaviour = Behaviour {
            slips: [
                slip("slipWrongSlot")?,
                slip("slipWrongDay")?,
                slip("slipExtraPill")?,
                slip("slipForgottenPill")?,
            ],
            practice: population.rate("practiceFactor")?,
            hesitates: population.rate("hesitatesBeforeHardStep")?,
            hesitation_seconds: population.range("hesitationSeconds")?,
            looks_at_robot: population.rate("looksAtRobotWhenHesitating")?,
            asks_why: population.rate("asksWhyAfterHint")?,
            states_up_front: population.rate("statesPreferenceUpFront")?,
            corrects: population.rate("correctsRobot")?,
            starts_partly_filled: population.rate("startsPartlyFilled")?,
        };
        Ok(Person {
            index,
            name: format!("person{index:05}"),
            prescription,
            calendars,
            preferences,
            behaviour,
        })
    }

    fn draw_calendar(
        population: &Population,
        rng: &mut ChaCha8Rng,
    ) -> Result<Vec<Activity>, StudyError> {
        let n = whole(
            population.weights("activitiesPerWeek")?.draw(rng),
            "activitiesPerWeek",
        )?;
        let mut days: Vec<usize> = Vec::new();
        for name in &population.activity_days {
            let day = crate::organizer::day_index(name).ok_or_else(|| {
                StudyError::Usage(format!("population: activityDay {name} is not a day"))
            })?;
            days.push(day);
        }
        let mut calendar = Vec::new();
        for _ in 0..n.min(days.len()) {
            let day = days.remove(rng.random_range(0..days.len()));
            let kind = sym(
                population.weights("activityKind")?.draw(rng),
                "activityKind",
            )?;
            let hour = whole(
                population.weights("activityHour")?.draw(rng),
                "activityHour",
            )? as u32;
            calendar.push(Activity {
                kind,
                day,
                hour,
                slot: slot_of_hour(hour),
            });
        }
        calendar.sort_by_key(|a| a.day);
        Ok(calendar)
    }

    /// How many slots before an activity they take `med`, if they hold a view.
    pub fn slots_before(&self, med: &str) -> Option<usize> {
        self.preferences.iter().find_map(|p| match p {
            Preference::SlotsBefore { med: m, slots } if m == med => Some(*slots),
            _ => None,
        })
    }

    /// The order they sort in.
    pub fn sort_order(&self) -> &str {
        self.preferences
            .iter()
            .find_map(|p| match p {
                Preference::SortOrder(o) => Some(o.as_str()),
                _ => None,
            })
            .unwrap_or("byMedication")
    }

    /// The slot of a time-of-day choice they made for `med`.
    pub fn time_of_day(&self, med: &str) -> Option<usize> {
        self.preferences.iter().find_map(|p| match p {
            Preference::TimeOfDay { med: m, slot } if m == med => Some(*slot),
            _ => None,
        })
    }

    /// The preferences the robot does not hold unless it learns them: those
    /// that differ from what the prescription's defaults and the robot's
    /// default order give.
    pub fn preferences_to_learn(&self) -> Vec<&Preference> {
        self.preferences
            .iter()
            .filter(|p| match p {
                Preference::SlotsBefore { med, slots } => self
                    .prescription
                    .iter()
                    .any(|m| &m.name == med && m.default_slots_before != *slots),
                Preference::SortOrder(order) => order != "byMedication",
                Preference::TimeOfDay { .. } => true,
            })
            .collect()
    }

    /// The slots each medication goes in on `day`, as this person sees it
    /// (prescription plus their preferences), for week `week` (from 1).
    pub fn slots_for(&self, med: &Medication, week: usize, day: usize) -> Vec<usize> {
        if med.before_activity {
            let before = self
                .slots_before(&med.name)
                .unwrap_or(med.default_slots_before);
            return self.calendars[week - 1]
                .iter()
                .filter(|a| a.day == day)
                .map(|a| a.slot.saturating_sub(before))
                .collect();
        }
        match self.time_of_day(&med.name) {
            Some(slot) if med.has_time_choice() => vec![slot],
            _ => med.prescribed_slots(),
        }
    }

    /// The organizer this person means to end the week with.
    pub fn intended(&self, week: usize) -> Organizer {
        let mut o = Organizer::new();
        for (med, day, slot) in self.steps(week) {
            o.add(&med, day, slot);
        }
        o
    }

    /// Every pill they mean to place, in their order.
    pub fn steps(&self, week: usize) -> Vec<Step> {
        let mut steps = Vec::new();
        if self.sort_order() == "byDay" {
            for day in 0..DAYS.len() {
                for med in &self.prescription {
                    for slot in self.slots_for(med, week, day) {
                        steps.push((med.name.clone(), day, slot));
                    }
                }
            }
        } else {
            for med in &self.prescription {
                for day in 0..DAYS.len() {
                    for slot in self.slots_for(med, week, day) {
                        steps.push((med.name.clone(), day, slot));
                    }
                }
            }
        }
        steps
    }

    /// The medication whose step is hard (it depends on the calendar).
    pub fn is_hard(&self, med: &str) -> bool {
        self.prescription
            .iter()
            .any(|m| m.name == med && m.before_activity)
    }

    /// How the person slips placing one pill in week `week`: the rates fall
    /// by the practice factor each week.
    pub fn slip(&self, week: usize, rng: &mut impl Rng) -> Slip {
        let scale = self.behaviour.practice.powi(week as i32 - 1);
        let mut at = rng.random::<f64>();
        for (rate, slip) in self.behaviour.slips.iter().zip([
            Slip::WrongSlot,
            Slip::WrongDay,
            Slip::ExtraPill,
            Slip::Forgotten,
        ]) {
            let p = rate * scale;
            if at < p {
                return slip;
            }
            at -= p;
        }
        Slip::None
    }

    /// Whether they pause before a step, and if so for how long and whether
    /// they look at the robot. Only hard steps make them pause.
    pub fn hesitation(&self, hard: bool, rng: &mut impl Rng) -> Option<(f64, bool)> {
        if !hard || rng.random::<f64>() >= self.behaviour.hesitates {
            return None;
        }
        let (low, high) = self.behaviour.hesitation_seconds;
        let seconds = rng.random_range(low..=high) as f64;
        Some((seconds, rng.random::<f64>() < self.behaviour.looks_at_robot))
    }

    /// Whether they ask "why?" after a hint.
    pub fn asks_why(&self, rng: &mut impl Rng) -> bool {
        rng.random::<f64>() < self.behaviour.asks_why
    }

    /// The preferences they say before they start this week.
    pub fn says_up_front(&self, rng: &mut impl Rng) -> Vec<Preference> {
        self.preferences_to_learn()
            .into_iter()
            .filter(|_| rng.random::<f64>() < self.behaviour.states_up_front)
            .cloned()
            .collect()
    }

    /// Whether they correct a hint that goes against their preference.
    pub fn corrects(&self, rng: &mut impl Rng) -> bool {
        rng.random::<f64>() < self.behaviour.corrects
    }

    /// Whether the week starts with the first medication already sorted.
    pub fn starts_partly_filled(&self, rng: &mut impl Rng) -> bool {
        rng.random::<f64>() < self.behaviour.starts_partly_filled
    }

    /// Their answer when the robot asks to confirm a preference (printed
    /// term): yes exactly when it is one they hold, or one the prescription's
    /// defaults already give them.
    pub fn agrees_with(&self, term: &str) -> bool {
        if self.preferences.iter().any(|p| p.term() == term) {
            return true;
        }
        // A time of day they never chose: they agree to the prescriber's.
        self.prescription.iter().any(|m| {
            m.has_time_choice()
                && self.time_of_day(&m.name).is_none()
                && term
                    == format!(
                        "(prefers user (takenAt {} {}))",
                        m.name,
                        SLOTS[m.prescribed_slots()[0]]
                    )
        })
    }

    /// What a hint asks of them, judged against what they mean to do.
    pub fn judge(&self, hint: &Hint, grid: &Organizer, intended: &Organizer) -> Judgement {
        let (med, day, slot) = (&hint.med, hint.day, hint.slot);
        let toward = if hint.add {
            grid.count(med, day, slot) < intended.count(med, day, slot)
        } else {
            grid.count(med, day, slot) > intended.count(med, day, slot)
        };
        if toward {
            return Judgement::Follow;
        }
        let against = self.preferences.iter().find(|p| match p {
            Preference::SlotsBefore { med: m, .. } | Preference::TimeOfDay { med: m, .. } => {
                m == med
            }
            Preference::SortOrder(_) => false,
        });
        match against {
            Some(p) => Judgement::AgainstPreference(p.clone()),
            None => Judgement::Disagree,
        }
    }
}

/// A hint the robot gave: add or remove one pill at a place.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Hint {
    /// Add (true) or remove.
    pub add: bool,
    /// The medication.
    pub med: String,
    /// The day index.
    pub day: usize,
    /// The slot index.
    pub slot: usize,
}

/// What each plan step a hint can name does to the organizer: adds a pill
/// (true) or removes one, by the agent's `(gridAction STEP EFFECT)` facts.
#[derive(Clone, Debug, Default)]
pub struct StepEffects(BTreeMap<String, bool>);

impl StepEffects {
    /// Records that `step` adds a pill (`adds`) or removes one.
    pub fn insert(&mut self, step: &str, adds: bool) {
        self.0.insert(step.to_owned(), adds);
    }
}

impl Hint {
    /// Reads a hint's focus, `(addPill Levodopa 3 0)`; a step that does not
    /// change the organizer is no hint to follow.
    pub fn from_focus(focus: &str, effects: &StepEffects) -> Option<Hint> {
        let term = candor_kb::read_term(focus, "<focus>").ok()?;
        let add = *effects.0.get(term.functor()?.as_str())?;
        let [m, d, s] = term.args() else { return None };
        let number = |t: &candor_kb::Term| match t {
            candor_kb::Term::Int(n) if *n >= 0 => Some(*n as usize),
            _ => None,
        };
        Some(Hint {
            add,
            med: m.as_sym()?.as_str().to_owned(),
            day: number(d)?.min(DAYS.len() - 1),
            slot: number(s)?.min(SLOTS.len() - 1),
        })
    }
}

/// What the person makes of a hint.
#[derive(Clone, Debug, PartialEq)]
pub enum Judgement {
    /// It is what they mean to do: they do it.
    Follow,
    /// It goes against one of their preferences.
    AgainstPreference(Preference),
    /// It is not what they mean to do, for no preference of theirs.
    Disagree,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn med(name: &str, doses: usize, allowed: &[usize], before: bool) -> Medication {
        Medication {
            name: name.into(),
            class: "Medication".into(),
            spoken: name.to_lowercase(),
            doses_per_day: doses,
            max_per_day: 3,
            allowed: allowed.to_vec(),
            default_slot: Some(allowed[0]),
            before_activity: before,
            default_slots_before: 1,
            same_time_each_day: false,
            timing: String::new(),
            source: String::new(),
        }
    }

    fn person(order: &str, behaviour: Behaviour) -> Person {
        Person {
            index: 0,
            name: "p".into(),
            prescription: vec![
                med("Levodopa", 0, &[0, 1, 2, 3], true),
                med("VitaminD", 1, &[0, 1, 2, 3], false),
                med("Metformin", 2, &[0, 2], false),
            ],
            calendars: vec![vec![Activity {
                kind: "PhysicalTherapy".into(),
                day: 3,
                hour: 13,
                slot: 1,
            }]],
            preferences: vec![
                Preference::SlotsBefore {
                    med: "Levodopa".into(),
                    slots: 0,
                },
                Preference::SortOrder(order.into()),
                Preference::TimeOfDay {
                    med: "VitaminD".into(),
                    slot: 3,
                },
            ],
            behaviour,
        }
    }

    fn never() -> Behaviour {
        Behaviour {
            slips: [0.0; 4],
            practice: 0.5,
            hesitates: 0.0,
            hesitation_seconds: (5, 5),
            looks_at_robot: 0.0,
            asks_why: 0.0,
            states_up_front: 0.0,
            corrects: 0.0,
            starts_partly_filled: 0.0,
        }
    }

    fn always() -> Behaviour {
        Behaviour {
            slips: [1.0, 0.0, 0.0, 0.0],
            practice: 0.5,
            hesitates: 1.0,
            hesitation_seconds: (8, 8),
            looks_at_robot: 1.0,
            asks_why: 1.0,
            states_up_front: 1.0,
            corrects: 1.0,
            starts_partly_filled: 1.0,
        }
    }

    fn rng() -> ChaCha8Rng {
        person_rng(7, 0, 1)
    }

    #[test]
    fn the_intended_organizer_follows_prescription_and_preferences() {
        let p = person("byMedication", never());
        let o = p.intended(1);
        // Levodopa right before Wednesday's 1pm therapy: Wednesday noon, nowhere else.
        assert_eq!(o.count("Levodopa", 3, 1), 1);
        assert_eq!((0..7).map(|d| o.count_on("Levodopa", d)).sum::<usize>(), 1);
        // Vitamin D at the bedtime they chose, every day; Metformin at both fixed slots.
        assert!((0..7).all(|d| o.count("VitaminD", d, 3) == 1 && o.count_on("VitaminD", d) == 1));
        assert!((0..7).all(|d| o.count("Metformin", d, 0) == 1 && o.count("Metformin", d, 2) == 1));
    }

    #[test]
    fn the_order_of_steps_is_the_persons_order() {
        let by_med = person("byMedication", never()).steps(1);
        assert_eq!(by_med[0].0, "Levodopa");
        assert!(by_med[1..8].iter().all(|s| s.0 == "VitaminD"));
        let by_day = person("byDay", never()).steps(1);
        assert!(by_day[..3].iter().all(|s| s.1 == 0), "{by_day:?}");
    }

    #[test]
    fn slips_happen_at_their_rate_and_fall_with_practice() {
        let sloppy = person("byDay", always());
        let mut r = rng();
        assert_eq!(sloppy.slip(1, &mut r), Slip::WrongSlot);
        let careful = person("byDay", never());
        assert!((0..100).all(|_| careful.slip(1, &mut r) == Slip::None));
        // Rate 1.0 halves each week: about a quarter of slips in week 3.
        let n = (0..4000)
            .filter(|_| sloppy.slip(3, &mut r) != Slip::None)
            .count();
        assert!((800..1200).contains(&n), "{n}");
    }

    #[test]
    fn only_a_hard_step_makes_them_pause_and_look() {
        let p = person("byDay", always());
        let mut r = rng();
        assert_eq!(p.hesitation(false, &mut r), None);
        assert_eq!(p.hesitation(true, &mut r), Some((8.0, true)));
        assert_eq!(person("byDay", never()).hesitation(true, &mut r), None);
        assert!(p.is_hard("Levodopa") && !p.is_hard("VitaminD"));
    }

    #[test]
    fn asking_why_stating_and_correcting_follow_their_chances() {
        let mut r = rng();
        let yes = person("byDay", always());
        let no = person("byDay", never());
        assert!(yes.asks_why(&mut r) && !no.asks_why(&mut r));
        assert!(yes.corrects(&mut r) && !no.corrects(&mut r));
        assert!(yes.starts_partly_filled(&mut r) && !no.starts_partly_filled(&mut r));
        // Up front they say only what the robot would not assume: Levodopa 0
        // (the default is 1), by day, Vitamin D at bedtime.
        assert_eq!(yes.says_up_front(&mut r).len(), 3);
        assert!(no.says_up_front(&mut r).is_empty());
        assert_eq!(
            person("byMedication", always()).says_up_front(&mut r).len(),
            2
        );
    }

    #[test]
    fn a_hint_is_followed_or_found_against_a_preference() {
        let p = person("byMedication", never());
        let intended = p.intended(1);
        let grid = Organizer::new();
        let mut effects = StepEffects::default();
        effects.insert("addPill", true);
        effects.insert("removePill", false);
        effects.insert("removeExtraPill", false);
        let hint = |focus: &str| Hint::from_focus(focus, &effects).unwrap();
        assert_eq!(
            p.judge(&hint("(addPill Levodopa 3 1)"), &grid, &intended),
            Judgement::Follow
        );
        assert_eq!(
            p.judge(&hint("(addPill Levodopa 3 0)"), &grid, &intended),
            Judgement::AgainstPreference(p.preferences[0].clone())
        );
        assert_eq!(
            p.judge(&hint("(addPill VitaminD 0 0)"), &grid, &intended),
            Judgement::AgainstPreference(p.preferences[2].clone())
        );
        assert_eq!(
            p.judge(&hint("(addPill Metformin 0 1)"), &grid, &intended),
            Judgement::Disagree
        );
        let mut placed = Organizer::new();
        placed.add("Levodopa", 3, 1);
        assert!(matches!(
            p.judge(&hint("(removePill Levodopa 3 1)"), &placed, &intended),
            Judgement::AgainstPreference(_)
        ));
        assert_eq!(
            hint("(removeExtraPill Metformin 0 0)"),
            Hint {
                add: false,
                med: "Metformin".into(),
                day: 0,
                slot: 0
            }
        );
        assert_eq!(Hint::from_focus("(sorted Levodopa)", &effects), None);
    }

    #[test]
    fn they_confirm_only_what_they_prefer() {
        let p = person("byDay", never());
        assert!(p.agrees_with("(prefers user (medicationBeforeActivityBy Levodopa 0))"));
        assert!(p.agrees_with("(prefers user (sortOrder byDay))"));
        assert!(!p.agrees_with("(prefers user (medicationBeforeActivityBy Levodopa 1))"));
        assert!(!p.agrees_with("(prefers user (takenAt VitaminD morning))"));
    }

    #[test]
    fn the_same_seed_draws_the_same_person() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/study");
        let formulary = Formulary::load(&dir.join("formulary.krf")).unwrap();
        let population = Population::load(&dir.join("population.krf")).unwrap();
        let a = Person::draw(7, 3, 2, &formulary, &population).unwrap();
        let b = Person::draw(7, 3, 2, &formulary, &population).unwrap();
        assert_eq!(a.preferences, b.preferences);
        assert_eq!(a.calendars, b.calendars);
        assert!((2..=8).contains(&a.prescription.len()));
        assert!(a.prescription.iter().any(|m| m.name == "Levodopa"));
    }
}
