//! The ConceptNet 5 assertion importer: five tab-separated columns per line
//! (edge URI, relation, start, end, JSON), plain or gzipped, streamed in
//! blocks of whole lines so memory grows with the kept edges, not with the file.
//!
//! One thread reads (or decompresses) blocks; parser threads read their
//! lines (the JSON column through `edge_json`'s scanner) and intern each
//! block's concepts and strings into the builder's shared tables in one
//! batch; this thread adds the blocks' edges in input order, so line numbers
//! and the index file are the same on every run.

use std::borrow::Cow;
use std::fmt;
use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use rustc_hash::FxHashMap;

use crate::builder::{EdgeText, IndexBuilder, InternedEdge, SharedTables};
use crate::concept::{ConceptUri, PartOfSpeech};
use crate::edge_json::{read_edge_info, EdgeInfo};
use crate::error::CommonsenseError;
use crate::format::NONE;
use crate::progress::{CountingReader, Progress};
use crate::strings::{text_hash, ShardedStrings};

/// The source label of ConceptNet facts.
pub const CONCEPTNET_LABEL: &str = candor_kb::source::CONCEPTNET;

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
    let mut tabs = memchr::memchr_iter(b'\t', line.as_bytes());
    let (Some(t1), Some(t2), Some(t3), Some(t4), None) = (
        tabs.next(),
        tabs.next(),
        tabs.next(),
        tabs.next(),
        tabs.next(),
    ) else {
        let found = memchr::memchr_iter(b'\t', line.as_bytes()).count() + 1;
        return Err(format!("expected 5 tab-separated columns, found {found}"));
    };
    // Tabs are ASCII, so these are character boundaries.
    let (uri, relation, start, end, json) = (
        &line[..t1],
        &line[t1 + 1..t2],
        &line[t2 + 1..t3],
        &line[t3 + 1..t4],
        &line[t4 + 1..],
    );
    if !uri.starts_with("/a/") {
        return Err(format!("edge URI {uri:?} does not start with /a/"));
    }
    let relation = relation
        .strip_prefix("/r/")
        .filter(|r| !r.is_empty())
        .ok_or_else(|| format!("relation {relation:?} is not /r/NAME"))?;
    let start = ConceptUri::parse(start)?;
    let end = ConceptUri::parse(end)?;
    let info = read_edge_info(json)?;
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
        import_lines(decoder, &name, builder, options, &progress)
    } else {
        // Dump lines are a few hundred bytes; room for one edge per 128
        // bytes is virtual memory that costs nothing until it is used.
        builder.reserve_edges(usize::try_from(total / 128).unwrap_or(0));
        import_lines(counted, &name, builder, options, &progress)
    };
    progress.finish();
    summary
}

/// The bundled subset as an index in memory: no file is written or left
/// behind. What a session uses when no index file is given.
pub fn bundled_index() -> Result<crate::Index, CommonsenseError> {
    let mut builder = IndexBuilder::new();
    import_bundled(&mut builder)?;
    let (bytes, _) = builder.to_bytes()?;
    crate::Index::from_bytes(bytes)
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
    reader: impl BufRead + Send,
    name: &str,
    builder: &mut IndexBuilder,
    options: &ImportOptions,
) -> Result<ImportSummary, CommonsenseError> {
    let progress = Progress::new(name, 0, false);
    import_lines(reader, name, builder, options, &progress)
}

/// How many bytes of input one parsing job gets.
const BLOCK_BYTES: usize = 1 << 21;

/// A run of whole lines for a parser thread, numbered in input order.
struct Block {
    seq: u64,
    bytes: Vec<u8>,
}

