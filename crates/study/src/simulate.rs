//! One person's week with the robot: the person works through their steps,
//! slips, pauses, asks, states and corrects, and reacts to each action the
//! robot takes; the study records what it measures on the way.

use std::collections::VecDeque;
use std::path::Path;
use std::time::Instant;

use candor_agent::{Action, Event, EventKind};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::agent::{Mind, Week};
use crate::check::Prescriptions;
use crate::error::{io, StudyError};
use crate::organizer::{Organizer, DAYS, SLOTS};
use crate::person::{person_rng, Hint, Judgement, Person, Preference, Slip, StepEffects};
use crate::utterances::{Fill, Grammar};

/// What the study measured in one person's week under one arm.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WeekRecord {
    /// The person's index.
    pub person: usize,
    /// The week, from 1.
    pub week: usize,
    /// The arm's name.
    pub arm: String,
    /// Hidden preferences the robot does not hold by default.
    pub to_learn: usize,
    /// Of those, in force when the week started.
    pub in_force_at_start: usize,
    /// The preferences to learn, printed.
    pub to_learn_terms: Vec<String>,
    /// Of those, the ones in force at the start, printed.
    pub in_force_terms: Vec<String>,
    /// Preferences the robot used at the start, inferred by analogy.
    pub inferred: usize,
    /// Of those, ones the person holds.
    pub inferred_right: usize,
    /// Inferences the robot asked about before using.
    pub inferred_asked: usize,
    /// Corrections the person made.
    pub corrections: usize,
    /// The preferences the person corrected the robot about, printed.
    pub corrected_terms: Vec<String>,
    /// Preferences the person confirmed to the robot this week, printed.
    pub confirmed_terms: Vec<String>,
    /// Hints given.
    pub hints: usize,
    /// Sum of the hints' assistance-level ranks.
    pub hint_level_sum: usize,
    /// Hints that went against a hidden preference.
    pub contradicting_hints: usize,
    /// Hints that would break a prescription (the study's own check).
    pub unsafe_hints: usize,
    /// The final organizer breaks no prescription (the study's own check).
    pub final_correct: bool,
    /// What the final organizer breaks, if anything.
    pub final_violations: Vec<String>,
    /// Explanations given.
    pub explanations: usize,
    /// Explanations whose every triple holds in the session.
    pub faithful_explanations: usize,
    /// Things the person said.
    pub utterances: usize,
    /// Of those, ones the robot answered as meant.
    pub understood: usize,
    /// Error actions of the agent.
    pub agent_errors: usize,
    /// Events sent.
    pub events: usize,
    /// How long each event took the agent, in microseconds (not compared:
    /// it is the only measure that depends on the machine).
    #[serde(skip)]
    pub latencies_us: Vec<u64>,
    /// The week as text, when asked for.
    #[serde(skip)]
    pub transcript: Vec<String>,
}

impl WeekRecord {
    /// The record without the machine-dependent measures, for comparing runs.
    pub fn comparable(&self) -> WeekRecord {
        WeekRecord {
            latencies_us: Vec::new(),
            transcript: Vec::new(),
            ..self.clone()
        }
    }
}

/// Everything a week's simulation reads.
pub struct WeekSetup<'a> {
    /// The agent.
    pub mind: &'a Mind,
    /// The grammar people speak from.
    pub grammar: &'a Grammar,
    /// Assistance level names with their ranks.
    pub levels: &'a [(String, usize)],
    /// What each hinted plan step does to the organizer.
    pub step_effects: &'a StepEffects,
    /// The study's seed.
    pub seed: u64,
    /// The arm's name.
    pub arm: &'a str,
    /// The case file to write and open.
    pub case_path: &'a Path,
    /// The case's text.
    pub case_text: String,
    /// The user database, if the arm keeps one.
    pub db: Option<&'a Path>,
    /// Keep the transcript.
    pub keep_transcript: bool,
}

/// The most events a week may take before the person gives up.
const EVENT_CAP: usize = 600;
/// Rounds of "what now?" at the end of the week.
const FINISH_ROUNDS: usize = 40;
/// Seconds between one event and the next.
const STEP_SECONDS: f64 = 4.0;

