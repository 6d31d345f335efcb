//! SME v4's own regression results (tests/data/sme/expected.json, BSD licence
//! beside it) and the README's current-default and normalized scores.

mod common;

use std::path::PathBuf;

use candor_analogy::{match_cases, read_dgr, Case, Match, SmeParams, Vocabulary};
use serde_json::Value;

fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/sme")
        .join(path)
}

fn vocabulary() -> Vocabulary {
    Vocabulary::read_vcb(&data("vocab/sys2lang.vcb")).unwrap()
}

fn case(name: &str, v: &Vocabulary) -> Case {
    read_dgr(&data(&format!("dgroup/{name}.dgr")), v).unwrap()
}

fn run(base: &str, target: &str, params: &SmeParams) -> Match {
    let v = vocabulary();
    match_cases(&case(base, &v), &case(target, &v), params)
}

#[test]
fn reproduces_sme_v4_regression_results() {
    let expected: Value =
        serde_json::from_str(&std::fs::read_to_string(data("expected.json")).unwrap()).unwrap();
    let mut failures = Vec::new();
    for test in expected.as_array().unwrap() {
        let name = test["name"].as_str().unwrap();
        let m = run(
            test["base"].as_str().unwrap(),
            test["target"].as_str().unwrap(),
            &SmeParams::sme3b(),
        );
        let actual = m.to_json();
        for key in ["mh-count", "mapping-count", "kernel-count"] {
            if test[key] != actual[key] {
                failures.push(format!(
                    "{name}: {key}: expected {} got {}",
                    test[key], actual[key]
                ));
            }
        }
        let empty = Vec::new();
        for found in common::mappings_disagree(
            test["mappings"].as_array().unwrap_or(&empty),
            actual["mappings"].as_array().unwrap_or(&empty),
            &["mh-count", "root-mh-count"],
            &["score"],
        ) {
            failures.push(format!("{name}: {found}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn reproduces_current_default_best_scores() {
    let params = SmeParams::default();
    for (base, target, score) in [
        ("swater", "sheat", 0.0926),
        ("solar", "ruther", 0.0985),
        ("waterf", "heatf", 6.4912),
    ] {
        let m = run(base, target, &params);
        let best = m.best().unwrap().score;
        assert!(
            (best - score).abs() <= 5e-5,
            "{base}/{target}: expected {score} got {best}"
        );
    }
}

#[test]
fn reproduces_normalized_scores() {
    let params = SmeParams::default();
    for (base, target, normalized) in [
        ("swater", "sheat", 0.1829),
        ("solar", "ruther", 0.0258),
        ("base-5", "ta-5", 0.8978),
        ("base-17", "ta-17", 0.5575),
    ] {
        let m = run(base, target, &params);
        let n = m.similarity();
        assert!(
            (n - normalized).abs() <= 5e-5,
            "{base}/{target}: expected {normalized} got {n} (score {}, self {} + {})",
            m.best().unwrap().score,
            m.base_self_score,
            m.target_self_score
        );
    }
}