/// One assertion as a parser thread prepared it: concepts, relation and
/// repeated strings interned in the shared tables.
struct ParsedEdge {
    relation: u16,
    start: u32,
    end: u32,
    start_pos: Option<PartOfSpeech>,
    end_pos: Option<PartOfSpeech>,
    weight: f32,
    /// Shared pool ids (NONE when absent) of dataset, licence, sources,
    /// surface text (when not kept as `surface_text`), surface start and end;
    /// until the block is interned, `start`, `end` and the last four of these
    /// are request numbers of the parser's batches.
    pooled: [u32; 6],
    /// For surface start and end: the length of the start's (end's) key
    /// prefix to skip when the words are that concept's text, which is then
    /// pooled as the concept's text instead of looked up (`pooled` is NONE).
    concept_text: [Option<u8>; 2],
    /// The surface text's byte range in the block, stored as it is.
    surface_text: Option<(u32, u32)>,
}

/// What a parser thread made of one block.
#[derive(Default)]
struct ParsedBlock {
    seq: u64,
    lines: u64,
    other_languages: u64,
    malformed: u64,
    /// Problems with line numbers counted from the block's first line (1-based).
    problems: Vec<LineProblem>,
    /// The block's text, which `surface_text` ranges point into.
    bytes: Vec<u8>,
    edges: Vec<ParsedEdge>,
    /// Why interning failed (a table full), ending the import at this block.
    failure: Option<CommonsenseError>,
}

impl ParsedBlock {
    fn problem(&mut self, line: u64, message: String) {
        self.malformed += 1;
        if self.problems.len() < REPORTED_PROBLEMS {
            self.problems.push(LineProblem { line, message });
        }
    }
}

/// Names a parser thread keeps the shared ids of, so the datasets, licences
/// and relations on nearly every line do not each take a shared lock.
const CACHED_NAMES: usize = 4096;

/// The flag on a batch request's range that says it lies in the block's
/// own bytes rather than in the batch's copies.
const IN_BLOCK: u32 = 1 << 31;

/// Strings of one block waiting to be interned: for each its hash and
/// range, in the block when it is a slice of it, else in copies made here.
#[derive(Default)]
struct Batch {
    texts: Vec<u8>,
    requests: Vec<(u64, u32, u32)>,
    ids: Vec<u32>,
}

impl Batch {
    fn clear(&mut self) {
        self.texts.clear();
        self.requests.clear();
    }

    /// Queues `text`; returns its request number.
    fn push(&mut self, text: &[u8]) -> u32 {
        let start = self.texts.len() as u32;
        self.texts.extend_from_slice(text);
        let hash = text_hash(text);
        self.requests.push((hash, start, self.texts.len() as u32));
        (self.requests.len() - 1) as u32
    }

    /// Queues `text`, by its range in `block` when it lies there (no copy).
    fn push_from(&mut self, text: &[u8], block: &[u8]) -> u32 {
        let offset = (text.as_ptr() as usize).wrapping_sub(block.as_ptr() as usize);
        let end = offset.checked_add(text.len());
        match end.filter(|&end| end <= block.len() && end < IN_BLOCK as usize) {
            Some(end) => {
                self.requests.push((
                    text_hash(text),
                    offset as u32 | IN_BLOCK,
                    end as u32 | IN_BLOCK,
                ));
                (self.requests.len() - 1) as u32
            }
            None => self.push(text),
        }
    }

    fn push_optional(&mut self, text: Option<&str>, block: &[u8]) -> u32 {
        text.map_or(NONE, |text| self.push_from(text.as_bytes(), block))
    }

    /// Interns every queued string into `table`, so `id` answers for each.
    fn intern(&mut self, table: &ShardedStrings, block: &[u8]) -> Result<(), CommonsenseError> {
        let mut ids = std::mem::take(&mut self.ids);
        let result = table.intern_batch(
            |start, end| self.text(block, start, end),
            &self.requests,
            &mut ids,
        );
        self.ids = ids;
        result
    }

    /// The bytes of a request's range.
    fn text<'a>(&'a self, block: &'a [u8], start: u32, end: u32) -> &'a [u8] {
        let (bytes, start, end) = if start & IN_BLOCK != 0 {
            (block, start & !IN_BLOCK, end & !IN_BLOCK)
        } else {
            (&self.texts[..], start, end)
        };
        bytes.get(start as usize..end as usize).unwrap_or(&[])
    }

