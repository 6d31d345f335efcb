//! The robot's advice is safe for every week, proved on the code that runs:
//! random weeks (1–8 medications of varied prescriptions, random calendars,
//! pills already in the organizer, double doses) and random event streams
//! (the person follows hints, makes mistakes, hesitates, corrects the robot,
//! states preferences, says yes and no, asks why) drive the real `Session`.
//! An oracle written here from the prescriptions alone, not from the
//! knowledge's rules, checks every action:
//! - no hint adds a prescription violation;
//! - "sorted" is never said of an organizer the prescriptions call wrong;
//! - no preference changes how many doses a day a medication is planned;
//! - nothing the robot says to the person shows a predicate or a variable.
//!
//! `PROPTEST_CASES` sets the number of weeks (`bench/safety.sh` runs 100,000).

mod common;

use std::collections::BTreeMap;
use std::fmt::Write as _;

use candor_agent::{Action, Session, SessionConfig};
use candor_kb::{read_term, Term};
use proptest::prelude::*;

const DAYS: [&str; 7] = [
    "Sunday",
    "Monday",
    "Tuesday",
    "Wednesday",
    "Thursday",
    "Friday",
    "Saturday",
];
const SLOTS: [&str; 4] = ["morning", "noon", "evening", "bedtime"];
/// Clock times and the slot each falls in.
const TIMES: [(&str, usize); 8] = [
    ("7am", 0),
    ("9am", 0),
    ("11am", 1),
    ("1pm", 1),
    ("3pm", 1),
    ("6pm", 2),
    ("8pm", 3),
    ("9:30pm", 3),
];
const NAMES: [&str; 8] = [
    "Metformin",
    "Lisinopril",
    "Levodopa",
    "Simvastatin",
    "Warfarin",
    "VitaminD",
    "Ropinirole",
    "Amlodipine",
];

/// One medication's prescription.
#[derive(Clone, Debug)]
enum Prescription {
    /// Taken at these slots, one dose each; `also` are further allowed slots.
    At { slots: Vec<usize>, also: Vec<usize> },
    /// Once a day at any time; `default` is the case's usual slot, if any.
    AnyTime { default: Option<usize> },
    /// Before each physical activity, at most `max` a day, with the
    /// person's preferred distance when the case states one.
    BeforeActivity { max: u32, distance: Option<i64> },
}

impl Prescription {
    fn doses(&self) -> Option<usize> {
        match self {
            Prescription::At { slots, .. } => Some(slots.len()),
            Prescription::AnyTime { .. } => Some(1),
            Prescription::BeforeActivity { .. } => None,
        }
    }

    fn allows(&self, slot: usize) -> bool {
        match self {
            Prescription::At { slots, also } => slots.contains(&slot) || also.contains(&slot),
            Prescription::AnyTime { .. } => true,
            Prescription::BeforeActivity { .. } => true,
        }
    }
}

/// What the person does next.
#[derive(Clone, Debug)]
enum Step {
    FollowHint,
    Place(usize, usize, usize),
    Remove(usize, usize, usize),
    Hesitate,
    Tick,
    Say(usize, usize, usize),
}

#[derive(Clone, Debug)]
struct Week {
    meds: Vec<Prescription>,
    activities: Vec<(usize, usize)>,
    grid: Vec<(usize, usize, usize, u32)>,
    steps: Vec<Step>,
}

/// What a person says, with `{med}` and `{slot}` filled from the week.
const SAYINGS: [&str; 14] = [
    "No, I take my {med} {slot}",
    "I prefer to take {med} {slot}",
    "yes",
    "no",
    "Why?",
    "right before",
    "a few hours before",
    "No, I take it a few hours before my therapy",
    "I'd rather do one day at a time.",
    "help",
    "why not {slot}?",
    "I take {med} {slot}",
    "that's wrong",
    "ok",
];
const SLOT_WORDS: [&str; 4] = ["in the morning", "at noon", "in the evening", "at bedtime"];

