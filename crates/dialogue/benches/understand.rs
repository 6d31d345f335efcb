//! Understanding throughput over the utterance corpus, and the slowest
//! utterance's time (the figure to hold under 1 ms).

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use candor_dialogue::{understand, DialogueContext, Lexicon};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn corpus() -> Vec<(DialogueContext, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let text = std::fs::read_to_string(root.join("corpus.tsv")).expect("corpus.tsv");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
        .filter_map(|l| {
            let mut fields = l.split('\t');
            let context = fields.next()?;
            let utterance = fields.next()?;
            let path = root.join(format!("contexts/{context}.krf"));
            let krf = std::fs::read_to_string(&path).ok()?;
            let ctx = DialogueContext::from_krf(&krf, &path.display().to_string()).ok()?;
            Some((ctx, utterance.to_owned()))
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let lexicon = Lexicon::load_knowledge_dir(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting"),
    )
    .expect("lexicon");
    let corpus = corpus();

    // Per-utterance latency percentiles, printed once beside criterion's figures.
    let mut times: Vec<f64> = Vec::new();
    for _ in 0..50 {
        for (ctx, text) in &corpus {
            let start = Instant::now();
            black_box(understand(&lexicon, black_box(text), ctx));
            times.push(start.elapsed().as_secs_f64() * 1e6);
        }
    }
    times.sort_by(|a, b| a.total_cmp(b));
    let at = |q: f64| times[((times.len() - 1) as f64 * q) as usize];
    println!(
        "understand latency over {} calls: p50 {:.1} us, p99 {:.1} us, max {:.1} us",
        times.len(),
        at(0.5),
        at(0.99),
        at(1.0)
    );

    let mut group = c.benchmark_group("understand");
    group.throughput(Throughput::Elements(corpus.len() as u64));
    group.bench_function("corpus", |b| {
        b.iter(|| {
            for (ctx, text) in &corpus {
                black_box(understand(&lexicon, black_box(text), ctx));
            }
        })
    });
    let long =
        "No, don't put that pill in the morning. I want to take it in the afternoon. ".repeat(40);
    let ctx = &corpus[0].0;
    group.throughput(Throughput::Elements(1));
    group.bench_function("long utterance", |b| {
        b.iter(|| black_box(understand(&lexicon, black_box(&long), ctx)))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
