//! What the paper leaves to future work: ranked explanations, the intro
//! dialogue's preferences, contrastive answers, help, verdicts, missing
//! premises, unknown constants and queries with variables.

mod common;

use candor_explain::{HelpJustification, Outcome, PlanContext};
use candor_kb::Symbol;
use common::*;

fn best(outcome: &Outcome) -> &candor_explain::Explanation {
    match outcome {
        Outcome::Justified(explanations) => &explanations[0],
        other => panic!("not justified: {other:?}"),
    }
}

#[test]
fn preference_one_reads_a_few_hours_before_in_the_morning() {
    let answers = explainer()
        .explain(
            &state8(),
            &term("(onDate Levodopa Wednesday)"),
            &paper_plan(),
            1,
        )
        .unwrap();
    assert_eq!(
        answers[0].english,
        "Levodopa needs to be taken before any physical activity, and you have a physical therapy \
         appointment at 1pm on Wednesday. Since you prefer to take it a few hours before activity, \
         you should take it in the morning."
    );
    assert!(best(&answers[0].outcome).score.through_deciding_preference);
}

#[test]
fn why_after_try_placing_in_the_morning_joins_both_chains() {
    let answers = explainer()
        .explain(
            &state8(),
            &term("(inSlot Levodopa Wednesday morning)"),
            &paper_plan(),
            1,
        )
        .unwrap();
    let explanation = best(&answers[0].outcome);
    assert!(explanation
        .trace
        .contains("(atTime appt afternoon)", "Rule fired"));
    assert!(explanation
        .trace
        .contains("(atTime appt \"1pm\")", "calendar"));
    assert!(explanation
        .justification
        .contains(&term("(onDate Levodopa Wednesday)")));
    assert!(answers[0]
        .english
        .ends_with("you should take it in the morning."));
    let noon = explainer()
        .explain(
            &state8(),
            &term("(inSlot Levodopa Wednesday noon)"),
            &paper_plan(),
            1,
        )
        .unwrap();
    assert!(
        matches!(noon[0].outcome, Outcome::Unjustified(_)),
        "{noon:?}"
    );
}

#[test]
fn preference_zero_reads_immediately_before_in_the_afternoon() {
    let plan = PlanContext::new()
        .with_deciding(term(
            "(prefers user (medicationBeforeActivityBy Levodopa 0))",
        ))
        .unwrap();
    let answers = explainer()
        .explain(&state8(), &term("(onDate Levodopa Wednesday)"), &plan, 1)
        .unwrap();
    assert_eq!(
        answers[0].english,
        "Levodopa needs to be taken before any physical activity, and you have a physical therapy \
         appointment at 1pm on Wednesday. Since you prefer to take it immediately before activity, \
         you should take it in the afternoon."
    );
    let explanation = best(&answers[0].outcome);
    assert!(explanation.grounds.contains(&term(
        "(prefers user (medicationBeforeActivityBy Levodopa 0))"
    )));
    assert!(!explanation.grounds.contains(&term(
        "(prefers user (medicationBeforeActivityBy Levodopa 1))"
    )));
}

#[test]
fn two_activities_give_chains_ranked_by_length_then_sources() {
    let kb = case("crates/explain/tests/data/two-activities.krf");
    let answers = explainer()
        .explain(
            &kb,
            &term("(onDate Levodopa Wednesday)"),
            &PlanContext::new(),
            3,
        )
        .unwrap();
    let Outcome::Justified(explanations) = &answers[0].outcome else {
        panic!("{:?}", answers[0]);
    };
    // Two chains through one activity each, and a longer one that mixes them.
    assert_eq!(explanations.len(), 3, "{explanations:#?}");
    assert!(!explanations[0]
        .trace
        .contains("(atTime walk afternoon)", "Rule fired"));
    assert!(explanations[2].score.facts > explanations[1].score.facts);
    assert!(explanations[0].score.reliability > explanations[1].score.reliability);
    assert!(explanations[0]
        .trace
        .contains("(atTime appt afternoon)", "Rule fired"));
    assert!(explanations[1]
        .trace
        .contains("(atTime walk afternoon)", "Rule fired"));
    let top1 = explainer()
        .explain(
            &kb,
            &term("(onDate Levodopa Wednesday)"),
            &PlanContext::new(),
            1,
        )
        .unwrap();
    assert!(matches!(&top1[0].outcome, Outcome::Justified(e) if e.len() == 1));
}

