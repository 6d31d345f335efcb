//! "Why?" after a hint to take a pill out says why that pill comes out, by
//! the knowledge's removal rules; a removal they do not explain (the paper's
//! misplaced Levodopa) is still answered by where the medication goes.

mod common;

use candor_explain::PlanContext;
use common::*;

/// The answer to the bare "Why?" (read as `query`) when the plan's next
/// step is `step`, over a case of scenarios/why/.
fn why_after(case_file: &str, step: &str, query: &str) -> String {
    let plan = PlanContext::new()
        .with_plan(term(&format!("(planFor whyCase () ({step}))")))
        .unwrap();
    explainer()
        .answer(&case(case_file), &term(query), false, &plan)
        .unwrap()
        .text
}

#[test]
fn an_extra_pill_is_one_dose_too_many_in_its_compartment() {
    assert_eq!(
        why_after(
            "scenarios/why/extra-pill.krf",
            "(removeExtraPill Lisinopril 0 0)",
            "(onDate Lisinopril Sunday)"
        ),
        "Lisinopril is prescribed 1 a day, and Lisinopril is taken in the morning, so one of the 2 in the morning on Sunday is extra."
    );
}

#[test]
fn a_pill_beyond_the_days_doses_is_one_too_many() {
    assert_eq!(
        why_after(
            "scenarios/why/doses-per-day.krf",
            "(removePill Metformin 0 1)",
            "(onDate Metformin Sunday)"
        ),
        "Metformin is prescribed 2 a day, so Sunday already has its doses and the one in the afternoon is one too many."
    );
}

#[test]
fn a_dose_the_preference_moved_is_said_to_move() {
    assert_eq!(
        why_after(
            "scenarios/why/displaced-dose.krf",
            "(removePill Metformin 0 2)",
            "(onDate Metformin Sunday)"
        ),
        "Metformin is taken in the evening, and Metformin may also be taken at bedtime. Since you prefer to take it at bedtime, you should take that dose at bedtime instead."
    );
}

#[test]
fn a_removal_about_another_day_or_an_addition_changes_nothing() {
    // The step is about Sunday; the question is about Monday.
    let other_day = why_after(
        "scenarios/why/doses-per-day.krf",
        "(removePill Metformin 0 1)",
        "(onDate Metformin Monday)",
    );
    assert!(!other_day.contains("one too many"), "{other_day}");
    let addition = why_after(
        "scenarios/why/time-of-day.krf",
        "(addPill Lisinopril 0 0)",
        "(onDate Lisinopril Sunday)",
    );
    assert_eq!(
        addition,
        "Lisinopril is taken in the morning, so you should take it in the morning."
    );
}

#[test]
fn the_papers_misplaced_levodopa_is_answered_by_where_it_goes() {
    let text = explainer()
        .answer(
            &state8(),
            &term("(onDate Levodopa Wednesday)"),
            false,
            &paper_plan(),
        )
        .unwrap()
        .text;
    assert_eq!(
        text,
        "Levodopa needs to be taken before any physical activity, and you have a physical therapy appointment at 1pm on Wednesday. Since you prefer to take it a few hours before activity, you should take it in the morning."
    );
}
