//! Reasoning always stops: every entry point (query, why, why not, derive)
//! takes limits and reports the one it reached with the rule that was growing.

use std::time::Duration;

use candor_kb::{read_term, Context, KbError, Limit, Limits, QueryOptions};

fn kb(text: &str) -> Context {
    let mut kb = Context::new();
    kb.load_str(text, "growth.krf").unwrap();
    kb
}

fn t(text: &str) -> candor_kb::Term {
    read_term(text, "<test>").unwrap()
}

const NAT: &str = "(nat z)\n(<- (nat (s ?x)) (nat ?x))\n";
const NUM: &str = "(num 0)\n(<- (num ?y) (num ?x) (sum ?x 1 ?y))\n";

/// The limit that stopped a run.
fn limit_of(err: &KbError) -> Limit {
    match err {
        KbError::LimitReached { limit, .. } => *limit,
        other => panic!("expected a limit, got {other}"),
    }
}

fn small(limits: Limits) -> QueryOptions {
    QueryOptions {
        limits,
        ..QueryOptions::default()
    }
}

fn facts(n: usize) -> Limits {
    Limits {
        facts: n,
        ..Limits::default()
    }
}

#[test]
fn an_infinite_query_stops_at_the_facts_limit_naming_the_rule() {
    let err = kb(NAT)
        .query_with(&t("(nat ?x)"), &small(facts(50)))
        .unwrap_err();
    let KbError::LimitReached { limit, growing, .. } = &err else {
        panic!("{err}");
    };
    assert_eq!(*limit, Limit::Facts(50));
    assert_eq!(growing.as_deref(), Some("nat at growth.krf:2"), "{err}");
    assert!(
        err.to_string()
            .starts_with("query (nat ?x) stopped: 50 derived facts (limit); the rule growing fastest is nat at growth.krf:2"),
        "{err}"
    );
}

#[test]
fn an_infinite_query_stops_at_the_step_limit() {
    let limits = Limits {
        steps: 2_000,
        ..Limits::default()
    };
    let err = kb(NAT)
        .query_with(&t("(nat ?x)"), &small(limits))
        .unwrap_err();
    assert!(matches!(limit_of(&err), Limit::Steps(2_000)), "{err}");
}

#[test]
fn an_infinite_query_stops_at_the_time_limit() {
    let limits = Limits {
        time: Duration::from_millis(200),
        ..Limits::default()
    };
    let err = kb(NAT)
        .query_with(&t("(nat ?x)"), &small(limits))
        .unwrap_err();
    assert!(matches!(limit_of(&err), Limit::Time(_)), "{err}");
}

#[test]
fn a_query_stops_at_the_memory_limit() {
    // A limit below what the test process already uses: the first reading stops it.
    let limits = Limits {
        memory: 1 << 20,
        ..Limits::default()
    };
    if candor_kb::resident_memory().is_none() {
        return;
    }
    let err = kb(NAT)
        .query_with(&t("(nat ?x)"), &small(limits))
        .unwrap_err();
    assert!(matches!(limit_of(&err), Limit::Memory(_)), "{err}");
}

#[test]
fn derive_of_nat_stops_at_the_facts_limit() {
    let mut kb = kb(NAT);
    let err = kb.derive_with(&facts(1_000)).unwrap_err();
    assert_eq!(
        err.to_string(),
        "derive stopped: 1000 derived facts (limit); the rule growing fastest is nat at growth.krf:2"
    );
}

#[test]
fn derive_of_counting_numbers_stops_at_the_facts_limit() {
    let mut kb = kb(NUM);
    let err = kb.derive_with(&facts(1_000)).unwrap_err();
    assert_eq!(
        err.to_string(),
        "derive stopped: 1000 derived facts (limit); the rule growing fastest is num at growth.krf:2"
    );
    // What was derived before the stop stays, and nothing more.
    assert_eq!(kb.derived_facts().len(), 1_001);
}

#[test]
fn derive_of_counting_numbers_stops_at_the_time_limit() {
    let mut kb = kb(NUM);
    let limits = Limits {
        time: Duration::from_millis(300),
        ..Limits::default()
    };
    let err = kb.derive_with(&limits).unwrap_err();
    assert!(
        matches!(
            err,
            KbError::LimitReached {
                limit: Limit::Time(_),
                ref growing,
                ..
            } if growing.as_deref() == Some("num at growth.krf:2")
        ),
        "{err}"
    );
}

#[test]
fn why_and_why_not_take_limits() {
    let kb = kb(NAT);
    let limits = Limits {
        steps: 1_000,
        ..Limits::default()
    };
    // Proving (nat ?x) tables every natural number, which never ends.
    let err = kb.why_with(&t("(nat ?x)"), &limits).unwrap_err();
    assert!(matches!(err, KbError::LimitReached { .. }), "{err}");
    let err = kb
        .why_not_with(&t("(and (nat ?x) (isa ?x Colour))"), &limits)
        .unwrap_err();
    assert!(matches!(err, KbError::LimitReached { .. }), "{err}");
}

/// A chain of `n` edges with a right-recursive path.
fn right_recursive_chain(n: usize) -> String {
    let mut text: String = (0..n)
        .map(|i| format!("(edge n{i} n{})\n", i + 1))
        .collect();
    text.push_str("(<- (path ?x ?y) (edge ?x ?y))\n(<- (path ?x ?z) (edge ?x ?y) (path ?y ?z))\n");
    text
}

#[test]
fn right_recursion_over_a_long_chain_proves_a_true_goal() {
    // 401 edges nest 401 tabled calls: more than the old depth limit of 2000
    // goals allowed, though the goal is true.
    let kb = kb(&right_recursive_chain(401));
    assert!(kb.holds(&t("(path n0 n401)")).unwrap());
    assert!(kb.why(&t("(path n0 n401)")).unwrap().is_some());
    assert!(!kb.holds(&t("(path n401 n0)")).unwrap());
}

#[test]
fn right_recursion_gives_every_answer() {
    let kb = kb(&right_recursive_chain(40));
    assert_eq!(kb.query(&t("(path n0 ?y)")).unwrap().len(), 40);
}