#[test]
fn why_not_at_noon_names_both_preferences() {
    let answer = explainer()
        .explain_why_not(
            &state8(),
            &term("(inSlot Levodopa Wednesday noon)"),
            &paper_plan(),
        )
        .unwrap();
    assert!(!answer.right_now);
    assert_eq!(
        answer.right_under[0].preference,
        term("(prefers user (medicationBeforeActivityBy Levodopa 0))")
    );
    assert_eq!(
        answer.ruled_out_by,
        [term(
            "(prefers user (medicationBeforeActivityBy Levodopa 1))"
        )]
    );
    assert_eq!(
        answer.instead,
        Some(term("(inSlot Levodopa Wednesday morning)"))
    );
    assert_eq!(
        answer.english,
        "That would be right if you preferred to take it immediately before activity, but you \
         prefer to take it a few hours before activity. You should take it in the morning."
    );
}

#[test]
fn why_not_the_right_place_says_it_is_right() {
    let answer = explainer()
        .explain_why_not(
            &state8(),
            &term("(inSlot Levodopa Wednesday morning)"),
            &paper_plan(),
        )
        .unwrap();
    assert!(answer.right_now);
    assert!(
        answer.english.starts_with("It is right."),
        "{}",
        answer.english
    );
}

#[test]
fn why_not_with_no_reason_at_all_names_what_is_missing() {
    let answer = explainer()
        .explain_why_not(
            &state8(),
            &term("(inSlot Levodopa Monday noon)"),
            &paper_plan(),
        )
        .unwrap();
    assert!(answer.right_under.is_empty());
    assert!(answer.missing.is_some());
    assert!(
        answer
            .english
            .starts_with("Nothing I know makes that right"),
        "{}",
        answer.english
    );
}

#[test]
fn why_did_you_help_gives_the_need_and_its_cues() {
    let plan = paper_plan().with_help(HelpJustification {
        need: term("(needLevel user 4)"),
        cues: vec![
            term("(needCue user hesitated 2)"),
            term("(needCue user madeAnError 3)"),
        ],
        hint_level: Some(Symbol::new("directive")),
    });
    let answer = explainer().explain_help(&plan).unwrap();
    assert_eq!(
        answer.english,
        "I helped because you paused and a pill went where it does not belong, so I judged your \
         need for help at level 4 and gave a directive hint."
    );
    let seconds = paper_plan().with_help(HelpJustification {
        need: term("(needLevel user 2)"),
        cues: vec![
            term("(hesitationSeconds user 8)"),
            term("(somethingNew user)"),
        ],
        hint_level: None,
    });
    assert_eq!(
        explainer().explain_help(&seconds).unwrap().english,
        "I helped because you paused for 8 seconds and (somethingNew user), so I judged your \
         need for help at level 2."
    );
    let none = explainer().explain_help(&PlanContext::new()).unwrap();
    assert_eq!(none.english, "I have no record of why I helped.");
}

#[test]
fn levodopa_at_wednesday_bedtime_is_unreasonable_because_of_the_1pm_appointment() {
    let verdict = explainer()
        .judge_placement(
            &state8(),
            &term("(pillAt Levodopa Wednesday bedtime)"),
            &paper_plan(),
        )
        .unwrap();
    assert!(!verdict.reasonable);
    assert!(
        verdict
            .facts_against
            .contains(&term("(atTime appt \"1pm\")")),
        "{verdict:#?}"
    );
    assert!(verdict.facts_against.contains(&term(
        "(prefers user (medicationBeforeActivityBy Levodopa 1))"
    )));
    assert!(verdict.facts_for.contains(&term("(onDay appt Wednesday)")));
    assert_eq!(
        verdict.right_instead,
        [term("(inSlot Levodopa Wednesday morning)")]
    );
    assert!(
        verdict
            .english
            .starts_with("Levodopa in the bedtime slot on Wednesday is not reasonable."),
        "{}",
        verdict.english
    );
    assert!(
        verdict.english.contains("at 1pm on Wednesday"),
        "{}",
        verdict.english
    );
}

#[test]
fn levodopa_at_wednesday_morning_is_reasonable() {
    let verdict = explainer()
        .judge_placement(&state8(), &term("(addPill Levodopa 3 0)"), &paper_plan())
        .unwrap();
    assert!(verdict.reasonable, "{verdict:#?}");
    assert!(verdict.facts_for.contains(&term("(atTime appt \"1pm\")")));
    assert!(verdict
        .english
        .starts_with("Levodopa in the morning slot on Wednesday is reasonable."));
}

#[test]
fn levodopa_on_monday_is_unreasonable_for_want_of_an_activity() {
    let verdict = explainer()
        .judge_placement(
            &state8(),
            &term("(pillAt Levodopa Monday noon)"),
            &paper_plan(),
        )
        .unwrap();
    assert!(!verdict.reasonable);
    assert!(verdict.missing.is_some());
    assert!(
        verdict
            .english
            .contains("nothing I know says it should go there"),
        "{}",
        verdict.english
    );
}

