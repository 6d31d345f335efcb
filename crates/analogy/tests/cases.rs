//! Reading cases from real files, and what bad input does.

use std::path::PathBuf;

use candor_analogy::{match_cases, read_dgr, AnalogyError, Case, SmeParams, Vocabulary};

fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(path)
}

fn vocabulary() -> Vocabulary {
    Vocabulary::read_vcb(&data("sme/vocab/sys2lang.vcb")).unwrap()
}

#[test]
fn krf_cases_match_like_their_description_groups() {
    let v = vocabulary();
    let solar = Case::read_krf(&data("cases/solar.krf"), &v).unwrap();
    let atom = Case::read_krf(&data("cases/atom.krf"), &v).unwrap();
    let m = match_cases(&solar, &atom, &SmeParams::sme3b());
    let best = m.best().unwrap();
    let pairs: Vec<String> = best
        .entity_pairs
        .iter()
        .map(|(b, t)| format!("{b}={t}"))
        .collect();
    assert_eq!(pairs.len(), 2);
    assert!(
        pairs.contains(&"sun=nucleus".to_owned()) && pairs.contains(&"planet=electron".to_owned())
    );
    let inferred: Vec<String> = best
        .candidate_inferences
        .iter()
        .map(|t| t.to_string())
        .collect();
    assert!(inferred.contains(
        &"(cause (gravity (mass nucleus) (mass electron)) (attracts nucleus electron))".to_owned()
    ));
    // Inferences run the other way too: the atom's charges explain the attraction.
    let back: Vec<String> = best
        .reverse_inferences
        .iter()
        .map(|t| t.to_string())
        .collect();
    assert!(
        back.contains(
            &"(cause (opposite-sign (charge sun) (charge planet)) (attracts sun planet))"
                .to_owned()
        ),
        "{back:?}"
    );
    // The same structure scores the same as the .dgr version's best mapping.
    let dgr = match_cases(
        &read_dgr(&data("sme/dgroup/solar.dgr"), &v).unwrap(),
        &read_dgr(&data("sme/dgroup/ruther.dgr"), &v).unwrap(),
        &SmeParams::sme3b(),
    );
    assert!((dgr.best().unwrap().score - best.score).abs() < 1e-9);
}

#[test]
fn unknown_predicates_take_the_default_with_a_warning() {
    let atom = Case::read_krf(&data("cases/atom.krf"), &vocabulary()).unwrap();
    assert_eq!(atom.warnings().len(), 1, "{:?}", atom.warnings());
    assert!(
        atom.warnings()[0].contains("atom.krf:6:1"),
        "{}",
        atom.warnings()[0]
    );
    assert!(
        atom.warnings()[0].contains("orbits"),
        "{}",
        atom.warnings()[0]
    );
}

#[test]
fn cyclic_expression_names_are_an_error() {
    let err = read_dgr(&data("bad/cycle.dgr"), &vocabulary()).unwrap_err();
    assert!(matches!(err, AnalogyError::CyclicNames { .. }), "{err}");
    let text = err.to_string();
    assert!(text.contains("cycle.dgr:5:17:"), "{text}");
    assert!(
        text.contains("reason -> effect -> reason") || text.contains("effect -> reason -> effect"),
        "{text}"
    );
}

#[test]
fn arity_mismatches_are_an_error() {
    let err = read_dgr(&data("bad/arity.dgr"), &vocabulary()).unwrap_err();
    assert_eq!(
        err.to_string().rsplit("bad/").next().unwrap(),
        "arity.dgr:5:17: greater takes 2 argument(s) but (greater (pressure a)) gives 1"
    );
}

#[test]
fn missing_files_are_an_error_naming_the_file() {
    let err = read_dgr(&data("nowhere.dgr"), &vocabulary()).unwrap_err();
    assert!(err.to_string().starts_with("cannot read ") && err.to_string().contains("nowhere.dgr"));
}
