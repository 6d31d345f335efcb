//! The `candor analogy` commands, run as a user runs them.

mod common;

use common::candor;

const CT5_BASE: &str = "crates/analogy/tests/data/sme/dgroup/ct5base.dgr";
const CT5_TARGET: &str = "crates/analogy/tests/data/sme/dgroup/ct5target.dgr";
const VOCAB: &str = "crates/analogy/tests/data/sme/vocab/sys2lang.vcb";

#[test]
fn map_explains_the_kernels_and_the_merge() {
    let (ok, out, err) = candor(
        &[
            "analogy",
            "map",
            CT5_BASE,
            CT5_TARGET,
            "--vocab",
            VOCAB,
            "--explain-merge",
        ],
        "",
    );
    assert!(ok, "{err}");
    for expected in [
        // The commutative `and` is a kernel whose argument pairings are still open…
        "kernel 0: (and henry bill sally) <-> (and seth bob henrietta) (score 0.000500, 2 hypotheses, open commutative choices)",
        "kernel 1: (authority henry) <-> (authority henrietta)",
        // …each kernel joins the group of its base root…
        "group (and henry bill sally): 1 kernel(s)",
        "group (authority henry): 1 kernel(s)",
        // …and the final merge settles the pairings: all nine hypotheses.
        "  solution: score 0.021500, 9 hypotheses, kernels [0, 1, 2]",
        "mapping: merge-time score 0.021500, rescored 0.021500, 9 hypotheses",
        "t5base -> t5target: 15 match hypotheses, 3 kernels, 1 mapping(s)",
        "  sally <-> seth",
    ] {
        assert!(out.contains(expected), "missing {expected:?} in:\n{out}");
    }
    let (ok, plain, err) = candor(
        &["analogy", "map", CT5_BASE, CT5_TARGET, "--vocab", VOCAB],
        "",
    );
    assert!(ok, "{err}");
    assert!(!plain.contains("kernel 0:"), "{plain}");
    assert!(plain.contains("  sally <-> seth"), "{plain}");
}

#[test]
fn generalize_never_states_a_fact_no_case_holds() {
    let dir = std::env::temp_dir().join(format!("candor-analogy-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (c1, c2) = (dir.join("c1.krf"), dir.join("c2.krf"));
    std::fs::write(&c1, "(dose ann 3)\n(likes ann tea)\n(takes ann pill)\n").unwrap();
    std::fs::write(&c2, "(dose bob 4)\n(likes bob tea)\n(takes bob pill)\n").unwrap();
    let (ok, out, err) = candor(
        &[
            "analogy",
            "generalize",
            c1.to_str().unwrap(),
            c2.to_str().unwrap(),
            "--threshold",
            "0.1",
        ],
        "",
    );
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(ok, "{err}");
    // 3 and 4 are different numbers, so they do not correspond: each dose
    // holds in one case of two, and no dose of 3 is claimed for both.
    assert!(out.contains("formed pool-gen-1 with c1"), "{out}");
    assert!(out.contains("0.500 (dose ann 3)"), "{out}");
    assert!(out.contains("0.500 (dose ann 4)"), "{out}");
    assert!(out.contains("1.000 (likes ann tea)"), "{out}");
}
