//! Rules, built-ins, forward chaining, truth maintenance and contexts, as a
//! user of the knowledge base sees them.

use std::sync::Arc;

use candor_kb::{read_term, Context, KbError, Limits, QueryOptions};

fn kb(text: &str) -> Context {
    let mut kb = Context::new();
    kb.load_str(text, "<test>").unwrap();
    kb
}

fn t(text: &str) -> candor_kb::Term {
    read_term(text, "<test>").unwrap()
}

fn answers(kb: &Context, goal: &str, var: &str) -> Vec<String> {
    let mut out: Vec<String> = kb
        .query(&t(goal))
        .unwrap()
        .iter()
        .map(|a| a.binding(var).unwrap().to_string())
        .collect();
    out.sort();
    out
}

const GRAPH: &str = "(edge a b) (edge b c) (edge c d)
    (<- (path ?x ?y) (edge ?x ?y))
    (<- (path ?x ?z) (path ?x ?y) (edge ?y ?z))";

#[test]
fn left_recursion_terminates_by_tabling() {
    let kb = kb(GRAPH);
    assert_eq!(answers(&kb, "(path a ?y)", "y"), ["b", "c", "d"]);
    assert_eq!(answers(&kb, "(path ?x d)", "x"), ["a", "b", "c"]);
}

#[test]
fn forward_chaining_reaches_the_fixpoint_with_justifications() {
    let mut kb = kb(GRAPH);
    let report = kb.derive().unwrap();
    assert_eq!(report.derived, 6);
    let why = kb.why(&t("(path a d)")).unwrap().unwrap();
    assert_eq!(why.label.as_str(), "Rule fired");
    let mut text = String::new();
    why.write_tree(&mut text, 0).unwrap();
    assert!(text.contains("(edge c d)  [Given]"), "{text}");
    assert!(text.contains("(edge a b)  [Given]"), "{text}");
    // Running again derives nothing new.
    assert_eq!(kb.derive().unwrap().derived, 0);
}

#[test]
fn retraction_withdraws_what_lost_its_support() {
    let mut kb = kb(GRAPH);
    kb.derive().unwrap();
    assert!(kb.retract(&t("(edge b c)")));
    assert!(kb.contains(&t("(path a b)")));
    assert!(!kb.contains(&t("(path a c)")));
    assert!(!kb.contains(&t("(path a d)")));
    assert!(kb.contains(&t("(path c d)")));
}

#[test]
fn a_fact_with_two_justifications_survives_losing_one() {
    let mut kb = kb("(p a) (q a) (<- (r ?x) (p ?x)) (<- (r ?x) (q ?x))");
    kb.derive().unwrap();
    assert!(kb.retract(&t("(p a)")));
    assert!(kb.contains(&t("(r a)")));
    assert!(kb.retract(&t("(q a)")));
    assert!(!kb.contains(&t("(r a)")));
}

#[test]
fn stratified_negation_and_its_maintenance() {
    let mut kb = kb("(pill a) (pill b) (placed a) (<- (missing ?x) (pill ?x) (not (placed ?x)))");
    kb.derive().unwrap();
    assert!(kb.contains(&t("(missing b)")));
    assert!(!kb.contains(&t("(missing a)")));
    // Placing b withdraws (missing b), which rested on b's absence.
    kb.load_str("(placed b)", "<more>").unwrap();
    assert!(!kb.contains(&t("(missing b)")));
    assert_eq!(answers(&kb, "(missing ?x)", "x"), Vec::<String>::new());
}

#[test]
fn negation_through_recursion_is_rejected() {
    let mut kb = kb("(<- (p ?x) (q ?x) (not (p ?x))) (q a)");
    let err = kb.derive().unwrap_err();
    assert!(matches!(err, KbError::NotStratifiable { .. }), "{err}");
    assert!(err.to_string().contains("p/1 -> not p/1"), "{err}");
    assert!(kb.query(&t("(p ?x)")).is_err());
}

