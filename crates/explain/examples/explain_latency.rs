//! Explanation latency on the paper's case (state8, "Why?" for
//! `(onDate Levodopa Wednesday)`), with the bundled commonsense subset and,
//! when given a synthetic ConceptNet file, with an index of that file merged
//! with the subset. Prints p50, p99 and max for each and their ratio.
//!
//! `cargo run --release -p candor-explain --example explain_latency -- [SYNTHETIC.csv] [ITERATIONS]`
//! (the merged index is built once beside the file, as SYNTHETIC.csv.idx).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use candor_commonsense::{import_bundled, import_conceptnet, ImportOptions, Index, IndexBuilder};
use candor_dialogue::Lexicon;
use candor_explain::{Explainer, Outcome, PlanContext};
use candor_kb::{read_term, Context, Term};

fn repo(path: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join(path)
}

fn term(text: &str) -> Term {
    read_term(text, "<bench>").expect("a bench term reads")
}

fn state8() -> Arc<Context> {
    let mut kb = Context::new();
    for file in [
        "knowledge/pill-sorting/vocabulary.krf",
        "knowledge/pill-sorting/medication-rules.krf",
        "scenarios/paper/state8.krf",
    ] {
        kb.load_file(repo(file)).expect("the paper's case loads");
    }
    Arc::new(kb)
}

fn paper_plan() -> PlanContext {
    PlanContext::new()
        .with_deciding(term(
            "(prefers user (medicationBeforeActivityBy Levodopa 1))",
        ))
        .expect("the deciding preference is well formed")
}

fn build(path: &Path, synthetic: Option<&Path>) -> Duration {
    let start = Instant::now();
    let mut builder = IndexBuilder::new();
    if let Some(csv) = synthetic {
        let options = ImportOptions {
            progress: false,
            ..ImportOptions::default()
        };
        import_conceptnet(csv, &mut builder, &options).expect("the synthetic file imports");
    }
    import_bundled(&mut builder).expect("the bundled subset imports");
    builder.write(path).expect("the index writes");
    start.elapsed()
}

/// (p50, p99, max) of `iterations` explanations.
fn measure(index: Arc<Index>, iterations: usize) -> (Duration, Duration, Duration) {
    let lexicon = Lexicon::load_knowledge_dir(repo("knowledge/pill-sorting")).expect("lexicon");
    let explainer = Explainer::new(index, lexicon).expect("bundled rules");
    let kb = state8();
    let query = term("(onDate Levodopa Wednesday)");
    let plan = paper_plan();
    let mut times = Vec::with_capacity(iterations);
    for _ in 0..iterations + iterations / 10 {
        let start = Instant::now();
        let answers = explainer.explain(&kb, &query, &plan, 3).expect("explains");
        times.push(start.elapsed());
        assert!(matches!(answers[0].outcome, Outcome::Justified(_)));
    }
    // The first tenth warms caches and is left out.
    let mut times = times.split_off(iterations / 10);
    times.sort();
    let at = |q: f64| times[((times.len() as f64 * q) as usize).min(times.len() - 1)];
    (at(0.5), at(0.99), times[times.len() - 1])
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let synthetic = args.first().map(PathBuf::from);
    let iterations: usize = args.get(1).and_then(|n| n.parse().ok()).unwrap_or(1000);
    let dir = tempfile::tempdir().expect("a temporary folder");
    let bundled = dir.path().join("bundled.idx");
    build(&bundled, None);
    let index = Arc::new(Index::open(&bundled).expect("bundled index opens"));
    let edges = index.edge_count();
    let (p50, p99, max) = measure(index, iterations);
    println!(
        "bundled subset ({edges} edges): p50 {:.3} ms  p99 {:.3} ms  max {:.3} ms  ({iterations} explanations)",
        ms(p50),
        ms(p99),
        ms(max)
    );
    let Some(csv) = synthetic else {
        return;
    };
    let merged = PathBuf::from(format!("{}.idx", csv.display()));
    if !merged.exists() {
        let took = build(&merged, Some(&csv));
        println!("built {} in {:.1} s", merged.display(), took.as_secs_f64());
    }
    let index = Arc::new(Index::open(&merged).expect("merged index opens"));
    let edges = index.edge_count();
    let (q50, q99, qmax) = measure(index, iterations);
    println!(
        "synthetic + subset ({edges} edges): p50 {:.3} ms  p99 {:.3} ms  max {:.3} ms",
        ms(q50),
        ms(q99),
        ms(qmax)
    );
    println!(
        "ratio synthetic/bundled: p50 {:.2}x  p99 {:.2}x",
        ms(q50) / ms(p50),
        ms(q99) / ms(p99)
    );
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}
