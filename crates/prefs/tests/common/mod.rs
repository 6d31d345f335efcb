//! What the reasoner's integration tests share: the domain folder, the
//! dates, and the one correction the learning tests start from.

#![allow(dead_code)]

use candor_kb::{read_term, Symbol, Term};
use candor_prefs::{Activity, Episode, EpisodeKind, Medication};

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
/// not one slot before.
pub fn levodopa_correction(person: &str) -> Episode {
    Episode {
        name: format!("{person}-week1-correction"),
        person: person.into(),
        kind: EpisodeKind::Correction,
        at: WEEK1,
        medication: Medication {
            name: Symbol::new("Levodopa"),
            constraints: vec![Symbol::new("takenBeforeActivity")],
        },
        activity: Activity {
            name: Symbol::new("appt"),
            kind: Symbol::new("PhysicalTherapy"),
            day: Symbol::new("Wednesday"),
            slot: Symbol::new("noon"),
        },
        slots_before: 0,
        refused_slots_before: Some(1),
        preference: term("(prefers user (medicationBeforeActivityBy Levodopa 0))"),
    }
}