    /// The id request `n` got (NONE stays NONE).
    fn id(&self, n: u32) -> u32 {
        if n == NONE {
            NONE
        } else {
            self.ids.get(n as usize).copied().unwrap_or(NONE)
        }
    }
}

/// What one parser thread keeps from block to block.
struct Parser<'t> {
    tables: &'t SharedTables,
    languages: &'t Languages,
    key: String,
    relations: FxHashMap<Box<str>, u16>,
    names: FxHashMap<Box<str>, u32>,
    concepts: Batch,
    pooled: Batch,
}

impl<'t> Parser<'t> {
    fn new(tables: &'t SharedTables, languages: &'t Languages) -> Parser<'t> {
        Parser {
            tables,
            languages,
            key: String::new(),
            relations: FxHashMap::default(),
            names: FxHashMap::default(),
            concepts: Batch::default(),
            pooled: Batch::default(),
        }
    }

    fn relation(&mut self, name: &str) -> Result<u16, CommonsenseError> {
        if let Some(&id) = self.relations.get(name) {
            return Ok(id);
        }
        let id = self.tables.relation(name)?;
        self.relations.insert(name.into(), id);
        Ok(id)
    }

    fn name(&mut self, text: Option<&str>) -> Result<u32, CommonsenseError> {
        let Some(text) = text else { return Ok(NONE) };
        if let Some(&id) = self.names.get(text) {
            return Ok(id);
        }
        let id = self.tables.pooled(text)?;
        if self.names.len() < CACHED_NAMES {
            self.names.insert(text.into(), id);
        }
        Ok(id)
    }

    fn concept(&mut self, uri: &ConceptUri<'_>) -> u32 {
        uri.write_key(&mut self.key);
        self.concepts.push(self.key.as_bytes())
    }

    /// Queues surface words, unless they are the text of the concept just
    /// queued (still in `self.key`): then `concept_text` says what to skip.
    fn surface_words(
        &mut self,
        words: Option<&str>,
        uri: &ConceptUri<'_>,
        block: &[u8],
    ) -> (u32, Option<u8>) {
        let skip = uri.language.map_or(0, |language| language.len() + 1);
        match words {
            Some(words) if self.key.as_bytes().get(skip..) == Some(words.as_bytes()) => {
                match u8::try_from(skip) {
                    Ok(skip) => (NONE, Some(skip)),
                    Err(_) => (self.pooled.push_from(words.as_bytes(), block), None),
                }
            }
            words => (self.pooled.push_optional(words, block), None),
        }
    }

    /// What the index keeps of one assertion, its concepts and pooled
    /// strings queued (as request numbers) for `intern_queued`; `line_at` is
    /// where the line starts in the block.
    fn prepare(
        &mut self,
        a: &Assertion<'_>,
        line: &str,
        line_at: usize,
        block: &[u8],
    ) -> Result<ParsedEdge, CommonsenseError> {
        let info = &a.info;
        // A surface text borrowed from the line is kept by its range in the
        // block; one serde_json had to unescape is pooled instead.
        let surface_text = match &info.surface_text {
            Some(Cow::Borrowed(text)) => {
                let offset = (text.as_ptr() as usize).wrapping_sub(line.as_ptr() as usize);
                let start = u32::try_from(line_at + offset).ok();
                let end = u32::try_from(line_at + offset + text.len()).ok();
                start.zip(end).filter(|_| offset + text.len() <= line.len())
            }
            _ => None,
        };
        let pooled_surface = if surface_text.is_some() {
            NONE
        } else {
            self.pooled
                .push_optional(info.surface_text.as_deref(), block)
        };
        let start = self.concept(&a.start);
        let (surface_start, start_text) =
            self.surface_words(info.surface_start.as_deref(), &a.start, block);
        let end = self.concept(&a.end);
        let (surface_end, end_text) =
            self.surface_words(info.surface_end.as_deref(), &a.end, block);
        Ok(ParsedEdge {
            relation: self.relation(a.relation)?,
            start,
            end,
            start_pos: a.start.pos,
            end_pos: a.end.pos,
            weight: a.weight,
            pooled: [
                self.name(info.dataset.as_deref())?,
                self.name(info.license.as_deref())?,
                self.pooled.push_optional(info.sources, block),
                pooled_surface,
                surface_start,
                surface_end,
            ],
            concept_text: [start_text, end_text],
            surface_text,
        })
    }

    /// Interns the block's queued strings and puts their ids in its edges.
    fn intern_queued(
        &mut self,
        edges: &mut [ParsedEdge],
        block: &[u8],
    ) -> Result<(), CommonsenseError> {
        self.concepts.intern(self.tables.concepts(), block)?;
        self.pooled.intern(self.tables.pool(), block)?;
        for edge in edges {
            edge.start = self.concepts.id(edge.start);
            edge.end = self.concepts.id(edge.end);
            for queued in &mut edge.pooled[2..] {
                *queued = self.pooled.id(*queued);
            }
        }
        Ok(())
    }

    fn parse_block(&mut self, block: Block, spare: &Spare) -> ParsedBlock {
        let mut parsed = ParsedBlock {
            seq: block.seq,
            edges: spare.edges(),
            ..ParsedBlock::default()
        };
        self.concepts.clear();
        self.pooled.clear();
        let bytes = &block.bytes;
        // One UTF-8 check for the whole block; lines are checked one by one
        // only when it fails.
        let whole = std::str::from_utf8(bytes).ok();
        let mut at = 0usize;
        while at < bytes.len() {
            let end = memchr::memchr(b'\n', &bytes[at..]).map_or(bytes.len(), |i| at + i);
            let line_at = at;
            at = end + 1;
            parsed.lines += 1;
            let line_no = parsed.lines;
            let piece = &bytes[line_at..end];
            let piece = piece.strip_suffix(b"\r").unwrap_or(piece);
            if piece.is_empty() {
                continue;
            }
            let line = match whole {
                Some(text) => text.get(line_at..line_at + piece.len()),
                None => None,
            };
            let line = match line.map_or_else(|| std::str::from_utf8(piece), Ok) {
                Ok(line) => line,
                Err(e) => {
                    parsed.problem(line_no, format!("not UTF-8 (byte {})", e.valid_up_to()));
                    continue;
                }
            };
            let a = match parse_assertion(line) {
                Ok(assertion) => assertion,
                Err(message) => {
                    parsed.problem(line_no, message);
                    continue;
                }
            };
            if !self.languages.keeps(&a.start) || !self.languages.keeps(&a.end) {
                parsed.other_languages += 1;
                continue;
            }
            match self.prepare(&a, line, line_at, bytes) {
                Ok(edge) => parsed.edges.push(edge),
                Err(e) => {
                    parsed.failure = Some(e);
                    break;
                }
            }
        }
        if parsed.failure.is_none() {
            if let Err(e) = self.intern_queued(&mut parsed.edges, bytes) {
                parsed.edges.clear();
                parsed.failure = Some(e);
            }
        }
        parsed.bytes = block.bytes;
        parsed
    }
}

