//! The ConceptNet importer on the real 764-edge sample and on damaged input.

use std::io::Write;
use std::path::{Path, PathBuf};

use candor_commonsense::{
    import_conceptnet, ImportOptions, ImportSummary, Index, IndexBuilder, Languages,
};

const SAMPLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/assertions-sample.csv"
);

fn all_languages() -> ImportOptions {
    ImportOptions {
        languages: Languages::All,
        progress: false,
    }
}

fn build(input: &Path, options: &ImportOptions, out: &Path) -> (ImportSummary, Index) {
    let mut builder = IndexBuilder::new();
    let summary = import_conceptnet(input, &mut builder, options).unwrap();
    builder.write(out).unwrap();
    (summary, Index::open(out).unwrap())
}

/// The key a dump node should be indexed under, worked out independently of the crate.
fn expected_key(node: &str) -> String {
    match node.strip_prefix("/c/") {
        Some(rest) => {
            let mut parts = rest.split('/');
            let language = parts.next().unwrap();
            let text = parts.next().unwrap().replace('_', " ");
            format!("{language}/{text}")
        }
        None => node.to_string(),
    }
}

type EdgeRow = (String, String, String, u32, Option<String>, Option<String>);

fn rows_of_file(path: &Path) -> Vec<EdgeRow> {
    let mut rows: Vec<EdgeRow> = std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|line| {
            let c: Vec<&str> = line.split('\t').collect();
            let json: serde_json::Value = serde_json::from_str(c[4]).unwrap();
            (
                c[1].trim_start_matches("/r/").to_string(),
                expected_key(c[2]),
                expected_key(c[3]),
                (json["weight"].as_f64().unwrap() as f32).to_bits(),
                json["surfaceText"].as_str().map(str::to_string),
                json["dataset"].as_str().map(str::to_string),
            )
        })
        .collect();
    rows.sort();
    rows
}

fn rows_of_index(index: &Index) -> Vec<EdgeRow> {
    let mut rows: Vec<EdgeRow> = index
        .edges()
        .map(|edge| {
            let edge = edge.unwrap();
            let details = index.details(&edge).unwrap();
            (
                index.relation_name(edge.relation).unwrap().to_string(),
                index.concept_key(edge.start).unwrap().to_string(),
                index.concept_key(edge.end).unwrap().to_string(),
                edge.weight.to_bits(),
                details.surface_text.map(str::to_string),
                details.dataset.map(str::to_string),
            )
        })
        .collect();
    rows.sort();
    rows
}

#[test]
fn every_sample_edge_is_imported_with_its_relation_concepts_weight_and_surface_text() {
    let dir = tempfile::tempdir().unwrap();
    let (summary, index) = build(
        Path::new(SAMPLE),
        &all_languages(),
        &dir.path().join("s.idx"),
    );
    assert_eq!(summary.lines, 764);
    assert_eq!(summary.edges, 764);
    assert_eq!(summary.malformed, 0, "{summary}");
    assert_eq!(index.edge_count(), 764);
    assert_eq!(rows_of_index(&index), rows_of_file(Path::new(SAMPLE)));
    index.verify().unwrap();
}

#[test]
fn sample_edges_keep_part_of_speech_sources_license_and_surface_words() {
    let dir = tempfile::tempdir().unwrap();
    let (_, index) = build(
        Path::new(SAMPLE),
        &all_languages(),
        &dir.path().join("s.idx"),
    );
    let assay = index.concept("/c/en/assay/n/wn").unwrap();
    let isa = index.relation("IsA").unwrap();
    let edges = index.out_edges_by(assay, isa).unwrap();
    assert_eq!(edges.len(), 1);
    let edge = &edges[0];
    assert_eq!(index.concept_text(edge.end).unwrap(), "test");
    assert_eq!(edge.start_pos.map(|p| p.code()), Some("n"));
    assert_eq!(edge.end_pos.map(|p| p.code()), Some("n"));
    assert_eq!(edge.weight, 2.0);
    let details = index.details(edge).unwrap();
    assert_eq!(details.label, "ConceptNet");
    assert_eq!(details.license, Some("cc:by/4.0"));
    assert_eq!(
        details.sources,
        Some("[{\"contributor\": \"/s/resource/wordnet/rdf/3.1\"}]")
    );
    assert_eq!(
        details.surface_text,
        Some("[[assay]] is a type of [[test]]")
    );
    assert_eq!(details.surface_start, Some("assay"));
    assert_eq!(details.surface_end, Some("test"));
    // The same edge is found from its end.
    let test = index.concept("test").unwrap();
    let incoming = index.in_edges_by(test, isa).unwrap();
    assert!(incoming.iter().any(|e| e.start == assay));
    assert!(index.in_edges(test).unwrap().len() > incoming.len());
}

