//! Inference by analogy over pools of 10,000 cases: a person's pool and the
//! population pool, each of 10,000 generated episodes, once as SAGE merges
//! them (few generalizations) and once with every case kept as an example
//! (10,000 members each, the worst case for retrieval). Besides criterion's
//! figures it prints the p50 and p99 of single inferences (target p99 ≤ 20 ms).
//!
//! `cargo bench -p candor-prefs --bench inference`

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use candor_analogy::{SageParams, Vocabulary};
use candor_kb::{Symbol, Term};
use candor_prefs::{
    Activity, Episode, EpisodeKind, Medication, MemoryStore, OwnerPools, PreferenceStore,
    PrefsKnowledge, Reasoner, Situation, StoredCase, POPULATION,
};
use criterion::{criterion_group, Criterion};

const DOMAIN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");
const CASES: usize = 10_000;

const MEDS: [&str; 8] = [
    "Levodopa",
    "Ropinirole",
    "Pramipexole",
    "Metformin",
    "Lisinopril",
    "Amlodipine",
    "Omeprazole",
    "Rasagiline",
];
const CONSTRAINTS: [&str; 4] = [
    "takenBeforeActivity",
    "takenWithFood",
    "takenOnEmptyStomach",
    "avoidsGrapefruit",
];
const KINDS: [&str; 6] = [
    "PhysicalTherapy",
    "DanceClass",
    "Exercise",
    "Yoga",
    "Walk",
    "TaiChi",
];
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

/// A small deterministic generator, so every run builds the same pools.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 33) as usize) % n
    }
}

fn episode(person: &str, i: usize, rng: &mut Lcg) -> Episode {
    let med = Symbol::new(MEDS[rng.next(MEDS.len())]);
    let mut constraints: Vec<Symbol> = CONSTRAINTS
        .iter()
        .filter(|_| rng.next(2) == 0)
        .map(|c| Symbol::new(c))
        .collect();
    constraints.sort_unstable_by(|a, b| a.as_str().cmp(b.as_str()));
    let kind = match rng.next(3) {
        0 => EpisodeKind::Correction,
        1 => EpisodeKind::Statement,
        _ => EpisodeKind::Placement,
    };
    let slots_before = rng.next(3) as i64;
    let preference = Term::app(
        "prefers",
        [
            Term::sym("user"),
            Term::app(
                "medicationBeforeActivityBy",
                [Term::Sym(med), Term::Int(slots_before)],
            ),
        ],
    );
    Episode {
        name: format!("{person}-{i}"),
        person: person.to_owned(),
        kind,
        at: 1_765_000_000.0 + i as f64 * 600.0,
        medication: Medication {
            name: med,
            constraints,
        },
        activity: Activity {
            name: Symbol::new(&format!("event{}", rng.next(50))),
            kind: Symbol::new(KINDS[rng.next(KINDS.len())]),
            day: Symbol::new(DAYS[rng.next(7)]),
            slot: Symbol::new(SLOTS[rng.next(4)]),
        },
        slots_before,
        refused_slots_before: (kind == EpisodeKind::Correction).then(|| (slots_before + 1) % 3),
        preference,
    }
}

/// Pools of `CASES` episodes of `person`, merged by SAGE or all kept as examples.
fn pools(
    person: &str,
    owner: &str,
    merged: bool,
    store: &mut MemoryStore,
    seed: u64,
) -> OwnerPools {
    let knowledge = PrefsKnowledge::load_dir(DOMAIN).unwrap();
    let sage = SageParams {
        assimilation_threshold: knowledge.assimilation_threshold,
        ..SageParams::default()
    };
    let vocabulary = Vocabulary::default();
    let mut rng = Lcg(seed);
    let episodes: Vec<Episode> = (0..CASES).map(|i| episode(person, i, &mut rng)).collect();
    for e in &episodes {
        store
            .add_case(&StoredCase {
                person: e.person.clone(),
                name: e.name.clone(),
                krf: e.to_krf(),
            })
            .unwrap();
    }
    let mut pools = OwnerPools::new(owner);
    if merged {
        for e in &episodes {
            pools.add(e, &sage, &vocabulary).unwrap();
        }
        return pools;
    }
    let mut labels: Vec<Term> = episodes.iter().map(Episode::generic_label).collect();
    labels.sort();
    labels.dedup();
    for (n, label) in labels.iter().enumerate() {
        let name = format!("{owner}-{n}");
        let mut krf = format!("(sagePool {name})\n");
        for e in episodes.iter().filter(|e| &e.generic_label() == label) {
            let _ = writeln!(krf, "(sageExample {name} {})", e.name);
        }
        for e in episodes.iter().filter(|e| &e.generic_label() == label) {
            let _ = writeln!(krf, "(in-microtheory {})", e.name);
            for fact in e.case_facts() {
                let _ = writeln!(krf, "{fact}");
            }
        }
        pools
            .add_examples_krf(label.clone(), &krf, &sage, &vocabulary)
            .unwrap();
    }
    pools
}

fn reasoner(merged: bool) -> (Reasoner<MemoryStore>, Situation) {
    let mut store = MemoryStore::new();
    let mine = pools("ann", "prefs-ann", merged, &mut store, 7);
    let population = pools("others", "prefs-population", merged, &mut store, 11);
    eprintln!(
        "{}: person pool {} cases in {} members, population pool {} cases in {} members",
        if merged { "SAGE-merged" } else { "unmerged" },
        mine.case_count(),
        mine.member_count(),
        population.case_count(),
        population.member_count()
    );
    let mut reasoner = Reasoner::new(PrefsKnowledge::load_dir(DOMAIN).unwrap(), store);
    reasoner.set_pools("ann", mine);
    reasoner.set_pools(POPULATION, population);
    let situation = Situation {
        medications: vec![Medication {
            name: Symbol::new("Safinamide"),
            constraints: vec![
                Symbol::new("takenBeforeActivity"),
                Symbol::new("takenWithFood"),
            ],
        }],
        activities: vec![Activity {
            name: Symbol::new("danceFriday"),
            kind: Symbol::new("DanceClass"),
            day: Symbol::new("Friday"),
            slot: Symbol::new("evening"),
        }],
    };
    (reasoner, situation)
}

fn percentiles(label: &str, reasoner: &mut Reasoner<MemoryStore>, situation: &Situation) {
    // The first inference builds the retrieval libraries; time the ones after.
    reasoner.infer("ann", situation, 1.0).unwrap();
    let mut times: Vec<Duration> = (0..300)
        .map(|i| {
            let start = Instant::now();
            let h = reasoner.infer("ann", situation, 2.0 + i as f64).unwrap();
            let elapsed = start.elapsed();
            assert!(!h.is_empty());
            elapsed
        })
        .collect();
    times.sort();
    let at = |q: f64| times[((times.len() as f64 * q) as usize).min(times.len() - 1)];
    println!(
        "{label}: inference p50 {:.2} ms, p99 {:.2} ms (target p99 <= 20 ms) over {} runs",
        at(0.50).as_secs_f64() * 1e3,
        at(0.99).as_secs_f64() * 1e3,
        times.len()
    );
}

fn bench(c: &mut Criterion) {
    for merged in [true, false] {
        let label = if merged {
            "infer_10k_sage_merged"
        } else {
            "infer_10k_unmerged"
        };
        let (mut reasoner, situation) = reasoner(merged);
        percentiles(label, &mut reasoner, &situation);
        c.bench_function(label, |b| {
            b.iter(|| reasoner.infer("ann", &situation, 3.0).unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(Duration::from_secs(5));
    targets = bench
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
}
