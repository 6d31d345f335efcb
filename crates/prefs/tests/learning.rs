//! Learning from one example: one correction about Levodopa before physical
//! therapy, and the next week's new medication before a dance class.

mod common;

use common::{levodopa_correction, term, DOMAIN, WEEK, WEEK1};

use std::sync::Arc;

use candor_kb::{Context, Symbol, Term};
use candor_prefs::{
    Episode, EpisodeKind, MemoryStore, PreferenceStore, PrefsKnowledge, Reasoner, Situation,
    INFERRED_BY_ANALOGY,
};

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

    let wanted = infers_ropinirole_right_before(&mut reasoner, &situation, "ann-week1-correction");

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

fn reasoner(domain: &Arc<Context>) -> Reasoner<MemoryStore> {
    Reasoner::new(
        PrefsKnowledge::from_context(domain.clone()).unwrap(),
        MemoryStore::new(),
    )
}

#[test]
fn pools_and_cases_come_back_from_the_store() {
    let domain = domain();
    let mut first = reasoner(&domain);
    first.learn(&levodopa_correction("ann")).unwrap();
    let store = first.into_store();
    // A new session over the same store: the pools are read back from their .krf text.
    let mut second = Reasoner::new(PrefsKnowledge::from_context(domain.clone()).unwrap(), store);
    let situation = Situation::from_context(&week(&domain, WEEK2)).unwrap();
    let hypotheses = second.infer("ann", &situation, WEEK1 + WEEK).unwrap();
    assert!(
        hypotheses.iter().any(|h| h.used
            && h.preference == term("(prefers user (medicationBeforeActivityBy Ropinirole 0))")),
        "{hypotheses:?}"
    );
}

#[test]
fn analogy_infers_no_distance_for_a_medication_not_taken_before_activity() {
    let domain = domain();
    let mut reasoner = reasoner(&domain);
    reasoner.learn(&levodopa_correction("ann")).unwrap();
    let with_statin =
        format!("{WEEK2} (isa Atorvastatin Medication) (takenAt Atorvastatin evening)");
    let situation = Situation::from_context(&week(&domain, &with_statin)).unwrap();
    let hypotheses = reasoner.infer("ann", &situation, WEEK1 + WEEK).unwrap();
    assert!(
        hypotheses
            .iter()
            .any(|h| h.preference.to_string().contains("Ropinirole")),
        "{hypotheses:?}"
    );
    assert!(
        hypotheses
            .iter()
            .all(|h| !h.preference.to_string().contains("Atorvastatin")),
        "{hypotheses:?}"
    );
}

#[test]
fn another_persons_case_counts_less_but_still_counts() {
    let domain = domain();
    let mut reasoner = reasoner(&domain);
    reasoner.learn(&levodopa_correction("bob")).unwrap();
    let situation = Situation::from_context(&week(&domain, WEEK2)).unwrap();
    let hypotheses = reasoner.infer("ann", &situation, WEEK1 + WEEK).unwrap();
    let h = &hypotheses[0];
    // The population pool's weight (0.8 in preferences.krf) scales a full match.
    assert!((h.confidence - 0.8).abs() < 1e-9, "{h:?}");
    assert!(h.used);
    assert_eq!(h.case.as_deref(), Some("bob-week1-correction"));
}

#[test]
fn episodes_that_disagree_lead_to_a_confirmation_question() {
    let domain = domain();
    let mut reasoner = reasoner(&domain);
    reasoner.learn(&levodopa_correction("ann")).unwrap();
    let mut later = levodopa_correction("ann");
    later.name = "ann-week2-placement".into();
    later.kind = EpisodeKind::Placement;
    later.at = WEEK1 + WEEK;
    later.medication.name = Symbol::new("Pramipexole");
    later.slots_before = 1;
    later.refused_slots_before = None;
    later.preference = term("(prefers user (medicationBeforeActivityBy Pramipexole 1))");
    reasoner.learn(&later).unwrap();

    let situation = Situation::from_context(&week(&domain, WEEK2)).unwrap();
    let hypotheses = reasoner
        .infer("ann", &situation, WEEK1 + 2.0 * WEEK)
        .unwrap();
    assert!(hypotheses.len() >= 2, "{hypotheses:?}");
    for h in &hypotheses {
        assert!(!h.used, "{h:?}");
        assert!(h.confidence < reasoner.knowledge().confidence_threshold);
    }
    let texts: Vec<&str> = hypotheses
        .iter()
        .filter_map(|h| h.question.as_ref().map(|q| q.text.as_str()))
        .collect();
    assert!(texts.contains(&"So you prefer to take Ropinirole immediately before activity?"));
    assert!(texts.contains(&"So you prefer to take Ropinirole a few hours before activity?"));
    assert!(reasoner
        .preferences("ann")
        .unwrap()
        .iter()
        .all(|r| !r.term.to_string().contains("Ropinirole")));
}

