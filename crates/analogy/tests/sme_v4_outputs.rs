//! SME v4's own outputs (tests/data/sme/oracle/, BSD licence beside it): for
//! every pair and both parameter sets, Candor's SME must report the same
//! match hypothesis, kernel and mapping counts, every mapping's score and
//! normalized score within 1e-4 relative, and the same entity pairs, root
//! pairs and candidate inferences (tied mappings in either order).

mod common;

use std::path::{Path, PathBuf};

use candor_analogy::{match_cases, read_dgr, Case, SmeParams, Vocabulary};
use serde_json::Value;

fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/sme")
        .join(path)
}

/// The vocabulary SME v4 read each pair with (see the data's README).
fn vocabulary_for(base: &str) -> PathBuf {
    if base.starts_with("rand") {
        data("random/vocab/randvocab.vcb")
    } else if base == "magi-sim" {
        data("vocab/sys2plus.vcb")
    } else if base == "light6" {
        data("vocab/kepler.vcb")
    } else {
        data("vocab/sys2lang.vcb")
    }
}

fn case(name: &str, v: &Vocabulary) -> Case {
    let plain = data(&format!("dgroup/{name}.dgr"));
    let path = if plain.exists() {
        plain
    } else {
        data(&format!("random/dgroup/{name}.dgr"))
    };
    read_dgr(&path, v).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// How one oracle run differs from Candor's match, or nothing when it agrees.
fn disagreements(file: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(file).unwrap();
    let expected: Value = serde_json::from_str(&text).unwrap();
    let base = expected["base"].as_str().unwrap();
    let target = expected["target"].as_str().unwrap();
    let params = SmeParams::named(expected["params"].as_str().unwrap()).unwrap();
    let v = Vocabulary::read_vcb(&vocabulary_for(base)).unwrap();
    let actual = match_cases(&case(base, &v), &case(target, &v), &params).to_json();
    let mut out = Vec::new();
    for key in ["mh-count", "kernel-count", "mapping-count"] {
        if expected[key] != actual[key] {
            out.push(format!(
                "{key}: expected {} got {}",
                expected[key], actual[key]
            ));
        }
    }
    for key in ["base-self-score", "target-self-score"] {
        let (e, a) = (common::number(&expected, key), common::number(&actual, key));
        if !common::close(a, e) {
            out.push(format!("{key}: expected {e} got {a}"));
        }
    }
    let empty = Vec::new();
    out.extend(common::mappings_disagree(
        expected["mappings"].as_array().unwrap_or(&empty),
        actual["mappings"].as_array().unwrap_or(&empty),
        &[],
        &["score", "normalized-score"],
    ));
    out
}

#[test]
fn reproduces_every_sme_v4_output() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(data("oracle"))
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    assert_eq!(
        files.len(),
        22,
        "the oracle holds 11 pairs × 2 parameter sets"
    );
    let mut failures = Vec::new();
    for file in &files {
        let found = disagreements(file);
        if !found.is_empty() {
            let name = file.file_stem().unwrap().to_string_lossy();
            failures.push(format!("{name}:\n  {}", found.join("\n  ")));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} SME v4 runs reproduced; disagreements:\n{}",
        files.len() - failures.len(),
        files.len(),
        failures.join("\n")
    );
}
