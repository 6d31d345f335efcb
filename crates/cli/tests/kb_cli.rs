//! The `candor kb` and `candor demo` commands, run as a user runs them.

mod common;

use common::candor;

#[test]
fn demo_replays_the_paper() {
    let (ok, out, err) = candor(&["demo"], "");
    assert!(ok, "{err}");
    for expected in [
        // The proof of concept's plan and alternative plan, exactly as the paper prints them.
        "(planFor state8 ((preference beforeActivity 1)) ((removePill Levodopa 3 1) (addPill Levodopa 3 0) (addPill Levodopa 5 2)))",
        "(alternativePlanFor state8 ((preference beforeActivity 0)) ((addPill Levodopa 5 3)))",
        // The hints of the introduction and of the proof of concept.
        "Robot: Try placing a Levodopa pill in the morning on Wednesday.",
        "Robot: Try removing a Levodopa from Wednesday.",
        // The explanations, for both preferences.
        "Since you prefer to take it a few hours before activity, you should take it in the morning.",
        "Since you prefer to take it immediately before activity, you should take it in the afternoon.",
        // The trace, with its sources.
        "[(IsA Levodopa pill), 'Given']",
        "[(IsA Wednesday weekday), 'ConceptNet']",
        "[(prefers user (before pill activity)), 'Given preference']",
        "[(IsA appt activity), 'Given knowledge']",
        "[(atTime appt \"1pm\"), 'calendar']",
        "[(onDay appt Wednesday), 'calendar']",
        "[(atTime appt afternoon), 'Rule fired']",
        // "Why not at noon?", answered from the alternative plan, with the
        // stated preference that rules noon out as its trace.
        "Robot: That would be right if you preferred to take it immediately before activity",
        "[(prefers user (medicationBeforeActivityBy Levodopa 1)), 'Given preference']",
    ] {
        assert!(out.contains(expected), "missing {expected}\n{out}");
    }
}

#[test]
fn query_prints_json() {
    let (ok, out, err) = candor(
        &[
            "kb",
            "query",
            "knowledge/pill-sorting",
            "scenarios/paper/state8.krf",
            "--query",
            "(beforeActivity Levodopa Wednesday ?slot appt)",
            "--json",
        ],
        "",
    );
    assert!(ok, "{err}");
    let value: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(value["answers"][0]["bindings"]["slot"], "morning");
    let trace = value["answers"][0]["trace"].as_array().unwrap();
    assert!(trace
        .iter()
        .any(|line| line[0] == "(atTime appt \"1pm\")" && line[1] == "calendar"));
}

#[test]
fn derive_and_why_explain_derived_facts() {
    let dir = std::env::temp_dir().join(format!("candor-kb-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("graph.krf");
    std::fs::write(
        &file,
        "(edge a b) (edge b c)\n(<- (path ?x ?y) (edge ?x ?y))\n(<- (path ?x ?z) (path ?x ?y) (edge ?y ?z))\n",
    )
    .unwrap();
    let file = file.to_str().unwrap();
    let (ok, out, err) = candor(&["kb", "derive", file], "");
    assert!(ok, "{err}");
    assert!(out.contains("(path a c)"), "{out}");
    assert!(out.contains("3 facts derived"), "{out}");
    let (ok, out, _) = candor(&["kb", "why", file, "--fact", "(path a c)"], "");
    assert!(ok);
    assert!(out.contains("(edge b c)  [Given]"), "{out}");
    let (ok, out, _) = candor(&["kb", "why", file, "--fact", "(path c a)", "--json"], "");
    assert!(ok);
    let value: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(value["holds"], false);
}

#[test]
fn a_malformed_file_is_one_clear_error() {
    let dir = std::env::temp_dir().join(format!("candor-kb-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.krf");
    std::fs::write(&file, "(isa a b)\n(isa c\n").unwrap();
    let (ok, out, err) = candor(
        &[
            "kb",
            "query",
            file.to_str().unwrap(),
            "--query",
            "(isa ?x ?y)",
        ],
        "",
    );
    assert!(!ok);
    assert!(out.is_empty());
    assert!(
        err.contains("bad.krf:2:1: this list is never closed"),
        "{err}"
    );
    assert!(err.contains("| (isa c"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}
