//! Limits stop the search, proofs inside preconditions included, with a
//! reason callers can match and a message naming the limit and what grew.
//! Its own test binary: the memory limit looks at the whole process.

use std::path::Path;
use std::time::Duration;

use candor_htn::hddl::read_hddl_domain;
use candor_htn::sexpr::Case;
use candor_htn::shop::read_shop;
use candor_htn::{Domain, Limit, Options, Problem, StopReason};

// Each test binary uses part of the shared helpers.
#[allow(dead_code)]
mod common;
use common::run;

fn shop_text(text: &str) -> (Domain, Vec<Problem>) {
    let mut f = read_shop(text, "<text>", Case::Fold).unwrap();
    (f.domains.remove(0), f.problems)
}

/// (max-per-day ?m ?n) holds for every number reached from a stated one
/// by steps of 1 or 2: the precondition asks for one that no answer is, so
/// its proof only ends at a limit.
const GROWING_RULE: &str = "(defdomain pills (
   (:- (max-per-day ?m ?n) ((max-per-day ?m ?k) (assign ?n (call + ?k 1))))
   (:- (max-per-day ?m ?n) ((max-per-day ?m ?k) (assign ?n (call + ?k 2))))
   (:operator (!give ?m) ((max-per-day ?m ?n) (never ?n)) () ())
   (:method (dose ?m) only () ((!give ?m)))))
 (defproblem p pills ((max-per-day aspirin 2)) ((dose aspirin)))";

fn counter() -> (Domain, Vec<Problem>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/own/counter.shop");
    shop_text(&std::fs::read_to_string(path).unwrap())
}

#[test]
fn a_method_recursing_with_a_counter_stops_at_the_node_limit_naming_it() {
    let (d, ps) = counter();
    let out = run(
        &d,
        &ps[0],
        &Options {
            max_nodes: 20_000,
            ..Options::default()
        },
    );
    assert!(out.plans.is_empty());
    let StopReason::Limit { limit, growing, .. } = &out.stop else {
        panic!("{:?}", out.stop)
    };
    assert_eq!(*limit, Limit::Nodes(20_000));
    let growing = growing.as_deref().unwrap();
    assert!(growing.starts_with("method `up`"), "{growing}");
    let msg = out.failure_message().unwrap();
    assert!(
        msg.starts_with("no plan within the limits: stopped by the node limit of 20000 search nodes while method `up`"),
        "{msg}"
    );
}

#[test]
fn a_method_recursing_with_a_counter_stops_at_the_memory_limit() {
    let (d, ps) = counter();
    let before = candor_htn::limits::resident_bytes().unwrap_or(0);
    let max = before + (64 << 20);
    let out = run(
        &d,
        &ps[0],
        &Options {
            max_memory: Some(max),
            max_time: Some(Duration::from_secs(600)),
            ..Options::default()
        },
    );
    assert!(out.plans.is_empty());
    assert!(
        matches!(&out.stop, StopReason::Limit { limit: Limit::Memory(m), growing: Some(g), .. } if *m == max && g.starts_with("method `up`")),
        "{:?}",
        out.stop
    );
}

#[test]
fn a_left_recursive_rule_in_a_precondition_stops_at_the_proof_step_limit() {
    let (d, ps) = shop_text(GROWING_RULE);
    let out = run(
        &d,
        &ps[0],
        &Options {
            max_proof_steps: 20_000,
            ..Options::default()
        },
    );
    assert!(out.plans.is_empty());
    let StopReason::Limit { limit, growing, .. } = &out.stop else {
        panic!("{:?}", out.stop)
    };
    assert_eq!(*limit, Limit::ProofSteps(20_000));
    assert!(
        growing
            .as_deref()
            .is_some_and(|g| g.contains("`max-per-day/2`")),
        "{growing:?}"
    );
}

#[test]
fn the_time_limit_covers_proofs_inside_preconditions() {
    let (d, ps) = shop_text(GROWING_RULE);
    let out = run(
        &d,
        &ps[0],
        &Options {
            max_time: Some(Duration::from_millis(200)),
            max_nodes: 1000,
            ..Options::default()
        },
    );
    assert!(
        matches!(out.stop, StopReason::Limit { .. }),
        "{:?}",
        out.stop
    );
}

#[test]
fn method_constraints_choose_different_objects() {
    let domain = "(define (domain pair) (:requirements :typing :hierarchy)
      (:types person)
      (:predicates (met ?a - person ?b - person))
      (:task meet :parameters ())
      (:method meet-two :parameters (?p1 - person ?p2 - person) :task (meet)
        :ordered-subtasks (and (greet ?p1 ?p2))
        :constraints (and (not (= ?p1 ?p2))))
      (:action greet :parameters (?a - person ?b - person)
        :precondition () :effect (met ?a ?b)))";
    let problem = "(define (problem p) (:domain pair)
      (:objects ann - person)
      (:htn :parameters () :ordered-subtasks (and (meet)) :constraints ( ))
      (:init))";
    let d = read_hddl_domain(domain, "d.hddl").unwrap();
    let p = d.read_problem(problem, "p.hddl").unwrap();
    let out = run(&d.domain, &p, &Options::default());
    assert!(out.plans.is_empty(), "one person cannot meet another");
    let problem2 = problem.replace("ann - person", "ann bob - person");
    let p2 = d.read_problem(&problem2, "p.hddl").unwrap();
    let out = run(&d.domain, &p2, &Options::default());
    let greeting = out.plans[0].actions()[0].to_string();
    assert!(
        ["(greet ann bob)", "(greet bob ann)"].contains(&greeting.as_str()),
        "{greeting}"
    );
}

#[test]
fn either_types_take_objects_of_each_member() {
    let domain = "(define (domain either) (:requirements :typing :hierarchy)
      (:types cat dog - object)
      (:predicates (fed ?x - (either cat dog)))
      (:task feed-all :parameters ())
      (:method feed-one :parameters (?x - (either cat dog)) :task (feed-all)
        :ordered-subtasks (and (feed ?x)))
      (:action feed :parameters (?x - (either cat dog))
        :precondition (not (fed ?x)) :effect (fed ?x)))";
    let problem = "(define (problem p) (:domain either)
      (:objects tom - dog)
      (:htn :parameters () :ordered-subtasks (and (feed-all)))
      (:init))";
    let d = read_hddl_domain(domain, "d.hddl").unwrap();
    let p = d.read_problem(problem, "p.hddl").unwrap();
    let out = run(&d.domain, &p, &Options::default());
    assert_eq!(out.plans[0].actions()[0].to_string(), "(feed tom)");
}