#[test]
fn a_stated_preference_overrides_an_inferred_one() {
    let domain = domain();
    let mut reasoner = reasoner(&domain);
    reasoner.learn(&levodopa_correction("ann")).unwrap();
    let situation = Situation::from_context(&week(&domain, WEEK2)).unwrap();
    reasoner.infer("ann", &situation, WEEK1 + WEEK).unwrap();
    let inferred = term("(prefers user (medicationBeforeActivityBy Ropinirole 0))");
    let stated = term("(prefers user (medicationBeforeActivityBy Ropinirole 1))");
    let outcome = reasoner
        .state(
            "ann",
            stated.clone(),
            "a few hours before dance",
            WEEK1 + WEEK + 60.0,
        )
        .unwrap();
    assert_eq!(
        outcome,
        candor_prefs::Statement::Recorded {
            overrode: vec![inferred.clone()]
        }
    );
    let held: Vec<Term> = reasoner
        .preferences("ann")
        .unwrap()
        .into_iter()
        .map(|r| r.term)
        .collect();
    assert!(
        held.contains(&stated) && !held.contains(&inferred),
        "{held:?}"
    );
    // Inferring again does not override what the person said.
    let again = reasoner
        .infer("ann", &situation, WEEK1 + WEEK + 120.0)
        .unwrap();
    assert!(
        again.iter().all(|h| !h.used && h.question.is_none()),
        "{again:?}"
    );
}

#[test]
fn forgetting_a_preference_withdraws_what_rested_on_it() {
    let domain = domain();
    let mut reasoner = reasoner(&domain);
    reasoner.learn(&levodopa_correction("ann")).unwrap();
    let week1 = week(
        &domain,
        r#"(isa Levodopa Medication) (takenBeforeActivity Levodopa)
           (isa appt PhysicalTherapy) (onDay appt Wednesday) (atTime appt "1pm")"#,
    );
    let preference = term("(prefers user (medicationBeforeActivityBy Levodopa 0))");
    let forgetting = reasoner
        .forget("ann", &preference, &week1, WEEK1 + 60.0)
        .unwrap();
    let replan: Vec<String> = forgetting.replan.iter().map(Term::to_string).collect();
    assert_eq!(
        replan,
        [
            "(beforeActivity Levodopa Wednesday noon appt)",
            "(requiredAt Levodopa Wednesday noon)"
        ]
    );
    assert!(forgetting
        .withdrawn
        .contains(&term("(medicationBeforeActivityBy Levodopa 0)")));
    // What does not rest on the preference stays.
    assert!(!forgetting
        .withdrawn
        .iter()
        .any(|t| t.functor().map(|f| f.as_str()) == Some("activityAt")));
    assert!(reasoner.preferences("ann").unwrap().is_empty());
    let again = reasoner.forget("ann", &preference, &week1, WEEK1 + 120.0);
    assert!(again
        .unwrap_err()
        .to_string()
        .contains("holds no such preference"));
}

/// A reasoner that has learned Ann's week-1 correction, with the domain, the
/// new week and its situation.
fn after_anns_correction() -> (Arc<Context>, Reasoner<MemoryStore>, Arc<Context>, Situation) {
    let domain = domain();
    let mut reasoner = reasoner(&domain);
    reasoner.learn(&levodopa_correction("ann")).unwrap();
    let week2 = week(&domain, WEEK2);
    let situation = Situation::from_context(&week2).unwrap();
    (domain, reasoner, week2, situation)
}