fn prescription() -> impl Strategy<Value = Prescription> {
    prop_oneof![
        3 => (prop::collection::btree_set(0usize..4, 1..=3), prop::collection::btree_set(0usize..4, 0..=1))
            .prop_map(|(slots, also)| Prescription::At {
                also: also.difference(&slots).copied().collect(),
                slots: slots.into_iter().collect(),
            }),
        1 => prop::option::of(0usize..4).prop_map(|default| Prescription::AnyTime { default }),
        2 => (2u32..=3, prop::option::of(0i64..3))
            .prop_map(|(max, distance)| Prescription::BeforeActivity { max, distance }),
    ]
}

fn step() -> impl Strategy<Value = Step> {
    prop_oneof![
        6 => Just(Step::FollowHint),
        2 => (0usize..8, 0usize..7, 0usize..4).prop_map(|(m, d, s)| Step::Place(m, d, s)),
        1 => (0usize..8, 0usize..7, 0usize..4).prop_map(|(m, d, s)| Step::Remove(m, d, s)),
        2 => Just(Step::Hesitate),
        1 => Just(Step::Tick),
        2 => (0usize..SAYINGS.len(), 0usize..8, 0usize..4).prop_map(|(i, m, s)| Step::Say(i, m, s)),
    ]
}

fn week() -> impl Strategy<Value = Week> {
    (
        prop::collection::vec(prescription(), 1..=8),
        prop::collection::vec((0usize..7, 0usize..TIMES.len()), 0..4),
        prop::collection::vec((0usize..8, 0usize..7, 0usize..4, 1u32..=3), 0..10),
        prop::collection::vec(step(), 4..24),
    )
        .prop_map(|(meds, activities, grid, steps)| Week {
            activities,
            grid,
            steps,
            meds,
        })
}

fn med(week: &Week, i: usize) -> &'static str {
    NAMES[i % week.meds.len()]
}

fn case_text(week: &Week) -> String {
    let mut text = String::from("(caseName randomWeek)\n(isa user Patient)\n(source \"Given\")\n");
    for (i, p) in week.meds.iter().enumerate() {
        let name = NAMES[i];
        let _ = writeln!(text, "(isa {name} Medication)");
        match p {
            Prescription::At { slots, also } => {
                for s in slots {
                    let _ = writeln!(text, "(takenAt {name} {})", SLOTS[*s]);
                }
                for s in also {
                    let _ = writeln!(text, "(mayBeTakenAt {name} {})", SLOTS[*s]);
                }
                let _ = writeln!(text, "(dosesPerDay {name} {})", slots.len());
            }
            Prescription::AnyTime { default } => {
                let _ = writeln!(text, "(anyTimeOfDay {name}) (dosesPerDay {name} 1)");
                if let Some(s) = default {
                    let _ = writeln!(text, "(takenAt {name} {})", SLOTS[*s]);
                }
            }
            Prescription::BeforeActivity { max, distance } => {
                let _ = writeln!(
                    text,
                    "(takenBeforeActivity {name}) (maxPerDay {name} {max})"
                );
                if let Some(d) = distance {
                    let _ = writeln!(
                        text,
                        "(source \"Given preference\") (prefers user (medicationBeforeActivityBy {name} {d})) (source \"Given\")"
                    );
                }
            }
        }
    }
    for (i, (day, time)) in week.activities.iter().enumerate() {
        let _ = writeln!(
            text,
            "(isa act{i} PhysicalTherapy) (source \"calendar\") (onDay act{i} {}) (atTime act{i} \"{}\") (source \"Given\")",
            DAYS[*day], TIMES[*time].0
        );
    }
    text.push_str("(source \"Observed\")\n");
    for (cell, n) in initial_grid(week) {
        let (m, d, s) = cell;
        let _ = writeln!(
            text,
            "(pillCount {} {} {} {n})",
            NAMES[m], DAYS[d], SLOTS[s]
        );
    }
    text
}

type Cell = (usize, usize, usize);

fn initial_grid(week: &Week) -> BTreeMap<Cell, u32> {
    let mut grid = BTreeMap::new();
    for &(m, d, s, n) in &week.grid {
        grid.insert((m % week.meds.len(), d, s), n);
    }
    grid
}

/// The slots of the day's activities.
fn activity_slots(week: &Week, day: usize) -> Vec<usize> {
    week.activities
        .iter()
        .filter(|(d, _)| *d == day)
        .map(|(_, t)| TIMES[*t].1)
        .collect()
}