#[test]
fn the_default_filter_keeps_english_edges_only() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(SAMPLE).unwrap();
    let english = |node: &str| !node.starts_with("/c/") || node.starts_with("/c/en/");
    let expected = text
        .lines()
        .filter(|l| {
            let c: Vec<&str> = l.split('\t').collect();
            english(c[2]) && english(c[3])
        })
        .count() as u64;
    let options = ImportOptions {
        progress: false,
        ..ImportOptions::default()
    };
    let (summary, index) = build(Path::new(SAMPLE), &options, &dir.path().join("en.idx"));
    assert_eq!(summary.edges, expected);
    assert_eq!(summary.other_languages, 764 - expected);
    assert_eq!(index.edge_count() as u64, expected);
    assert!(index.concept("/c/ja/テスト").is_none());
}

fn gzip(path: &Path, out: &Path) -> Vec<u8> {
    let mut encoder = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    encoder.write_all(&std::fs::read(path).unwrap()).unwrap();
    let bytes = encoder.finish().unwrap();
    std::fs::write(out, &bytes).unwrap();
    bytes
}

#[test]
fn gzipped_dumps_import_the_same_edges() {
    let dir = tempfile::tempdir().unwrap();
    let gz = dir.path().join("sample.csv.gz");
    gzip(Path::new(SAMPLE), &gz);
    let (summary, index) = build(&gz, &all_languages(), &dir.path().join("gz.idx"));
    assert_eq!(summary.edges, 764);
    assert_eq!(rows_of_index(&index), rows_of_file(Path::new(SAMPLE)));
}

#[test]
fn a_truncated_gzip_is_reported_and_keeps_what_was_read() {
    let dir = tempfile::tempdir().unwrap();
    let gz = dir.path().join("sample.csv.gz");
    let bytes = gzip(Path::new(SAMPLE), &gz);
    std::fs::write(&gz, &bytes[..bytes.len() / 2]).unwrap();
    let (summary, _) = build(&gz, &all_languages(), &dir.path().join("t.idx"));
    assert!(summary.stopped_early.is_some(), "{summary}");
    assert!(summary.edges > 0 && summary.edges < 764);
    assert!(summary.to_string().contains("input ended early"));
}

#[test]
fn malformed_lines_are_counted_reported_by_line_and_skipped() {
    let dir = tempfile::tempdir().unwrap();
    let sample = std::fs::read_to_string(SAMPLE).unwrap();
    let good: Vec<&str> = sample.lines().take(3).collect();
    let mut bytes = Vec::new();
    bytes.extend_from_slice(format!("{}\n", good[0]).as_bytes());
    bytes.extend_from_slice(b"/a/x\t/r/IsA\t/c/en/a\n"); // line 2: 3 columns
    bytes.extend_from_slice(format!("{}\n", good[1]).as_bytes());
    bytes.extend_from_slice(b"/a/x\t/r/IsA\t/c/en/a\t/c/en/b\t{\"weight\": \n"); // line 4: bad JSON
    bytes.extend_from_slice(b"/a/x\t/r/IsA\t/c/en/\xff\xfe\t/c/en/b\t{\"weight\": 1.0}\n"); // line 5: not UTF-8
    bytes.extend_from_slice(b"/a/x\t/r/\t/c/en/a\t/c/en/b\t{\"weight\": 1.0}\n"); // line 6: no relation
    bytes.extend_from_slice(format!("{}\n", good[2]).as_bytes());
    let path = dir.path().join("bad.csv");
    std::fs::write(&path, bytes).unwrap();
    let (summary, index) = build(&path, &all_languages(), &dir.path().join("bad.idx"));
    assert_eq!(summary.lines, 7);
    assert_eq!(summary.edges, 3);
    assert_eq!(summary.malformed, 4);
    let lines: Vec<u64> = summary.problems.iter().map(|p| p.line).collect();
    assert_eq!(lines, [2, 4, 5, 6]);
    assert!(summary.problems[0]
        .message
        .contains("5 tab-separated columns"));
    assert!(summary.problems[1].message.contains("JSON"));
    assert!(summary.problems[2].message.contains("UTF-8"));
    assert_eq!(index.edge_count(), 3);
    assert!(summary.to_string().contains("bad.csv:4:"));
}