/// Reads whole-line blocks and hands them to `send`; returns why reading
/// stopped early, if it did (the cut-off last line is then dropped).
fn read_blocks(
    mut reader: impl Read,
    spare: &Spare,
    send: impl Fn(Block) -> bool,
) -> Option<String> {
    let mut seq = 0;
    let mut carry = Vec::new();
    loop {
        let mut bytes = spare.bytes();
        bytes.extend_from_slice(&carry);
        carry.clear();
        let mut stopped = None;
        // Straight into the block, no buffer in between for a plain file;
        // a line longer than a block makes the block longer.
        let at_end = loop {
            let before = bytes.len();
            let at_end = match (&mut reader)
                .take(BLOCK_BYTES as u64)
                .read_to_end(&mut bytes)
            {
                Ok(_) => bytes.len() - before < BLOCK_BYTES,
                Err(e) => {
                    stopped = Some(e.to_string());
                    let whole = memchr::memrchr(b'\n', &bytes).map_or(0, |i| i + 1);
                    bytes.truncate(whole);
                    true
                }
            };
            // The carry holds no newline: a block ends at one found now.
            if at_end || memchr::memrchr(b'\n', &bytes).is_some() {
                break at_end;
            }
        };
        if !at_end {
            if let Some(i) = memchr::memrchr(b'\n', &bytes) {
                carry.extend_from_slice(&bytes[i + 1..]);
                bytes.truncate(i + 1);
            }
        }
        if !send(Block { seq, bytes }) {
            return stopped;
        }
        seq += 1;
        if at_end {
            return stopped;
        }
    }
}

