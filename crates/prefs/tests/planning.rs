//! The pill planner follows what the reasoner inferred: after one correction
//! about Levodopa before physical therapy, the first hint of a new week with
//! a dance class and Ropinirole puts Ropinirole in the class's own slot.

mod common;

use common::{levodopa_correction, term, DOMAIN, WEEK, WEEK1};

use std::path::Path;
use std::sync::Arc;

use candor_htn::pill::{load_pill_domain, plan_pills};
use candor_htn::Options;
use candor_kb::{Context, Symbol};
use candor_prefs::{MemoryStore, Placement, PrefsKnowledge, Reasoner, Situation};

fn steps(plan: &candor_htn::Plan) -> Vec<String> {
    plan.actions().iter().map(|a| a.to_string()).collect()
}

#[test]
fn the_first_hint_of_a_new_week_follows_the_corrected_preference() {
    let pill = load_pill_domain(Path::new(DOMAIN)).unwrap();
    let knowledge = Arc::new(pill.knowledge.clone());
    let mut reasoner = Reasoner::new(
        PrefsKnowledge::load_dir(DOMAIN).unwrap(),
        MemoryStore::new(),
    );
    reasoner.learn(&levodopa_correction("ann")).unwrap();

    let mut week2 = Context::child(&knowledge);
    week2
        .load_str(
            r#"(caseName week2) (isa user Patient)
               (isa Ropinirole Medication) (takenBeforeActivity Ropinirole) (maxPerDay Ropinirole 3)
               (isa dance DanceClass) (onDay dance Friday) (atTime dance "6pm")"#,
            "<week2>",
        )
        .unwrap();
    let week2 = Arc::new(week2);
    let situation = Situation::from_context(&week2).unwrap();
    let hypotheses = reasoner.infer("ann", &situation, WEEK1 + WEEK).unwrap();
    assert!(hypotheses.iter().any(|h| h.used), "{hypotheses:?}");

    let planning = reasoner.context("ann", &week2).unwrap();
    let plan = plan_pills(&pill.domain, &planning, &Options::default()).unwrap();
    // Friday is day 5; the 6pm class is in the evening, slot 2.
    assert_eq!(steps(&plan)[0], "(!addPill Ropinirole 5 2)");
}

#[test]
fn the_planner_sorts_in_the_order_the_first_placements_show() {
    let pill = load_pill_domain(Path::new(DOMAIN)).unwrap();
    let knowledge = Arc::new(pill.knowledge.clone());
    let mut reasoner = Reasoner::new(
        PrefsKnowledge::load_dir(DOMAIN).unwrap(),
        MemoryStore::new(),
    );
    let placed = |med: &str, day: &str| Placement {
        med: Symbol::new(med),
        day: Symbol::new(day),
        slot: Symbol::new("morning"),
    };
    let first = [
        placed("VitaminD", "Sunday"),
        placed("Metformin", "Sunday"),
        placed("Lisinopril", "Sunday"),
    ];
    let order = reasoner.observe_placements("ann", &first, WEEK1).unwrap();
    assert_eq!(order, Some(term("(prefers user (sortOrder byDay))")));

    let mut week = Context::child(&knowledge);
    week.load_str(
        "(caseName daily) (isa user Patient)
         (isa VitaminD Vitamin) (takenAt VitaminD morning)
         (isa Metformin Medication) (takenAt Metformin evening)",
        "<week>",
    )
    .unwrap();
    let week = Arc::new(week);
    let planning = reasoner.context("ann", &week).unwrap();
    let plan = steps(&plan_pills(&pill.domain, &planning, &Options::default()).unwrap());
    // One day at a time: both of Sunday's pills (day 0) before Monday's first.
    let day = |step: &str| step.split(' ').nth(2).map(str::to_owned);
    let days: Vec<_> = plan.iter().take(3).map(|s| day(s)).collect();
    assert_eq!(
        days,
        [Some("0".into()), Some("0".into()), Some("1".into())],
        "{plan:?}"
    );
}
