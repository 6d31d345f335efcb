//! How the HDDL planner searches: declared types always hold, preconditions
//! lifted from subtasks cut the search without changing the plan, a task that
//! recurs after it is done is not mistaken for a loop, and the checker still
//! refuses a decomposition the methods do not license.

use candor_htn::check::check_plan;
use candor_htn::hddl::read_hddl_domain;
use candor_htn::plan::NodeKind;
use candor_htn::{Domain, Options, Outcome, Problem};
use candor_kb::{Symbol, Term};

mod common;
use common::first as actions;

fn run(domain: &Domain, problem: &Problem) -> Outcome {
    common::run(domain, problem, &Options::default())
}

fn read(domain: &str, problem: &str) -> (Domain, Problem) {
    let d = read_hddl_domain(domain, "domain.hddl").unwrap();
    let p = d.read_problem(problem, "problem.hddl").unwrap();
    (d.domain, p)
}

const DEPOT: &str = "
(define (domain depot)
  (:types place locatable - object hoist crate - locatable)
  (:predicates (at ?x - locatable ?p - place) (done ?x - locatable))
  (:task handle :parameters (?x - locatable))
  (:task operate :parameters (?p - place))
  (:method by_crate :parameters (?x - crate) :task (handle ?x)
    :ordered-subtasks (and (t1 (stow ?x))))
  (:method by_hoist :parameters (?x - hoist) :task (handle ?x)
    :ordered-subtasks (and (t1 (work ?x))))
  (:method any_hoist :parameters (?p - place ?h - hoist) :task (operate ?p)
    :precondition (at ?h ?p)
    :ordered-subtasks (and (t1 (work ?h))))
  (:action stow :parameters (?c - crate) :precondition () :effect (done ?c))
  (:action work :parameters (?h - hoist) :precondition () :effect (done ?h)))";

fn depot_problem(tasks: &str) -> String {
    format!(
        "(define (problem p) (:domain depot)
          (:objects depot1 - place crate1 - crate hoist1 - hoist)
          (:htn :ordered-subtasks (and {tasks}))
          (:init (at crate1 depot1) (at hoist1 depot1)))"
    )
}

#[test]
fn a_parameter_bound_by_a_wider_atom_keeps_its_declared_type() {
    // `(at ?h ?p)` is declared over locatables, and crate1 is found first.
    let (d, p) = read(DEPOT, &depot_problem("(t1 (operate depot1))"));
    assert_eq!(actions(&d, &p), ["(work hoist1)"]);
}

#[test]
fn a_method_applies_only_to_tasks_of_its_parameters_types() {
    let (d, p) = read(
        DEPOT,
        &depot_problem("(t1 (handle hoist1)) (t2 (handle crate1))"),
    );
    assert_eq!(actions(&d, &p), ["(work hoist1)", "(stow crate1)"]);
}

#[test]
fn an_action_refuses_arguments_outside_its_parameters_types() {
    // The only method passes any locatable to `work`, which takes hoists.
    let domain = "
    (define (domain loose)
      (:types place locatable - object hoist crate - locatable)
      (:predicates (done ?x - locatable))
      (:task handle :parameters (?x - locatable))
      (:method any :parameters (?x - locatable) :task (handle ?x)
        :ordered-subtasks (and (work ?x)))
      (:action work :parameters (?h - hoist) :precondition () :effect (done ?h)))";
    let problem = "(define (problem p) (:domain loose)
      (:objects crate1 - crate hoist1 - hoist)
      (:htn :ordered-subtasks (and (handle crate1))) (:init))";
    let (d, p) = read(domain, problem);
    assert!(run(&d, &p).plans.is_empty());
    let (d, p) = read(
        domain,
        &problem.replace("(handle crate1)", "(handle hoist1)"),
    );
    assert_eq!(actions(&d, &p), ["(work hoist1)"]);
}

