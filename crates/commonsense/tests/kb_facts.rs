//! Look-up results as candor-kb facts, asserted into a context.

use candor_commonsense::{assert_facts, import_bundled, ConceptNames, Index, IndexBuilder};
use candor_kb::{read_term, Context, Symbol, Term};

fn bundled(dir: &std::path::Path) -> Index {
    let path = dir.join("core.idx");
    let mut builder = IndexBuilder::new();
    import_bundled(&mut builder).unwrap();
    builder.write(&path).unwrap();
    Index::open(path).unwrap()
}

#[test]
fn isa_facts_use_the_kbs_constants_and_carry_conceptnet_and_weight() {
    let dir = tempfile::tempdir().unwrap();
    let index = bundled(dir.path());
    let names = ConceptNames::for_symbols(["Wednesday", "PhysicalTherapy"].map(Symbol::new));
    let wednesday = index
        .concept(&names.text_of(&Term::sym("Wednesday")).unwrap())
        .unwrap();
    let facts = index
        .facts_about(wednesday, &["IsA"], 0.0, 10, &names)
        .unwrap();
    let printed: Vec<String> = facts.iter().map(|f| f.term.to_string()).collect();
    assert_eq!(printed[0], "(IsA Wednesday weekday)");
    assert!(printed.contains(&"(IsA Wednesday day)".to_string()));
    assert!(printed.contains(&"(IsA Wednesday |business day|)".to_string()));
    assert_eq!(facts[0].source.label.as_str(), "ConceptNet");
    assert_eq!(facts[0].source.weight, Some(3.46));

    let mut kb = Context::new();
    assert_eq!(assert_facts(&mut kb, &facts).unwrap(), facts.len());
    let fact = read_term("(IsA Wednesday weekday)", "<test>").unwrap();
    assert!(kb.contains(&fact));
    assert_eq!(kb.supports(&fact)[0].label().as_str(), "ConceptNet");

    let therapy = index
        .concept(&names.text_of(&Term::sym("PhysicalTherapy")).unwrap())
        .unwrap();
    let facts = index
        .facts_about(therapy, &["IsA"], 2.0, 1, &names)
        .unwrap();
    assert_eq!(facts.len(), 1);
    assert_eq!(facts[0].term.to_string(), "(IsA PhysicalTherapy therapy)");
}

#[test]
fn clock_times_and_locations_become_facts() {
    let dir = tempfile::tempdir().unwrap();
    let index = bundled(dir.path());
    let mut names = ConceptNames::new();
    names.alias("1pm", Term::string("1pm"));
    let one_pm = index.concept("1pm").unwrap();
    let facts = index.facts_about(one_pm, &["IsA"], 2.0, 5, &names).unwrap();
    assert_eq!(facts[0].term.to_string(), "(IsA \"1pm\" afternoon)");
    let pill = index.concept("pill").unwrap();
    let facts = index
        .facts_about(pill, &["AtLocation"], 0.0, 10, &names)
        .unwrap();
    assert!(facts
        .iter()
        .any(|f| f.term.to_string() == "(AtLocation pill cabinet)"));
}

#[test]
fn kb_terms_find_their_facts_and_unknown_ones_find_none() {
    let dir = tempfile::tempdir().unwrap();
    let index = bundled(dir.path());
    let names = ConceptNames::for_symbols(["Levodopa", "Wednesday"].map(Symbol::new));
    let facts = index
        .facts_for(&Term::sym("Levodopa"), &["IsA"], 0.0, 10, &names)
        .unwrap();
    let printed: Vec<String> = facts.iter().map(|f| f.term.to_string()).collect();
    assert_eq!(printed[0], "(IsA Levodopa medication)");
    assert!(printed.contains(&"(IsA Levodopa pill)".to_string()));
    let none = index
        .facts_for(&Term::sym("Zeppelin"), &[], 0.0, 10, &names)
        .unwrap();
    assert!(none.is_empty());
}
