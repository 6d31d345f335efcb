//! Properties over random input: the printer and reader agree, and the
//! reader never panics.

use std::sync::Arc;

use candor_kb::{read_knowledge, read_term, read_terms, Decimal, Symbol, Term};
use proptest::prelude::*;

fn symbol_text() -> impl Strategy<Value = String> {
    prop_oneof![
        "[A-Za-z][A-Za-z0-9_-]{0,8}",
        // Names that need quoting: spaces, digits first, bars and quotes.
        "[a-z 0-9|\"\\\\()?;]{1,8}",
    ]
}

fn term() -> impl Strategy<Value = Term> {
    let leaf = prop_oneof![
        symbol_text().prop_map(|s| Term::Sym(Symbol::new(&s))),
        "[a-z][a-z0-9]{0,5}".prop_map(|s| Term::var(&s)),
        any::<i64>().prop_map(Term::Int),
        any::<f64>()
            .prop_filter_map("finite", Decimal::new)
            .prop_map(Term::Dec),
        "[ -~\n\t]{0,10}".prop_map(|s| Term::string(&s)),
    ];
    leaf.prop_recursive(4, 32, 5, |inner| {
        prop::collection::vec(inner, 0..5).prop_map(|items| Term::List(Arc::from(items)))
    })
}

proptest! {
    #[test]
    fn reading_the_printed_form_gives_the_term_back(t in term()) {
        let printed = t.to_string();
        let read = read_term(&printed, "<prop>").unwrap();
        prop_assert_eq!(&read, &t);
        prop_assert_eq!(read.to_string(), printed);
    }

    #[test]
    fn the_reader_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = read_terms(&text, "<bytes>");
        let _ = read_knowledge(&text, "<bytes>");
    }

    #[test]
    fn the_reader_never_panics_on_near_krf(text in "[()?\"|;\\\\ a-z0-9.<>-]{0,80}") {
        let _ = read_terms(&text, "<krf>");
        let _ = read_knowledge(&text, "<krf>");
    }

    #[test]
    fn the_lisp_reader_never_panics(text in "[()'`#|;\"\\\\ .a-z0-9\n]{0,120}") {
        let _ = candor_kb::sexpr::read_sexprs(&text, "<lisp>");
    }

    #[test]
    fn the_lisp_reader_never_panics_on_bytes(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        let _ = candor_kb::sexpr::read_sexprs(&String::from_utf8_lossy(&bytes), "<bytes>");
    }
}

/// Rules over `e/2` and `f/1`: recursion both ways, negation, a join.
const RULES: &[&str] = &[
    "(<- (p ?x ?y) (e ?x ?y))",
    "(<- (p ?x ?z) (p ?x ?y) (e ?y ?z))",
    "(<- (p ?x ?z) (e ?x ?y) (p ?y ?z))",
    "(<- (q ?x) (p ?x ?x))",
    "(<- (r ?x ?y) (p ?x ?y) (not (e ?y ?x)))",
    "(<- (s ?x) (f ?x) (not (q ?x)))",
    "(<- (t ?x ?y) (p ?x ?y) (p ?y ?x))",
];
const DERIVED: &[&str] = &["(p ?a ?b)", "(q ?a)", "(r ?a ?b)", "(s ?a)", "(t ?a ?b)"];

fn program(edges: &[(u8, u8)], marks: &[u8], rules: &[bool]) -> String {
    let mut text = String::new();
    for (a, b) in edges {
        text.push_str(&format!("(e n{a} n{b})\n"));
    }
    for m in marks {
        text.push_str(&format!("(f n{m})\n"));
    }
    for (rule, on) in RULES.iter().zip(rules) {
        if *on {
            text.push_str(rule);
            text.push('\n');
        }
    }
    text
}

fn stored(kb: &candor_kb::Context, pattern: &str) -> Vec<String> {
    let goal = read_term(pattern, "<p>").unwrap();
    let pred = candor_kb::Pred::of(&goal).unwrap();
    let mut out = Vec::new();
    let _ = kb.for_each_fact(pred, &[], &mut |_, t| {
        out.push(t.to_string());
        std::ops::ControlFlow::Continue(())
    });
    out.sort();
    out.dedup();
    out
}

fn proved(kb: &candor_kb::Context, pattern: &str) -> Vec<String> {
    let goal = read_term(pattern, "<p>").unwrap();
    let mut out: Vec<String> = kb
        .query(&goal)
        .unwrap()
        .iter()
        .map(|a| {
            let (x, y) = (a.binding("a").cloned(), a.binding("b").cloned());
            let name = goal.functor().unwrap();
            match y {
                Some(y) => format!("({name} {} {y})", x.unwrap()),
                None => format!("({name} {})", x.unwrap()),
            }
        })
        .collect();
    out.sort();
    out.dedup();
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Forward chaining stores exactly what backward chaining proves.
    #[test]
    fn forward_and_backward_chaining_agree(
        edges in prop::collection::vec((0u8..5, 0u8..5), 0..9),
        marks in prop::collection::vec(0u8..5, 0..4),
        rules in prop::collection::vec(any::<bool>(), RULES.len()),
    ) {
        let text = program(&edges, &marks, &rules);
        let mut backward = candor_kb::Context::new();
        backward.load_str(&text, "<program>").unwrap();
        let mut forward = backward.clone();
        forward.derive().unwrap();
        for pattern in DERIVED {
            prop_assert_eq!(stored(&forward, pattern), proved(&backward, pattern), "{} in\n{}", pattern, text);
        }
    }

    /// After a retraction, truth maintenance leaves exactly what deriving
    /// from scratch without the fact gives.
    #[test]
    fn truth_maintenance_matches_recomputation(
        edges in prop::collection::vec((0u8..5, 0u8..5), 1..9),
        marks in prop::collection::vec(0u8..5, 0..4),
        rules in prop::collection::vec(any::<bool>(), RULES.len()),
        pick in any::<prop::sample::Index>(),
    ) {
        let mut kb = candor_kb::Context::new();
        kb.load_str(&program(&edges, &marks, &rules), "<program>").unwrap();
        kb.derive().unwrap();
        let gone = edges[pick.index(edges.len())];
        let fact = read_term(&format!("(e n{} n{})", gone.0, gone.1), "<p>").unwrap();
        prop_assert!(kb.retract(&fact));
        // Retracting may make negated premises true; deriving again adds those.
        kb.derive().unwrap();
        let rest: Vec<(u8, u8)> = edges.iter().copied().filter(|e| *e != gone).collect();
        let mut fresh = candor_kb::Context::new();
        fresh.load_str(&program(&rest, &marks, &rules), "<program>").unwrap();
        fresh.derive().unwrap();
        for pattern in DERIVED.iter().chain(["(e ?a ?b)"].iter()) {
            prop_assert_eq!(stored(&kb, pattern), stored(&fresh, pattern), "{} after retracting {}", pattern, fact);
        }
    }
}