/// Packages are delivered by trucks over a ring of roads; each method leaves
/// its locations free, as the IPC Transport domain does.
const ROADS: &str = "
(define (domain roads)
  (:types location package vehicle - object)
  (:predicates (road ?a ?b - location) (at ?x - object ?l - location)
               (in ?p - package ?v - vehicle))
  (:task deliver :parameters (?p - package ?l - location))
  (:task get_to :parameters (?v - vehicle ?l - location))
  (:method m_deliver :parameters (?p - package ?l1 ?l2 - location ?v - vehicle)
    :task (deliver ?p ?l2)
    :ordered-subtasks (and (get_to ?v ?l1) (pick ?v ?p ?l1) (get_to ?v ?l2) (drop ?v ?p ?l2)))
  (:method m_drive :parameters (?v - vehicle ?l1 ?l2 - location) :task (get_to ?v ?l2)
    :ordered-subtasks (and (drive ?v ?l1 ?l2)))
  (:method m_via :parameters (?v - vehicle ?l2 ?l3 - location) :task (get_to ?v ?l3)
    :ordered-subtasks (and (get_to ?v ?l2) (drive ?v ?l2 ?l3)))
  (:method m_there :parameters (?v - vehicle ?l - location) :task (get_to ?v ?l)
    :ordered-subtasks (and (noop ?v ?l)))
  (:action drive :parameters (?v - vehicle ?a ?b - location)
    :precondition (and (at ?v ?a) (road ?a ?b))
    :effect (and (not (at ?v ?a)) (at ?v ?b)))
  (:action noop :parameters (?v - vehicle ?l - location) :precondition (at ?v ?l) :effect ())
  (:action pick :parameters (?v - vehicle ?p - package ?l - location)
    :precondition (and (at ?v ?l) (at ?p ?l))
    :effect (and (not (at ?p ?l)) (in ?p ?v)))
  (:action drop :parameters (?v - vehicle ?p - package ?l - location)
    :precondition (and (at ?v ?l) (in ?p ?v))
    :effect (and (not (in ?p ?v)) (at ?p ?l))))";

fn ring_problem(size: usize) -> String {
    let locs: Vec<String> = (0..size).map(|i| format!("l{i}")).collect();
    let roads: String = (0..size)
        .map(|i| {
            format!(
                "(road l{i} l{}) (road l{} l{i}) ",
                (i + 1) % size,
                (i + 1) % size
            )
        })
        .collect();
    format!(
        "(define (problem ring) (:domain roads)
          (:objects {} - location p1 p2 - package t1 t2 - vehicle)
          (:htn :ordered-subtasks (and (deliver p1 l{}) (deliver p2 l0)))
          (:init {roads} (at t1 l0) (at t2 l{}) (at p1 l{}) (at p2 l1)))",
        locs.join(" "),
        size / 2,
        size - 1,
        size - 2,
    )
}

#[test]
fn lifted_preconditions_bind_free_parameters_and_cut_the_search() {
    let (d, p) = read(ROADS, &ring_problem(12));
    let out = run(&d, &p);
    let plan = out.plans.first().expect("a plan");
    check_plan(&d, &p, plan).unwrap();
    let steps: Vec<String> = plan.actions().iter().map(|a| a.to_string()).collect();
    // The truck goes to the package (its location bound from `(at ?p ?l1)`,
    // lifted from `pick`) by roads that exist (`(road ?l2 ?l3)`, lifted from
    // `drive`), picks it up, and carries it.
    let has = |verb: &str, rest: &str| {
        steps
            .iter()
            .any(|s| s.starts_with(verb) && s.ends_with(rest))
    };
    assert!(
        has("(pick ", " p1 l10)") && has("(drop ", " p1 l6)"),
        "{steps:?}"
    );
    assert!(
        has("(pick ", " p2 l1)") && has("(drop ", " p2 l0)"),
        "{steps:?}"
    );
    // Trying every location for the package's place and every road's start
    // would take tens of thousands of nodes; with the lifted atoms the search
    // hardly backtracks.
    assert!(out.nodes < 2_000, "{} nodes", out.nodes);
}

#[test]
fn an_unreachable_place_ends_with_no_plan() {
    let problem = ring_problem(6).replace("(road l2 l3) (road l3 l2) ", "");
    let problem = problem.replace("(road l5 l0) (road l0 l5) ", "");
    let problem = problem.replace("(deliver p2 l0)", "(deliver p2 l4)");
    let problem = problem.replace("(at t2 l5)", "(at t2 l0)");
    let problem = problem.replace("(deliver p1 l3)", "");
    let (d, p) = read(ROADS, &problem);
    let out = run(&d, &p);
    assert!(out.plans.is_empty());
    assert!(!out.stop.is_limit(), "the recursion must end by itself");
}

