//! `candor kb query|why|derive` always stop: with small limits, each of the
//! runaway examples of issue 18 ends with the limit's message and a failure
//! exit, and a true right-recursive goal over a long chain is proved.

mod common;

use common::candor;

const NAT: &str = "crates/cli/tests/data/nat.krf";
const NUM: &str = "crates/cli/tests/data/num.krf";
const CHAIN: &str = "crates/cli/tests/data/right-chain.krf";

/// Runs candor, expecting it to fail; its stderr.
fn fails(args: &[&str]) -> String {
    let (ok, out, err) = candor(args, "");
    assert!(!ok, "expected a failure\n{out}\n{err}");
    err
}

#[test]
fn query_of_every_natural_number_stops_at_the_fact_limit() {
    let err = fails(&[
        "kb",
        "query",
        NAT,
        "--query",
        "(nat ?x)",
        "--fact-limit",
        "50",
    ]);
    assert!(
        err.contains("query (nat ?x) stopped: 50 derived facts (limit); the rule growing fastest is nat at crates/cli/tests/data/nat.krf:3"),
        "{err}"
    );
}

#[test]
fn query_stops_at_the_time_limit() {
    let err = fails(&[
        "kb",
        "query",
        NAT,
        "--query",
        "(nat ?x)",
        "--time-limit",
        "0.5",
    ]);
    assert!(err.contains("stopped: 0.5 s (time limit)"), "{err}");
}

#[test]
fn derive_of_natural_numbers_stops_at_the_step_limit() {
    let err = fails(&["kb", "derive", NAT, "--step-limit", "5000"]);
    assert!(
        err.contains("derive stopped: 5000 steps (limit); the rule growing fastest is nat at"),
        "{err}"
    );
}

#[test]
fn derive_of_counting_numbers_stops_at_the_fact_limit() {
    let err = fails(&["kb", "derive", NUM, "--fact-limit", "1000", "--summary"]);
    assert!(
        err.contains("derive stopped: 1000 derived facts (limit); the rule growing fastest is num at crates/cli/tests/data/num.krf:3"),
        "{err}"
    );
}

#[test]
fn why_stops_at_the_memory_limit() {
    // One megabyte is less than the process needs to start: the first reading stops it.
    if !cfg!(target_os = "linux") {
        return;
    }
    let err = fails(&["kb", "why", NUM, "--fact", "(num 5)", "--memory-limit", "1"]);
    assert!(
        err.contains("derive stopped: 1 MB of memory (limit)"),
        "{err}"
    );
}

#[test]
fn a_bad_time_limit_is_a_clear_error() {
    let err = fails(&["kb", "derive", NUM, "--time-limit=-1"]);
    assert!(
        err.contains("--time-limit -1: give a number of seconds"),
        "{err}"
    );
}

#[test]
fn a_right_recursive_path_over_401_edges_is_proved() {
    let (ok, out, err) = candor(&["kb", "query", CHAIN, "--query", "(path n0 n401)"], "");
    assert!(ok, "{err}");
    assert!(out.starts_with("answer 1: yes"), "{out}");
    let (ok, out, err) = candor(
        &[
            "kb",
            "why",
            CHAIN,
            "--fact",
            "(path n0 n401)",
            "--step-limit",
            "100000000",
        ],
        "",
    );
    assert!(ok, "{err}");
    assert!(out.starts_with("(path n0 n401)"), "{out}");
}
