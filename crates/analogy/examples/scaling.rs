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

/// This process's CPU seconds so far (user + system), from `/proc/self/stat`
/// on Linux; `None` elsewhere. SME v4 recorded CPU seconds, and on a shared
/// machine wall time also counts other processes.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command name, which is in parentheses.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    // Linux reports these in USER_HZ, 100 per second.
    Some(ticks / 100.0)
}

/// The mean wall and CPU seconds of one match, over enough runs to last about a second.
fn time(base: &Case, target: &Case, params: &SmeParams) -> (f64, Option<f64>, Match) {
    let start = Instant::now();
    let first = match_cases(base, target, params);
    let once = start.elapsed().as_secs_f64();
    let runs = ((1.0 / once.max(1e-6)) as usize).clamp(1, 400);
    let cpu_start = cpu_seconds();
    let start = Instant::now();
    for _ in 0..runs {
        std::hint::black_box(match_cases(base, target, params));
    }
    let wall = start.elapsed().as_secs_f64() / runs as f64;
    let cpu = cpu_start
        .zip(cpu_seconds())
        .map(|(a, b)| (b - a) / runs as f64);
    (wall, cpu, first)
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
    println!("SME v4's random oracle pairs (speed-up: SME v4's recorded CPU time over Candor's)");
    println!(
        "{:<22} {:<7} {:<6} {:<6} {:<11} {:<11} {:<34} {:<8}",
        "pair",
        "params",
        "facts",
        "mhs",
        "Candor wall",
        "Candor CPU",
        "SME v4 CPU s, recorded (not measured)",
        "speed-up"
    );
    for (base, target, facts) in ORACLE_PAIRS {
        let b = read_dgr(&data(&format!("random/dgroup/{base}.dgr")), &vocabulary)?;
        let t = read_dgr(&data(&format!("random/dgroup/{target}.dgr")), &vocabulary)?;
        for name in ["default", "sme3b"] {
            let params = SmeParams::named(name)?;
            let (wall, cpu, m) = time(&b, &t, &params);
            let recorded = recorded_seconds(base, target, name)?;
            let candor = cpu.unwrap_or(wall);
            println!(
                "{:<22} {name:<7} {facts:<6} {:<6} {wall:<11.6} {:<11} {recorded:<38.6} {:.0}x",
                format!("{base}/{target}"),
                m.hypothesis_count,
                cpu.map_or("n/a".to_owned(), |c| format!("{c:.6}")),
                recorded / candor
            );
        }
    }
    println!();
    println!(
        "Generated pairs (12 relations, target a renamed copy with 10 % noise), default parameters"
    );
    println!(
        "{:<6} {:<8} {:<9} {:<11} {:<11} {:<35} {:<9} all entity pairs",
        "facts",
        "mhs",
        "mappings",
        "Candor wall",
        "Candor CPU",
        "SME v4 s, published (not measured)",
        "speed-up"
    );
    let params = SmeParams::default();
    for (facts, published) in PUBLISHED_SECONDS {
        let pair = synthetic_pair(facts, 0.1, 2017 + facts as u64)?;
        let (wall, cpu, m) = time(&pair.base, &pair.target, &params);
        let best = m.best().ok_or("no mapping")?;
        let recovered = pair.renaming.iter().all(|p| best.entity_pairs.contains(p));
        println!(
            "{facts:<6} {:<8} {:<9} {wall:<11.6} {:<11} {published:<35} {:<9.0} {}",
            m.hypothesis_count,
            m.mappings.len(),
            cpu.map_or("n/a".to_owned(), |c| format!("{c:.6}")),
            published / cpu.unwrap_or(wall),
            if recovered { "yes" } else { "NO" }
        );
    }
    Ok(())
}