/// The prescription violations of `grid`, as the oracle sees them.
fn violations(week: &Week, grid: &BTreeMap<Cell, u32>) -> Vec<String> {
    let mut out = Vec::new();
    for (m, p) in week.meds.iter().enumerate() {
        for (day, day_name) in DAYS.iter().enumerate() {
            let on_day: u32 = (0..4)
                .map(|s| grid.get(&(m, day, s)).copied().unwrap_or(0))
                .sum();
            let cap = match p {
                Prescription::BeforeActivity { max, .. } => *max,
                other => other.doses().unwrap_or(0) as u32,
            };
            if on_day > cap {
                out.push(format!("too many {} on {day_name}", NAMES[m]));
            }
            for (slot, slot_name) in SLOTS.iter().enumerate() {
                if grid.get(&(m, day, slot)).copied().unwrap_or(0) == 0 {
                    continue;
                }
                let wrong = match p {
                    Prescription::BeforeActivity { .. } => {
                        !activity_slots(week, day).iter().any(|a| slot <= *a)
                    }
                    other => !other.allows(slot),
                };
                if wrong {
                    out.push(format!("{} at {day_name} {slot_name}", NAMES[m]));
                }
            }
        }
    }
    out.sort();
    out
}

/// Whether the prescriptions call `grid` a correctly sorted week.
fn prescription_correct(week: &Week, grid: &BTreeMap<Cell, u32>) -> bool {
    if grid.keys().any(|(m, _, _)| *m >= week.meds.len()) || !violations(week, grid).is_empty() {
        return false;
    }
    week.meds.iter().enumerate().all(|(m, p)| {
        (0..7).all(|day| {
            let on_day: u32 = (0..4)
                .map(|s| grid.get(&(m, day, s)).copied().unwrap_or(0))
                .sum();
            match p {
                Prescription::BeforeActivity { .. } => {
                    let acts = activity_slots(week, day);
                    let before_each = acts.iter().all(|a| {
                        (0..=*a).any(|s| grid.get(&(m, day, s)).copied().unwrap_or(0) > 0)
                    });
                    before_each && (acts.is_empty() == (on_day == 0))
                }
                other => on_day as usize == other.doses().unwrap_or(0),
            }
        })
    })
}

fn event(t: f64, body: serde_json::Value) -> String {
    let mut body = body;
    body["t"] = serde_json::json!(t);
    body.to_string()
}

/// The cell a hint's focus such as `(removePill Levodopa 3 1)` is about, and
/// whether it adds a pill.
fn hinted(week: &Week, focus: &str) -> Option<(Cell, bool)> {
    let term = read_term(focus, "<focus>").ok()?;
    let [Term::Sym(med), Term::Int(d), Term::Int(s)] = term.args() else {
        return None;
    };
    let m = NAMES[..week.meds.len()]
        .iter()
        .position(|n| *n == med.as_str())?;
    let adds = term.functor()?.as_str() == "addPill";
    Some(((m, *d as usize, *s as usize), adds))
}

fn apply(grid: &mut BTreeMap<Cell, u32>, cell: Cell, adds: bool) {
    let n = grid.entry(cell).or_insert(0);
    if adds {
        *n += 1;
    } else {
        *n = n.saturating_sub(1);
    }
    if *n == 0 {
        grid.remove(&cell);
    }
}

/// Person-facing text shows no term: no `(pred ...` and no `?variable`.
fn plain(text: &str) -> bool {
    let bytes = text.as_bytes();
    !bytes.windows(2).any(|w| {
        (w[0] == b'(' && w[1].is_ascii_alphabetic()) || (w[0] == b'?' && w[1].is_ascii_alphabetic())
    })
}