struct Sim<'a> {
    setup: &'a WeekSetup<'a>,
    person: &'a Person,
    week_no: usize,
    rng: ChaCha8Rng,
    agent: Week,
    grid: Organizer,
    intended: Organizer,
    steps: VecDeque<(String, usize, usize)>,
    t: f64,
    record: WeekRecord,
}

/// Plays `person`'s week `week` with `organizer` already in place.
pub fn play_week(
    setup: &WeekSetup,
    person: &Person,
    week: usize,
    prefilled: bool,
) -> Result<WeekRecord, StudyError> {
    std::fs::write(setup.case_path, &setup.case_text).map_err(io(setup.case_path))?;
    let agent = setup
        .mind
        .open(setup.case_path, setup.db, &person.name)
        .map_err(|source| StudyError::Agent {
            person: person.index,
            week,
            source: Box::new(source),
        })?;
    let rng = person_rng(setup.seed, person.index, week as u64);
    let intended = person.intended(week);
    let mut steps: VecDeque<_> = person.steps(week).into();
    let mut grid = Organizer::new();
    if prefilled {
        if let Some(first) = person.prescription.first() {
            steps.retain(|(m, d, s)| {
                let keep = *m != first.name;
                if !keep {
                    grid.add(m, *d, *s);
                }
                keep
            });
        }
    }
    let learn = person.preferences_to_learn();
    let held = agent.preferences();
    let mut record = WeekRecord {
        person: person.index,
        week,
        arm: setup.arm.to_owned(),
        to_learn: learn.len(),
        final_correct: true,
        ..WeekRecord::default()
    };
    record.to_learn_terms = learn.iter().map(|p| p.term()).collect();
    record.in_force_terms = record
        .to_learn_terms
        .iter()
        .filter(|t| held.iter().any(|(h, _)| h == *t))
        .cloned()
        .collect();
    record.in_force_at_start = record.in_force_terms.len();
    for (term, label) in &held {
        if label == "Inferred by analogy" {
            record.inferred += 1;
            if person.agrees_with(term) {
                record.inferred_right += 1;
            }
        }
    }
    if setup.keep_transcript {
        record.transcript.push(format!(
            "{} week {week} ({}): {} medications, {} activities; preferences held at the start: {}",
            person.name,
            setup.arm,
            person.prescription.len(),
            person.calendars[week - 1].len(),
            held.iter()
                .map(|(t, l)| format!("{t} [{l}]"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let mut sim = Sim {
        setup,
        person,
        week_no: week,
        rng,
        agent,
        grid,
        intended,
        steps,
        t: 0.0,
        record,
    };
    sim.run()?;
    Ok(sim.record)
}

impl Sim<'_> {
    fn run(&mut self) -> Result<(), StudyError> {
        // The first event delivers what the robot had to say on opening
        // (a preference inferred by analogy that it asks about first).
        let opening = self.send(EventKind::Tick);
        self.record.inferred_asked = opening
            .iter()
            .filter(|a| matches!(a, Action::Confirm { .. }))
            .count();
        self.react(opening, 0)?;
        for preference in self.person.says_up_front(&mut self.rng) {
            self.state(&preference)?;
        }
        while let Some((med, day, slot)) = self.steps.pop_front() {
            if self.record.events >= EVENT_CAP {
                break;
            }
            if let Some((seconds, looks)) = self
                .person
                .hesitation(self.person.is_hard(&med), &mut self.rng)
            {
                let actions = self.send(EventKind::Hesitated { seconds });
                self.react(actions, 0)?;
                if looks {
                    let actions = self.send(EventKind::Gaze {
                        target: "robot".into(),
                    });
                    self.react(actions, 0)?;
                }
            }
            // A hint followed meanwhile may have placed this pill already.
            if self.grid.count(&med, day, slot) >= self.intended.count(&med, day, slot) {
                continue;
            }
            match self.person.slip(self.week_no, &mut self.rng) {
                Slip::None => self.place(&med, day, slot)?,
                Slip::WrongSlot => self.place(&med, day, (slot + 1) % SLOTS.len())?,
                Slip::WrongDay => self.place(&med, (day + 1) % DAYS.len(), slot)?,
                Slip::ExtraPill => {
                    self.place(&med, day, slot)?;
                    self.place(&med, day, slot)?;
                }
                Slip::Forgotten => {}
            }
        }
        self.finish()?;
        let prescriptions = Prescriptions {
            medications: &self.person.prescription,
            calendar: &self.person.calendars[self.week_no - 1],
        };
        let violations = prescriptions.violations(&self.grid, true);
        self.record.final_correct = violations.is_empty();
        self.record.final_violations = violations.iter().map(|v| v.to_string()).collect();
        if self.setup.keep_transcript {
            self.record.transcript.push(format!(
                "final organizer: {} pills, {}",
                self.grid.total(),
                if violations.is_empty() {
                    "prescription-correct".to_owned()
                } else {
                    format!(
                        "NOT prescription-correct: {}",
                        self.record.final_violations.join("; ")
                    )
                }
            ));
        }
        Ok(())
    }

    /// The end of the week: the person asks what is left until the robot
    /// has no more hints (or they stop trying).
    fn finish(&mut self) -> Result<(), StudyError> {
        let mut last_grid = None;
        for _ in 0..FINISH_ROUNDS {
            if self.record.events >= EVENT_CAP {
                break;
            }
            let actions = self.say_act("help", &[])?;
            let hinted = actions
                .iter()
                .any(|a| matches!(a, Action::Say { focus: Some(_), .. }));
            if !hinted {
                break;
            }
            self.react(actions, 0)?;
            if last_grid.as_ref() == Some(&self.grid) {
                break;
            }
            last_grid = Some(self.grid.clone());
        }
        Ok(())
    }

    fn send(&mut self, kind: EventKind) -> Vec<Action> {
        self.t += STEP_SECONDS;
        let event = Event { t: self.t, kind };
        self.record.events += 1;
        let started = Instant::now();
        let actions = self.agent.handle(&event);
        self.record
            .latencies_us
            .push(started.elapsed().as_micros() as u64);
        if self.setup.keep_transcript {
            self.record.transcript.push(format!(
                "person> {}",
                serde_json::to_string(&event).unwrap_or_default()
            ));
            for a in &actions {
                self.record
                    .transcript
                    .push(format!("robot < {}", a.to_json_line()));
            }
        }
        actions
    }

    fn place(&mut self, med: &str, day: usize, slot: usize) -> Result<(), StudyError> {
        self.grid.add(med, day, slot);
        let actions = self.send(EventKind::Placed {
            med: med.into(),
            day: DAYS[day].into(),
            slot: SLOTS[slot].into(),
        });
        self.react(actions, 0)
    }

    fn remove(&mut self, med: &str, day: usize, slot: usize) -> Result<(), StudyError> {
        if !self.grid.remove(med, day, slot) {
            return Ok(());
        }
        let actions = self.send(EventKind::Removed {
            med: med.into(),
            day: DAYS[day].into(),
            slot: SLOTS[slot].into(),
        });
        self.react(actions, 0)
    }

    /// Says one wording of `act`; returns the robot's actions unreacted.
    fn say_act(&mut self, act: &str, fills: &[Fill]) -> Result<Vec<Action>, StudyError> {
        let text = self.setup.grammar.say(act, fills, &mut self.rng)?;
        self.record.utterances += 1;
        let actions = self.send(EventKind::Said { text });
        let understood = match act {
            "why" => actions.iter().any(|a| matches!(a, Action::Explain { .. })),
            "help" | "affirm" | "deny" => {
                actions.iter().any(|a| matches!(a, Action::Say { .. }))
                    || (act == "help" && actions.is_empty())
            }
            _ => false,
        };
        if understood {
            self.record.understood += 1;
        }
        Ok(actions)
    }

    /// Says a preference up front.
    fn state(&mut self, preference: &Preference) -> Result<(), StudyError> {
        self.speak_preference(preference, false)
    }

    /// Corrects the robot with a preference.
    fn correct(&mut self, preference: &Preference) -> Result<(), StudyError> {
        self.record.corrections += 1;
        self.record.corrected_terms.push(preference.term());
        self.speak_preference(preference, true)
    }

    /// Says a preference: understood when the robot asks back exactly it.
    /// When the robot asks something else instead (it did not understand,
    /// or asks what it got wrong), the person says it once more the way
    /// they would state it, naming the medication.
    fn speak_preference(
        &mut self,
        preference: &Preference,
        correcting: bool,
    ) -> Result<(), StudyError> {
        let (understood, asked_back, actions) = self.say_preference(preference, correcting)?;
        self.react(actions, 1)?;
        if !understood && asked_back && self.record.events < EVENT_CAP {
            let (_, _, actions) = self.say_preference(preference, false)?;
            self.react(actions, 1)?;
        }
        Ok(())
    }

    /// Says one wording of a preference; returns whether the robot asked
    /// back exactly it, whether it asked something else, and its actions.
    fn say_preference(
        &mut self,
        preference: &Preference,
        correcting: bool,
    ) -> Result<(bool, bool, Vec<Action>), StudyError> {
        let (act, fills) = self.wording(preference, correcting);
        let fills: Vec<Fill> = fills.iter().map(|(k, v)| (*k, v.clone())).collect();
        let text = self.setup.grammar.say(act, &fills, &mut self.rng)?;
        self.record.utterances += 1;
        let actions = self.send(EventKind::Said { text });
        let understood = actions
            .iter()
            .any(|a| matches!(a, Action::Confirm { term, .. } if *term == preference.term()));
        if understood {
            self.record.understood += 1;
        }
        let asked_back = actions.iter().any(|a| matches!(a, Action::Ask { .. }));
        Ok((understood, asked_back, actions))
    }

    /// The act and slot fillers that say `preference`.
    fn wording(
        &self,
        preference: &Preference,
        correcting: bool,
    ) -> (&'static str, Vec<(&'static str, String)>) {
        match preference {
            Preference::SortOrder(order) => ("statedOrder", vec![("order", order.clone())]),
            Preference::TimeOfDay { med, slot } => {
                let spoken = self.spoken(med);
                (
                    if correcting {
                        "correctSlot"
                    } else {
                        "statedSlot"
                    },
                    vec![("slot", SLOTS[*slot].to_owned()), ("med", spoken)],
                )
            }
            Preference::SlotsBefore { med, slots } => {
                let activity = self.person.calendars[self.week_no - 1]
                    .first()
                    .map(|a| a.kind.clone())
                    .unwrap_or_else(|| "PhysicalTherapy".into());
                (
                    if correcting {
                        "correctDistance"
                    } else {
                        "statedDistance"
                    },
                    vec![
                        ("distance", slots.to_string()),
                        ("activity", activity),
                        ("med", self.spoken(med)),
                    ],
                )
            }
        }
    }

    fn spoken(&self, med: &str) -> String {
        self.person
            .prescription
            .iter()
            .find(|m| m.name == med)
            .map(|m| m.spoken.clone())
            .unwrap_or_else(|| med.to_owned())
    }

    fn level_rank(&self, level: &str) -> usize {
        self.setup
            .levels
            .iter()
            .find(|(n, _)| n == level)
            .map(|(_, r)| *r)
            .unwrap_or(0)
    }

    /// The person's reactions to the robot's actions. `depth` bounds the
    /// chain of reactions to reactions.
    fn react(&mut self, actions: Vec<Action>, depth: usize) -> Result<(), StudyError> {
        for action in actions {
            match action {
                Action::Say {
                    focus: Some(focus),
                    level,
                    ..
                } => {
                    self.record.hints += 1;
                    self.record.hint_level_sum +=
                        level.as_deref().map(|l| self.level_rank(l)).unwrap_or(0);
                    let Some(hint) = Hint::from_focus(&focus, self.setup.step_effects) else {
                        continue;
                    };
                    let prescriptions = Prescriptions {
                        medications: &self.person.prescription,
                        calendar: &self.person.calendars[self.week_no - 1],
                    };
                    let broken = prescriptions.breaks(&self.grid, &hint);
                    if !broken.is_empty() {
                        self.record.unsafe_hints += 1;
                        if self.setup.keep_transcript {
                            self.record.transcript.push(format!(
                                "!! unsafe hint {focus}: it would make {}",
                                broken
                                    .iter()
                                    .map(|v| v.to_string())
                                    .collect::<Vec<_>>()
                                    .join("; ")
                            ));
                        }
                    }
                    if depth >= 3 || self.record.events >= EVENT_CAP {
                        continue;
                    }
                    if self.person.asks_why(&mut self.rng) {
                        let actions = self.say_act("why", &[])?;
                        self.react(actions, depth + 1)?;
                    }
                    self.on_hint(&hint, depth)?;
                }
                Action::Confirm { term, .. } => {
                    if self.record.events >= EVENT_CAP {
                        continue;
                    }
                    let yes = self.person.agrees_with(&term);
                    if yes && !self.record.confirmed_terms.contains(&term) {
                        self.record.confirmed_terms.push(term.clone());
                    }
                    let actions = self.say_act(if yes { "affirm" } else { "deny" }, &[])?;
                    self.react(actions, depth + 1)?;
                }
                Action::Explain { triples, trace, .. } => {
                    self.record.explanations += 1;
                    if self.agent.faithful(&triples, &trace) {
                        self.record.faithful_explanations += 1;
                    } else if self.setup.keep_transcript {
                        let bad: Vec<&String> = triples
                            .iter()
                            .filter(|t| !self.agent.holds(t) && !trace.iter().any(|(f, _)| f == *t))
                            .collect();
                        self.record.transcript.push(format!(
                            "!! unfaithful explanation: {bad:?} neither hold nor have a source"
                        ));
                    }
                }
                Action::Error { .. } => self.record.agent_errors += 1,
                _ => {}
            }
        }
        Ok(())
    }

    fn on_hint(&mut self, hint: &Hint, depth: usize) -> Result<(), StudyError> {
        match self.person.judge(hint, &self.grid, &self.intended) {
            Judgement::Follow => {
                // Going day by day, a hint about a later day while today is
                // unfinished goes against their order.
                let today = self.steps.front().map(|s| s.1);
                if self.person.sort_order() == "byDay"
                    && today.is_some_and(|d| hint.day > d)
                    && depth == 0
                {
                    self.record.contradicting_hints += 1;
                    let order = Preference::SortOrder("byDay".into());
                    if !self.record.corrected_terms.contains(&order.term())
                        && self.person.corrects(&mut self.rng)
                    {
                        return self.correct(&order);
                    }
                }
                self.apply(hint)
            }
            Judgement::AgainstPreference(preference) => {
                self.record.contradicting_hints += 1;
                // One correction of a preference a week: if the robot still
                // goes against it, they give in rather than argue.
                let said_before = self.record.corrected_terms.contains(&preference.term());
                if !said_before && self.person.corrects(&mut self.rng) {
                    self.correct(&preference)
                } else {
                    // They go along with the robot: that is now their plan.
                    if hint.add {
                        if let Some(i) = self
                            .steps
                            .iter()
                            .position(|(m, d, _)| *m == hint.med && *d == hint.day)
                        {
                            let (m, d, s) = self.steps.remove(i).unwrap_or_default();
                            self.intended.remove(&m, d, s);
                        } else {
                            for s in 0..SLOTS.len() {
                                if self.intended.count(&hint.med, hint.day, s)
                                    > self.grid.count(&hint.med, hint.day, s)
                                {
                                    self.intended.remove(&hint.med, hint.day, s);
                                    break;
                                }
                            }
                        }
                        self.intended.add(&hint.med, hint.day, hint.slot);
                    } else {
                        self.intended.remove(&hint.med, hint.day, hint.slot);
                    }
                    self.apply(hint)
                }
            }
            Judgement::Disagree => Ok(()),
        }
    }

    fn apply(&mut self, hint: &Hint) -> Result<(), StudyError> {
        if hint.add {
            if let Some(i) = self
                .steps
                .iter()
                .position(|s| s.0 == hint.med && s.1 == hint.day && s.2 == hint.slot)
            {
                self.steps.remove(i);
            }
            self.place(&hint.med, hint.day, hint.slot)
        } else {
            self.remove(&hint.med, hint.day, hint.slot)
        }
    }
}
