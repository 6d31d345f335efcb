//! Look-ups with one bound argument, and backward chaining the paper's
//! beforeActivity query.

use std::ops::ControlFlow;
use std::path::Path;

use candor_kb::{read_term, Context, Pred, Query, QueryOptions, Symbol, Term};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

fn lookups(c: &mut Criterion) {
    let mut text = String::new();
    for i in 0..100_000 {
        text.push_str(&format!("(edge n{i} n{})\n", (i * 7919) % 100_000));
    }
    let mut kb = Context::new();
    kb.load_str(&text, "<bench>").unwrap();
    let pred = Pred {
        name: Symbol::new("edge"),
        arity: 2,
    };
    let keys: Vec<Term> = (0..1000)
        .map(|i| Term::sym(&format!("n{}", i * 97)))
        .collect();
    let mut group = c.benchmark_group("lookup");
    group.throughput(Throughput::Elements(keys.len() as u64));
    group.bench_function("one bound argument, 100k facts", |b| {
        b.iter(|| {
            let mut found = 0;
            for key in &keys {
                let _ = kb.for_each_fact(pred, &[(0, key)], &mut |_, _| {
                    found += 1;
                    ControlFlow::Continue(())
                });
            }
            black_box(found)
        })
    });
    group.finish();
}

fn before_activity(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut kb = Context::new();
    for file in [
        "knowledge/pill-sorting/vocabulary.krf",
        "knowledge/pill-sorting/medication-rules.krf",
        "scenarios/paper/state8.krf",
    ] {
        kb.load_file(root.join(file)).unwrap();
    }
    let goal = read_term("(beforeActivity ?pill ?day ?slot ?activity)", "<bench>").unwrap();
    let query = Query::new(&goal).unwrap();
    let mut group = c.benchmark_group("backward");
    group.bench_function("beforeActivity with proofs", |b| {
        b.iter(|| black_box(kb.query(&goal).unwrap().len()))
    });
    let no_proofs = QueryOptions {
        proofs: false,
        ..QueryOptions::default()
    };
    group.bench_function("beforeActivity without proofs", |b| {
        b.iter(|| {
            let mut n = 0;
            kb.solve(&query, &[], &no_proofs, &mut |_| {
                n += 1;
                ControlFlow::Continue(())
            })
            .unwrap();
            black_box(n)
        })
    });
    group.finish();
}

criterion_group!(benches, lookups, before_activity);
criterion_main!(benches);
