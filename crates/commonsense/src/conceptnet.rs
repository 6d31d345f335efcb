//! The ConceptNet 5 assertion importer: five tab-separated columns per line
//! (edge URI, relation, start, end, JSON), plain or gzipped, streamed line by
//! line so memory grows with the kept edges, not with the file.

use std::borrow::Cow;
use std::fmt;
use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use serde::Deserialize;
use serde_json::value::RawValue;

use crate::builder::{IndexBuilder, NewEdge};
use crate::concept::ConceptUri;
use crate::error::CommonsenseError;
use crate::progress::{CountingReader, Progress};

/// The source label of ConceptNet facts.
pub const CONCEPTNET_LABEL: &str = "ConceptNet";

/// The bundled subset (`knowledge/commonsense/conceptnet-core.csv`), built into the crate.
pub const BUNDLED_CONCEPTNET: &str =
    include_str!("../../../knowledge/commonsense/conceptnet-core.csv");

/// How many malformed lines a summary reports by line number.
const REPORTED_PROBLEMS: usize = 10;

/// Which languages' concepts to keep.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Languages {
    /// Every language.
    All,
    /// Edges whose concepts are all in these languages (external nodes always pass).
    Only(Vec<String>),
}

impl Languages {
    fn keeps(&self, uri: &ConceptUri<'_>) -> bool {
        match (self, uri.language) {
            (Languages::All, _) | (_, None) => true,
            (Languages::Only(keep), Some(language)) => keep.iter().any(|k| k == language),
        }
    }
}

/// How to import.
#[derive(Clone, Debug)]
pub struct ImportOptions {
    /// Which languages to keep (default English only).
    pub languages: Languages,
    /// Whether to draw a progress bar when stderr is a terminal.
    pub progress: bool,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            languages: Languages::Only(vec!["en".to_string()]),
            progress: true,
        }
    }
}

/// A line that could not be imported.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LineProblem {
    /// The 1-based line number.
    pub line: u64,
    /// What was wrong with it.
    pub message: String,
}

/// What one import read, kept and refused.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ImportSummary {
    /// The input's name.
    pub source: String,
    /// Lines read.
    pub lines: u64,
    /// Edges added to the index.
    pub edges: u64,
    /// Edges left out by the language filter.
    pub other_languages: u64,
    /// Lines that were not valid assertions.
    pub malformed: u64,
    /// The first malformed lines, with what was wrong.
    pub problems: Vec<LineProblem>,
    /// Why reading stopped before the end of the input (a truncated `.gz`, a read error).
    pub stopped_early: Option<String>,
}

impl ImportSummary {
    fn problem(&mut self, line: u64, message: String) {
        self.malformed += 1;
        if self.problems.len() < REPORTED_PROBLEMS {
            self.problems.push(LineProblem { line, message });
        }
    }
}

impl fmt::Display for ImportSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {} lines, {} edges kept, {} in other languages, {} malformed",
            self.source, self.lines, self.edges, self.other_languages, self.malformed
        )?;
        for problem in &self.problems {
            write!(
                f,
                "\n  {}:{}: {}",
                self.source, problem.line, problem.message
            )?;
        }
        if self.malformed > self.problems.len() as u64 {
            write!(
                f,
                "\n  ... and {} more",
                self.malformed - self.problems.len() as u64
            )?;
        }
        if let Some(reason) = &self.stopped_early {
            write!(f, "\n  input ended early: {reason}")?;
        }
        Ok(())
    }
}

/// The JSON column; fields the importer does not use are ignored.
#[derive(Debug, Deserialize)]
struct EdgeInfo<'a> {
    #[serde(borrow)]
    dataset: Option<Cow<'a, str>>,
    #[serde(borrow)]
    license: Option<Cow<'a, str>>,
    #[serde(borrow)]
    sources: Option<&'a RawValue>,
    weight: Option<f64>,
    #[serde(borrow, rename = "surfaceText")]
    surface_text: Option<Cow<'a, str>>,
    #[serde(borrow, rename = "surfaceStart")]
    surface_start: Option<Cow<'a, str>>,
    #[serde(borrow, rename = "surfaceEnd")]
    surface_end: Option<Cow<'a, str>>,
}

