//! SHOP3's logistics and depots examples: Candor finds a valid plan for
//! every problem; how many are SHOP3's plan exactly, or its steps in
//! another order, is asserted as measured.

use std::path::Path;

use candor_htn::check::check_plan;
use candor_htn::sexpr::{read_all, Case};
use candor_htn::shop::read_shop;
use candor_htn::{plan, Domain, Options, Problem, State};
use candor_kb::Symbol;

fn data(rel: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/shop3")
        .join(rel);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn domain(rel: &str) -> Domain {
    let mut file = read_shop(&data(rel), rel, Case::Fold).unwrap();
    file.domains.remove(0)
}

/// SHOP3's plans, without its `!!` bookkeeping steps, in upper case, with
/// the problem's name when the file gives it.
fn expected(rel: &str) -> Vec<(Option<String>, Vec<String>)> {
    let forms = read_all(&data(rel), rel, Case::Fold).unwrap();
    let plans = forms[0].list().unwrap();
    plans
        .iter()
        .map(|p| {
            let items = p.list().unwrap();
            (
                items.first().and_then(|s| s.sym()).map(str::to_string),
                items
                    .iter()
                    .filter(|s| s.list().is_some())
                    .map(|s| s.to_term())
                    .filter(|t| !t.functor().is_some_and(|f| f.as_str().starts_with("!!")))
                    .map(|t| t.to_string().to_uppercase())
                    .collect(),
            )
        })
        .collect()
}

fn solve(domain: &Domain, problem: &Problem) -> Vec<String> {
    let state = State::new(
        problem
            .facts
            .iter()
            .map(|f| (f.clone(), Symbol::new("Given"))),
    );
    let outcome = plan(domain, problem, state, &Options::default());
    let found = outcome
        .plans
        .first()
        .unwrap_or_else(|| panic!("{}: {:?}", problem.name, outcome.failure_message()));
    check_plan(domain, problem, found).unwrap_or_else(|e| panic!("{}: {e}", problem.name));
    found
        .actions()
        .iter()
        .map(|t| t.to_string().to_uppercase())
        .collect()
}

/// How Candor's plans compare with SHOP3's.
#[derive(Debug, PartialEq, Eq)]
struct Agreement {
    /// The same steps in the same order.
    equal: usize,
    /// The same steps in another order.
    permutations: usize,
    /// Problems.
    total: usize,
}

fn run(domain_file: &str, problem_files: &[String], plans_file: &str) -> Agreement {
    let dom = domain(domain_file);
    let want = expected(plans_file);
    let mut problems = Vec::new();
    for f in problem_files {
        problems.extend(read_shop(&data(f), f, Case::Fold).unwrap().problems);
    }
    assert_eq!(problems.len(), want.len(), "one expected plan per problem");
    let mut same = 0;
    let mut permutations = 0;
    for (i, p) in problems.iter().enumerate() {
        let w = match want
            .iter()
            .find(|(n, _)| n.as_deref() == Some(p.name.as_str()))
        {
            Some((_, w)) => w,
            None => &want[i].1,
        };
        let got = solve(&dom, p);
        if &got == w {
            same += 1;
        } else {
            let (mut a, mut b) = (got.clone(), w.clone());
            a.sort();
            b.sort();
            if a == b {
                permutations += 1;
            }
            let at = got.iter().zip(w).position(|(a, b)| a != b).unwrap_or(0);
            eprintln!(
                "{}: differs from SHOP3 at step {at} of {}: {:?} vs {:?}",
                p.name,
                w.len(),
                got.get(at..at + 3),
                w.get(at..at + 3)
            );
        }
    }
    Agreement {
        equal: same,
        permutations,
        total: problems.len(),
    }
}

#[test]
fn logistics_plans_are_valid_and_match_shop3() {
    let files: Vec<String> = [15, 20, 25, 30, 35, 40, 45, 50, 55, 60]
        .iter()
        .map(|n| format!("logistic/Log_ran_problems_{n}.shop"))
        .collect();
    let agreement = run("logistic/logistic.shop", &files, "logistic/plans.sexp");
    eprintln!("logistics: {agreement:?}");
    // Every plan is valid (checked in `solve`). SHOP3 interleaves the
    // problems' :unordered deliveries in an order Candor does not
    // reproduce: one plan is SHOP3's, three more are its steps in another
    // order, and the rest deliver in another order with other steps.
    assert_eq!(
        agreement,
        Agreement {
            equal: 1,
            permutations: 3,
            total: 100
        }
    );
}

#[test]
fn depots_plans_are_valid_and_match_shop3() {
    let files: Vec<String> = (1..=22)
        .map(|n| format!("depots/pfile{n:02}.shop"))
        .collect();
    let agreement = run("depots/depots.shop", &files, "depots/plans.sexp");
    assert_eq!(
        agreement,
        Agreement {
            equal: 22,
            permutations: 0,
            total: 22
        }
    );
}
