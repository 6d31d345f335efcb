//! Times the phases of planning the paper's case: finding the relevant
//! predicates, adding the rules, building the state (and settling the
//! recursive rules), and the whole plan.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use candor_htn::pill::{
    load_pill_domain, plan_pills, planning_input, relevant_preds, state_of, with_rules,
};
use candor_htn::Options;
use candor_kb::Context;

// The allocator of the `candor` binary.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let pill = load_pill_domain(&root.join("knowledge/pill-sorting")).unwrap();
    let mut ctx = Context::child(&Arc::new(pill.knowledge.clone()));
    ctx.load_file(root.join("scenarios/paper/state8.krf"))
        .unwrap();
    let n = 200;
    let time = |name: &str, f: &mut dyn FnMut()| {
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        println!("{name}: {:?}", t.elapsed() / n);
    };
    let relevant = relevant_preds(&pill.domain, &ctx);
    time("relevant predicates", &mut || {
        drop(std::hint::black_box(relevant_preds(&pill.domain, &ctx)))
    });
    time("domain with rules", &mut || {
        drop(std::hint::black_box(with_rules(
            &pill.domain,
            &ctx,
            &relevant,
        )))
    });
    time("state", &mut || {
        drop(std::hint::black_box(state_of(&ctx, &relevant)))
    });
    time("domain and state, recursive rules settled", &mut || {
        drop(std::hint::black_box(planning_input(
            &pill.domain,
            &ctx,
            &candor_kb::Limits::default(),
        )))
    });
    time("whole plan", &mut || {
        drop(std::hint::black_box(
            plan_pills(&pill.domain, &ctx, &Options::default()).unwrap(),
        ))
    });
    // The benchmark's week: ten medications, half the pills in, some misplaced.
    let mut week = Context::child(&Arc::new(pill.knowledge.clone()));
    week.load_str(&ten_medications(), "<week>").unwrap();
    time("10 medications, 7x4", &mut || {
        drop(std::hint::black_box(
            plan_pills(&pill.domain, &week, &Options::default()).unwrap(),
        ))
    });
}

fn ten_medications() -> String {
    const SLOTS: [&str; 4] = ["morning", "noon", "evening", "bedtime"];
    const WEEK: [&str; 7] = [
        "Sunday",
        "Monday",
        "Tuesday",
        "Wednesday",
        "Thursday",
        "Friday",
        "Saturday",
    ];
    let mut out = String::from(
        "(caseName bench) (isa user Patient) (prefers user (sortOrder byMedication))\n",
    );
    for m in 0..10 {
        out += &format!("(isa Med{m} Medication) (maxPerDay Med{m} 3)\n");
        if m < 6 {
            out += &format!("(takenAt Med{m} {}) (dosesPerDay Med{m} 1)\n", SLOTS[m % 4]);
        } else {
            out += &format!("(takenBeforeActivity Med{m}) (prefers user (medicationBeforeActivityBy Med{m} {}))\n", m % 2);
        }
    }
    for d in (1..7).step_by(3) {
        out += &format!(
            "(isa act{d} PhysicalTherapy) (onDay act{d} {}) (atTime act{d} \"1pm\")\n",
            WEEK[d]
        );
    }
    for m in 0..6 {
        for d in (0..7).filter(|d| (d + m) % 2 == 0) {
            let slot = if (d + m) % 5 == 0 { (m + 1) % 4 } else { m % 4 };
            out += &format!("(pillAt Med{m} {} {})\n", WEEK[d], SLOTS[slot]);
        }
    }
    out
}