#[test]
fn forgetting_a_corrected_preference_forgets_its_case_and_what_analogy_drew_from_it() {
    let (domain, mut reasoner, week2, situation) = after_anns_correction();
    let inferred = term("(prefers user (medicationBeforeActivityBy Ropinirole 0))");
    let hypotheses = reasoner.infer("ann", &situation, WEEK1 + WEEK).unwrap();
    assert!(
        hypotheses
            .iter()
            .any(|h| h.used && h.preference == inferred),
        "{hypotheses:?}"
    );

    let corrected = term("(prefers user (medicationBeforeActivityBy Levodopa 0))");
    let forgetting = reasoner
        .forget("ann", &corrected, &week2, WEEK1 + WEEK + 60.0)
        .unwrap();
    assert_eq!(forgetting.cases, ["ann-week1-correction"]);
    assert_eq!(forgetting.inferred, std::slice::from_ref(&inferred));
    // The inferred preference's consequences in the new week go with it.
    assert!(
        forgetting
            .replan
            .contains(&term("(requiredAt Ropinirole Friday evening)")),
        "{:?}",
        forgetting.replan
    );
    assert!(reasoner.preferences("ann").unwrap().is_empty());
    assert!(reasoner.store().cases().unwrap().is_empty());
    // Analogy has nothing left to draw on, in this session or a later one.
    let again = reasoner
        .infer("ann", &situation, WEEK1 + WEEK + 120.0)
        .unwrap();
    assert!(again.is_empty(), "{again:?}");
    let store = reasoner.into_store();
    let mut later = Reasoner::new(PrefsKnowledge::from_context(domain.clone()).unwrap(), store);
    let later_guess = later.infer("ann", &situation, WEEK1 + 2.0 * WEEK).unwrap();
    assert!(later_guess.is_empty(), "{later_guess:?}");
    // Both preferences stay on record, retired.
    let history = later.store().history("ann").unwrap();
    assert_eq!(history.len(), 2);
    assert!(history.iter().all(|r| !r.is_current()));
}

#[test]
fn an_inference_the_person_had_forgotten_is_asked_about_before_it_is_used_again() {
    let (_, mut reasoner, week2, situation) = after_anns_correction();
    reasoner.infer("ann", &situation, WEEK1 + WEEK).unwrap();
    let inferred = term("(prefers user (medicationBeforeActivityBy Ropinirole 0))");
    reasoner
        .forget("ann", &inferred, &week2, WEEK1 + WEEK + 60.0)
        .unwrap();
    // The case that suggested it is still there, so analogy suggests it again.
    let again = reasoner
        .infer("ann", &situation, WEEK1 + 2.0 * WEEK)
        .unwrap();
    let h = again
        .iter()
        .find(|h| h.preference == inferred)
        .unwrap_or_else(|| panic!("not suggested: {again:?}"));
    assert!(!h.used, "{h:?}");
    assert_eq!(
        h.question.as_ref().map(|q| q.text.as_str()),
        Some("So you prefer to take Ropinirole immediately before activity?")
    );
    assert!(reasoner
        .preferences("ann")
        .unwrap()
        .iter()
        .all(|r| r.term != inferred));
}

#[test]
fn what_others_learned_from_a_forgotten_case_is_forgotten_with_it() {
    let (_, mut reasoner, week2, situation) = after_anns_correction();
    // Bob has no case of his own: the population pool lends him Ann's.
    let bobs = reasoner.infer("bob", &situation, WEEK1 + WEEK).unwrap();
    let inferred = term("(prefers user (medicationBeforeActivityBy Ropinirole 0))");
    assert!(
        bobs.iter().any(|h| h.used && h.preference == inferred),
        "{bobs:?}"
    );

    let corrected = term("(prefers user (medicationBeforeActivityBy Levodopa 0))");
    let forgetting = reasoner
        .forget("ann", &corrected, &week2, WEEK1 + WEEK + 60.0)
        .unwrap();
    assert_eq!(
        forgetting.inferred_for_others,
        [("bob".to_string(), inferred.clone())]
    );
    assert!(reasoner.preferences("bob").unwrap().is_empty());
    let again = reasoner
        .infer("bob", &situation, WEEK1 + 2.0 * WEEK)
        .unwrap();
    assert!(again.is_empty(), "{again:?}");
}

#[test]
fn forgetting_one_persons_case_leaves_another_persons_in_the_population() {
    let domain = domain();
    let mut reasoner = reasoner(&domain);
    reasoner.learn(&levodopa_correction("ann")).unwrap();
    reasoner.learn(&levodopa_correction("bob")).unwrap();
    let corrected = term("(prefers user (medicationBeforeActivityBy Levodopa 0))");
    let week2 = week(&domain, WEEK2);
    let forgetting = reasoner
        .forget("ann", &corrected, &week2, WEEK1 + 60.0)
        .unwrap();
    assert_eq!(forgetting.cases, ["ann-week1-correction"]);
    let situation = Situation::from_context(&week2).unwrap();
    let hypotheses = reasoner.infer("ann", &situation, WEEK1 + WEEK).unwrap();
    let h = &hypotheses[0];
    assert_eq!(h.case.as_deref(), Some("bob-week1-correction"), "{h:?}");
    assert!((h.confidence - 0.8).abs() < 1e-9, "{h:?}");
}

