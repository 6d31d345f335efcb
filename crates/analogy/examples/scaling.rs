//! Times SME on random case pairs of 129, 262, 525 and 1046 facts and prints
//! each against SME v4's published times (`bench/analogy.sh` runs this).

use std::time::Instant;

use candor_analogy::{match_cases, synthetic_pair, SmeParams};

/// SME v4 under SBCL on this kind of case (Forbus et al. 2017), in seconds.
const SME_V4_SECONDS: [(usize, f64); 4] = [(129, 0.09), (262, 1.27), (525, 44.0), (1046, 258.0)];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let params = SmeParams::default();
    println!("facts  mhs      mappings  s per match      SME v4 s  speed-up  all entity pairs");
    for (facts, published) in SME_V4_SECONDS {
        let pair = synthetic_pair(facts, 0.1, 2017 + facts as u64)?;
        let runs = if facts <= 262 { 20 } else { 5 };
        let start = Instant::now();
        let mut result = None;
        for _ in 0..runs {
            result = Some(match_cases(&pair.base, &pair.target, &params));
        }
        let seconds = start.elapsed().as_secs_f64() / runs as f64;
        let m = result.ok_or("no run")?;
        let best = m.best().ok_or("no mapping")?;
        let recovered = pair.renaming.iter().all(|p| best.entity_pairs.contains(p));
        println!(
            "{facts:<6} {:<8} {:<9} {seconds:<16.6} {published:<9} {:<9.0} {}",
            m.hypothesis_count,
            m.mappings.len(),
            published / seconds,
            if recovered { "yes" } else { "NO" }
        );
    }
    Ok(())
}
