//! Comparing Candor's match JSON with SME v4's recorded results.

use std::collections::BTreeSet;

use serde_json::Value;

/// A list of strings or of pairs (`"base => target"`) as a set.
pub fn strings(value: &Value) -> BTreeSet<String> {
    let list: Vec<String> = value
        .as_array()
        .map(|a| a.as_slice())
        .unwrap_or_default()
        .iter()
        .map(|v| match v {
            Value::String(s) => s.clone(),
            Value::Array(pair) => format!(
                "{} => {}",
                pair[0].as_str().unwrap_or_default(),
                pair[1].as_str().unwrap_or_default()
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

/// Within 1e-4 relative of `expected`.
pub fn close(actual: f64, expected: f64) -> bool {
    (actual - expected).abs() <= 1e-4 * expected.abs().max(1e-12)
}

/// The number under `key`, NaN when there is none.
pub fn number(value: &Value, key: &str) -> f64 {
    value[key].as_f64().unwrap_or(f64::NAN)
}

/// Whether a mapping agrees with SME v4's: `exact` keys equal, `scores`
/// within 1e-4 relative, entity pairs, root pairs and inferences as sets.
pub fn mapping_agrees(
    expected: &Value,
    actual: &Value,
    exact: &[&str],
    scores: &[&str],
) -> Result<(), String> {
    for key in exact {
        if expected[key] != actual[key] {
            return Err(format!(
                "{key}: expected {} got {}",
                expected[key], actual[key]
            ));
        }
    }
    for key in scores {
        let (e, a) = (number(expected, key), number(actual, key));
        if !close(a, e) {
            return Err(format!("{key}: expected {e} got {a}"));
        }
    }
    for key in ["entity-pairs", "root-pairs", "candidate-inferences"] {
        let (e, a) = (strings(&expected[key]), strings(&actual[key]));
        if e != a {
            return Err(format!(
                "{key}:\n    missing {:?}\n    unexpected {:?}",
                e.difference(&a).collect::<Vec<_>>(),
                a.difference(&e).collect::<Vec<_>>()
            ));
        }
    }
    Ok(())
}

/// Every expected mapping agrees with some actual one at its place or tied
/// with it in score (where SME v4's mappings tie, either order is right).
pub fn mappings_disagree(
    expected: &[Value],
    actual: &[Value],
    exact: &[&str],
    scores: &[&str],
) -> Vec<String> {
    let mut out = Vec::new();
    for (i, e) in expected.iter().enumerate() {
        let results: Vec<Result<(), String>> = actual
            .iter()
            .enumerate()
            .filter(|(j, a)| *j == i || close(number(a, "score"), number(e, "score")))
            .map(|(_, a)| mapping_agrees(e, a, exact, scores))
            .collect();
        if !results.iter().any(Result::is_ok) {
            out.push(format!(
                "mapping {}: {}",
                i + 1,
                results
                    .into_iter()
                    .filter_map(Result::err)
                    .collect::<Vec<_>>()
                    .join(" | ")
            ));
        }
    }
    out
}
