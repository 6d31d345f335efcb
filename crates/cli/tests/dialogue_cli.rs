//! `candor understand` and `candor say`, run as a user runs them, on the
//! cases a new user found: an unknown medication, a calendar slot, the pill
//! just handled, and a question back.

mod common;

use common::candor;

#[test]
fn understand_names_an_unknown_medication_instead_of_the_focus() {
    let context = "crates/dialogue/tests/data/contexts/add.krf";
    let (ok, out, err) = candor(
        &[
            "understand",
            "I prefer to take aspirin at bedtime",
            "--context",
            context,
        ],
        "",
    );
    assert!(ok, "{err}");
    assert_eq!(
        out,
        "unknown\t(unknownMedication \"aspirin\")\nclarify\tI don't know a medication called aspirin.\n"
    );
}

#[test]
fn understand_puts_a_time_of_day_in_the_calendar_as_a_clock_time() {
    let (ok, out, err) = candor(
        &[
            "understand",
            "My dance class on Friday is in the morning",
            "--json",
        ],
        "",
    );
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(json["act"], "calendar");
    assert_eq!(
        json["facts"],
        serde_json::json!([
            "(isa danceClassFriday DanceClass)",
            "(onDay danceClassFriday Friday)",
            "(atTime danceClassFriday \"9am\")"
        ])
    );
}

#[test]
fn understand_reads_it_as_the_pill_just_handled() {
    let context = "crates/dialogue/tests/data/contexts/vitamin.krf";
    let (ok, out, err) = candor(
        &[
            "understand",
            "Why?",
            "--context",
            context,
            "--handled",
            "Levodopa Wednesday morning",
        ],
        "",
    );
    assert!(ok, "{err}");
    assert_eq!(out, "why\t(inSlot Levodopa Wednesday morning)\n");
    let (ok, _, err) = candor(
        &[
            "understand",
            "Why?",
            "--handled",
            "Aspirin Wednesday morning",
        ],
        "",
    );
    assert!(!ok);
    assert!(err.contains("no medication Aspirin"), "{err}");
}

#[test]
fn understand_asks_back_and_takes_the_answer() {
    let (ok, out, err) = candor(&["understand", "I take it just before my walk"], "");
    assert!(ok, "{err}");
    assert_eq!(
        out,
        "unknown\t(ambiguous statedPreference med (anyOf) (prefers user (medicationBeforeActivityBy ?med 0)))\n\
         clarify\tWhich medication do you mean?\n"
    );
    let context = "crates/dialogue/tests/data/contexts/asked.krf";
    let (ok, out, err) = candor(&["understand", "the second one", "--context", context], "");
    assert!(ok, "{err}");
    assert_eq!(
        out,
        "statedPreference\t(prefers user (takenAt Metformin bedtime))\n"
    );
}

#[test]
fn understand_lists_the_kinds_it_can_emit() {
    let (ok, out, err) = candor(&["understand", "--kinds"], "");
    assert!(ok, "{err}");
    for line in [
        "calendar\tcalendarEntry\tand isa onDay atTime",
        "statedPreference\tpreferSlot\tprefers takenAt",
        "unknown\t-\tambiguous anyOf",
        "unknown\t-\tunknownMedication",
    ] {
        assert!(out.lines().any(|l| l == line), "{line} not in\n{out}");
    }
}

#[test]
fn say_clarifies_a_question_back() {
    let (ok, out, err) = candor(
        &[
            "say",
            "(ambiguous statedPreference med (anyOf Levodopa Metformin) (prefers user (takenAt ?med bedtime)))",
        ],
        "",
    );
    assert!(ok, "{err}");
    assert_eq!(
        out,
        "Which medication do you mean: Levodopa or Metformin?\n"
    );
}
