//! Event-to-hint latency of a whole session (planner, Hint Engine, safety
//! guard, realization and the log writes to SQLite): on the paper's case,
//! the first event "hesitated 8 s" of a fresh session, and misplaced pills
//! in one long session (each re-plans); on a generated week of ten
//! medications, misplaced pills; and "Why?" to explanation on the paper's
//! case. Prints p50, p99 and the maximum in milliseconds.
//!
//! `cargo run --release -p candor-agent --example latency [SAMPLES]`

use std::path::{Path, PathBuf};
use std::time::Instant;

use candor_agent::{Action, Mind, Session, SessionConfig};

const MEDICATIONS: [(&str, &str); 10] = [
    ("VitaminD", "morning"),
    ("Metformin", "evening"),
    ("Lisinopril", "morning"),
    ("Omeprazole", "morning"),
    ("Amlodipine", "bedtime"),
    ("Atorvastatin", "bedtime"),
    ("Levothyroxine", "morning"),
    ("Gabapentin", "noon"),
    ("Sertraline", "noon"),
    ("Donepezil", "evening"),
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

/// A sorted week of ten medications, one pill a day each.
fn ten_medications() -> String {
    let mut krf = String::from("(in-microtheory TenMedications)\n(caseName tenMedications)\n(source \"Given\")\n(isa user Patient)\n");
    for (med, slot) in MEDICATIONS {
        krf.push_str(&format!(
            "(isa {med} Medication) (takenAt {med} {slot}) (dosesPerDay {med} 1)\n"
        ));
    }
    krf.push_str("(source \"Given preference\")\n(prefers user (sortOrder byMedication))\n(source \"Observed\")\n");
    for (med, slot) in MEDICATIONS {
        for day in DAYS {
            krf.push_str(&format!("(pillAt {med} {day} {slot})\n"));
        }
    }
    krf
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let at = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[at.min(sorted.len() - 1)]
}

fn report(label: &str, mut times: Vec<f64>) {
    times.sort_by(f64::total_cmp);
    println!(
        "{label}: {} samples: p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
        times.len(),
        percentile(&times, 0.5),
        percentile(&times, 0.99),
        times[times.len() - 1]
    );
}

fn open(knowledge: &Path, case: &Path, db: PathBuf) -> Session {
    let config = SessionConfig {
        case: case.to_path_buf(),
        db: Some(db),
        person: "user".into(),
    };
    Session::open(&Mind::load(knowledge).unwrap(), &config).unwrap()
}

fn is_hint(actions: &[Action]) -> bool {
    actions
        .iter()
        .any(|a| matches!(a, Action::Say { level: Some(_), .. }))
}

/// One fresh session per sample, timing its first event.
fn first_event(
    label: &str,
    knowledge: &Path,
    case: &Path,
    event: &str,
    samples: usize,
    dir: &Path,
) {
    let mut times = Vec::with_capacity(samples);
    for i in 0..samples {
        let mut session = open(knowledge, case, dir.join(format!("first-{i}.db")));
        let start = Instant::now();
        let actions = session.handle_line(event, 1);
        times.push(start.elapsed().as_secs_f64() * 1e3);
        assert!(is_hint(&actions), "{label}: no hint: {actions:?}");
    }
    report(&format!("{label}, first event to hint"), times);
}

/// A fresh session per sample on the paper's case: after the hint, the first
/// "Why?" (timed: alternative plans, commonsense look-up, forward chaining,
/// ranking and English).
fn first_why(knowledge: &Path, case: &Path, samples: usize, dir: &Path) {
    let mut times = Vec::with_capacity(samples);
    for i in 0..samples {
        let mut session = open(knowledge, case, dir.join(format!("first-why-{i}.db")));
        let hint = session.handle_line(r#"{"t": 45.0, "event": "hesitated", "seconds": 8}"#, 1);
        assert!(is_hint(&hint), "no hint: {hint:?}");
        let start = Instant::now();
        let actions = session.handle_line(r#"{"t": 47.0, "event": "said", "text": "Why?"}"#, 2);
        times.push(start.elapsed().as_secs_f64() * 1e3);
        assert!(
            actions.iter().any(|a| matches!(a, Action::Explain { .. })),
            "no explanation: {actions:?}"
        );
    }
    report("paper state8, first \"Why?\" to explanation", times);
}

/// One session on the paper's case: after the hint, each sample asks "Why?"
/// again (the alternative plans of the unchanged state are reused).
fn why(knowledge: &Path, case: &Path, samples: usize, dir: &Path) {
    let mut session = open(knowledge, case, dir.join("why.db"));
    let hint = session.handle_line(r#"{"t": 45.0, "event": "hesitated", "seconds": 8}"#, 1);
    assert!(is_hint(&hint), "no hint: {hint:?}");
    let mut times = Vec::with_capacity(samples);
    for i in 0..samples {
        let line = format!(r#"{{"t": {}, "event": "said", "text": "Why?"}}"#, 46 + i);
        let start = Instant::now();
        let actions = session.handle_line(&line, i + 2);
        times.push(start.elapsed().as_secs_f64() * 1e3);
        assert!(
            actions.iter().any(|a| matches!(a, Action::Explain { .. })),
            "no explanation: {actions:?}"
        );
    }
    report("paper state8, \"Why?\" again to explanation", times);
}

/// One session; each sample misplaces `med` at noon on the next day (timed:
/// re-plan and hint) and takes it out again (untimed).
fn misplacements(
    label: &str,
    knowledge: &Path,
    case: &Path,
    med: &str,
    samples: usize,
    dir: &Path,
) {
    let mut session = open(knowledge, case, dir.join("misplacements.db"));
    let mut times = Vec::with_capacity(samples);
    for i in 0..samples {
        let day = DAYS[i % DAYS.len()];
        let t = i as f64 * 10.0;
        let place = format!(
            r#"{{"t": {t}, "event": "placed", "med": "{med}", "day": "{day}", "slot": "noon"}}"#
        );
        let start = Instant::now();
        let actions = session.handle_line(&place, 2 * i + 1);
        times.push(start.elapsed().as_secs_f64() * 1e3);
        assert!(
            is_hint(&actions),
            "{label}: no hint after {place}: {actions:?}"
        );
        let remove = place
            .replace("placed", "removed")
            .replace(&format!("{t}"), &format!("{}", t + 5.0));
        session.handle_line(&remove, 2 * i + 2);
    }
    report(&format!("{label}, misplaced pill to hint"), times);
}

fn main() {
    let samples: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let knowledge = root.join("knowledge/pill-sorting");
    let dir = std::env::temp_dir().join(format!("candor-latency-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let state8 = root.join("scenarios/paper/state8.krf");
    let hesitated = r#"{"t": 45.0, "event": "hesitated", "seconds": 8}"#;
    first_event(
        "paper state8",
        &knowledge,
        &state8,
        hesitated,
        samples,
        &dir,
    );
    misplacements(
        "paper state8",
        &knowledge,
        &state8,
        "VitaminD",
        samples,
        &dir,
    );
    first_why(&knowledge, &state8, samples, &dir);
    why(&knowledge, &state8, samples, &dir);
    let ten = dir.join("ten-medications.krf");
    std::fs::write(&ten, ten_medications()).unwrap();
    misplacements(
        "7 days x 10 medications",
        &knowledge,
        &ten,
        "Metformin",
        samples,
        &dir,
    );
    let _ = std::fs::remove_dir_all(&dir);
}
