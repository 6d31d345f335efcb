//! What the reasoner's integration tests share: the domain folder, the
//! dates, and the one correction the learning tests start from.

#![allow(dead_code)]

use candor_kb::{read_term, Term};
use candor_prefs::Episode;

/// The pill-sorting knowledge folder.
pub const DOMAIN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");
/// Wednesday 10 December 2025, 13:00 UTC.
pub const WEEK1: f64 = 1_765_371_600.0;
/// A week in seconds.
pub const WEEK: f64 = 7.0 * 86_400.0;

/// A term read from text.
pub fn term(text: &str) -> Term {
    read_term(text, "<test>").unwrap()
}

/// Last week's correction: Levodopa immediately before physical therapy,
/// not one slot before (scenarios/correction/levodopa-right-before.episode).
pub fn levodopa_correction(person: &str) -> Episode {
    let mut e = Episode::parse_krf(LEVODOPA_CORRECTION, "levodopa-right-before.episode").unwrap();
    e.name = format!("{person}-week1-correction");
    e.person = person.into();
    e.at = WEEK1;
    e
}

/// The paper's correction, as stored.
const LEVODOPA_CORRECTION: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenarios/correction/levodopa-right-before.episode"
));