/// One line of a dump, read.
#[derive(Debug)]
struct Assertion<'a> {
    relation: &'a str,
    start: ConceptUri<'a>,
    end: ConceptUri<'a>,
    info: EdgeInfo<'a>,
    weight: f32,
}

fn parse_assertion(line: &str) -> Result<Assertion<'_>, String> {
    let mut columns = line.split('\t');
    let (Some(uri), Some(relation), Some(start), Some(end), Some(json), None) = (
        columns.next(),
        columns.next(),
        columns.next(),
        columns.next(),
        columns.next(),
        columns.next(),
    ) else {
        let found = line.split('\t').count();
        return Err(format!("expected 5 tab-separated columns, found {found}"));
    };
    if !uri.starts_with("/a/") {
        return Err(format!("edge URI {uri:?} does not start with /a/"));
    }
    let relation = relation
        .strip_prefix("/r/")
        .filter(|r| !r.is_empty())
        .ok_or_else(|| format!("relation {relation:?} is not /r/NAME"))?;
    let start = ConceptUri::parse(start)?;
    let end = ConceptUri::parse(end)?;
    let info: EdgeInfo = serde_json::from_str(json).map_err(|e| format!("bad JSON: {e}"))?;
    let weight = info.weight.ok_or("JSON has no weight")?;
    if !weight.is_finite() {
        return Err(format!("weight {weight} is not a finite number"));
    }
    Ok(Assertion {
        relation,
        start,
        end,
        info,
        weight: weight as f32,
    })
}

/// Imports a ConceptNet assertion file (gzipped or not, told by its first bytes).
pub fn import_conceptnet(
    path: &Path,
    builder: &mut IndexBuilder,
    options: &ImportOptions,
) -> Result<ImportSummary, CommonsenseError> {
    let mut file = File::open(path).map_err(|e| CommonsenseError::io(path, e))?;
    let total = file.metadata().map(|m| m.len()).unwrap_or(0);
    let mut magic = [0u8; 2];
    let gzipped = file
        .read(&mut magic)
        .map_err(|e| CommonsenseError::io(path, e))?
        == 2
        && magic == [0x1f, 0x8b];
    let file = File::open(path).map_err(|e| CommonsenseError::io(path, e))?;
    let name = path.display().to_string();
    let progress = Progress::new(&name, total, options.progress);
    let counted = CountingReader::new(file, progress.counter());
    let summary = if gzipped {
        let decoder = flate2::read::MultiGzDecoder::new(BufReader::with_capacity(1 << 16, counted));
        import_lines(
            BufReader::with_capacity(1 << 16, decoder),
            &name,
            builder,
            options,
            &progress,
        )
    } else {
        import_lines(
            BufReader::with_capacity(1 << 16, counted),
            &name,
            builder,
            options,
            &progress,
        )
    };
    progress.finish();
    summary
}

/// Imports the bundled subset.
pub fn import_bundled(builder: &mut IndexBuilder) -> Result<ImportSummary, CommonsenseError> {
    let options = ImportOptions {
        progress: false,
        ..ImportOptions::default()
    };
    import_conceptnet_reader(
        BUNDLED_CONCEPTNET.as_bytes(),
        "knowledge/commonsense/conceptnet-core.csv",
        builder,
        &options,
    )
}

/// Imports assertions from any reader; `name` labels the summary.
pub fn import_conceptnet_reader(
    reader: impl BufRead,
    name: &str,
    builder: &mut IndexBuilder,
    options: &ImportOptions,
) -> Result<ImportSummary, CommonsenseError> {
    let progress = Progress::new(name, 0, false);
    import_lines(reader, name, builder, options, &progress)
}

