//! The index file: look-ups, merging, and refusing damaged files clearly.

use std::path::{Path, PathBuf};

use candor_commonsense::{import_bundled, import_wordnet, CommonsenseError, Index, IndexBuilder};

const WORDNET: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/wordnet");

fn bundled_index(dir: &Path) -> PathBuf {
    let path = dir.join("core.idx");
    let mut builder = IndexBuilder::new();
    let summary = import_bundled(&mut builder).unwrap();
    assert_eq!(summary.malformed, 0, "{summary}");
    builder.write(&path).unwrap();
    path
}

fn names(index: &Index, found: &[(candor_commonsense::ConceptId, usize)]) -> Vec<String> {
    found
        .iter()
        .map(|(c, _)| index.concept_text(*c).unwrap().to_string())
        .collect()
}

#[test]
fn out_and_in_edges_by_relation() {
    let dir = tempfile::tempdir().unwrap();
    let index = Index::open(bundled_index(dir.path())).unwrap();
    let pill = index.concept("pill").unwrap();
    let at = index.relation("AtLocation").unwrap();
    let places: Vec<&str> = index
        .out_edges_by(pill, at)
        .unwrap()
        .iter()
        .map(|e| index.concept_text(e.end).unwrap())
        .collect();
    assert!(places.contains(&"cabinet") && places.contains(&"pill organizer"));
    let out = index.out_edges(pill).unwrap();
    assert!(out.len() > places.len());
    // Out-edges come grouped by relation.
    let relations: Vec<u16> = out.iter().map(|e| e.relation.0).collect();
    let mut sorted = relations.clone();
    sorted.sort();
    assert_eq!(relations, sorted);
    let weekday = index.concept("weekday").unwrap();
    let isa = index.relation("IsA").unwrap();
    let days: Vec<&str> = index
        .in_edges_by(weekday, isa)
        .unwrap()
        .iter()
        .map(|e| index.concept_text(e.start).unwrap())
        .collect();
    assert_eq!(
        days,
        ["friday", "monday", "thursday", "tuesday", "wednesday"]
    );
    assert!(index.concept("no such concept").is_none());
}

#[test]
fn isa_closure_reaches_the_parents_of_parents() {
    let dir = tempfile::tempdir().unwrap();
    let index = Index::open(bundled_index(dir.path())).unwrap();
    let wednesday = index.concept("Wednesday").unwrap();
    let one = names(&index, &index.isa_closure(wednesday, 1).unwrap());
    assert!(one.contains(&"weekday".to_string()) && one.contains(&"day".to_string()));
    assert!(!one.contains(&"unit of time".to_string()));
    let three = index.isa_closure(wednesday, 3).unwrap();
    assert!(names(&index, &three).contains(&"unit of time".to_string()));
    let unit = index.concept("unit of time").unwrap();
    assert_eq!(three.iter().find(|(c, _)| *c == unit).unwrap().1, 2);
    let one_pm = index.concept("1pm").unwrap();
    assert!(
        names(&index, &index.isa_closure(one_pm, 1).unwrap()).contains(&"afternoon".to_string())
    );
}

#[test]
fn path_is_shortest_by_hops_then_heaviest() {
    let dir = tempfile::tempdir().unwrap();
    let index = Index::open(bundled_index(dir.path())).unwrap();
    let c = |t: &str| index.concept(t).unwrap();
    let direct = index
        .path(c("wednesday"), c("day"), 4, &["IsA"])
        .unwrap()
        .unwrap();
    assert_eq!(direct.edges.len(), 1);
    // levodopa IsA medication IsA medicine (2.83 + 2.0) beats levodopa IsA pill IsA medicine (1.0 + 3.46).
    let path = index
        .path(c("levodopa"), c("medicine"), 4, &["IsA"])
        .unwrap()
        .unwrap();
    let via: Vec<&str> = path
        .edges
        .iter()
        .map(|e| index.concept_text(e.end).unwrap())
        .collect();
    assert_eq!(via, ["medication", "medicine"]);
    assert!((path.weight - 4.83).abs() < 1e-4);
    assert!(index
        .path(c("levodopa"), c("medicine"), 1, &["IsA"])
        .unwrap()
        .is_none());
    assert!(index
        .path(c("pill"), c("cabinet"), 3, &["IsA"])
        .unwrap()
        .is_none());
    assert_eq!(
        index
            .path(c("pill"), c("cabinet"), 3, &[])
            .unwrap()
            .unwrap()
            .edges
            .len(),
        1
    );
    assert!(index
        .path(c("pill"), c("pill"), 3, &[])
        .unwrap()
        .unwrap()
        .edges
        .is_empty());
}