#[test]
fn a_task_done_again_in_the_same_state_is_not_a_loop() {
    let domain = "
    (define (domain twice)
      (:predicates (ready))
      (:task both :parameters ())
      (:task check :parameters ())
      (:method m_both :parameters () :task (both)
        :ordered-subtasks (and (check) (check)))
      (:method m_check :parameters () :task (check) :precondition (ready)
        :ordered-subtasks (and (look)))
      (:action look :parameters () :precondition (ready) :effect ()))";
    let problem = "(define (problem p) (:domain twice)
      (:htn :ordered-subtasks (and (both))) (:init (ready)))";
    let (d, p) = read(domain, problem);
    assert_eq!(actions(&d, &p), ["(look)", "(look)"]);
}

#[test]
fn the_checker_refuses_a_subtask_its_method_does_not_license() {
    let (d, p) = read(ROADS, &ring_problem(6));
    let mut plan = run(&d, &p).plans.remove(0);
    // Make the first pick-up take the other package, in the step and the tree alike.
    let step = plan
        .steps
        .iter()
        .position(|s| s.action.functor() == Some(Symbol::new("pick")))
        .unwrap();
    let swapped = |t: &Term| {
        let mut items = t.items().unwrap().to_vec();
        items[2] = Term::sym("p2");
        Term::list(items)
    };
    plan.steps[step].action = swapped(&plan.steps[step].action);
    for n in &mut plan.nodes {
        if matches!(n.kind, NodeKind::Primitive { step: s } if s == step) {
            n.task = swapped(&n.task);
        }
    }
    let err = check_plan(&d, &p, &plan).unwrap_err().to_string();
    assert!(err.contains("does not"), "{err}");
}

#[test]
fn a_plan_decomposed_thousands_deep_is_checked_and_printed() {
    // Each step reduces `(walk ?from)` to a move and `(walk ?next)`: the
    // tree is as deep as the plan is long.
    let domain = "
    (define (domain chain)
      (:types spot)
      (:predicates (next ?a ?b - spot) (end ?a - spot) (at ?a - spot))
      (:task walk :parameters (?a - spot))
      (:method done :parameters (?a - spot) :task (walk ?a) :precondition (end ?a)
        :ordered-subtasks (and))
      (:method on :parameters (?a ?b - spot) :task (walk ?a) :precondition (next ?a ?b)
        :ordered-subtasks (and (step ?a ?b) (walk ?b)))
      (:action step :parameters (?a ?b - spot) :precondition (at ?a)
        :effect (and (not (at ?a)) (at ?b))))";
    let n = 5_000;
    let spots: String = (0..=n).map(|i| format!("s{i} ")).collect();
    let next: String = (0..n).map(|i| format!("(next s{i} s{}) ", i + 1)).collect();
    let problem = format!(
        "(define (problem p) (:domain chain) (:objects {spots}- spot)
          (:htn :ordered-subtasks (and (walk s0))) (:init (at s0) (end s{n}) {next}))"
    );
    // On a small stack, so that anything recursing once per level overflows.
    std::thread::Builder::new()
        .stack_size(256 << 10)
        .spawn(move || {
            let (d, p) = read(domain, &problem);
            let plan = run(&d, &p).plans.remove(0);
            assert_eq!(plan.steps.len(), n);
            check_plan(&d, &p, &plan).unwrap();
            assert!(plan.to_tree().lines().count() > n);
            assert!(plan.to_ipc().ends_with("<==\n"));
        })
        .unwrap()
        .join()
        .unwrap();
}

#[test]
fn an_initial_task_with_an_argument_of_the_wrong_type_is_an_error() {
    let d = read_hddl_domain(DEPOT, "domain.hddl").unwrap();
    let error = |tasks: &str| {
        d.read_problem(&depot_problem(tasks), "problem.hddl")
            .unwrap_err()
            .to_string()
    };
    let e = error("(t1 (operate crate1))");
    assert!(e.contains("crate1 is a crate, not a place"), "{e}");
    assert!(e.contains("problem.hddl:3:"), "{e}");
    let e = error("(t1 (work crate1))");
    assert!(e.contains("crate1 is a crate, not a hoist"), "{e}");
    let e = error("(t1 (work hoist9))");
    assert!(e.contains("hoist9 is not an object of the problem"), "{e}");
    // A subtype is of its supertypes' types.
    assert!(d
        .read_problem(&depot_problem("(t1 (handle hoist1))"), "problem.hddl")
        .is_ok());
}