#[test]
fn cyclic_genls_is_rejected_and_nothing_is_loaded() {
    let mut kb = Context::new();
    let err = kb
        .load_str("(genls A B)\n(genls B C)\n(genls C A)", "cyc.krf")
        .unwrap_err();
    let text = err.to_string();
    assert!(text.contains("cyc.krf:3:1"), "{text}");
    assert!(
        text.contains("cyclic genls: A -> B -> C -> A") || text.contains("C -> A -> B -> C"),
        "{text}"
    );
    assert!(kb.facts().is_empty(), "a failed load adds nothing");
}

#[test]
fn isa_climbs_genls() {
    let kb = kb("(isa appt PhysicalTherapy) (genls PhysicalTherapy PhysicalActivity) (genls PhysicalActivity Activity)");
    assert_eq!(
        answers(&kb, "(isa appt ?c)", "c"),
        ["Activity", "PhysicalActivity", "PhysicalTherapy"]
    );
    let answer = kb.first_answer(&t("(isa appt Activity)")).unwrap().unwrap();
    let trace = answer.proofs[0].trace();
    assert!(
        trace.contains("(genls PhysicalActivity Activity)", "Given"),
        "{trace}"
    );
    assert!(
        trace.contains("(isa appt PhysicalTherapy)", "Given"),
        "{trace}"
    );
}

#[test]
fn arithmetic_in_the_papers_order() {
    let kb = kb("(slot 2)");
    assert_eq!(
        answers(&kb, "(and (slot ?a) (difference ?a ?b 1))", "b"),
        ["1"]
    );
    assert_eq!(answers(&kb, "(difference ?c 1 1)", "c"), ["2"]);
    assert_eq!(answers(&kb, "(sum 2 3 ?c)", "c"), ["5"]);
    assert_eq!(answers(&kb, "(product 2 ?b 6)", "b"), ["3"]);
    assert_eq!(answers(&kb, "(quotient 7 2 ?c)", "c"), ["3.5"]);
    assert_eq!(answers(&kb, "(member ?x (a b))", "x"), ["a", "b"]);
    assert!(kb
        .holds(&t("(and (< 1 2) (>= 2 2) (different a b))"))
        .unwrap());
    assert!(!kb.holds(&t("(= a b)")).unwrap());
    assert_eq!(answers(&kb, "(clockHour \"8:30pm\" ?h)", "h"), ["20.5"]);
}

