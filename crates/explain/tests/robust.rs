//! No query, contrast or placement makes the explainer panic: it answers or
//! returns an error.

mod common;

use common::*;
use proptest::prelude::*;

const FUNCTORS: [&str; 8] = [
    "onDate", "inSlot", "pillAt", "isa", "IsA", "addPill", "flies", "atTime",
];
const ARGS: [&str; 10] = [
    "Levodopa",
    "Wednesday",
    "?x",
    "?y",
    "\"1pm\"",
    "3",
    "appt",
    "Zorblax",
    "noon",
    "(prefers user ?p)",
];

fn query() -> impl Strategy<Value = String> {
    (
        0..FUNCTORS.len(),
        prop::collection::vec(0..ARGS.len(), 0..4),
    )
        .prop_map(|(f, args)| {
            let args: Vec<&str> = args.into_iter().map(|a| ARGS[a]).collect();
            format!("({} {})", FUNCTORS[f], args.join(" "))
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn any_query_is_answered_or_refused(text in query()) {
        let explainer = explainer();
        let kb = state8();
        let plan = paper_plan();
        let query = term(&text);
        let _ = explainer.explain(&kb, &query, &plan, 2);
        let _ = explainer.explain_why_not(&kb, &query, &plan);
        let _ = explainer.judge_placement(&kb, &query, &plan);
    }
}