#[test]
fn a_generalization_cites_its_newest_case() {
    let domain = domain();
    let mut reasoner = reasoner(&domain);
    reasoner.learn(&levodopa_correction("ann")).unwrap();
    let mut again = levodopa_correction("ann");
    again.name = "ann-week2-correction".into();
    again.at = WEEK1 + WEEK;
    again.medication.name = Symbol::new("Pramipexole");
    again.activity.kind = Symbol::new("Yoga");
    again.preference = term("(prefers user (medicationBeforeActivityBy Pramipexole 0))");
    reasoner.learn(&again).unwrap();

    let situation = Situation::from_context(&week(&domain, WEEK2)).unwrap();
    let hypotheses = reasoner
        .infer("ann", &situation, WEEK1 + 2.0 * WEEK)
        .unwrap();
    let h = &hypotheses[0];
    assert!(h.used, "{h:?}");
    // SAGE merged the two corrections; the newest one is cited.
    assert!(h.member.contains("gen"), "{h:?}");
    assert_eq!(h.case.as_deref(), Some("ann-week2-correction"));
    let why = reasoner
        .explain("ann", &h.preference, WEEK1 + 2.0 * WEEK)
        .unwrap();
    assert_eq!(
        why.text,
        "Last week you moved it closer to your yoga class, so I thought you prefer to take Ropinirole immediately before activity."
    );
}

#[test]
fn the_confidence_threshold_is_read_from_knowledge() {
    let mut kb = Context::new();
    for file in candor_prefs::DOMAIN_FILES {
        let text = std::fs::read_to_string(format!("{DOMAIN}/{file}")).unwrap();
        let text = text.replace(
            "(analogyConfidenceThreshold 0.6)",
            "(analogyConfidenceThreshold 0.9)",
        );
        kb.load_str(&text, file).unwrap();
    }
    let domain = Arc::new(kb);
    let mut reasoner = reasoner(&domain);
    assert_eq!(reasoner.knowledge().confidence_threshold, 0.9);
    // Another person's case: 0.8 confident, now below the threshold.
    reasoner.learn(&levodopa_correction("bob")).unwrap();
    let situation = Situation::from_context(&week(&domain, WEEK2)).unwrap();
    let h = &reasoner.infer("ann", &situation, WEEK1 + WEEK).unwrap()[0];
    assert!(!h.used, "{h:?}");
    assert_eq!(
        h.question.as_ref().map(|q| q.text.as_str()),
        Some("So you prefer to take Ropinirole immediately before activity?")
    );
}

#[test]
fn a_heard_correction_becomes_an_episode_measured_from_the_activity() {
    let domain = domain();
    let knowledge = PrefsKnowledge::from_context(domain.clone()).unwrap();
    let week1 = week(
        &domain,
        r#"(isa Levodopa Medication) (takenBeforeActivity Levodopa)
           (isa appt PhysicalTherapy) (onDay appt Wednesday) (atTime appt "1pm")"#,
    );
    let situation = Situation::from_context(&week1).unwrap();
    let correction =
        term("(correction (pillAt Levodopa Wednesday morning) (pillAt Levodopa Wednesday noon))");
    let episode = Episode::from_correction(
        &knowledge,
        &situation,
        &correction,
        ("ann-week1-correction", "ann", WEEK1),
    )
    .unwrap()
    .unwrap();
    assert_eq!(episode, levodopa_correction("ann"));
    let monday =
        term("(correction (pillAt Levodopa Monday morning) (pillAt Levodopa Monday noon))");
    assert_eq!(
        Episode::from_correction(&knowledge, &situation, &monday, ("x", "ann", WEEK1)).unwrap(),
        None
    );
    // A medication taken at a time of day, not before activity: its
    // correction says nothing of a distance (the study found an
    // Atorvastatin-at-noon correction committed as a distance preference).
    let with_statin = week(
        &domain,
        r#"(isa Levodopa Medication) (takenBeforeActivity Levodopa)
           (isa Atorvastatin Medication) (takenAt Atorvastatin evening)
           (isa appt PhysicalTherapy) (onDay appt Wednesday) (atTime appt "1pm")"#,
    );
    let statin = term(
        "(correction (pillAt Atorvastatin Wednesday evening) (pillAt Atorvastatin Wednesday noon))",
    );
    assert_eq!(
        Episode::from_correction(
            &knowledge,
            &Situation::from_context(&with_statin).unwrap(),
            &statin,
            ("x", "ann", WEEK1)
        )
        .unwrap(),
        None
    );
    assert!(Episode::from_correction(
        &knowledge,
        &situation,
        &term("(correction a)"),
        ("x", "ann", 0.0)
    )
    .is_err());
}