#[test]
fn a_missing_file_is_an_error_naming_it() {
    let mut builder = IndexBuilder::new();
    let missing = PathBuf::from("/nonexistent/assertions.csv");
    let err = import_conceptnet(&missing, &mut builder, &all_languages()).unwrap_err();
    assert!(err.to_string().contains("/nonexistent/assertions.csv"));
}

#[test]
fn a_large_file_keeps_line_numbers_and_every_edge_across_read_blocks() {
    let dir = tempfile::tempdir().unwrap();
    let sample = std::fs::read_to_string(SAMPLE).unwrap();
    let copies = 40; // well over one read block
    let mut text = String::new();
    let mut bad_lines = Vec::new();
    let mut line = 0u64;
    for copy in 0..copies {
        for sample_line in sample.lines() {
            text.push_str(sample_line);
            text.push('\n');
            line += 1;
        }
        if copy % 10 == 9 {
            text.push_str("not an assertion\n");
            line += 1;
            bad_lines.push(line);
        }
    }
    let path = dir.path().join("big.csv");
    std::fs::write(&path, &text).unwrap();
    assert!(text.len() > 4 << 20);
    let (summary, index) = build(&path, &all_languages(), &dir.path().join("big.idx"));
    assert_eq!(summary.lines, line);
    assert_eq!(summary.edges, 764 * copies);
    assert_eq!(index.edge_count() as u64, 764 * copies);
    let reported: Vec<u64> = summary.problems.iter().map(|p| p.line).collect();
    assert_eq!(reported, bad_lines);
}

proptest::proptest! {
    /// Whatever bytes a dump holds, the import counts them and goes on.
    #[test]
    fn arbitrary_bytes_never_panic_the_importer(lines in proptest::collection::vec(proptest::collection::vec(proptest::prelude::any::<u8>(), 0..120), 0..20)) {
        let mut bytes = Vec::new();
        for line in &lines {
            bytes.extend_from_slice(line);
            bytes.push(b'\n');
        }
        let mut builder = IndexBuilder::new();
        let summary = candor_commonsense::import_conceptnet_reader(&bytes[..], "<fuzz>", &mut builder, &all_languages()).unwrap();
        proptest::prop_assert_eq!(summary.edges + summary.malformed + summary.other_languages <= summary.lines, true);
    }

    /// Lines that are almost right (one column damaged) are refused or kept, never a panic.
    #[test]
    fn damaged_sample_lines_never_panic(line in 0usize..764, column in 0usize..5, junk in "\\PC{0,12}") {
        let sample = std::fs::read_to_string(SAMPLE).unwrap();
        let original = sample.lines().nth(line).unwrap();
        let mut columns: Vec<String> = original.split('\t').map(str::to_string).collect();
        let damaged = &mut columns[column];
        let middle = damaged
            .char_indices()
            .map(|(i, _)| i)
            .nth(damaged.chars().count() / 2)
            .unwrap_or(damaged.len());
        damaged.insert_str(middle, &junk);
        let text = columns.join("\t");
        let mut builder = IndexBuilder::new();
        let summary = candor_commonsense::import_conceptnet_reader(text.as_bytes(), "<fuzz>", &mut builder, &all_languages()).unwrap();
        proptest::prop_assert_eq!(summary.lines, 1);
    }
}
