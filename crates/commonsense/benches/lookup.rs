//! Look-ups on the bundled subset's index, as the Explanation Synthesizer
//! makes them: a concept's edges, its IsA closure, a path, its kb facts, and
//! opening the file. The large-scale comparison with SQLite is
//! `bench/commonsense.sh`.

use candor_commonsense::{import_bundled, ConceptNames, Index, IndexBuilder};
use candor_kb::Symbol;
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn lookups(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temporary folder");
    let path = dir.path().join("core.idx");
    let mut builder = IndexBuilder::new();
    import_bundled(&mut builder).expect("bundled subset");
    builder.write(&path).expect("index written");
    let index = Index::open(&path).expect("index opens");
    let wednesday = index.concept("wednesday").expect("wednesday");
    let levodopa = index.concept("levodopa").expect("levodopa");
    let medicine = index.concept("medicine").expect("medicine");
    let isa = index.relation("IsA").expect("IsA");
    let names = ConceptNames::for_symbols(["Wednesday", "Levodopa"].map(Symbol::new));

    c.bench_function("concept by text", |b| {
        b.iter(|| index.concept(black_box("physical therapy")))
    });
    c.bench_function("out edges by relation", |b| {
        b.iter(|| index.out_edges_by(black_box(wednesday), isa))
    });
    c.bench_function("isa closure depth 3", |b| {
        b.iter(|| index.isa_closure(black_box(wednesday), 3))
    });
    c.bench_function("path levodopa to medicine", |b| {
        b.iter(|| index.path(black_box(levodopa), medicine, 4, &["IsA"]))
    });
    c.bench_function("facts about wednesday", |b| {
        b.iter(|| index.facts_about(black_box(wednesday), &["IsA"], 0.0, 10, &names))
    });
    c.bench_function("open index", |b| b.iter(|| Index::open(black_box(&path))));
}

criterion_group!(benches, lookups);
criterion_main!(benches);