#[test]
fn an_unjustified_query_names_the_missing_premise() {
    let answers = explainer()
        .explain(
            &state8(),
            &term("(onDate Levodopa Thursday)"),
            &paper_plan(),
            3,
        )
        .unwrap();
    let Outcome::Unjustified(missing) = &answers[0].outcome else {
        panic!("{:?}", answers[0]);
    };
    assert_eq!(missing.chain[0], term("(onDate Levodopa Thursday)"));
    assert!(
        missing.chain.contains(&term("(onDay pill Thursday)")),
        "{missing:#?}"
    );
    assert!(
        answers[0].english.starts_with("I can't justify that:"),
        "{}",
        answers[0].english
    );
}

#[test]
fn an_unknown_constant_is_said_to_be_unknown() {
    let answers = explainer()
        .explain(
            &state8(),
            &term("(onDate Zorblax Wednesday)"),
            &paper_plan(),
            3,
        )
        .unwrap();
    assert_eq!(answers[0].outcome, Outcome::Unknown(vec![term("Zorblax")]));
    assert_eq!(answers[0].english, "I don't know anything about Zorblax.");
}

#[test]
fn a_query_with_a_variable_is_answered_per_binding() {
    let answers = explainer()
        .explain(&state8(), &term("(onDate Levodopa ?day)"), &paper_plan(), 1)
        .unwrap();
    let queries: Vec<String> = answers.iter().map(|a| a.query.to_string()).collect();
    assert_eq!(
        queries,
        ["(onDate Levodopa Wednesday)", "(onDate Levodopa Friday)"]
    );
    assert!(answers
        .iter()
        .all(|a| matches!(a.outcome, Outcome::Justified(_))));
    assert_eq!(answers[1].bindings[0].1, term("Friday"));
}

#[test]
fn a_given_fact_is_explained_by_its_source() {
    let answers = explainer()
        .explain(&state8(), &term("(onDay appt Wednesday)"), &paper_plan(), 3)
        .unwrap();
    let explanation = best(&answers[0].outcome);
    assert_eq!(
        explanation.trace.to_string(),
        "[(onDay appt Wednesday), 'calendar']\n"
    );
    assert_eq!(
        answers[0].english,
        "(onDay appt Wednesday) is given (calendar)."
    );
}

#[test]
fn a_query_that_is_not_a_goal_is_an_error_not_a_panic() {
    let err = explainer()
        .explain(&state8(), &term("Levodopa"), &paper_plan(), 3)
        .unwrap_err();
    assert!(err.to_string().contains("predicate name"), "{err}");
}

#[test]
fn json_follows_the_explain_action_of_the_event_protocol() {
    let answers = explainer()
        .explain(
            &state8(),
            &term("(onDate Levodopa Wednesday)"),
            &paper_plan(),
            1,
        )
        .unwrap();
    let json = answers[0].to_json();
    assert_eq!(json["outcome"], "justified");
    let explanation = &json["explanations"][0];
    assert_eq!(explanation["trace"][0][0], "(IsA Levodopa pill)");
    assert_eq!(explanation["trace"][0][1], "Given");
    assert!(explanation["triples"]
        .as_array()
        .unwrap()
        .iter()
        .any(|t| t == "(atTime appt \"1pm\")"));
    assert_eq!(json["text"], answers[0].english.as_str());
}

#[test]
fn a_medication_taken_with_food_is_explained_through_the_cases_own_rule() {
    let kb = case("scenarios/food/metformin-with-meals.krf");
    let answers = explainer()
        .explain(
            &kb,
            &term("(inSlot Metformin Monday evening)"),
            &PlanContext::new(),
            1,
        )
        .unwrap();
    let explanation = best(&answers[0].outcome);
    assert!(explanation
        .trace
        .contains("(takenWithFood Metformin)", "Given"));
    assert!(explanation
        .trace
        .contains("(takenAt Metformin evening)", "Rule fired"));
    assert_eq!(
        answers[0].english,
        "Metformin is taken with food, you have your main meal in the evening, and Metformin is taken in the evening, so you should take it in the evening."
    );
    let verdict = explainer()
        .judge_placement(
            &kb,
            &term("(pillAt Metformin Monday morning)"),
            &PlanContext::new(),
        )
        .unwrap();
    assert!(!verdict.reasonable);
    assert_eq!(
        verdict.right_instead,
        [term("(inSlot Metformin Monday evening)")]
    );
}