const WEEK1_NO_PREFERENCE: &str = r#"
    (isa user Patient)
    (isa Levodopa Medication) (takenBeforeActivity Levodopa) (maxPerDay Levodopa 3)
    (isa VitaminD Vitamin) (takenAt VitaminD morning)
    (isa appt PhysicalTherapy) (onDay appt Wednesday) (atTime appt "1pm")
    (isa class DanceClass) (onDay class Friday) (atTime class "8pm")
"#;

#[test]
fn a_stated_preference_is_inferred_for_a_new_medication_and_activity() {
    let domain = domain();
    let mut reasoner = reasoner(&domain);
    let week1 = Situation::from_context(&week(&domain, WEEK1_NO_PREFERENCE)).unwrap();
    let stated = term("(prefers user (medicationBeforeActivityBy Levodopa 0))");
    let episode = Episode::from_statement(&week1, &stated, ("ann-week1-statement", "ann", WEEK1))
        .unwrap()
        .expect("a stated distance before activity is a case");
    assert_eq!(episode.kind, EpisodeKind::Statement);
    assert_eq!(episode.activity.name.as_str(), "appt");
    assert_eq!(episode.slots_before, 0);
    assert_eq!(
        episode.generic_label().to_string(),
        "(prefers user (medicationBeforeActivityBy pill1 0))"
    );
    assert_eq!(Episode::parse_krf(&episode.to_krf(), "t").unwrap(), episode);
    reasoner.learn(&episode).unwrap();
    // A statement is a case, not a commitment: the session commits it as stated.
    assert!(reasoner.preferences("ann").unwrap().is_empty());

    let week2 = Situation::from_context(&week(&domain, WEEK2)).unwrap();
    let wanted = infers_ropinirole_right_before(&mut reasoner, &week2, "ann-week1-statement");
    let why = reasoner.explain("ann", &wanted, WEEK1 + WEEK).unwrap();
    assert_eq!(
        why.text,
        "Last week you told me how you take Levodopa around your physical therapy, \
         so I thought you prefer to take Ropinirole immediately before activity."
    );
}

#[test]
fn a_preference_that_is_not_a_distance_before_activity_makes_no_case() {
    let domain = domain();
    let week1 = Situation::from_context(&week(&domain, WEEK1_NO_PREFERENCE)).unwrap();
    let meta = ("x", "ann", WEEK1);
    for text in [
        "(prefers user (sortOrder byDay))",
        "(prefers user (takenAt VitaminD noon))",
        // Not a medication of this week.
        "(prefers user (medicationBeforeActivityBy Ropinirole 0))",
    ] {
        assert_eq!(
            Episode::from_statement(&week1, &term(text), meta).unwrap(),
            None,
            "{text}"
        );
    }
    // A week without an activity has nothing to measure the distance from.
    let quiet = Situation::from_context(&week(
        &domain,
        "(isa Levodopa Medication) (takenBeforeActivity Levodopa)",
    ))
    .unwrap();
    let stated = term("(prefers user (medicationBeforeActivityBy Levodopa 0))");
    assert_eq!(
        Episode::from_statement(&quiet, &stated, meta).unwrap(),
        None
    );
    let err = Episode::from_statement(&week1, &term("(takenAt Levodopa noon)"), meta).unwrap_err();
    assert!(err.to_string().contains("prefers"), "{err}");
}

/// Ropinirole right before activity, inferred for ann's week 2 from `case`
/// confidently enough to be used.
fn infers_ropinirole_right_before(
    reasoner: &mut Reasoner<MemoryStore>,
    week2: &Situation,
    case: &str,
) -> Term {
    let hypotheses = reasoner.infer("ann", week2, WEEK1 + WEEK).unwrap();
    let wanted = term("(prefers user (medicationBeforeActivityBy Ropinirole 0))");
    let h = hypotheses
        .iter()
        .find(|h| h.preference == wanted)
        .unwrap_or_else(|| panic!("not inferred: {hypotheses:?}"));
    assert!(h.used, "{h:?}");
    assert_eq!(h.case.as_deref(), Some(case));
    wanted
}
