//! SME on random case pairs of 129 to 1046 facts (12 relations, target a
//! renamed copy with 10 % noise), and on SME v4's random oracle pairs of 250
//! facts with both parameter sets: the time of one match.

use std::path::{Path, PathBuf};

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

use candor_analogy::{match_cases, read_dgr, synthetic_pair, SmeParams, Vocabulary};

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

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/sme/random")
        .join(path)
}

fn oracle_pairs(c: &mut Criterion) {
    let vocabulary =
        Vocabulary::read_vcb(&data("vocab/randvocab.vcb")).expect("the oracle's vocabulary reads");
    let mut group = c.benchmark_group("sme_oracle");
    group.sample_size(20);
    for name in ["rand250", "rand250nf"] {
        let case = |side: &str| {
            read_dgr(&data(&format!("dgroup/{name}{side}.dgr")), &vocabulary)
                .expect("the oracle's cases read")
        };
        let (base, target) = (case("b"), case("t"));
        for params in ["default", "sme3b"] {
            let p = SmeParams::named(params).expect("both parameter sets are known");
            group.bench_function(format!("{name}/{params}"), |b| {
                b.iter(|| match_cases(&base, &target, &p))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, scaling, oracle_pairs);
criterion_main!(benches);
