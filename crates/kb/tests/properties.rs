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
}
