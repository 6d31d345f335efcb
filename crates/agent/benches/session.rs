//! Event to hint and "Why?" to explanation through a whole session on the
//! paper's case (planner, Hint Engine, safety guard, realization, the
//! explainer and the log writes to SQLite). `examples/latency.rs` prints the
//! p99 figures; this gives criterion's means.

use std::path::PathBuf;

use candor_agent::{Mind, Session, SessionConfig};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn session(dir: &std::path::Path, n: usize) -> Session {
    let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let knowledge = root.join("knowledge/pill-sorting");
    let config = SessionConfig {
        case: root.join("scenarios/paper/state8.krf"),
        db: Some(dir.join(format!("bench-{n}.db"))),
        person: "user".into(),
    };
    Session::open(&Mind::load(&knowledge).unwrap(), &config).unwrap()
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let mut s = session(dir.path(), 1);
    c.bench_function("state8: help request to hint", |b| {
        b.iter(|| {
            black_box(s.handle_line(r#"{"t": 45.0, "event": "said", "text": "I'm stuck"}"#, 1))
        })
    });
    let mut s = session(dir.path(), 0);
    let mut i = 0usize;
    const DAYS: [&str; 7] = [
        "Sunday",
        "Monday",
        "Tuesday",
        "Wednesday",
        "Thursday",
        "Friday",
        "Saturday",
    ];
    c.bench_function("state8: misplaced pill to hint (re-plan), and its removal", |b| {
        b.iter(|| {
            i += 1;
            let day = DAYS[i % 7];
            let place = format!(r#"{{"t": {i}, "event": "placed", "med": "VitaminD", "day": "{day}", "slot": "noon"}}"#);
            let hint = s.handle_line(&place, 1);
            s.handle_line(&place.replace("placed", "removed"), 2);
            black_box(hint)
        })
    });
    let mut s = session(dir.path(), usize::MAX);
    s.handle_line(r#"{"t": 45.0, "event": "hesitated", "seconds": 8}"#, 1);
    c.bench_function("state8: Why? to explanation", |b| {
        b.iter(|| black_box(s.handle_line(r#"{"t": 47.0, "event": "said", "text": "Why?"}"#, 2)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
