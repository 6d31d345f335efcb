//! Times Candor's SME on SME v4's random oracle pairs and on generated case
//! pairs of 129 to 1046 facts (`bench/analogy.sh` runs this).
//!
//! SME v4's own times are not measured here: for the oracle pairs they are
//! the match times SME v4 recorded in `tests/data/sme/oracle/` (the fastest
//! of its recorded runs, CPU seconds under SBCL); for the generated pairs
//! they are the published figures (Forbus et al. 2017).

use std::path::{Path, PathBuf};
use std::time::Instant;

use candor_analogy::{match_cases, read_dgr, synthetic_pair, Case, Match, SmeParams, Vocabulary};

/// SME v4 under SBCL on generated pairs of this kind (Forbus et al. 2017), in seconds.
const PUBLISHED_SECONDS: [(usize, f64); 4] = [(129, 0.09), (262, 1.27), (525, 44.0), (1046, 258.0)];

/// The oracle's random pairs: (base, target, facts).
const ORACLE_PAIRS: [(&str, &str, usize); 3] = [
    ("rand100b", "rand100t", 100),
    ("rand250b", "rand250t", 250),
    ("rand250nfb", "rand250nft", 250),
];

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/sme")
        .join(path)
}

/// The mean seconds of one match, over enough runs to last about half a second.
fn time(base: &Case, target: &Case, params: &SmeParams) -> (f64, Match) {
    let start = Instant::now();
    let first = match_cases(base, target, params);
    let once = start.elapsed().as_secs_f64();
    let runs = ((0.5 / once.max(1e-6)) as usize).clamp(1, 200);
    let start = Instant::now();
    for _ in 0..runs {
        std::hint::black_box(match_cases(base, target, params));
    }
    (start.elapsed().as_secs_f64() / runs as f64, first)
}

/// The fastest match time SME v4 recorded for this run of the oracle.
fn recorded_seconds(
    base: &str,
    target: &str,
    params: &str,
) -> Result<f64, Box<dyn std::error::Error>> {
    let path = data(&format!("oracle/{base}_{target}_{params}.json"));
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let value: serde_json::Value = serde_json::from_str(&text)?;
    value["match-cpu-seconds"]
        .as_array()
        .and_then(|runs| runs.iter().filter_map(|r| r.as_f64()).reduce(f64::min))
        .ok_or_else(|| format!("{}: no match-cpu-seconds", path.display()).into())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let vocabulary = Vocabulary::read_vcb(&data("random/vocab/randvocab.vcb"))?;
    println!("SME v4's random oracle pairs");
    println!(
        "{:<22} {:<7} {:<6} {:<6} {:<14} {:<34} {:<8}",
        "pair",
        "params",
        "facts",
        "mhs",
        "Candor s",
        "SME v4 s, recorded (not measured)",
        "speed-up"
    );
    for (base, target, facts) in ORACLE_PAIRS {
        let b = read_dgr(&data(&format!("random/dgroup/{base}.dgr")), &vocabulary)?;
        let t = read_dgr(&data(&format!("random/dgroup/{target}.dgr")), &vocabulary)?;
        for name in ["default", "sme3b"] {
            let params = SmeParams::named(name)?;
            let (seconds, m) = time(&b, &t, &params);
            let recorded = recorded_seconds(base, target, name)?;
            println!(
                "{:<22} {name:<7} {facts:<6} {:<6} {seconds:<14.6} {recorded:<34.6} {:.0}x",
                format!("{base}/{target}"),
                m.hypothesis_count,
                recorded / seconds
            );
        }
    }
    println!();
    println!(
        "Generated pairs (12 relations, target a renamed copy with 10 % noise), default parameters"
    );
    println!(
        "{:<6} {:<8} {:<9} {:<14} {:<35} {:<9} all entity pairs",
        "facts", "mhs", "mappings", "Candor s", "SME v4 s, published (not measured)", "speed-up"
    );
    let params = SmeParams::default();
    for (facts, published) in PUBLISHED_SECONDS {
        let pair = synthetic_pair(facts, 0.1, 2017 + facts as u64)?;
        let (seconds, m) = time(&pair.base, &pair.target, &params);
        let best = m.best().ok_or("no mapping")?;
        let recovered = pair.renaming.iter().all(|p| best.entity_pairs.contains(p));
        println!(
            "{facts:<6} {:<8} {:<9} {seconds:<14.6} {published:<35} {:<9.0} {}",
            m.hypothesis_count,
            m.mappings.len(),
            published / seconds,
            if recovered { "yes" } else { "NO" }
        );
    }
    Ok(())
}
