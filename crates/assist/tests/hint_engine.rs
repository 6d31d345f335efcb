//! The Hint Engine on the bundled pill-sorting models and the paper's case.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use candor_assist::{AssistError, AssistState, Cues, Gaze, HintEngine};
use candor_kb::{read_term, Context, Term};

fn domain() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting")
}

fn engine() -> HintEngine {
    HintEngine::load(domain()).unwrap()
}

fn t(text: &str) -> Term {
    read_term(text, "<test>").unwrap()
}

fn state8() -> Arc<Context> {
    let mut kb = Context::new();
    for file in ["vocabulary.krf", "medication-rules.krf"] {
        kb.load_file(domain().join(file)).unwrap();
    }
    kb.load_file(domain().join("../../scenarios/paper/state8.krf"))
        .unwrap();
    Arc::new(kb)
}

#[test]
fn need_levels_follow_the_cues() {
    let engine = engine();
    let level = |cues: Cues| engine.assess_need(&cues).unwrap().level;
    assert_eq!(level(Cues::default()), 0);
    assert_eq!(
        level(Cues {
            hesitation_seconds: 8.0,
            ..Cues::default()
        }),
        2
    );
    assert_eq!(
        level(Cues {
            hesitation_seconds: 20.0,
            ..Cues::default()
        }),
        3
    );
    assert_eq!(
        level(Cues {
            errors: 1,
            ..Cues::default()
        }),
        3
    );
    assert_eq!(
        level(Cues {
            errors: 1,
            errors_after_hint: 1,
            ..Cues::default()
        }),
        4
    );
    assert_eq!(
        level(Cues {
            help_requests: 2,
            ..Cues::default()
        }),
        4
    );
    assert_eq!(
        level(Cues {
            gaze: Some(Gaze::Robot),
            ..Cues::default()
        }),
        1
    );
}

#[test]
fn the_need_comes_with_its_justification() {
    let need = engine()
        .assess_need(&Cues {
            hesitation_seconds: 8.0,
            errors: 1,
            ..Cues::default()
        })
        .unwrap();
    assert_eq!(need.level, 3);
    let cues: Vec<String> = need.cues.iter().map(Term::to_string).collect();
    assert!(
        cues.contains(&"(needCue user madeAnError 3)".to_string()),
        "{cues:?}"
    );
    assert!(
        need.trace.contains("(errors user 1)", "Observed"),
        "{}",
        need.trace
    );
    assert!(
        need.trace
            .contains("(needThreshold hesitation 5)", "Given knowledge"),
        "{}",
        need.trace
    );
}

#[test]
fn the_paper_hint_is_directive_speech_about_a_move() {
    let engine = engine();
    let need = engine
        .assess_need(&Cues {
            errors: 1,
            hesitation_seconds: 8.0,
            ..Cues::default()
        })
        .unwrap();
    let plan = [
        t("(removePill Levodopa 3 1)"),
        t("(addPill Levodopa 3 0)"),
        t("(addPill Levodopa 5 2)"),
    ];
    let help = engine
        .choose(&need, &plan, &AssistState::default(), 45.0)
        .unwrap()
        .unwrap();
    assert_eq!(help.level.as_str(), "directive");
    assert_eq!(help.robot_action.as_str(), "say");
    assert_eq!(help.user_action.as_str(), "move");
    assert_eq!(help.focus, plan[0]);
}

#[test]
fn help_escalates_without_progress_and_fades_with_it() {
    let engine = engine();
    let need = engine
        .assess_need(&Cues {
            errors: 1,
            ..Cues::default()
        })
        .unwrap();
    let plan = [t("(addPill Levodopa 5 2)")];
    let after_hint = AssistState {
        last_rank: Some(3),
        last_hint_at: Some(10.0),
        progress_since_hint: false,
        steps_right_alone: 0,
    };
    let soon = engine
        .choose(&need, &plan, &after_hint, 15.0)
        .unwrap()
        .unwrap();
    assert_eq!(soon.level.as_str(), "directive");
    let later = engine
        .choose(&need, &plan, &after_hint, 31.0)
        .unwrap()
        .unwrap();
    assert_eq!(later.level.as_str(), "gesture");
    assert_eq!(later.robot_action.as_str(), "point");
    assert!(later.reason.contains("one level more"), "{}", later.reason);
    let doing_well = AssistState {
        progress_since_hint: true,
        steps_right_alone: 2,
        ..after_hint
    };
    let faded = engine
        .choose(&need, &plan, &doing_well, 31.0)
        .unwrap()
        .unwrap();
    assert_eq!(faded.level.as_str(), "nonDirective");
    assert_eq!(faded.robot_action.as_str(), "ask");
}

#[test]
fn no_need_no_hint() {
    let engine = engine();
    let need = engine.assess_need(&Cues::default()).unwrap();
    let plan = [t("(addPill Levodopa 5 2)")];
    assert!(engine
        .choose(&need, &plan, &AssistState::default(), 1.0)
        .unwrap()
        .is_none());
    let need = engine
        .assess_need(&Cues {
            errors: 1,
            ..Cues::default()
        })
        .unwrap();
    assert!(engine
        .choose(&need, &[], &AssistState::default(), 1.0)
        .unwrap()
        .is_none());
}