#[test]
fn sources_merge_into_one_index() {
    let dir = tempfile::tempdir().unwrap();
    let core = Index::open(bundled_index(dir.path())).unwrap();
    let mut builder = IndexBuilder::new();
    builder.add_index(&core).unwrap();
    import_wordnet(Path::new(WORDNET), &mut builder).unwrap();
    let merged_path = dir.path().join("merged.idx");
    let stats = builder.write(&merged_path).unwrap();
    let merged = Index::open(&merged_path).unwrap();
    assert_eq!(stats.edges as usize, merged.edge_count());
    assert!(merged.edge_count() > core.edge_count());
    let wednesday = merged.concept("wednesday").unwrap();
    let isa = merged.relation("IsA").unwrap();
    let labels: Vec<&str> = merged
        .out_edges_by(wednesday, isa)
        .unwrap()
        .iter()
        .filter(|e| merged.concept_text(e.end).unwrap() == "weekday")
        .map(|e| merged.label(e).unwrap())
        .collect();
    assert_eq!(labels.len(), 2);
    assert!(labels.contains(&"ConceptNet") && labels.contains(&"WordNet"));
}

fn rewrite(path: &Path, change: impl FnOnce(&mut Vec<u8>)) -> PathBuf {
    let mut bytes = std::fs::read(path).unwrap();
    change(&mut bytes);
    let out = path.with_extension("damaged");
    std::fs::write(&out, bytes).unwrap();
    out
}

#[test]
fn a_truncated_index_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = bundled_index(dir.path());
    let cut = rewrite(&path, |b| b.truncate(b.len() / 2));
    let err = Index::open(&cut).unwrap_err();
    assert!(matches!(err, CommonsenseError::Truncated { .. }), "{err}");
    assert!(err.to_string().contains("truncated"));
    let tiny = rewrite(&path, |b| b.truncate(20));
    assert!(matches!(
        Index::open(&tiny).unwrap_err(),
        CommonsenseError::Truncated { .. }
    ));
}

#[test]
fn another_version_is_refused_with_the_way_out() {
    let dir = tempfile::tempdir().unwrap();
    let path = bundled_index(dir.path());
    let old = rewrite(&path, |b| b[8..12].copy_from_slice(&7u32.to_le_bytes()));
    let err = Index::open(&old).unwrap_err();
    assert!(
        matches!(err, CommonsenseError::WrongVersion { found: 7, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("rebuild"));
}

#[test]
fn other_files_are_not_taken_for_indexes() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("x.idx");
    std::fs::write(&csv, vec![b'a'; 4096]).unwrap();
    assert!(matches!(
        Index::open(&csv).unwrap_err(),
        CommonsenseError::NotAnIndex { .. }
    ));
    std::fs::write(&csv, b"").unwrap();
    assert!(matches!(
        Index::open(&csv).unwrap_err(),
        CommonsenseError::NotAnIndex { .. }
    ));
    assert!(matches!(
        Index::open(dir.path().join("missing.idx")).unwrap_err(),
        CommonsenseError::Io { .. }
    ));
}

#[test]
fn a_damaged_header_or_data_is_reported_as_corrupt() {
    let dir = tempfile::tempdir().unwrap();
    let path = bundled_index(dir.path());
    let header = rewrite(&path, |b| b[44] ^= 0x40);
    let err = Index::open(&header).unwrap_err();
    assert!(matches!(err, CommonsenseError::Corrupt { .. }), "{err}");
    assert!(err.to_string().contains("header checksum"));
    let len = std::fs::metadata(&path).unwrap().len() as usize;
    let data = rewrite(&path, |b| b[len - 3] ^= 0x01);
    let err = Index::open(&data).and_then(|i| i.verify()).unwrap_err();
    assert!(err.to_string().contains("checksum mismatch"), "{err}");
    let longer = rewrite(&path, |b| b.extend_from_slice(b"junk"));
    assert!(matches!(
        Index::open(&longer).unwrap_err(),
        CommonsenseError::Corrupt { .. }
    ));
}

/// Damage one byte at a time after the header; whatever opens must answer
/// every look-up with a result or an error, never a panic.
#[test]
fn damaged_data_never_panics_a_reader() {
    let dir = tempfile::tempdir().unwrap();
    let path = bundled_index(dir.path());
    let clean = std::fs::read(&path).unwrap();
    let damaged = dir.path().join("damaged.idx");
    for at in (320..clean.len()).step_by(61) {
        let mut bytes = clean.clone();
        bytes[at] ^= 0xa5;
        std::fs::write(&damaged, &bytes).unwrap();
        let Ok(index) = Index::open(&damaged) else {
            continue;
        };
        assert!(index.verify().is_err(), "byte {at} damaged unnoticed");
        for id in 0..index.concept_count() as u32 {
            let c = candor_commonsense::ConceptId(id);
            let _ = index.concept_key(c);
            for edges in [index.out_edges(c), index.in_edges(c)] {
                for edge in edges.iter().flatten() {
                    let _ = index.details(edge);
                    let _ = index.relation_name(edge.relation);
                    let _ = index.concept_text(edge.end);
                }
            }
            let _ = index.isa_closure(c, 3);
            let _ = index.path(c, candor_commonsense::ConceptId(0), 3, &[]);
        }
    }
}
