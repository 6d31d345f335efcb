//! Learning from one example: one correction about Levodopa before physical
//! therapy, and the next week's new medication before a dance class.

use std::sync::Arc;

use candor_kb::{read_term, Context, Symbol, Term};
use candor_prefs::{
    Activity, Episode, EpisodeKind, Medication, MemoryStore, PrefsKnowledge, Reasoner, Situation,
    INFERRED_BY_ANALOGY,
};

const DOMAIN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");
/// Wednesday 10 December 2025, 13:00 UTC.
const WEEK1: f64 = 1_765_371_600.0;
const WEEK: f64 = 7.0 * 86_400.0;

fn term(text: &str) -> Term {
    read_term(text, "<test>").unwrap()
}

fn domain() -> Arc<Context> {
    let mut kb = Context::new();
    for file in candor_prefs::DOMAIN_FILES {
        kb.load_file(format!("{DOMAIN}/{file}")).unwrap();
    }
    Arc::new(kb)
}

fn week(domain: &Arc<Context>, facts: &str) -> Arc<Context> {
    let mut kb = Context::child(domain);
    kb.load_str(facts, "<week>").unwrap();
    Arc::new(kb)
}

fn levodopa_correction(person: &str) -> Episode {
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

const WEEK2: &str = r#"
    (isa user Patient)
    (isa Ropinirole Medication) (takenBeforeActivity Ropinirole)
    (isa VitaminD Vitamin) (takenAt VitaminD morning)
    (isa dance DanceClass) (onDay dance Friday) (atTime dance "6pm")
"#;

#[test]
fn one_correction_is_inferred_for_a_new_medication_and_activity() {
    let domain = domain();
    let knowledge = PrefsKnowledge::from_context(domain.clone()).unwrap();
    let mut reasoner = Reasoner::new(knowledge, MemoryStore::new());
    reasoner.learn(&levodopa_correction("ann")).unwrap();

    let week2 = week(&domain, WEEK2);
    let situation = Situation::from_context(&week2).unwrap();
    assert_eq!(situation.medications.len(), 1, "{situation:?}");
    assert_eq!(situation.activities[0].slot.as_str(), "evening");

    let hypotheses = reasoner.infer("ann", &situation, WEEK1 + WEEK).unwrap();
    let wanted = term("(prefers user (medicationBeforeActivityBy Ropinirole 0))");
    let h = hypotheses
        .iter()
        .find(|h| h.preference == wanted)
        .unwrap_or_else(|| panic!("not inferred: {hypotheses:?}"));
    assert!(h.used, "{h:?}");
    assert_eq!(h.case.as_deref(), Some("ann-week1-correction"));

    let context = reasoner.context("ann", &week2).unwrap();
    let labels: Vec<String> = context
        .supports(&wanted)
        .iter()
        .map(|s| s.label().to_string())
        .collect();
    assert_eq!(labels, [INFERRED_BY_ANALOGY]);

    let why = reasoner.explain("ann", &wanted, WEEK1 + WEEK).unwrap();
    assert_eq!(
        why.text,
        "Last week you moved it closer to your physical therapy, so I thought you prefer to take Ropinirole immediately before activity."
    );
    assert_eq!(why.case.as_deref(), Some("ann-week1-correction"));
}
