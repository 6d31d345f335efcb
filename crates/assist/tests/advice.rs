//! The Hint Engine's advice over the pill planner: the paper's hint, and the
//! safety property over random weeks and random event streams.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use candor_assist::{apply, AssistState, Cues, HintEngine};
use candor_htn::pill::{load_pill_domain, PillDomain};
use candor_htn::Options;
use candor_kb::Context;
use proptest::prelude::*;

fn domain_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting")
}

fn view(domain: &PillDomain, case: &str) -> Arc<Context> {
    let mut ctx = Context::child(&Arc::new(domain.knowledge.clone()));
    ctx.load_str(case, "<case>").unwrap();
    Arc::new(ctx)
}

#[test]
fn the_papers_hint_is_to_remove_the_wednesday_levodopa() {
    let engine = HintEngine::load(domain_dir()).unwrap();
    let domain = load_pill_domain(&domain_dir()).unwrap();
    let case =
        std::fs::read_to_string(domain_dir().join("../../scenarios/paper/state8.krf")).unwrap();
    let view = view(&domain, &case);
    let cues = Cues {
        errors: 1,
        hesitation_seconds: 8.0,
        ..Cues::default()
    };
    let advice = engine
        .advise(
            &domain.domain,
            &view,
            &cues,
            &AssistState::default(),
            45.0,
            &Options::default(),
        )
        .unwrap();
    assert_eq!(
        advice.plans.lines(),
        [
            "(planFor state8 ((preference beforeActivity 1)) ((removePill Levodopa 3 1) (addPill Levodopa 3 0) (addPill Levodopa 5 2)))",
            "(alternativePlanFor state8 ((preference beforeActivity 0)) ((addPill Levodopa 5 3)))",
        ]
    );
    assert_eq!(
        advice.focus.unwrap().to_string(),
        "(removePill Levodopa 3 1)"
    );
    let help = advice.assistance.unwrap();
    assert_eq!(help.level.as_str(), "directive");
    assert!(advice.refused.is_empty());
}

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
const TIMES: [&str; 5] = ["8am", "11am", "1pm", "6pm", "8pm"];

/// One medication's prescription: a time of day, or before activity with a
/// preferred distance.
#[derive(Clone, Debug)]
enum Prescription {
    At(usize),
    BeforeActivity(i64),
}

#[derive(Clone, Debug)]
struct Week {
    meds: Vec<Prescription>,
    activities: Vec<(usize, usize)>,
    placed: Vec<(usize, usize, usize)>,
    mistakes: Vec<(usize, usize, usize)>,
}

fn week() -> impl Strategy<Value = Week> {
    let prescription = prop_oneof![
        (0usize..4).prop_map(Prescription::At),
        (0i64..3).prop_map(Prescription::BeforeActivity),
    ];
    (
        prop::collection::vec(prescription, 1..=6),
        prop::collection::vec((0usize..7, 0usize..5), 0..4),
        prop::collection::vec((0usize..6, 0usize..7, 0usize..4), 0..8),
        prop::collection::vec((0usize..6, 0usize..7, 0usize..4), 0..3),
    )
        .prop_map(|(meds, activities, placed, mistakes)| {
            let n = meds.len();
            Week {
                activities,
                placed: placed.into_iter().map(|(m, d, s)| (m % n, d, s)).collect(),
                mistakes: mistakes
                    .into_iter()
                    .map(|(m, d, s)| (m % n, d, s))
                    .collect(),
                meds,
            }
        })
}

fn case_text(week: &Week) -> String {
    let mut text = String::from("(caseName randomWeek)\n(isa user Patient)\n");
    let mut before_activity_pref = None;
    for (i, med) in week.meds.iter().enumerate() {
        match med {
            Prescription::At(slot) => text.push_str(&format!(
                "(isa Med{i} Medication) (takenAt Med{i} {}) (dosesPerDay Med{i} 1)\n",
                SLOTS[*slot]
            )),
            Prescription::BeforeActivity(distance) => {
                text.push_str(&format!(
                    "(isa Med{i} Medication) (takenBeforeActivity Med{i}) (maxPerDay Med{i} 3)\n"
                ));
                if before_activity_pref.is_none() {
                    before_activity_pref = Some(*distance);
                }
                text.push_str(&format!(
                    "(source \"Given preference\") (prefers user (medicationBeforeActivityBy Med{i} {distance})) (source \"Given\")\n"
                ));
            }
        }
    }
    for (i, (day, time)) in week.activities.iter().enumerate() {
        text.push_str(&format!(
            "(isa act{i} PhysicalTherapy) (source \"calendar\") (onDay act{i} {}) (atTime act{i} \"{}\") (source \"Given\")\n",
            DAYS[*day], TIMES[*time]
        ));
    }
    text.push_str("(source \"Observed\")\n");
    for (m, d, s) in &week.placed {
        text.push_str(&format!("(pillAt Med{m} {} {})\n", DAYS[*d], SLOTS[*s]));
    }
    text
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Following the robot's hints, with the person's own mistakes in between,
    /// never breaks a prescription constraint that was not already broken.
    #[test]
    fn no_hint_ever_breaks_a_prescription(week in week()) {
        let engine = HintEngine::load(domain_dir()).unwrap();
        let domain = load_pill_domain(&domain_dir()).unwrap();
        let mut grid = view(&domain, &case_text(&week));
        let cues = Cues { errors: 1, hesitation_seconds: 8.0, ..Cues::default() };
        let options = Options { max_nodes: 200_000, ..Options::default() };
        let mut mistakes = week.mistakes.iter();
        for step in 0..8 {
            let advice = match engine.advise(&domain.domain, &grid, &cues, &AssistState::default(), step as f64, &options) {
                Ok(advice) => advice,
                // No plan is a clear error, never a panic; there is no hint to check.
                Err(_) => break,
            };
            prop_assert!(advice.refused.is_empty(), "the planner proposed unsafe steps: {:?}", advice.refused);
            let Some(focus) = advice.focus else { break };
            let before = engine.safety.violations(&grid).unwrap();
            let mut next = Context::child(&grid);
            apply(&mut next, &focus).unwrap();
            let next = Arc::new(next);
            let after = engine.safety.violations(&next).unwrap();
            for v in &after {
                prop_assert!(before.contains(v), "hint {focus} broke {v}");
            }
            grid = next;
            // Now and then the person makes a mistake of their own.
            if step % 2 == 1 {
                if let Some((m, d, s)) = mistakes.next() {
                    let mut mistaken = Context::child(&grid);
                    mistaken.load_str(&format!("(source \"Observed\") (pillAt Med{m} {} {})", DAYS[*d], SLOTS[*s]), "<mistake>").unwrap();
                    grid = Arc::new(mistaken);
                }
            }
        }
    }
}