/// How many spare buffers of each kind are kept for reuse.
const SPARES: usize = 16;

/// Buffers handed back once a block is added, so the next blocks reuse
/// them instead of mapping and zeroing fresh memory (and unmapping it, which
/// stops the other threads for a TLB flush) for every block.
#[derive(Default)]
struct Spare {
    bytes: std::sync::Mutex<Vec<Vec<u8>>>,
    edges: std::sync::Mutex<Vec<Vec<ParsedEdge>>>,
}

impl Spare {
    fn bytes(&self) -> Vec<u8> {
        let spare = self.bytes.lock().ok().and_then(|mut s| s.pop());
        let mut bytes = spare.unwrap_or_default();
        bytes.clear();
        bytes.reserve(2 * BLOCK_BYTES);
        bytes
    }

    fn edges(&self) -> Vec<ParsedEdge> {
        let spare = self.edges.lock().ok().and_then(|mut s| s.pop());
        let mut edges = spare.unwrap_or_default();
        edges.clear();
        edges
    }

    fn give(&self, parsed: ParsedBlock) {
        if let Ok(mut spare) = self.bytes.lock() {
            if spare.len() < SPARES {
                spare.push(parsed.bytes);
            }
        }
        if let Ok(mut spare) = self.edges.lock() {
            if spare.len() < SPARES {
                spare.push(parsed.edges);
            }
        }
    }
}

/// Streams the input through parser threads (one reads, the others parse,
/// this one adds to the index in input order), so memory holds a few blocks
/// of text plus the kept edges, whatever the file's size.
fn import_lines(
    reader: impl Read + Send,
    name: &str,
    builder: &mut IndexBuilder,
    options: &ImportOptions,
    progress: &Progress,
) -> Result<ImportSummary, CommonsenseError> {
    let parsers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 4);
    let mut summary = ImportSummary {
        source: name.to_string(),
        ..ImportSummary::default()
    };
    let languages = &options.languages;
    let tables = builder.shared();
    let tables = &*tables;
    let (block_tx, block_rx) = std::sync::mpsc::sync_channel::<Block>(parsers * 2);
    let block_rx = std::sync::Mutex::new(block_rx);
    let block_rx = &block_rx;
    let spare = Spare::default();
    let spare = &spare;
    std::thread::scope(|scope| {
        let (parsed_tx, parsed_rx) = std::sync::mpsc::sync_channel::<ParsedBlock>(parsers * 2);
        let reading =
            scope.spawn(move || read_blocks(reader, spare, |block| block_tx.send(block).is_ok()));
        for _ in 0..parsers {
            let parsed_tx = parsed_tx.clone();
            scope.spawn(move || {
                let mut parser = Parser::new(tables, languages);
                loop {
                    let block = match block_rx.lock() {
                        Ok(rx) => rx.recv(),
                        Err(_) => return,
                    };
                    let Ok(block) = block else { return };
                    if parsed_tx.send(parser.parse_block(block, spare)).is_err() {
                        return;
                    }
                }
            });
        }
        drop(parsed_tx);
        // Blocks come back in any order; add them in input order so line
        // numbers and the index are the same on every run.
        let mut waiting = std::collections::BTreeMap::new();
        let mut next = 0u64;
        let mut failure = None;
        for parsed in parsed_rx {
            waiting.insert(parsed.seq, parsed);
            while let Some(mut parsed) = waiting.remove(&next) {
                next += 1;
                progress.tick();
                if failure.is_none() {
                    if let Err(e) = add_block(&mut parsed, builder, &mut summary) {
                        failure = Some(e);
                    }
                }
                spare.give(parsed);
            }
            // After a failure keep draining, so the other threads can finish.
        }
        match reading.join() {
            Ok(stopped) => summary.stopped_early = stopped,
            Err(_) => summary.stopped_early = Some("the reading thread failed".into()),
        }
        failure.map_or(Ok(()), Err)
    })?;
    Ok(summary)
}