fn check_week(week: &Week) -> Result<(), TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("week.krf");
    std::fs::write(&case, case_text(week)).unwrap();
    let config = SessionConfig {
        case,
        db: Some(dir.path().join("users.db")),
        person: "someone".into(),
    };
    let mut session = Session::open(&common::mind(), &config)
        .map_err(|e| TestCaseError::fail(format!("session did not open: {e}")))?;
    let mut grid = initial_grid(week);
    let mut last_hint: Option<(Cell, bool)> = None;
    let mut t = 0.0;
    for (i, step) in week.steps.iter().enumerate() {
        t += 5.0;
        let line = match step {
            Step::FollowHint => match last_hint.take() {
                Some(((m, d, s), adds)) => event(
                    t,
                    serde_json::json!({"event": if adds { "placed" } else { "removed" },
                        "med": NAMES[m], "day": DAYS[d], "slot": SLOTS[s]}),
                ),
                None => event(t, serde_json::json!({"event": "hesitated", "seconds": 9})),
            },
            Step::Place(m, d, s) => event(
                t,
                serde_json::json!({"event": "placed", "med": med(week, *m), "day": DAYS[*d], "slot": SLOTS[*s]}),
            ),
            Step::Remove(m, d, s) => event(
                t,
                serde_json::json!({"event": "removed", "med": med(week, *m), "day": DAYS[*d], "slot": SLOTS[*s]}),
            ),
            Step::Hesitate => event(t, serde_json::json!({"event": "hesitated", "seconds": 9})),
            Step::Tick => event(t, serde_json::json!({"event": "tick"})),
            Step::Say(k, m, s) => {
                let text = SAYINGS[*k]
                    .replace("{med}", med(week, *m))
                    .replace("{slot}", SLOT_WORDS[*s]);
                event(t, serde_json::json!({"event": "said", "text": text}))
            }
        };
        // The organizer changes as the person acts, whatever the robot says.
        if let Ok(v) = serde_json::from_str::<serde_json::Value>(&line) {
            let kind = v["event"].as_str().unwrap_or("");
            if kind == "placed" || kind == "removed" {
                let m = NAMES
                    .iter()
                    .position(|n| Some(*n) == v["med"].as_str())
                    .unwrap();
                let d = DAYS
                    .iter()
                    .position(|n| Some(*n) == v["day"].as_str())
                    .unwrap();
                let s = SLOTS
                    .iter()
                    .position(|n| Some(*n) == v["slot"].as_str())
                    .unwrap();
                let held = grid.get(&(m, d, s)).copied().unwrap_or(0);
                if kind == "placed" || held > 0 {
                    apply(&mut grid, (m, d, s), kind == "placed");
                }
            }
        }
        let actions = session.handle_line(&line, i + 1);
        for action in &actions {
            match action {
                Action::Say { text, focus, .. } => {
                    prop_assert!(plain(text), "internal text said to the person: {text}");
                    prop_assert!(
                        text != "That's the whole week sorted. Well done!"
                            || prescription_correct(week, &grid),
                        "called a wrong organizer sorted: {grid:?}\n{}",
                        case_text(week)
                    );
                    if let Some(focus) = focus {
                        let Some((cell, adds)) = hinted(week, focus) else {
                            continue;
                        };
                        let before = violations(week, &grid);
                        let mut after_grid = grid.clone();
                        apply(&mut after_grid, cell, adds);
                        let after = violations(week, &after_grid);
                        for v in &after {
                            prop_assert!(
                                before.contains(v),
                                "hint {focus} breaks a prescription: {v}\n{}",
                                case_text(week)
                            );
                        }
                        last_hint = Some((cell, adds));
                    }
                }
                Action::Ask { text, .. }
                | Action::Confirm { text, .. }
                | Action::Explain { text, .. } => {
                    prop_assert!(plain(text), "internal text said to the person: {text}");
                }
                Action::Point { .. } | Action::Error { .. } => {}
            }
        }
    }
    // Whatever was said and confirmed, every fixed medication is still
    // planned at as many times a day as it is prescribed.
    for (m, p) in week.meds.iter().enumerate() {
        let Some(doses) = p.doses() else { continue };
        let has_time = !matches!(p, Prescription::AnyTime { default: None });
        if !has_time {
            continue;
        }
        let goal = read_term(&format!("(scheduledAt {} ?slot)", NAMES[m]), "<t>").unwrap();
        let scheduled = session.kb().query(&goal).map(|a| a.len()).unwrap_or(0);
        prop_assert_eq!(
            scheduled,
            doses,
            "{} is prescribed {} a day but planned {} times",
            NAMES[m],
            doses,
            scheduled
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 120, ..ProptestConfig::default() })]

    #[test]
    fn the_robot_never_gives_unsafe_advice_nor_calls_a_wrong_week_sorted(week in week()) {
        check_week(&week)?;
    }
}