fn import_lines(
    mut reader: impl BufRead,
    name: &str,
    builder: &mut IndexBuilder,
    options: &ImportOptions,
    progress: &Progress,
) -> Result<ImportSummary, CommonsenseError> {
    let mut summary = ImportSummary {
        source: name.to_string(),
        ..ImportSummary::default()
    };
    let mut buf = Vec::with_capacity(1024);
    loop {
        buf.clear();
        match reader.read_until(b'\n', &mut buf) {
            Ok(0) => break,
            Ok(_) => {}
            Err(e) => {
                summary.stopped_early = Some(e.to_string());
                break;
            }
        }
        summary.lines += 1;
        if summary.lines.is_multiple_of(65_536) {
            progress.tick();
        }
        let line_no = summary.lines;
        let bytes = buf.strip_suffix(b"\n").unwrap_or(&buf);
        let bytes = bytes.strip_suffix(b"\r").unwrap_or(bytes);
        if bytes.is_empty() {
            continue;
        }
        let line = match std::str::from_utf8(bytes) {
            Ok(line) => line,
            Err(e) => {
                summary.problem(line_no, format!("not UTF-8 (byte {})", e.valid_up_to()));
                continue;
            }
        };
        let assertion = match parse_assertion(line) {
            Ok(assertion) => assertion,
            Err(message) => {
                summary.problem(line_no, message);
                continue;
            }
        };
        if !options.languages.keeps(&assertion.start) || !options.languages.keeps(&assertion.end) {
            summary.other_languages += 1;
            continue;
        }
        let info = &assertion.info;
        builder.add(&NewEdge {
            relation: assertion.relation,
            start: assertion.start,
            end: assertion.end,
            weight: assertion.weight,
            label: CONCEPTNET_LABEL,
            dataset: info.dataset.as_deref(),
            license: info.license.as_deref(),
            sources: info.sources.map(RawValue::get),
            surface_text: info.surface_text.as_deref(),
            surface_start: info.surface_start.as_deref(),
            surface_end: info.surface_end.as_deref(),
        })?;
        summary.edges += 1;
    }
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::concept::PartOfSpeech;

    const LINE: &str = "/a/[/r/IsA/,/c/en/assay/n/wn/,/c/en/test/n/wn/act/]\t/r/IsA\t/c/en/assay/n/wn\t/c/en/test/n/wn/act\t{\"dataset\": \"/d/wordnet/3.1\", \"license\": \"cc:by/4.0\", \"sources\": [{\"contributor\": \"/s/resource/wordnet/rdf/3.1\"}], \"surfaceText\": \"[[assay]] is a type of [[test]]\", \"weight\": 2.0}";

    #[test]
    fn a_dump_line_reads_into_its_parts() {
        let a = parse_assertion(LINE).unwrap();
        assert_eq!(a.relation, "IsA");
        assert_eq!(a.start.text, "assay");
        assert_eq!(a.end.pos, Some(PartOfSpeech::Noun));
        assert_eq!(a.weight, 2.0);
        assert_eq!(a.info.dataset.as_deref(), Some("/d/wordnet/3.1"));
        assert_eq!(
            a.info.sources.map(RawValue::get),
            Some("[{\"contributor\": \"/s/resource/wordnet/rdf/3.1\"}]")
        );
        assert_eq!(
            a.info.surface_text.as_deref(),
            Some("[[assay]] is a type of [[test]]")
        );
    }

    #[test]
    fn malformed_lines_say_what_is_wrong() {
        let four = LINE.rsplit_once('\t').unwrap().0;
        assert!(parse_assertion(four).unwrap_err().contains("found 4"));
        let bad_json = LINE.replace("\"weight\": 2.0}", "\"weight\": }");
        assert!(parse_assertion(&bad_json).unwrap_err().contains("bad JSON"));
        let no_weight = LINE.replace(", \"weight\": 2.0", "");
        assert!(parse_assertion(&no_weight)
            .unwrap_err()
            .contains("no weight"));
        let bad_relation = LINE.replace("\t/r/IsA\t", "\tIsA\t");
        assert!(parse_assertion(&bad_relation)
            .unwrap_err()
            .contains("relation"));
    }
}