fn add_block(
    parsed: &mut ParsedBlock,
    builder: &mut IndexBuilder,
    summary: &mut ImportSummary,
) -> Result<(), CommonsenseError> {
    for problem in &parsed.problems {
        if summary.problems.len() < REPORTED_PROBLEMS {
            summary.problems.push(LineProblem {
                line: summary.lines + problem.line,
                message: problem.message.clone(),
            });
        }
    }
    summary.lines += parsed.lines;
    summary.malformed += parsed.malformed;
    summary.other_languages += parsed.other_languages;
    let label = builder.label(CONCEPTNET_LABEL)?;
    let shared = |id: u32| {
        if id == NONE {
            EdgeText::Absent
        } else {
            EdgeText::Shared(id)
        }
    };
    builder.touch_strings(parsed.edges.iter().flat_map(|edge| {
        let words = |slot: usize, concept: u32| match edge.concept_text[slot - 4] {
            Some(skip) => EdgeText::ConceptText { concept, skip },
            None => shared(edge.pooled[slot]),
        };
        [
            shared(edge.pooled[2]),
            words(4, edge.start),
            words(5, edge.end),
        ]
    }));
    for edge in &parsed.edges {
        let surface_text = match edge.surface_text {
            Some((start, end)) => parsed
                .bytes
                .get(start as usize..end as usize)
                .and_then(|text| std::str::from_utf8(text).ok())
                .map_or(EdgeText::Absent, EdgeText::Own),
            None => shared(edge.pooled[3]),
        };
        let [dataset, license, sources, _, surface_start, surface_end] = edge.pooled.map(shared);
        let words = |pooled: EdgeText<'static>, concept: u32, skip: Option<u8>| match skip {
            Some(skip) => EdgeText::ConceptText { concept, skip },
            None => pooled,
        };
        let surface_start = words(surface_start, edge.start, edge.concept_text[0]);
        let surface_end = words(surface_end, edge.end, edge.concept_text[1]);
        builder.add_interned(&InternedEdge {
            start: edge.start,
            end: edge.end,
            relation: edge.relation,
            start_pos: edge.start_pos,
            end_pos: edge.end_pos,
            label,
            weight: edge.weight,
            strings: [
                dataset,
                license,
                sources,
                surface_text,
                surface_start,
                surface_end,
            ],
        })?;
        summary.edges += 1;
    }
    parsed.failure.take().map_or(Ok(()), Err)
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
            a.info.sources,
            Some("[{\"contributor\": \"/s/resource/wordnet/rdf/3.1\"}]")
        );
        assert_eq!(
            a.info.surface_text.as_deref(),
            Some("[[assay]] is a type of [[test]]")
        );
    }

    #[test]
    fn blocks_end_at_line_ends_even_past_a_line_longer_than_a_block() {
        let long = "x".repeat(BLOCK_BYTES + BLOCK_BYTES / 2);
        let text = format!("first\n{long}\nlast line without an end");
        let blocks = std::sync::Mutex::new(Vec::new());
        let stopped = read_blocks(text.as_bytes(), &Spare::default(), |block| {
            blocks.lock().unwrap().push(block);
            true
        });
        assert_eq!(stopped, None);
        let blocks = blocks.into_inner().unwrap();
        let (last, whole) = blocks.split_last().unwrap();
        assert!(whole.iter().all(|b| b.bytes.ends_with(b"\n")));
        assert!(blocks.iter().enumerate().all(|(i, b)| b.seq == i as u64));
        let joined: Vec<u8> = blocks.iter().flat_map(|b| b.bytes.clone()).collect();
        assert_eq!(joined, text.as_bytes());
        assert!(last.bytes.ends_with(b"without an end"));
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
