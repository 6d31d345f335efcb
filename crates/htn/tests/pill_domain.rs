//! The paper's pill-sorting cases, planned from the real knowledge files.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use candor_htn::pill::{load_pill_domain, plan_pills, plan_with_alternatives};
use candor_htn::Options;
use candor_kb::Context;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn case(extra: &str) -> (candor_htn::pill::PillDomain, Context) {
    let pill = load_pill_domain(&root().join("knowledge/pill-sorting")).unwrap();
    let mut ctx = Context::child(&Arc::new(pill.knowledge.clone()));
    ctx.load_file(root().join("scenarios/paper/state8.krf"))
        .unwrap();
    ctx.load_str(extra, "<test>").unwrap();
    (pill, ctx)
}

/// The introduction's case: physical therapy Wednesday at 1pm, an empty grid.
fn intro(distance: i64) -> Vec<String> {
    let pill = load_pill_domain(&root().join("knowledge/pill-sorting")).unwrap();
    let mut ctx = Context::child(&Arc::new(pill.knowledge.clone()));
    let text = format!(
        "(caseName intro) (isa user Patient) (isa Levodopa Medication) (takenBeforeActivity Levodopa)
         (maxPerDay Levodopa 3) (isa appt PhysicalTherapy) (onDay appt Wednesday) (atTime appt \"1pm\")
         (prefers user (medicationBeforeActivityBy Levodopa {distance}))"
    );
    ctx.load_str(&text, "<intro>").unwrap();
    let plan = plan_pills(&pill.domain, &ctx, &Options::default()).unwrap();
    plan.actions().iter().map(|a| a.to_string()).collect()
}

#[test]
fn therapy_at_1pm_one_slot_before_is_wednesday_morning() {
    assert_eq!(intro(1), ["(!addPill Levodopa 3 0)"]);
}

#[test]
fn therapy_at_1pm_right_before_is_wednesday_noon() {
    assert_eq!(intro(0), ["(!addPill Levodopa 3 1)"]);
}

#[test]
fn every_step_is_explained_by_its_tasks_and_facts() {
    let (pill, ctx) = case("");
    let plan = plan_pills(&pill.domain, &ctx, &Options::default()).unwrap();
    let chain: Vec<String> = plan.chain(0).iter().map(|n| n.task.to_string()).collect();
    assert_eq!(
        chain,
        [
            "(sortAllMedications)",
            "(sortMedications)",
            "(sortMedications)",
            "(sortMedicationFrom Levodopa 0)",
            "(sortMedicationFrom Levodopa 1)",
            "(sortMedicationFrom Levodopa 2)",
            "(sortMedicationFrom Levodopa 3)",
            "(sortDay Levodopa 3)",
            "(!removePill Levodopa 3 1)",
        ]
    );
    let tree = plan.to_tree();
    assert!(
        tree.contains("because (atTime appt \"1pm\") [calendar]"),
        "{tree}"
    );
    assert!(
        tree.contains(
            "because (prefers user (medicationBeforeActivityBy Levodopa 1)) [Given preference]"
        ),
        "{tree}"
    );
    assert!(
        tree.contains("because (misplacedAt Levodopa Wednesday noon) [Rule fired]"),
        "{tree}"
    );
}

#[test]
fn by_day_order_sorts_each_day_in_turn() {
    let (pill, mut ctx) = case("");
    let pref = candor_kb::read_term("(prefers user (sortOrder byMedication))", "t").unwrap();
    ctx.retract(&pref);
    ctx.load_str("(prefers user (sortOrder byDay)) (takenAt Aspirin evening) (pillAt Aspirin Monday morning)", "<t>").unwrap();
    let plan = plan_pills(&pill.domain, &ctx, &Options::default()).unwrap();
    let steps: Vec<String> = plan.actions().iter().map(|a| a.to_string()).collect();
    // Monday's Aspirin comes before Wednesday's Levodopa, and Sunday's Aspirin first.
    assert_eq!(steps[0], "(!addPill Aspirin 0 2)");
    assert_eq!(steps[1], "(!removePill Aspirin 1 0)");
    assert_eq!(steps[2], "(!addPill Aspirin 1 2)");
    assert!(steps.iter().position(|s| s.contains("Levodopa 3")).unwrap() > 3);
}

#[test]
fn state8_gives_the_papers_two_plans() {
    let (pill, ctx) = case("");
    let plans = plan_with_alternatives(&pill.domain, &Arc::new(ctx), &Options::default()).unwrap();
    assert_eq!(
        plans.lines(),
        [
            "(planFor state8 ((preference beforeActivity 1)) ((removePill Levodopa 3 1) (addPill Levodopa 3 0) (addPill Levodopa 5 2)))",
            "(alternativePlanFor state8 ((preference beforeActivity 0)) ((addPill Levodopa 5 3)))",
        ]
    );
}

/// The planner answers the knowledge base's rules itself (its fast path);
/// its answers must be the knowledge base's own.
#[test]
fn the_planner_answers_rules_as_the_knowledge_base_does() {
    use candor_htn::compile::Compiler;
    use candor_htn::pill::planning_input;
    use candor_htn::prover::Prover;
    use std::collections::BTreeSet;

    let (pill, ctx) = case(
        "(pillAt Levodopa Monday bedtime) (takenAt Aspirin evening)
         (isa Sinemet Medication) (takenBeforeActivity Sinemet)
         (prefers user (medicationBeforeActivityBy Sinemet 0))",
    );
    let input = planning_input(&pill.domain, &ctx, &candor_kb::Limits::default()).unwrap();
    let (domain, state) = (&input.domain, &input.state);
    // One answer table for every question, as in a search.
    let tables = candor_htn::tables::Tables::for_domain(domain);
    for goal in [
        "(medicationBeforeActivityBy Levodopa ?n)",
        "(medicationBeforeActivityBy Sinemet ?n)",
        "(requiredAt Levodopa Wednesday ?s)",
        "(requiredAt Sinemet Wednesday ?s)",
        "(beforeActivity ?m ?d ?s ?a)",
        "(requiredAt ?m ?d ?s)",
        "(misplacedAt ?m ?d ?s)",
        "(missingAt ?m ?d ?s)",
        "(fullOn ?m ?d)",
        "(activityAt ?a ?d ?s)",
        // Settled by the knowledge base before planning: rules that ask
        // about the same predicate first.
        "(atTime ?e ?t)",
        "(prefers user ?p)",
        // A narrower question than one already tabled is answered from its table.
        "(requiredAt Levodopa Wednesday morning)",
        "(beforeActivity Levodopa Wednesday morning ?a)",
    ] {
        let term = candor_kb::read_term(goal, "<test>").unwrap();
        let kb: BTreeSet<String> = ctx
            .query(&term)
            .unwrap()
            .iter()
            .map(|a| {
                term.vars()
                    .iter()
                    .map(|v| {
                        a.binding(v.as_str())
                            .map(|t| t.to_string())
                            .unwrap_or_default()
                    })
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .collect();
        let defined = Default::default();
        let mut c = Compiler::new(&defined);
        let cond = c.atom(&term);
        let vars = c.vars;
        let mut p = Prover::with_tables(domain, state, &tables);
        let base = p.env.alloc(vars.len());
        let ours: BTreeSet<String> = p
            .answers(&cond, base, usize::MAX)
            .into_iter()
            .map(|a| {
                let m = p.env.mark();
                p.env.restore(&a.bindings);
                let row = (0..vars.len())
                    .map(|v| {
                        p.env
                            .value(v, base)
                            .map(|t| t.to_string())
                            .unwrap_or_default()
                    })
                    .collect::<Vec<_>>()
                    .join(" ");
                p.env.undo(m);
                row
            })
            .collect();
        assert!(
            !kb.is_empty() || goal.starts_with("(fullOn"),
            "{goal} has no answers"
        );
        assert_eq!(ours, kb, "{goal}");
    }
}

/// The binding's failures are errors a caller can match: no root task, and
/// no plan with why the search stopped.
#[test]
fn no_root_task_and_no_plan_are_typed_errors() {
    use candor_htn::{HtnError, Limit, StopReason};
    let (pill, mut ctx) = case("");
    let options = Options {
        max_nodes: 1,
        ..Options::default()
    };
    match plan_pills(&pill.domain, &ctx, &options) {
        Err(HtnError::NoPlan(StopReason::Limit {
            limit: Limit::Nodes(1),
            ..
        })) => {}
        other => panic!("expected no plan within the node limit, got {other:?}"),
    }
    ctx.retract(&candor_kb::read_term("(htnRootTask (sortAllMedications))", "t").unwrap());
    let err = plan_pills(&pill.domain, &ctx, &Options::default()).unwrap_err();
    assert!(matches!(err, HtnError::NoRootTask { .. }), "{err}");
    assert_eq!(
        err.to_string(),
        "the knowledge base names no root task: no (htnRootTask TASK) fact"
    );
}

/// A case rule whose answers grow for ever, asked by the knowledge base
/// before the search, stops at the caller's limit with the kb's error
/// naming the rule, instead of running on under the planner's own prover.
#[test]
fn a_growing_case_rule_stops_at_the_callers_limit_naming_the_rule() {
    let (pill, ctx) = case("(<- (maxPerDay ?m ?n) (maxPerDay ?m ?k) (sum ?k 1 ?n))");
    let options = Options {
        max_proof_steps: 100_000,
        ..Options::default()
    };
    match plan_pills(&pill.domain, &ctx, &options) {
        Err(candor_htn::HtnError::Kb(candor_kb::KbError::LimitReached {
            limit: candor_kb::Limit::Steps(100_000),
            growing: Some(rule),
            ..
        })) => assert!(rule.starts_with("maxPerDay at <test>"), "{rule}"),
        other => panic!("expected the step limit naming maxPerDay, got {other:?}"),
    }
}

/// What the binding reads is named by the knowledge's `planningPredicate`
/// facts: renamed there, the case is planned from the new names, and a
/// missing one is an error naming its role.
#[test]
fn the_bindings_predicates_are_named_by_the_knowledge() {
    let (pill, mut ctx) = case("");
    let renamed = [
        ("rootTask", "htnRootTask", "startWith"),
        ("deciding", "decidingPreference", "decides"),
        ("choice", "preferenceValue", "mayBe"),
        ("preferred", "prefers", "wants"),
    ];
    let mut rewritten = String::new();
    for (role, old, new) in renamed {
        let binding = format!("(planningPredicate {role} {old})");
        assert!(
            ctx.retract(&candor_kb::read_term(&binding, "t").unwrap()),
            "{binding}"
        );
        rewritten += &format!("(planningPredicate {role} {new})\n");
    }
    rewritten += "(startWith (sortAllMedications))
        (decides medicationBeforeActivityBy beforeActivity)
        (mayBe medicationBeforeActivityBy 0) (mayBe medicationBeforeActivityBy 1)
        (wants user (medicationBeforeActivityBy Levodopa 1))";
    ctx.load_str(&rewritten, "<renamed>").unwrap();
    let plans = plan_with_alternatives(&pill.domain, &Arc::new(ctx), &Options::default()).unwrap();
    let lines = plans.lines();
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert!(
        lines[0].starts_with("(planFor state8 ((preference beforeActivity 1))"),
        "{lines:?}"
    );
    assert!(
        plans.alternatives[0]
            .deciding
            .as_ref()
            .is_some_and(|d| d.to_string().starts_with("(wants user")),
        "{:?}",
        plans.alternatives[0].deciding
    );
    let (pill, mut ctx) = case("");
    ctx.retract(&candor_kb::read_term("(planningPredicate choice preferenceValue)", "t").unwrap());
    let err =
        plan_with_alternatives(&pill.domain, &Arc::new(ctx), &Options::default()).unwrap_err();
    assert!(
        err.to_string()
            .contains("(planningPredicate choice PREDICATE)"),
        "{err}"
    );
}
