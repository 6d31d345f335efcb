//! Times Candor's SME on SME v4's random oracle pairs and on generated case
//! pairs of 129 to 1046 facts (`bench/analogy.sh` runs this).
//!
//! SME v4's own times are not measured here: for the oracle pairs they are
//! the match times SME v4 recorded in `tests/data/sme/oracle/` (the fastest
//! of its recorded runs, CPU seconds under SBCL); for the generated pairs
//! they are the published figures (Forbus et al. 2017).
//!
//! Candor's time is measured in several rounds, each the mean CPU time of a
//! match over enough matches to last about half a second; the fastest and
//! the median round are printed, because on a shared machine other
//! processes slow some rounds down.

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

/// How many timed rounds each pair gets.
const ROUNDS: usize = 7;

/// The seconds of one match, fastest and median round.
struct Timing {
    wall_median: f64,
    /// CPU seconds (wall seconds where the CPU clock cannot be read).
    fastest: f64,
    median: f64,
    cpu: bool,
}

/// Times matching `base` with `target` over [`ROUNDS`] rounds.
fn time(base: &Case, target: &Case, params: &SmeParams) -> (Timing, Match) {
    let start = Instant::now();
    let first = match_cases(base, target, params);
    let once = start.elapsed().as_secs_f64();
    let runs = ((0.5 / once.max(1e-6)) as usize).clamp(1, 400);
    let mut walls = Vec::with_capacity(ROUNDS);
    let mut cpus = Vec::with_capacity(ROUNDS);
    for _ in 0..ROUNDS {
        let cpu_start = cpu_seconds();
        let start = Instant::now();
        for _ in 0..runs {
            std::hint::black_box(match_cases(base, target, params));
        }
        walls.push(start.elapsed().as_secs_f64() / runs as f64);
        if let Some(cpu) = cpu_start
            .zip(cpu_seconds())
            .map(|(a, b)| (b - a) / runs as f64)
        {
            cpus.push(cpu);
        }
    }
    let sorted = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v
    };
    let walls = sorted(walls);
    let cpu = cpus.len() == ROUNDS;
    let times = if cpu { sorted(cpus) } else { walls.clone() };
    let timing = Timing {
        wall_median: walls[ROUNDS / 2],
        fastest: times[0],
        median: times[ROUNDS / 2],
        cpu,
    };
    (timing, first)
}

/// "fastest / median" of `seconds` divided by Candor's times.
fn speed_up(seconds: f64, t: &Timing) -> String {
    format!("{:.0}x / {:.0}x", seconds / t.fastest, seconds / t.median)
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
    println!(
        "Candor: seconds per match over {ROUNDS} rounds, fastest and median round \
         (CPU time; wall time is the median round's)"
    );
    println!();
    println!("SME v4's random oracle pairs (speed-up: SME v4's recorded CPU time over Candor's)");
    println!(
        "{:<22} {:<7} {:<6} {:<6} {:<11} {:<11} {:<11} {:<38} speed-up fastest / median",
        "pair",
        "params",
        "facts",
        "mhs",
        "wall",
        "fastest",
        "median",
        "SME v4 CPU s, recorded (not measured)",
    );
    let mut wall_only = false;
    for (base, target, facts) in ORACLE_PAIRS {
        let b = read_dgr(&data(&format!("random/dgroup/{base}.dgr")), &vocabulary)?;
        let t = read_dgr(&data(&format!("random/dgroup/{target}.dgr")), &vocabulary)?;
        for name in ["default", "sme3b"] {
            let params = SmeParams::named(name)?;
            let (timing, m) = time(&b, &t, &params);
            wall_only |= !timing.cpu;
            let recorded = recorded_seconds(base, target, name)?;
            println!(
                "{:<22} {name:<7} {facts:<6} {:<6} {:<11.6} {:<11.6} {:<11.6} {recorded:<38.6} {}",
                format!("{base}/{target}"),
                m.hypothesis_count,
                timing.wall_median,
                timing.fastest,
                timing.median,
                speed_up(recorded, &timing)
            );
        }
    }
    println!();
    println!(
        "Generated pairs (12 relations, target a renamed copy with 10 % noise), default parameters"
    );
    println!(
        "{:<6} {:<8} {:<9} {:<11} {:<11} {:<11} {:<35} {:<27} all entity pairs",
        "facts",
        "mhs",
        "mappings",
        "wall",
        "fastest",
        "median",
        "SME v4 s, published (not measured)",
        "speed-up fastest / median"
    );
    let params = SmeParams::default();
    for (facts, published) in PUBLISHED_SECONDS {
        let pair = synthetic_pair(facts, 0.1, 2017 + facts as u64)?;
        let (timing, m) = time(&pair.base, &pair.target, &params);
        wall_only |= !timing.cpu;
        let best = m.best().ok_or("no mapping")?;
        let recovered = pair.renaming.iter().all(|p| best.entity_pairs.contains(p));
        println!(
            "{facts:<6} {:<8} {:<9} {:<11.6} {:<11.6} {:<11.6} {published:<35} {:<27} {}",
            m.hypothesis_count,
            m.mappings.len(),
            timing.wall_median,
            timing.fastest,
            timing.median,
            speed_up(published, &timing),
            if recovered { "yes" } else { "NO" }
        );
    }
    if wall_only {
        println!();
        println!("The CPU clock could not be read here: Candor's times are wall times.");
    }
    Ok(())
}