#[test]
fn unbound_arithmetic_and_bad_arguments_are_clear_errors() {
    let kb = kb("(slot 2)");
    let err = kb.query(&t("(sum ?a ?b 3)")).unwrap_err().to_string();
    assert!(
        err.contains("needs two of its three arguments bound"),
        "{err}"
    );
    let err = kb.query(&t("(< a 3)")).unwrap_err().to_string();
    assert!(err.contains("a is not one"), "{err}");
    let err = kb
        .query(&t("(clockHour \"soon\" ?h)"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("is not a clock time"), "{err}");
    let err = kb.query(&t("(!= 1 2)")).unwrap_err().to_string();
    assert!(err.contains("is not a built-in"), "{err}");
    let err = kb.query(&t("(difference 1 2)")).unwrap_err().to_string();
    assert!(err.contains("takes 3 arguments, not 2"), "{err}");
}

#[test]
fn runaway_recursion_hits_a_limit_not_a_hang() {
    // Non-tabled growth: each call builds a bigger term.
    let kb = kb("(<- (grow ?x) (grow (s ?x)))");
    let options = QueryOptions {
        limits: Limits {
            steps: 5_000,
            ..Limits::default()
        },
        ..QueryOptions::default()
    };
    let err = kb.query_with(&t("(grow z)"), &options).unwrap_err();
    assert!(matches!(err, KbError::LimitReached { .. }), "{err}");
}

#[test]
fn answer_limit_is_an_error() {
    let kb = kb("(n 1) (n 2) (n 3)");
    let options = QueryOptions {
        max_answers: 2,
        ..QueryOptions::default()
    };
    let err = kb.query_with(&t("(n ?x)"), &options).unwrap_err();
    assert!(err.to_string().contains("2 answers (limit)"), "{err}");
}

#[test]
fn why_not_names_the_first_missing_premise() {
    let kb = kb("(takenBeforeActivity Levodopa) (<- (needsSlot ?m) (takenBeforeActivity ?m) (activityAt ?a ?day))");
    let why = kb.why_not(&t("(needsSlot Levodopa)")).unwrap().unwrap();
    assert_eq!(why.failed.to_string(), "(activityAt ?a_0 ?day_0)");
    assert!(
        why.reason.contains("nothing is known about activityAt/2"),
        "{}",
        why.reason
    );
    assert!(kb
        .why_not(&t("(takenBeforeActivity Levodopa)"))
        .unwrap()
        .is_none());
}

#[test]
fn a_fact_asserted_twice_is_one_fact_with_both_sources() {
    let mut kb = kb("(source \"calendar\") (onDay appt Wednesday)");
    kb.load_str("(source \"Observed\") (onDay appt Wednesday)", "<b>")
        .unwrap();
    assert_eq!(kb.facts().len(), 1);
    let labels: Vec<String> = kb
        .supports(&t("(onDay appt Wednesday)"))
        .iter()
        .map(|s| s.label().to_string())
        .collect();
    assert_eq!(labels, ["calendar", "Observed"]);
}

#[test]
fn child_contexts_add_and_retract_without_touching_the_parent() {
    let parent = Arc::new(kb(
        "(pillAt Levodopa Wednesday noon) (pillAt VitaminD Monday morning)",
    ));
    let mut child = Context::child(&parent);
    assert!(child.retract(&t("(pillAt Levodopa Wednesday noon)")));
    child
        .load_str("(pillAt Levodopa Wednesday morning)", "<child>")
        .unwrap();
    assert_eq!(
        answers(&child, "(pillAt Levodopa Wednesday ?s)", "s"),
        ["morning"]
    );
    assert_eq!(answers(&child, "(pillAt VitaminD ?d ?s)", "d"), ["Monday"]);
    assert_eq!(
        answers(&parent, "(pillAt Levodopa Wednesday ?s)", "s"),
        ["noon"]
    );
    drop(child);
    assert_eq!(
        answers(&parent, "(pillAt Levodopa Wednesday ?s)", "s"),
        ["noon"]
    );
}

#[test]
fn checkpoints_roll_back_every_change() {
    let mut kb = kb("(at a 1)");
    let mark = kb.checkpoint();
    kb.retract(&t("(at a 1)"));
    kb.load_str("(at a 2) (at b 3)", "<step>").unwrap();
    assert_eq!(answers(&kb, "(at ?x ?n)", "n"), ["2", "3"]);
    kb.rollback(mark);
    assert_eq!(answers(&kb, "(at ?x ?n)", "n"), ["1"]);
}

#[test]
fn lookups_use_any_bound_argument() {
    let mut text = String::new();
    for i in 0..2000 {
        text.push_str(&format!("(edge n{i} n{})\n", i + 1));
    }
    let kb = kb(&text);
    assert_eq!(answers(&kb, "(edge ?x n1500)", "x"), ["n1499"]);
    assert_eq!(answers(&kb, "(edge n7 ?y)", "y"), ["n8"]);
}

#[test]
fn count_gives_the_number_of_distinct_solutions() {
    let kb = kb("(pillAt L Wed morning) (pillAt L Wed noon) (pillAt L Fri evening) (maxPerDay L 1)
        (<- (tooMany ?m ?d) (maxPerDay ?m ?max) (pillAt ?m ?d ?s) (count ?n (pillAt ?m ?d ?any)) (> ?n ?max))");
    assert_eq!(answers(&kb, "(count ?n (pillAt L Wed ?s))", "n"), ["2"]);
    assert_eq!(answers(&kb, "(count ?n (pillAt L Sat ?s))", "n"), ["0"]);
    assert_eq!(answers(&kb, "(tooMany L ?d)", "d"), ["Wed"]);
    let mut forward = kb.clone();
    forward.derive().unwrap();
    assert!(forward.contains(&t("(tooMany L Wed)")));
    assert!(!forward.contains(&t("(tooMany L Fri)")));
}