#[test]
fn the_guard_refuses_hints_that_break_a_prescription() {
    let engine = engine();
    let grid = state8();
    // The paper's plan steps are safe.
    for hint in [
        "(removePill Levodopa 3 1)",
        "(addPill Levodopa 3 0)",
        "(addPill Levodopa 5 2)",
        "(addPill Levodopa 5 3)",
    ] {
        engine.check_safe(&grid, &t(hint)).unwrap();
    }
    let refused = |hint: &str| match engine.check_safe(&grid, &t(hint)) {
        Err(AssistError::Unsafe { violations, .. }) => {
            violations.iter().map(|v| v.to_string()).collect::<Vec<_>>()
        }
        other => panic!("{hint} was not refused: {other:?}"),
    };
    // Levodopa at Wednesday bedtime comes after the 1pm appointment.
    assert_eq!(
        refused("(addPill Levodopa 3 3)"),
        ["(violation notBeforeAnActivity Levodopa Wednesday bedtime)"]
    );
    // No activity on Monday.
    assert_eq!(
        refused("(addPill Levodopa 1 0)"),
        ["(violation notBeforeAnActivity Levodopa Monday morning)"]
    );
    // Vitamin D is a morning pill, one a day.
    assert_eq!(
        refused("(addPill VitaminD 1 2)"),
        [
            "(violation exceedsDosesPerDay VitaminD Monday allDay)",
            "(violation wrongTimeOfDay VitaminD Monday evening)",
        ]
    );
    let err = engine
        .check_safe(&grid, &t("(addPill VitaminD 1 2)"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("would break a prescription"), "{err}");
}

#[test]
fn a_hint_that_is_no_action_is_an_error() {
    let err = engine()
        .check_safe(&state8(), &t("(addPill Levodopa Wednesday noon)"))
        .unwrap_err();
    assert!(matches!(err, AssistError::NotAnAction { .. }), "{err}");
    let err = engine()
        .check_safe(&state8(), &t("(addPill Levodopa 9 0)"))
        .unwrap_err();
    assert!(matches!(err, AssistError::NotAnAction { .. }), "{err}");
}

#[test]
fn a_model_missing_its_timings_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("candor-assist-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for entry in std::fs::read_dir(domain()).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(&path, dir.join(path.file_name().unwrap())).unwrap();
    }
    std::fs::write(
        dir.join("assistance.krf"),
        "(assistanceLevel none 0) (assistanceLevel directive 3)",
    )
    .unwrap();
    let err = HintEngine::load(&dir).unwrap_err().to_string();
    assert!(
        err.contains("assistance.krf") && err.contains("escalateAfterSeconds"),
        "{err}"
    );
}

#[test]
fn a_medication_taken_at_two_times_may_go_at_either() {
    let engine = engine();
    let mut kb = Context::new();
    for file in ["vocabulary.krf", "medication-rules.krf"] {
        kb.load_file(domain().join(file)).unwrap();
    }
    kb.load_str(
        "(isa Metformin Medication) (takenAt Metformin morning) (takenAt Metformin evening) (dosesPerDay Metformin 2)",
        "<two times>",
    )
    .unwrap();
    let grid = Arc::new(kb);
    engine
        .check_safe(&grid, &t("(addPill Metformin 1 0)"))
        .unwrap();
    engine
        .check_safe(&grid, &t("(addPill Metformin 1 2)"))
        .unwrap();
    let err = engine
        .check_safe(&grid, &t("(addPill Metformin 1 1)"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("wrongTimeOfDay Metformin Monday noon"),
        "{err}"
    );
}

/// The organizer's predicates are the knowledge's `gridPredicate` facts:
/// renamed there, the Hint Engine reads and writes the new names.
#[test]
fn the_organizers_predicates_are_named_by_the_knowledge() {
    let mut kb = Context::new();
    kb.load_str(
        "(gridPredicate present holds) (gridPredicate counted holdsMany)
         (gridPredicate held heldIn) (gridPredicate dayNumber dayNo)
         (gridPredicate slotNumber slotNo) (gridPredicate stepEffect does)
         (<- (heldIn ?m ?d ?s ?n) (holdsMany ?m ?d ?s ?n))
         (<- (heldIn ?m ?d ?s 1) (holds ?m ?d ?s))
         (dayNo Monday 1) (slotNo noon 1) (does put add)",
        "<renamed>",
    )
    .unwrap();
    let step = t("(put Aspirin 1 1)");
    candor_assist::apply(&mut kb, &step).unwrap();
    candor_assist::apply(&mut kb, &step).unwrap();
    for fact in [
        "(holds Aspirin Monday noon)",
        "(holdsMany Aspirin Monday noon 2)",
    ] {
        assert!(kb.first_answer(&t(fact)).unwrap().is_some(), "{fact}");
    }
    let (aspirin, monday, noon) = (
        candor_kb::Symbol::new("Aspirin"),
        candor_kb::Symbol::new("Monday"),
        candor_kb::Symbol::new("noon"),
    );
    assert_eq!(
        candor_assist::pill_count(&kb, aspirin, monday, noon).unwrap(),
        2
    );
    let err = candor_assist::pill_count(&Context::new(), aspirin, monday, noon).unwrap_err();
    assert!(
        err.to_string()
            .contains("no (gridPredicate present PREDICATE) fact"),
        "{err}"
    );
}
