//! SME on random case pairs of 129 to 1046 facts (12 relations, target a
//! renamed copy with 10 % noise): the time of one match.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

use candor_analogy::{match_cases, synthetic_pair, SmeParams};

fn scaling(c: &mut Criterion) {
    let params = SmeParams::default();
    let mut group = c.benchmark_group("sme_match");
    group.sample_size(10);
    for facts in [129, 262, 525, 1046] {
        let pair = synthetic_pair(facts, 0.1, 2017 + facts as u64)
            .expect("synthetic cases are well-formed");
        group.bench_with_input(BenchmarkId::from_parameter(facts), &pair, |b, pair| {
            b.iter(|| match_cases(&pair.base, &pair.target, &params))
        });
    }
    group.finish();
}

criterion_group!(benches, scaling);
criterion_main!(benches);
