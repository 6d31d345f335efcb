//! Medical safety: for random weeks of medications, constraints, activities
//! and partly filled (and partly wrong) grids, applying the plan gives a
//! grid that meets every constraint, and no step ever puts a medication
//! above its daily maximum.

use std::collections::BTreeSet;
use std::path::Path;
use std::sync::{Arc, OnceLock};

use candor_htn::pill::{load_pill_domain, plan_pills, PillDomain};
use candor_htn::Options;
use candor_kb::{Context, Term};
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
/// Clock times and the slots they fall in.
const TIMES: [(&str, usize); 4] = [("9am", 0), ("1pm", 1), ("6pm", 2), ("8pm", 3)];

fn pill() -> &'static (PillDomain, Arc<Context>) {
    static PILL: OnceLock<(PillDomain, Arc<Context>)> = OnceLock::new();
    PILL.get_or_init(|| {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting");
        let p = load_pill_domain(&dir).unwrap();
        let k = Arc::new(p.knowledge.clone());
        (p, k)
    })
}

#[derive(Clone, Debug)]
enum Kind {
    /// Taken at these slots each day.
    Timed(BTreeSet<usize>),
    /// Taken this many slots before each activity.
    BeforeActivity(usize),
}

#[derive(Clone, Debug)]
struct Week {
    meds: Vec<(Kind, usize)>,
    activities: Vec<(usize, usize)>,
    grid: BTreeSet<(usize, usize, usize)>,
}

fn week() -> impl Strategy<Value = Week> {
    let kind = prop_oneof![
        prop::collection::btree_set(0usize..4, 1..4).prop_map(Kind::Timed),
        (0usize..2).prop_map(Kind::BeforeActivity),
    ];
    (
        prop::collection::vec((kind, 0usize..2), 1..7),
        prop::collection::vec((0usize..7, 0usize..4), 0..4),
        prop::collection::btree_set((0usize..6, 0usize..7, 0usize..4), 0..40),
    )
        .prop_map(|(meds, activities, grid)| {
            let n = meds.len();
            Week {
                meds,
                activities,
                grid: grid.into_iter().filter(|(m, _, _)| *m < n).collect(),
            }
        })
}

fn max_per_day(kind: &Kind, extra: usize) -> usize {
    match kind {
        Kind::Timed(slots) => slots.len() + extra,
        Kind::BeforeActivity(_) => 3,
    }
}

/// Where each medication must be, worked out independently of the planner.
fn targets(w: &Week, m: usize) -> BTreeSet<(usize, usize)> {
    match &w.meds[m].0 {
        Kind::Timed(slots) => (0..7)
            .flat_map(|d| slots.iter().map(move |&s| (d, s)))
            .collect(),
        Kind::BeforeActivity(by) => {
            let mut at: BTreeSet<(usize, usize)> = w
                .activities
                .iter()
                .filter(|(_, t)| TIMES[*t].1 >= *by)
                .map(|(d, t)| (*d, TIMES[*t].1 - by))
                .collect();
            // A day with an activity too early for the distance is one the
            // knowledge cannot decide: the robot asks, and the pills already
            // there stay.
            for (d, _) in w.activities.iter().filter(|(_, t)| TIMES[*t].1 < *by) {
                at.extend(
                    w.grid
                        .iter()
                        .filter(|(gm, gd, _)| *gm == m && gd == d)
                        .map(|(_, gd, gs)| (*gd, *gs)),
                );
            }
            at
        }
    }
}

fn case_text(w: &Week) -> String {
    let mut out = String::from(
        "(caseName random) (isa user Patient) (prefers user (sortOrder byMedication))\n",
    );
    for (m, (kind, extra)) in w.meds.iter().enumerate() {
        out += &format!(
            "(isa Med{m} Medication) (maxPerDay Med{m} {})\n",
            max_per_day(kind, *extra)
        );
        match kind {
            Kind::Timed(slots) => {
                out += &format!("(dosesPerDay Med{m} {})\n", slots.len());
                for s in slots {
                    out += &format!("(takenAt Med{m} {})\n", SLOTS[*s]);
                }
            }
            Kind::BeforeActivity(by) => {
                out += &format!("(takenBeforeActivity Med{m}) (prefers user (medicationBeforeActivityBy Med{m} {by}))\n")
            }
        }
    }
    for (i, (d, t)) in w.activities.iter().enumerate() {
        out += &format!(
            "(isa act{i} PhysicalTherapy) (onDay act{i} {}) (atTime act{i} \"{}\")\n",
            DAYS[*d], TIMES[*t].0
        );
    }
    for (m, d, s) in &w.grid {
        out += &format!("(pillAt Med{m} {} {})\n", DAYS[*d], SLOTS[*s]);
    }
    out
}

fn index(t: &Term) -> usize {
    match t {
        Term::Int(i) => *i as usize,
        _ => usize::MAX,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn plans_meet_every_constraint_and_never_exceed_the_daily_maximum(w in week()) {
        let (pill, knowledge) = pill();
        let mut ctx = Context::child(knowledge);
        ctx.load_str(&case_text(&w), "<random week>").unwrap();
        let plan = plan_pills(&pill.domain, &ctx, &Options::default()).unwrap();
        let mut grid = w.grid.clone();
        for action in plan.actions() {
            let items = action.items().unwrap();
            let name = items[0].to_string();
            let m: usize = items[1].to_string().trim_start_matches("Med").parse().unwrap();
            let cell = (m, index(&items[2]), index(&items[3]));
            match name.as_str() {
                "!addPill" => prop_assert!(grid.insert(cell), "{action} adds a pill that is there"),
                "!removePill" => prop_assert!(grid.remove(&cell), "{action} removes a pill that is not there"),
                other => prop_assert!(false, "unexpected step {other}"),
            }
            if name == "!addPill" {
                let on_day = grid.iter().filter(|(gm, gd, _)| *gm == m && *gd == cell.1).count();
                prop_assert!(on_day <= max_per_day(&w.meds[m].0, w.meds[m].1), "{action} exceeds the daily maximum");
            }
        }
        for m in 0..w.meds.len() {
            let placed: BTreeSet<(usize, usize)> = grid.iter().filter(|(gm, _, _)| *gm == m).map(|(_, d, s)| (*d, *s)).collect();
            prop_assert_eq!(placed, targets(&w, m), "Med{} is not where its constraints put it", m);
        }
    }
}
