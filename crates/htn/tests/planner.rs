//! Domains written for the project, with known plans: SHOP blocks world and
//! logistics, search modes, loops and limits, hand-written HDDL, and the
//! errors bad input gets.

use std::path::Path;
use std::time::Duration;

use candor_htn::check::check_plan;
use candor_htn::hddl::read_hddl_domain;
use candor_htn::sexpr::Case;
use candor_htn::shop::read_shop;
use candor_htn::{Domain, Mode, Options, Problem};

mod common;
use common::{first, run};

fn data(rel: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data")
            .join(rel),
    )
    .unwrap()
}

fn shop(rel: &str) -> (Domain, Vec<Problem>) {
    let mut f = read_shop(&data(rel), rel, Case::Fold).unwrap();
    (f.domains.remove(0), f.problems)
}

#[test]
fn blocks_world_builds_the_tower() {
    let (d, ps) = shop("own/blocks.shop");
    assert_eq!(
        first(&d, &ps[0]),
        [
            "(!unstack a b)",
            "(!putdown a)",
            "(!pickup b)",
            "(!stack b c)",
            "(!pickup a)",
            "(!stack a b)"
        ]
    );
}

#[test]
fn small_logistics_delivers_both_packages() {
    let (d, ps) = shop("own/logistics.shop");
    assert_eq!(
        first(&d, &ps[0]),
        [
            "(!drive t a b)",
            "(!load p1 t b)",
            "(!drive t b c)",
            "(!unload p1 t c)",
            "(!drive t c b)",
            "(!load p2 t b)",
            "(!drive t b c)",
            "(!unload p2 t c)"
        ]
    );
}

#[test]
fn all_and_cheapest_modes() {
    let (d, ps) = shop("own/choices.shop");
    let all = run(
        &d,
        &ps[0],
        &Options {
            mode: Mode::All(10),
            ..Options::default()
        },
    );
    let plans: Vec<String> = all.plans.iter().map(|p| p.to_shop()).collect();
    assert_eq!(plans, ["((!walk town))", "((!bus town))", "((!taxi town))"]);
    let cheapest = run(
        &d,
        &ps[0],
        &Options {
            mode: Mode::Cheapest,
            ..Options::default()
        },
    );
    assert_eq!(cheapest.plans.len(), 1);
    assert_eq!(cheapest.plans[0].to_shop(), "((!bus town))");
    assert_eq!(cheapest.plans[0].cost, 2.0);
}

#[test]
fn loops_are_cut_and_hopeless_tasks_end() {
    let (d, ps) = shop("own/choices.shop");
    assert_eq!(first(&d, &ps[1]), ["(!walk home)"]);
    let out = run(&d, &ps[2], &Options::default());
    assert!(out.plans.is_empty());
    assert!(!out.stop.is_limit());
    assert_eq!(
        out.failure_message().unwrap().split(';').next(),
        Some("no plan")
    );
}

#[test]
fn limits_give_no_plan_within_the_limits() {
    let (d, ps) = shop("own/logistics.shop");
    let out = run(
        &d,
        &ps[0],
        &Options {
            max_nodes: 3,
            max_time: Some(Duration::from_secs(5)),
            ..Options::default()
        },
    );
    assert!(out.plans.is_empty());
    assert!(out
        .failure_message()
        .unwrap()
        .starts_with("no plan within the limits"));
}

#[test]
fn the_deepest_failed_precondition_is_named() {
    let (d, mut ps) = shop("own/blocks.shop");
    ps[0].facts.retain(|f| f.to_string() != "(clear c)");
    let out = run(&d, &ps[0], &Options::default());
    let msg = out.failure_message().unwrap();
    assert!(msg.contains("task (move b c): method from-table branch from-table: precondition (clear c) does not hold"), "{msg}");
}

#[test]
fn plans_print_in_ipc_format() {
    let (d, ps) = shop("own/blocks.shop");
    let out = run(&d, &ps[0], &Options::default());
    let ipc = out.plans[0].to_ipc();
    assert!(
        ipc.starts_with("==>\n0 unstack a b\n1 putdown a\n"),
        "{ipc}"
    );
    assert!(ipc.contains("\nroot 6 7 8\n"), "{ipc}");
    assert!(ipc.contains("move b c -> from-table 2 3\n"), "{ipc}");
    assert!(ipc.ends_with("<==\n"));
}

#[test]
fn hand_written_hddl_parses_plans_and_checks() {
    let dom = read_hddl_domain(&data("hddl/domain.hddl"), "domain.hddl").unwrap();
    let problem = dom
        .read_problem(&data("hddl/problem.hddl"), "problem.hddl")
        .unwrap();
    assert_eq!(
        first(&dom.domain, &problem),
        [
            "(drive t1 a b)",
            "(mark b)",
            "(pick t1 p1 b)",
            "(drive t1 b c)",
            "(mark c)",
            "(drop t1 p1 c)"
        ]
    );
}

#[test]
fn the_checker_rejects_a_tampered_plan() {
    let (d, ps) = shop("own/blocks.shop");
    let mut p = run(&d, &ps[0], &Options::default()).plans.remove(0);
    p.steps.swap(0, 1);
    assert!(check_plan(&d, &ps[0], &p).is_err());
}

fn shop_error(text: &str) -> String {
    read_shop(text, "bad.shop", Case::Fold)
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_shop_input_gets_clear_errors() {
    assert_eq!(
        shop_error("(defdomain d\n  ((:operator (!a) () ())"),
        "bad.shop:2:3: unclosed parenthesis"
    );
    assert_eq!(
        shop_error("(defdomain d\n ((:method (t) () ((nope)))))"),
        "bad.shop:2:20: undefined task `nope`"
    );
    assert_eq!(
        shop_error(
            "(defdomain d\n ((:operator (!go ?x) () () ())\n  (:method (t) () ((!go a b)))))"
        ),
        "bad.shop:3:20: `!go` takes 1 arguments, given 2"
    );
    assert_eq!(
        shop_error("(defdomain d\n ((:operator (!go ?x) () () ((at ?y)))))"),
        "bad.shop:2:3: variable ?y in the effects of `!go` is not bound by its head or precondition"
    );
    assert!(
        shop_error("(defdomain d ((:method (t) ((setof ?x (p ?x) ?l)) ())))")
            .contains("unsupported SHOP precondition `setof`")
    );
}

#[test]
fn unsupported_hddl_is_named() {
    let partial = data("hddl/domain.hddl").replace(":ordering (and (< t1 t2))", "");
    let err = read_hddl_domain(&partial, "partial.hddl")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("unsupported partially ordered subtasks"),
        "{err}"
    );
    let numeric = data("hddl/domain.hddl").replace(
        "(:predicates",
        "(:functions (fuel ?v - vehicle))\n  (:predicates",
    );
    let err = read_hddl_domain(&numeric, "numeric.hddl")
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("numeric.hddl:5:3: unsupported numeric fluents"),
        "{err}"
    );
    let undefined = data("hddl/domain.hddl").replace("(pick ?v ?p ?from)", "(grab ?v ?p ?from)");
    let err = read_hddl_domain(&undefined, "u.hddl")
        .unwrap_err()
        .to_string();
    assert!(err.contains("undefined task `grab`"), "{err}");
}
