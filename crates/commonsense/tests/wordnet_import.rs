//! The WordNet importer on a fixture in WordNet's own format and, where it is
//! installed, on Debian's WordNet 3.0.

use std::path::Path;

use candor_commonsense::{import_wordnet, Index, IndexBuilder};

const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/wordnet");

fn wordnet_index(folder: &Path, dir: &Path) -> Index {
    let mut builder = IndexBuilder::new();
    let summary = import_wordnet(folder, &mut builder).unwrap();
    assert_eq!(summary.malformed, 0, "{summary}");
    let path = dir.join("wordnet.idx");
    builder.write(&path).unwrap();
    Index::open(path).unwrap()
}

fn related(index: &Index, from: &str, relation: &str) -> Vec<String> {
    let concept = index.concept(from).unwrap();
    let relation = index.relation(relation).unwrap();
    index
        .out_edges_by(concept, relation)
        .unwrap()
        .iter()
        .map(|e| index.concept_text(e.end).unwrap().to_string())
        .collect()
}

#[test]
fn pointers_become_relations_between_lemmas() {
    let dir = tempfile::tempdir().unwrap();
    let index = wordnet_index(Path::new(FIXTURE), dir.path());
    assert_eq!(related(&index, "wednesday", "IsA"), ["weekday"]);
    assert_eq!(related(&index, "wed", "IsA"), ["weekday"]);
    assert_eq!(related(&index, "paris", "InstanceOf"), ["city"]);
    assert_eq!(related(&index, "day", "PartOf"), ["hebdomad", "week"]);
    assert_eq!(
        related(&index, "parent", "MemberOf"),
        ["family", "household"]
    );
    assert_eq!(related(&index, "good", "Antonym"), ["bad"]);
    let pill = index.concept("pill").unwrap();
    let medicine = index.concept("medicine").unwrap();
    let path = index.path(pill, medicine, 3, &["IsA"]).unwrap().unwrap();
    assert_eq!(path.edges.len(), 2);
}

#[test]
fn edges_carry_the_wordnet_label_part_of_speech_and_gloss() {
    let dir = tempfile::tempdir().unwrap();
    let index = wordnet_index(Path::new(FIXTURE), dir.path());
    let wednesday = index.concept("wednesday").unwrap();
    let edge = index.out_edges(wednesday).unwrap()[0];
    let details = index.details(&edge).unwrap();
    assert_eq!(details.label, "WordNet");
    assert_eq!(
        details.surface_text,
        Some("the fourth day of the week; the third working day")
    );
    assert_eq!(edge.start_pos.map(|p| p.code()), Some("n"));
    assert_eq!(edge.weight, 2.0);
}

// Ignored, not silently passed, where WordNet is absent: `.ci/run` installs
// it and runs this test with `--ignored`.
#[test]
#[ignore = "needs WordNet 3.0 in /usr/share/wordnet (apt-get install wordnet-base); run with --ignored"]
fn debian_wordnet_takes_wednesday_to_weekday_and_pill_to_medicine() {
    let folder = Path::new("/usr/share/wordnet");
    assert!(
        folder.join("data.noun").exists(),
        "{}/data.noun is missing: install WordNet 3.0 with apt-get install wordnet-base",
        folder.display()
    );
    let dir = tempfile::tempdir().unwrap();
    let mut builder = IndexBuilder::new();
    let summary = import_wordnet(folder, &mut builder).unwrap();
    assert!(summary.edges > 100_000, "{summary}");
    let path = dir.path().join("wn.idx");
    builder.write(&path).unwrap();
    let index = Index::open(&path).unwrap();
    let reaches = |from: &str, to: &str| {
        let target = index.concept(to).unwrap();
        index
            .isa_closure(index.concept(from).unwrap(), 6)
            .unwrap()
            .iter()
            .any(|(c, _)| *c == target)
    };
    assert!(reaches("wednesday", "weekday"));
    assert!(reaches("pill", "medicine"));
}
