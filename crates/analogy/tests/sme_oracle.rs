//! SME v4's own regression results (tests/data/sme/expected.json, BSD licence
//! beside it) and the README's current-default and normalized scores.

use std::collections::BTreeSet;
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

fn strings(value: &Value) -> BTreeSet<String> {
    let list: Vec<String> = value
        .as_array()
        .unwrap()
        .iter()
        .map(|v| match v {
            Value::String(s) => s.clone(),
            Value::Array(pair) => format!(
                "{} => {}",
                pair[0].as_str().unwrap(),
                pair[1].as_str().unwrap()
            ),
            other => other.to_string(),
        })
        .collect();
    // SME printed an empty list of inferences as the letters of "nil".
    if list.concat() == "nil" {
        return BTreeSet::new();
    }
    list.into_iter().collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-4 * b.abs().max(1e-12)
}

fn mapping_agrees(expected: &Value, actual: &Value) -> Result<(), String> {
    for key in ["mh-count", "root-mh-count"] {
        if expected[key] != actual[key] {
            return Err(format!(
                "{key}: expected {} got {}",
                expected[key], actual[key]
            ));
        }
    }
    let (e, a) = (
        expected["score"].as_f64().unwrap(),
        actual["score"].as_f64().unwrap(),
    );
    if !close(a, e) {
        return Err(format!("score: expected {e} got {a}"));
    }
    for key in ["entity-pairs", "root-pairs", "candidate-inferences"] {
        let (e, a) = (strings(&expected[key]), strings(&actual[key]));
        if e != a {
            return Err(format!(
                "{key}:\n  missing {:?}\n  unexpected {:?}",
                e.difference(&a).collect::<Vec<_>>(),
                a.difference(&e).collect::<Vec<_>>()
            ));
        }
    }
    Ok(())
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
        let expected_maps = test["mappings"].as_array().unwrap();
        let actual_maps = actual["mappings"].as_array().unwrap();
        for (i, e) in expected_maps.iter().enumerate() {
            // Where two mappings tie, either order is right.
            let candidates: Vec<&Value> = actual_maps
                .iter()
                .enumerate()
                .filter(|(j, a)| {
                    *j == i || close(a["score"].as_f64().unwrap(), e["score"].as_f64().unwrap())
                })
                .map(|(_, a)| a)
                .collect();
            let results: Vec<Result<(), String>> =
                candidates.iter().map(|a| mapping_agrees(e, a)).collect();
            if !results.iter().any(Result::is_ok) {
                failures.push(format!(
                    "{name}: mapping {}: {}",
                    i + 1,
                    results
                        .into_iter()
                        .filter_map(Result::err)
                        .collect::<Vec<_>>()
                        .join(" | ")
                ));
            }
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
