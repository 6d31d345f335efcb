//! The pill domain with 10 medications on a one-week (7x4) and a four-week
//! (28x4) organizer, partly filled with some pills in the wrong place.
//! After criterion's figures it prints the p99 of 1000 plans on 7x4
//! (target: at most 1 ms).

use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use candor_htn::pill::{load_pill_domain, plan_pills, PillDomain};
use candor_htn::Options;
use candor_kb::{Context, Term};
use criterion::Criterion;

// The allocator the `candor` binary plans with, so the figures are the ones a
// person talking to the robot waits for.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const SLOTS: [&str; 4] = ["morning", "noon", "evening", "bedtime"];

fn day(d: usize) -> String {
    const WEEK: [&str; 7] = [
        "Sunday",
        "Monday",
        "Tuesday",
        "Wednesday",
        "Thursday",
        "Friday",
        "Saturday",
    ];
    if d < 7 {
        WEEK[d].to_string()
    } else {
        format!("Day{d}")
    }
}

/// Ten medications: six taken at fixed times, four before activities.
fn case(days: usize) -> String {
    let mut out = String::from(
        "(caseName bench) (isa user Patient) (prefers user (sortOrder byMedication))\n",
    );
    for d in 7..days {
        out += &format!("(isa {} Day) (dayIndex {} {d})\n", day(d), day(d));
    }
    for m in 0..10 {
        out += &format!("(isa Med{m} Medication) (maxPerDay Med{m} 3)\n");
        if m < 6 {
            out += &format!("(takenAt Med{m} {}) (dosesPerDay Med{m} 1)\n", SLOTS[m % 4]);
        } else {
            out += &format!("(takenBeforeActivity Med{m}) (prefers user (medicationBeforeActivityBy Med{m} {}))\n", m % 2);
        }
    }
    for d in (1..days).step_by(3) {
        out += &format!(
            "(isa act{d} PhysicalTherapy) (onDay act{d} {}) (atTime act{d} \"1pm\")\n",
            day(d)
        );
    }
    // About half the pills are in, a few in the wrong slot.
    for m in 0..6 {
        for d in (0..days).filter(|d| (d + m) % 2 == 0) {
            let slot = if (d + m) % 5 == 0 { (m + 1) % 4 } else { m % 4 };
            out += &format!("(pillAt Med{m} {} {})\n", day(d), SLOTS[slot]);
        }
    }
    out
}

fn setup(days: usize) -> (PillDomain, Context) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting");
    let pill = load_pill_domain(&dir).unwrap();
    let mut ctx = Context::child(&Arc::new(pill.knowledge.clone()));
    if days != 7 {
        ctx.retract(&candor_kb::read_term("(organizerDays 7)", "bench").unwrap());
        ctx.assert(
            Term::app("organizerDays", [Term::Int(days as i64)]),
            candor_kb::Source::labelled("Given"),
        )
        .unwrap();
    }
    ctx.load_str(&case(days), "<bench>").unwrap();
    (pill, ctx)
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    for days in [7, 28] {
        let (pill, ctx) = setup(days);
        let steps = plan_pills(&pill.domain, &ctx, &Options::default())
            .unwrap()
            .actions()
            .len();
        eprintln!("{days}x4 grid, 10 medications: {steps} steps");
        c.bench_function(&format!("plan pills {days}x4, 10 medications"), |b| {
            b.iter(|| {
                plan_pills(
                    black_box(&pill.domain),
                    black_box(&ctx),
                    &Options::default(),
                )
                .unwrap()
            })
        });
    }
    let (pill, ctx) = setup(7);
    let mut times: Vec<f64> = (0..1000)
        .map(|_| {
            let start = Instant::now();
            black_box(plan_pills(&pill.domain, &ctx, &Options::default()).unwrap());
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    eprintln!(
        "7x4 plan: p50 {:.3} ms, p99 {:.3} ms (target p99 <= 1 ms)",
        times[500], times[990]
    );
    c.final_summary();
}
