//! Writes a preference store holding one correction (Levodopa right before
//! physical therapy, last week) and what it suggests for this week's
//! Ropinirole before a dance class, for trying `candor prefs show` and
//! `candor prefs forget`:
//!
//! ```text
//! cargo run -p candor-prefs --example one_correction -- /tmp/prefs.krf
//! candor prefs show --user ann --db /tmp/prefs.krf
//! ```

use std::sync::Arc;

use candor_kb::Context;
use candor_prefs::{Episode, FileStore, PrefsKnowledge, Reasoner, Situation, DOMAIN_FILES};

const DOMAIN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");
const WEEK: f64 = 7.0 * 86_400.0;
/// The paper's correction, as the reasoner stores it.
const CORRECTION: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenarios/correction/levodopa-right-before.episode"
);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: one_correction STORE.krf")?;
    let mut kb = Context::new();
    for file in DOMAIN_FILES {
        kb.load_file(format!("{DOMAIN}/{file}"))?;
    }
    let kb = Arc::new(kb);
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)?
        .as_secs_f64();
    let mut reasoner = Reasoner::new(
        PrefsKnowledge::from_context(kb.clone())?,
        FileStore::open(&path)?,
    );
    let mut correction = Episode::parse_krf(&std::fs::read_to_string(CORRECTION)?, CORRECTION)?;
    correction.at = now - WEEK - 3600.0;
    reasoner.learn(&correction)?;
    let mut week = Context::child(&kb);
    week.load_str(
        r#"(isa Ropinirole Medication) (takenBeforeActivity Ropinirole)
           (isa dance DanceClass) (onDay dance Friday) (atTime dance "6pm")"#,
        "<this week>",
    )?;
    for h in reasoner.infer("ann", &Situation::from_context(&week)?, now)? {
        println!(
            "{} confidence {:.2} from {} used {}",
            h.preference, h.confidence, h.member, h.used
        );
    }
    Ok(())
}
