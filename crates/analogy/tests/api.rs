//! The library API as the Preference Reasoner uses it: cases from kb terms,
//! matching, retrieval, generalization, and inferences as terms.

use candor_analogy::{
    match_cases, Assimilation, Case, Library, MacFacParams, Pool, SageParams, SmeParams,
    Vocabulary, SKOLEM,
};
use candor_kb::{read_terms, Term};

fn facts(text: &str) -> Vec<Term> {
    read_terms(text, "<test>")
        .unwrap()
        .into_iter()
        .map(|s| s.term)
        .collect()
}

fn case(name: &str, text: &str) -> Case {
    Case::from_facts(name, &facts(text), &Vocabulary::default()).unwrap()
}

const REMEMBERED: &str = "(isa user Patient) (isa Levodopa Medication) (takenBeforeActivity Levodopa)
    (isa walk PhysicalActivity) (onDay walk Monday)
    (prefers user (medicationBeforeActivityBy Levodopa 1))
    (because (takenBeforeActivity Levodopa) (prefers user (medicationBeforeActivityBy Levodopa 1)))";

const NOW: &str = "(isa user Patient) (isa Sinemet Medication) (takenBeforeActivity Sinemet)
    (isa appt PhysicalActivity) (onDay appt Wednesday)";

#[test]
fn inferences_come_back_as_terms_with_skolems_for_the_unmatched() {
    let m = match_cases(
        &case("then", REMEMBERED),
        &case("now", NOW),
        &SmeParams::default(),
    );
    let best = m.best().unwrap();
    assert!(best
        .entity_pairs
        .contains(&(Term::sym("Levodopa"), Term::sym("Sinemet"))));
    // SME's candidate inferences start from the base's top-level expressions …
    let inferred: Vec<String> = best
        .candidate_inferences
        .iter()
        .map(Term::to_string)
        .collect();
    assert_eq!(inferred.len(), 1, "{inferred:?}");
    // … while every stated base fact carried over is in the fact inferences.
    let stated: Vec<String> = best.fact_inferences.iter().map(Term::to_string).collect();
    assert!(
        stated.contains(&"(prefers user (medicationBeforeActivityBy Sinemet 1))".to_owned()),
        "{stated:?}"
    );
    assert!(inferred.contains(
        &"(because (takenBeforeActivity Sinemet) (prefers user (medicationBeforeActivityBy Sinemet 1)))".to_owned()
    ));
    // Monday has no counterpart, so an inference about it would name a skolem.
    let skolem = Term::app(SKOLEM, [Term::sym("Monday")]);
    assert!(best
        .candidate_inferences
        .iter()
        .all(|t| !t.to_string().contains(&skolem.to_string())));
    assert_eq!(
        best.target_of(
            &case("then", REMEMBERED),
            &case("now", NOW),
            &Term::sym("walk")
        ),
        Some(Term::sym("appt"))
    );
}

#[test]
fn cases_come_from_knowledge_base_contexts() {
    let mut kb = candor_kb::Context::new();
    kb.load_str(NOW, "<now>").unwrap();
    let now = Case::from_context("now", &kb, &Vocabulary::default()).unwrap();
    assert_eq!(now.fact_count(), 5);
    let m = match_cases(&case("then", REMEMBERED), &now, &SmeParams::default());
    let direct = match_cases(
        &case("then", REMEMBERED),
        &case("now", NOW),
        &SmeParams::default(),
    );
    assert!(m.similarity() > 0.0);
    assert!((m.similarity() - direct.similarity()).abs() < 1e-12);
}

#[test]
fn retrieval_finds_the_analogous_case_among_unrelated_ones() {
    let mut library = Library::new(&[]);
    library.add(case(
        "shopping",
        "(buys user milk) (isa milk Food) (at user store)",
    ));
    let wanted = library.add(case("then", REMEMBERED));
    library.add(case("weather", "(isa Monday Day) (rainy Monday)"));
    let found = library.retrieve(&case("now", NOW), &MacFacParams::default());
    assert_eq!(found.remindings[0].case, wanted);
    assert!(!found.remindings[0]
        .comparison
        .best()
        .unwrap()
        .candidate_inferences
        .is_empty());
}

#[test]
fn pools_generalize_cases_added_as_terms() {
    let mut pool = Pool::new("prefs", SageParams::default(), Vocabulary::default());
    pool.add(case("then", &format!("{REMEMBERED} (isa walk Outdoors)")))
        .unwrap();
    let formed = pool
        .add(case(
            "again",
            "(isa user Patient) (isa Rytary Medication) (takenBeforeActivity Rytary)
             (isa swim PhysicalActivity) (onDay swim Friday)
             (prefers user (medicationBeforeActivityBy Rytary 1))
             (because (takenBeforeActivity Rytary) (prefers user (medicationBeforeActivityBy Rytary 1)))",
        ))
        .unwrap();
    assert!(matches!(formed, Assimilation::Formed { .. }), "{formed:?}");
    let g = &pool.generalizations()[0];
    let summary: Vec<String> = g.summary(1.0).iter().map(|(t, _)| t.to_string()).collect();
    assert!(
        summary.contains(&"(prefers user (medicationBeforeActivityBy Levodopa 1))".to_owned()),
        "{summary:?}"
    );
    let probability = |fact: &str| {
        g.facts()
            .into_iter()
            .find(|(t, _)| t.to_string() == fact)
            .map(|(_, p)| p)
    };
    // Monday corresponds to Friday, so the day's fact holds in both cases.
    assert_eq!(probability("(onDay walk Monday)"), Some(1.0));
    // The swim's one `isa` fact corresponds to one of the walk's two: the
    // structures tie, and SME v4 takes whichever comes first in its order,
    // so one of the two holds in both cases and the other in one.
    let mut isa = [
        probability("(isa walk Outdoors)"),
        probability("(isa walk PhysicalActivity)"),
    ];
    isa.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(isa, [Some(0.5), Some(1.0)]);
}

#[test]
fn probabilities_weigh_match_hypotheses() {
    let v = Vocabulary::default();
    let mut generalization = Case::new("g");
    generalization
        .add_fact_with_probability(&facts("(p x)")[0], 1.0, &v)
        .unwrap();
    generalization
        .add_fact_with_probability(&facts("(q x)")[0], 0.5, &v)
        .unwrap();
    let target = case("t", "(p y) (q y)");
    let params = SmeParams::default();
    let score = match_cases(&generalization, &target, &params)
        .best()
        .unwrap()
        .score;
    // p scores 0.0005, q 0.0005 × (1 − |0.5 − 1|), and x↔y inherits 8 × both.
    let expected = 0.0005 + 0.00025 + 8.0 * (0.0005 + 0.00025);
    assert!((score - expected).abs() < 1e-12, "{score} vs {expected}");
}
