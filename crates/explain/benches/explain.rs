//! Criterion bench of explanation latency on the paper's case with the
//! bundled commonsense subset, and with a bigger index when
//! `CANDOR_EXPLAIN_INDEX` names one (bench/explain.sh builds a 3 M-edge one).

use std::path::PathBuf;
use std::sync::Arc;

use candor_commonsense::{import_bundled, Index, IndexBuilder};
use candor_dialogue::Lexicon;
use candor_explain::{Explainer, PlanContext};
use candor_kb::{read_term, Context};
use criterion::{criterion_group, criterion_main, Criterion};

fn repo(path: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join(path)
}

fn bench_index(c: &mut Criterion, name: &str, index: Arc<Index>) {
    let lexicon = Lexicon::load_knowledge_dir(repo("knowledge/pill-sorting")).unwrap();
    let explainer = Explainer::new(index, lexicon).unwrap();
    let mut kb = Context::new();
    for file in [
        "knowledge/pill-sorting/vocabulary.krf",
        "knowledge/pill-sorting/medication-rules.krf",
        "scenarios/paper/state8.krf",
    ] {
        kb.load_file(repo(file)).unwrap();
    }
    let kb = Arc::new(kb);
    let query = read_term("(onDate Levodopa Wednesday)", "<bench>").unwrap();
    let plan = PlanContext::new()
        .with_deciding(
            read_term(
                "(prefers user (medicationBeforeActivityBy Levodopa 1))",
                "<bench>",
            )
            .unwrap(),
        )
        .unwrap();
    c.bench_function(&format!("explain state8 why ({name})"), |b| {
        b.iter(|| explainer.explain(&kb, &query, &plan, 3).unwrap())
    });
    let why_not = read_term("(inSlot Levodopa Wednesday noon)", "<bench>").unwrap();
    c.bench_function(&format!("explain state8 why-not ({name})"), |b| {
        b.iter(|| explainer.explain_why_not(&kb, &why_not, &plan).unwrap())
    });
}

fn explanation_latency(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bundled.idx");
    let mut builder = IndexBuilder::new();
    import_bundled(&mut builder).unwrap();
    builder.write(&path).unwrap();
    bench_index(c, "bundled subset", Arc::new(Index::open(&path).unwrap()));
    if let Some(big) = std::env::var_os("CANDOR_EXPLAIN_INDEX") {
        let index = Arc::new(Index::open(&big).unwrap());
        let name = format!("{} edges", index.edge_count());
        bench_index(c, &name, index);
    }
}

criterion_group!(benches, explanation_latency);
criterion_main!(benches);
