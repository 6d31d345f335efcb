//! What the planner tests share: planning a problem from its own facts, and
//! the checked actions of its first plan.

use candor_htn::check::check_plan;
use candor_htn::{plan, Domain, Options, Outcome, Problem, State};
use candor_kb::Symbol;

/// Plans `problem` from its own facts.
pub fn run(domain: &Domain, problem: &Problem, options: &Options) -> Outcome {
    let state = State::new(
        problem
            .facts
            .iter()
            .map(|f| (f.clone(), Symbol::new("Given"))),
    );
    plan(domain, problem, state, options)
}

/// The actions of the first plan, after the checker has accepted it.
pub fn first(domain: &Domain, problem: &Problem) -> Vec<String> {
    let out = run(domain, problem, &Options::default());
    let p = out
        .plans
        .first()
        .unwrap_or_else(|| panic!("{:?}", out.failure_message()));
    check_plan(domain, problem, p).unwrap();
    p.actions().iter().map(|a| a.to_string()).collect()
}
