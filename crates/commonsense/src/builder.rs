//! Collects edges from any number of sources and writes them as one index file.

use std::fs::File;
use std::io::{Seek, SeekFrom, Write};
use std::path::Path;
use std::sync::{Arc, Mutex, PoisonError};

use rustc_hash::FxHashMap;

use crate::concept::{ConceptUri, PartOfSpeech};
use crate::error::CommonsenseError;
use crate::format::{EdgeRecord, Header, Section, HEADER_LEN, NONE, SECTION_COUNT, VERSION};
use crate::strings::{join_id, split_id, text_hash, Shard, ShardedStrings, SHARDS};
use crate::writeback;

/// An edge to add to the index, borrowed from whatever the importer read.
#[derive(Clone, Copy, Debug)]
pub struct NewEdge<'a> {
    /// The relation without its `/r/` prefix (`IsA`).
    pub relation: &'a str,
    /// The start node.
    pub start: ConceptUri<'a>,
    /// The end node.
    pub end: ConceptUri<'a>,
    /// How strongly the source asserts the edge.
    pub weight: f32,
    /// The source label facts from this edge carry (`ConceptNet`, `WordNet`).
    pub label: &'a str,
    /// The dataset (`/d/conceptnet/4/en`).
    pub dataset: Option<&'a str>,
    /// The licence (`cc:by/4.0`).
    pub license: Option<&'a str>,
    /// The sources, as the JSON array the dump writes.
    pub sources: Option<&'a str>,
    /// The sentence the edge was stated in; WordNet edges keep the start synset's gloss here.
    pub surface_text: Option<&'a str>,
    /// The words of the sentence that name the start.
    pub surface_start: Option<&'a str>,
    /// The words of the sentence that name the end.
    pub surface_end: Option<&'a str>,
}

/// What a written index holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IndexStats {
    /// Distinct concepts (nodes).
    pub concepts: u64,
    /// Edges.
    pub edges: u64,
    /// Distinct relations.
    pub relations: u64,
    /// The file's size in bytes.
    pub bytes: u64,
}

/// A small table of names (relations, labels) numbered in order of first use.
#[derive(Default)]
struct NameTable {
    names: Vec<String>,
    ids: FxHashMap<String, usize>,
}

impl NameTable {
    fn id(&mut self, name: &str, limit: usize, what: &str) -> Result<usize, CommonsenseError> {
        if let Some(&id) = self.ids.get(name) {
            return Ok(id);
        }
        if self.names.len() >= limit {
            return Err(CommonsenseError::TooLarge(format!(
                "more than {limit} {what}"
            )));
        }
        self.ids.insert(name.to_string(), self.names.len());
        self.names.push(name.to_string());
        Ok(self.names.len() - 1)
    }
}

/// The tables importers' parser threads intern into while the builder adds
/// edges in input order: concept keys, pooled edge strings and relation names.
pub(crate) struct SharedTables {
    concepts: ShardedStrings,
    pool: ShardedStrings,
    relations: Mutex<NameTable>,
}

impl SharedTables {
    fn new() -> SharedTables {
        SharedTables {
            concepts: ShardedStrings::new("concepts"),
            pool: ShardedStrings::new("pooled strings"),
            relations: Mutex::default(),
        }
    }

    /// The concept keys.
    pub(crate) fn concepts(&self) -> &ShardedStrings {
        &self.concepts
    }

    /// The pooled edge strings.
    pub(crate) fn pool(&self) -> &ShardedStrings {
        &self.pool
    }

    /// The id of a concept key (its number until the index is written).
    pub(crate) fn concept(&self, key: &str) -> Result<u32, CommonsenseError> {
        self.concepts.intern(key, text_hash(key.as_bytes()))
    }

    /// The id of a pooled string (dataset, licence, sources, surface words).
    pub(crate) fn pooled(&self, text: &str) -> Result<u32, CommonsenseError> {
        self.pool.intern(text, text_hash(text.as_bytes()))
    }

    /// The id of a relation name, numbered in the order any thread first asked.
    pub(crate) fn relation(&self, name: &str) -> Result<u16, CommonsenseError> {
        self.relations
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .id(name, u16::MAX as usize, "relations")
            .map(|id| id as u16)
    }
}

/// A pooled string of an edge, as an importer hands it to the builder.
#[derive(Clone, Copy, Debug)]
pub(crate) enum EdgeText<'a> {
    /// The edge has none.
    Absent,
    /// A string interned in the shared pool.
    Shared(u32),
    /// A string stored as it is, without looking for an earlier copy
    /// (ConceptNet's surface sentences are nearly all distinct).
    Own(&'a str),
    /// A concept's key without its first `skip` bytes (its language and
    /// slash): the surface words of most edges, pooled once per concept
    /// without a look-up of their own.
    ConceptText { concept: u32, skip: u8 },
}

/// An edge whose concepts, relation and strings are interned in the
/// builder's `SharedTables`, possibly by another thread.
#[derive(Clone, Copy, Debug)]
pub(crate) struct InternedEdge<'a> {
    pub(crate) start: u32,
    pub(crate) end: u32,
    pub(crate) relation: u16,
    pub(crate) start_pos: Option<PartOfSpeech>,
    pub(crate) end_pos: Option<PartOfSpeech>,
    pub(crate) label: u8,
    pub(crate) weight: f32,
    /// Dataset, licence, sources, surface text, surface start, surface end.
    pub(crate) strings: [EdgeText<'a>; 6],
}

/// Room reserved for an edge's own pooled strings, in bytes.
const POOLED_BYTES_PER_EDGE: usize = 32;

/// Where one pooled string of the index comes from.
#[derive(Clone, Copy)]
enum PoolEntry {
    Shared(u32),
    Own(usize, usize),
    ConceptText(u32, u8),
}

/// The index's pooled strings, numbered in the order edges (added in input
/// order) first use them, so the file does not depend on which parser
/// thread happened to intern a string first.
struct PoolOrder {
    /// Per shard of the shared pool, each string's number in the index (NONE until used).
    numbers: Vec<Vec<u32>>,
    /// The same for concept texts, per shard of the concept table.
    concept_numbers: Vec<Vec<u32>>,
    /// For each number: the shared string, or a range of `own`.
    entries: Vec<PoolEntry>,
    own: Vec<u8>,
}

impl PoolOrder {
    fn new() -> PoolOrder {
        PoolOrder {
            numbers: vec![Vec::new(); SHARDS],
            concept_numbers: vec![Vec::new(); SHARDS],
            entries: Vec::new(),
            own: Vec::new(),
        }
    }

    fn next_number(&self) -> Result<u32, CommonsenseError> {
        u32::try_from(self.entries.len())
            .ok()
            .filter(|&n| n < NONE)
            .ok_or_else(|| CommonsenseError::TooLarge(format!("more than {NONE} pooled strings")))
    }

    /// Reads the number slots of these strings, so that numbering a block's
    /// edges finds them in cache instead of waiting for each in turn.
    fn touch(&self, texts: impl Iterator<Item = EdgeText<'static>>) -> u32 {
        texts
            .filter_map(|text| {
                let (table, id) = match text {
                    EdgeText::Shared(id) => (&self.numbers, id),
                    EdgeText::ConceptText { concept, .. } => (&self.concept_numbers, concept),
                    _ => return None,
                };
                let (shard, local) = split_id(id);
                table[shard].get(local as usize).copied()
            })
            .fold(0, u32::wrapping_add)
    }

    /// The number of a string that is stored once: its first use numbers it.
    fn number_once(&mut self, id: u32, entry: PoolEntry) -> Result<u32, CommonsenseError> {
        let (shard, local) = split_id(id);
        let local = local as usize;
        let table = match entry {
            PoolEntry::ConceptText(..) => &self.concept_numbers,
            _ => &self.numbers,
        };
        if let Some(&number) = table[shard].get(local).filter(|&&n| n != NONE) {
            return Ok(number);
        }
        let number = self.next_number()?;
        let numbers = match entry {
            PoolEntry::ConceptText(..) => &mut self.concept_numbers[shard],
            _ => &mut self.numbers[shard],
        };
        if numbers.len() <= local {
            numbers.resize(local + 1, NONE);
        }
        numbers[local] = number;
        self.entries.push(entry);
        Ok(number)
    }

    fn number(&mut self, text: EdgeText<'_>) -> Result<u32, CommonsenseError> {
        match text {
            EdgeText::Absent => Ok(NONE),
            EdgeText::Shared(id) => self.number_once(id, PoolEntry::Shared(id)),
            EdgeText::ConceptText { concept, skip } => {
                self.number_once(concept, PoolEntry::ConceptText(concept, skip))
            }
            EdgeText::Own(text) => {
                let number = self.next_number()?;
                let start = self.own.len();
                self.own.extend_from_slice(text.as_bytes());
                self.entries.push(PoolEntry::Own(start, self.own.len()));
                Ok(number)
            }
        }
    }
}

/// Gathers edges in memory (40 bytes each plus their distinct strings) and
/// writes the index: sources merge simply by adding them to one builder.
pub struct IndexBuilder {
    shared: Arc<SharedTables>,
    labels: NameTable,
    /// Per shared relation id, its number in the index (u16::MAX until used).
    relation_numbers: Vec<u16>,
    /// The shared relation id of each relation number.
    relation_order: Vec<u16>,
    pool: PoolOrder,
    edges: Vec<EdgeRecord>,
    start_key: String,
    end_key: String,
}

impl Default for IndexBuilder {
    fn default() -> Self {
        IndexBuilder {
            shared: Arc::new(SharedTables::new()),
            labels: NameTable::default(),
            relation_numbers: Vec::new(),
            relation_order: Vec::new(),
            pool: PoolOrder::new(),
            edges: Vec::new(),
            start_key: String::new(),
            end_key: String::new(),
        }
    }
}

impl IndexBuilder {
    /// An empty builder.
    pub fn new() -> IndexBuilder {
        IndexBuilder::default()
    }

    /// The number of edges added so far.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Makes room for `more` edges at once if the system grants it, so the
    /// edge table is not copied (or remapped, which stops every thread for a
    /// TLB flush) as it grows; without the room it simply grows as needed.
    /// The same goes for the pooled strings they bring: about one (a
    /// surface text) per edge, of some tens of bytes. (mimalloc, which the
    /// `candor` binary uses, copies a large block to grow it.)
    pub(crate) fn reserve_edges(&mut self, more: usize) {
        let _ = self.edges.try_reserve(more);
        let _ = self.pool.entries.try_reserve(more);
        let _ = self
            .pool
            .own
            .try_reserve(more.saturating_mul(POOLED_BYTES_PER_EDGE));
    }

    /// The tables parser threads intern into before handing edges to `add_interned`.
    pub(crate) fn shared(&self) -> Arc<SharedTables> {
        Arc::clone(&self.shared)
    }

    /// The number of a source label (`ConceptNet`, `WordNet`).
    pub(crate) fn label(&mut self, name: &str) -> Result<u8, CommonsenseError> {
        self.labels
            .id(name, u8::MAX as usize, "source labels")
            .map(|id| id as u8)
    }

    /// Adds one edge.
    pub fn add(&mut self, edge: &NewEdge<'_>) -> Result<(), CommonsenseError> {
        edge.start.write_key(&mut self.start_key);
        edge.end.write_key(&mut self.end_key);
        let shared = &self.shared;
        let start = shared.concept(&self.start_key)?;
        let end = shared.concept(&self.end_key)?;
        let relation = shared.relation(edge.relation)?;
        let pooled = |text: Option<&str>| -> Result<EdgeText<'static>, CommonsenseError> {
            Ok(match text {
                Some(text) => EdgeText::Shared(shared.pooled(text)?),
                None => EdgeText::Absent,
            })
        };
        let strings = [
            pooled(edge.dataset)?,
            pooled(edge.license)?,
            pooled(edge.sources)?,
            pooled(edge.surface_text)?,
            pooled(edge.surface_start)?,
            pooled(edge.surface_end)?,
        ];
        let label = self.label(edge.label)?;
        self.add_interned(&InternedEdge {
            start,
            end,
            relation,
            start_pos: edge.start.pos,
            end_pos: edge.end.pos,
            label,
            weight: edge.weight,
            strings,
        })
    }

    /// Prepares to add edges with these strings (see `PoolOrder::touch`).
    pub(crate) fn touch_strings(&self, texts: impl Iterator<Item = EdgeText<'static>>) {
        std::hint::black_box(self.pool.touch(texts));
    }

    /// Adds one edge whose strings are already in the shared tables.
    pub(crate) fn add_interned(&mut self, edge: &InternedEdge<'_>) -> Result<(), CommonsenseError> {
        if self.edges.len() >= (u32::MAX - 1) as usize {
            return Err(CommonsenseError::TooLarge("more than 2^32-2 edges".into()));
        }
        let shared_relation = edge.relation as usize;
        if self.relation_numbers.len() <= shared_relation {
            self.relation_numbers.resize(shared_relation + 1, u16::MAX);
        }
        if self.relation_numbers[shared_relation] == u16::MAX {
            self.relation_numbers[shared_relation] = self.relation_order.len() as u16;
            self.relation_order.push(edge.relation);
        }
        let relation = self.relation_numbers[shared_relation];
        let mut ids = [NONE; 6];
        for (id, text) in ids.iter_mut().zip(edge.strings) {
            *id = self.pool.number(text)?;
        }
        let [dataset, license, sources, surface_text, surface_start, surface_end] = ids;
        self.edges.push(EdgeRecord {
            start: edge.start,
            end: edge.end,
            relation,
            pos: PartOfSpeech::to_bits(edge.start_pos) | (PartOfSpeech::to_bits(edge.end_pos) << 4),
            label: edge.label,
            weight: edge.weight,
            dataset,
            license,
            sources,
            surface_text,
            surface_start,
            surface_end,
        });
        Ok(())
    }

    /// Writes the index to `path` (through a temporary file beside it, so a
    /// failed build never leaves a half-written index under the final name).
    pub fn write(self, path: &Path) -> Result<IndexStats, CommonsenseError> {
        let tmp = path.with_extension("partial");
        let stats = self.write_to(&tmp).inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })?;
        std::fs::rename(&tmp, path).map_err(|e| CommonsenseError::io(path, e))?;
        Ok(stats)
    }

    /// Builds the index in memory: its bytes, which
    /// [`Index::from_bytes`](crate::Index::from_bytes) opens, with no file.
    pub fn to_bytes(self) -> Result<(Vec<u8>, IndexStats), CommonsenseError> {
        let name = Path::new(MEMORY_NAME);
        let (sink, stats) = self.encode(Sink::Memory(std::io::Cursor::new(Vec::new())), name)?;
        match sink {
            Sink::Memory(cursor) => Ok((cursor.into_inner(), stats)),
            Sink::File(_) => Err(CommonsenseError::io(
                name,
                std::io::Error::other("the index was written to a file, not to memory"),
            )),
        }
    }

    fn write_to(self, path: &Path) -> Result<IndexStats, CommonsenseError> {
        let file = File::create(path).map_err(|e| CommonsenseError::io(path, e))?;
        self.encode(Sink::File(file), path).map(|(_, stats)| stats)
    }

    /// Encodes the index into `sink`; `path` names it in errors.
    fn encode(self, sink: Sink, path: &Path) -> Result<(Sink, IndexStats), CommonsenseError> {
        let IndexBuilder {
            shared,
            labels,
            relation_order,
            pool,
            mut edges,
            ..
        } = self;
        let concept_shards = shared.concepts.lock_all();
        // Concept ids are ranks in byte order, so the fst's values are the ids.
        let keys = sorted_keys(&concept_shards);
        let concept_count = keys.len();
        let mut rank: Vec<Vec<u32>> = concept_shards.iter().map(|s| vec![0; s.len()]).collect();
        for (new, &(_, _, id)) in keys.iter().enumerate() {
            let (shard, local) = split_id(id);
            rank[shard][local as usize] = new as u32;
        }
        let (key_offsets, key_bytes) = string_table(keys.iter().map(|k| k.1));
        drop(keys);
        let rank_of = |id: u32| {
            let (shard, local) = split_id(id);
            rank[shard][local as usize]
        };
        for edge in &mut edges {
            edge.start = rank_of(edge.start);
            edge.end = rank_of(edge.end);
        }
        drop(rank);

        std::thread::scope(|scope| {
            // The fst is built while the edge tables are sorted and written,
            // so it goes into the file after them.
            let fst = scope.spawn(|| concept_fst(&key_offsets, &key_bytes));
            let out_offsets = bucket_offsets(concept_count, edges.iter().map(|e| e.start));
            let edges = sorted_edges(edges, &out_offsets);
            let in_offsets = bucket_offsets(concept_count, edges.iter().map(|e| e.end));
            // Edges are in start order, so filling each end's bucket in that order
            // leaves it sorted by start; a stable sort by relation finishes the job.
            let mut in_edges = vec![0u32; edges.len()];
            let mut next: Vec<u32> = in_offsets[..concept_count].to_vec();
            for (id, edge) in edges.iter().enumerate() {
                let slot = &mut next[edge.end as usize];
                in_edges[*slot as usize] = id as u32;
                *slot += 1;
            }
            drop(next);
            let relation: Vec<u16> = edges.iter().map(|e| e.relation).collect();
            for bucket in in_offsets.windows(2) {
                let bucket = &mut in_edges[bucket[0] as usize..bucket[1] as usize];
                if bucket.len() > 1 {
                    bucket.sort_by_key(|&id| relation[id as usize]);
                }
            }
            drop(relation);

            let mut out = SectionWriter::new(scope, sink, path)?;
            out.section(Section::ConceptOffsets, |w| w.u64s(&key_offsets))?;
            out.section(Section::ConceptBytes, |w| w.bytes(&key_bytes))?;
            let relations = shared
                .relations
                .lock()
                .unwrap_or_else(PoisonError::into_inner);
            let relation_names = relation_order.iter().map(|&shared_id| {
                relations
                    .names
                    .get(shared_id as usize)
                    .map_or(&[][..], |n| n.as_bytes())
            });
            let (rel_offsets, rel_bytes) = string_table(relation_names);
            out.section(Section::RelationOffsets, |w| w.u64s(&rel_offsets))?;
            out.section(Section::RelationBytes, |w| w.bytes(&rel_bytes))?;
            let (label_offsets, label_bytes) =
                string_table(labels.names.iter().map(String::as_bytes));
            out.section(Section::LabelOffsets, |w| w.u64s(&label_offsets))?;
            out.section(Section::LabelBytes, |w| w.bytes(&label_bytes))?;
            out.section(Section::OutOffsets, |w| w.u32s(&out_offsets))?;
            out.section(Section::Edges, |w| {
                edges.iter().try_for_each(|e| w.bytes(&e.encode()))
            })?;
            out.section(Section::InOffsets, |w| w.u32s(&in_offsets))?;
            out.section(Section::InEdges, |w| w.u32s(&in_edges))?;
            let pool_shards = shared.pool.lock_all();
            let pooled = |entry: &PoolEntry| match *entry {
                PoolEntry::Shared(id) => {
                    let (shard, local) = split_id(id);
                    pool_shards[shard].get(local)
                }
                PoolEntry::Own(start, end) => pool.own.get(start..end).unwrap_or(&[]),
                PoolEntry::ConceptText(id, skip) => {
                    let (shard, local) = split_id(id);
                    concept_shards[shard]
                        .get(local)
                        .get(skip as usize..)
                        .unwrap_or(&[])
                }
            };
            out.section(Section::PoolOffsets, |w| {
                let mut at = 0u64;
                w.bytes(&at.to_le_bytes())?;
                pool.entries.iter().try_for_each(|entry| {
                    at += pooled(entry).len() as u64;
                    w.bytes(&at.to_le_bytes())
                })
            })?;
            let fst = fst
                .join()
                .map_err(|_| CommonsenseError::TooLarge("concept map: builder failed".into()))??;
            out.section(Section::ConceptFst, |w| w.bytes(&fst))?;
            drop(fst);
            out.section(Section::PoolBytes, |w| {
                pool.entries
                    .iter()
                    .try_for_each(|entry| w.bytes(pooled(entry)))
            })?;

            let mut header = Header {
                version: VERSION,
                concepts: concept_count as u32,
                relations: relation_order.len() as u32,
                labels: labels.names.len() as u32,
                edges: edges.len() as u32,
                pool: pool.entries.len() as u32,
                ..Header::default()
            };
            let (sink, bytes) = out.finish(&mut header)?;
            Ok((
                sink,
                IndexStats {
                    concepts: concept_count as u64,
                    edges: edges.len() as u64,
                    relations: relation_order.len() as u64,
                    bytes,
                },
            ))
        })
    }
}

/// A concept key with its first eight bytes as a big-endian number (so
/// most comparisons are one integer compare) and its id.
type SortKey<'s> = (u64, &'s [u8], u32);

/// Every concept key in byte order, sorted in two halves on two threads and merged.
fn sorted_keys<'s>(shards: &'s [std::sync::MutexGuard<'_, Shard>]) -> Vec<SortKey<'s>> {
    let mut keys: Vec<SortKey<'s>> = Vec::with_capacity(shards.iter().map(|s| s.len()).sum());
    for (shard_no, shard) in shards.iter().enumerate() {
        for local in 0..shard.len() as u32 {
            let key = shard.get(local);
            let mut prefix = [0u8; 8];
            let n = key.len().min(8);
            prefix[..n].copy_from_slice(&key[..n]);
            keys.push((u64::from_be_bytes(prefix), key, join_id(shard_no, local)));
        }
    }
    let order = |a: &SortKey<'_>, b: &SortKey<'_>| a.0.cmp(&b.0).then_with(|| a.1.cmp(b.1));
    let mid = keys.len() / 2;
    let (low, high) = keys.split_at_mut(mid);
    std::thread::scope(|scope| {
        scope.spawn(|| low.sort_unstable_by(order));
        high.sort_unstable_by(order);
    });
    let mut merged = Vec::with_capacity(keys.len());
    let (mut i, mut j) = (0, mid);
    while i < mid && j < keys.len() {
        if order(&keys[i], &keys[j]).is_le() {
            merged.push(keys[i]);
            i += 1;
        } else {
            merged.push(keys[j]);
            j += 1;
        }
    }
    merged.extend_from_slice(&keys[i..mid]);
    merged.extend_from_slice(&keys[j..]);
    merged
}

/// The concept map from sorted keys to their ranks.
fn concept_fst(offsets: &[u64], bytes: &[u8]) -> Result<Vec<u8>, CommonsenseError> {
    let too_large = |e: fst::Error| CommonsenseError::TooLarge(format!("concept map: {e}"));
    let mut fst = fst::MapBuilder::memory();
    for (id, range) in offsets.windows(2).enumerate() {
        let key = bytes
            .get(range[0] as usize..range[1] as usize)
            .unwrap_or(&[]);
        fst.insert(key, id as u64).map_err(too_large)?;
    }
    fst.into_inner().map_err(too_large)
}

/// The edges in (start, relation, end) order, equal ones in the order they
/// were added: a counting sort by start, then a sort of each start's run.
fn sorted_edges(edges: Vec<EdgeRecord>, out_offsets: &[u32]) -> Vec<EdgeRecord> {
    let mut next: Vec<u32> = out_offsets[..out_offsets.len() - 1].to_vec();
    let mut sorted = edges.clone();
    for edge in edges {
        let slot = &mut next[edge.start as usize];
        sorted[*slot as usize] = edge;
        *slot += 1;
    }
    drop(next);
    for run in out_offsets.windows(2) {
        let run = &mut sorted[run[0] as usize..run[1] as usize];
        if run.len() > 1 {
            run.sort_by_key(|e| (e.relation, e.end));
        }
    }
    sorted
}

/// CSR offsets: for each of `count` buckets, where its run starts, plus the end.
fn bucket_offsets(count: usize, buckets: impl Iterator<Item = u32>) -> Vec<u32> {
    let mut offsets = vec![0u32; count + 1];
    for bucket in buckets {
        offsets[bucket as usize + 1] += 1;
    }
    for i in 1..offsets.len() {
        offsets[i] += offsets[i - 1];
    }
    offsets
}

/// A string table: count + 1 offsets into the concatenated bytes.
fn string_table<'a>(names: impl Iterator<Item = &'a [u8]>) -> (Vec<u64>, Vec<u8>) {
    let mut offsets = vec![0u64];
    let mut bytes = Vec::new();
    for name in names {
        bytes.extend_from_slice(name);
        offsets.push(bytes.len() as u64);
    }
    (offsets, bytes)
}

/// How many bytes the writer gathers before handing them to be written.
const WRITE_BUFFER: usize = 1 << 22;

/// The name errors give an index built in memory.
pub(crate) const MEMORY_NAME: &str = "<commonsense index in memory>";

/// Where an index is written: a file, or memory.
enum Sink {
    File(File),
    Memory(std::io::Cursor<Vec<u8>>),
}

impl Sink {
    fn write_all(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        match self {
            Sink::File(file) => file.write_all(bytes),
            Sink::Memory(cursor) => cursor.write_all(bytes),
        }
    }

    /// Asks the kernel to start writing a file's new bytes out (see `writeback`).
    fn start_writeback(&self, offset: u64, len: usize) {
        if let Sink::File(file) = self {
            writeback::start(file, offset, len);
        }
    }

    /// Writes the header over the placeholder at the start, and makes a
    /// file durable.
    fn finish(&mut self, header: &[u8]) -> std::io::Result<()> {
        match self {
            Sink::File(file) => {
                file.seek(SeekFrom::Start(0))?;
                file.write_all(header)?;
                file.sync_all()
            }
            Sink::Memory(cursor) => {
                cursor.seek(SeekFrom::Start(0))?;
                cursor.write_all(header)
            }
        }
    }
}

/// What the writing thread hands back: the sink, the crc of every byte it
/// wrote, and its first error.
type Written = (Sink, crc32fast::Hasher, std::io::Result<()>);

/// Writes sections one after another, keeping the section table. The bytes
/// go in buffers to a thread of their own, which checksums and writes them,
/// so copying them into the page cache overlaps with encoding the next ones.
struct SectionWriter<'p, 'scope> {
    full: Option<std::sync::mpsc::SyncSender<Vec<u8>>>,
    empty: std::sync::mpsc::Receiver<Vec<u8>>,
    writing: std::thread::ScopedJoinHandle<'scope, Written>,
    buffer: Vec<u8>,
    path: &'p Path,
    at: u64,
    sections: [(u64, u64); SECTION_COUNT],
}

impl<'p, 'scope> SectionWriter<'p, 'scope> {
    fn new<'env>(
        scope: &'scope std::thread::Scope<'scope, 'env>,
        mut file: Sink,
        path: &'p Path,
    ) -> Result<SectionWriter<'p, 'scope>, CommonsenseError> {
        file.write_all(&[0u8; HEADER_LEN])
            .map_err(|e| CommonsenseError::io(path, e))?;
        let (full, to_write) = std::sync::mpsc::sync_channel::<Vec<u8>>(2);
        let (written, empty) = std::sync::mpsc::channel::<Vec<u8>>();
        let writing = scope.spawn(move || {
            let mut crc = crc32fast::Hasher::new();
            let mut result = Ok(());
            let mut written_to = HEADER_LEN as u64;
            for mut buffer in to_write {
                if result.is_ok() {
                    crc.update(&buffer);
                    result = file.write_all(&buffer);
                    file.start_writeback(written_to, buffer.len());
                    written_to += buffer.len() as u64;
                }
                buffer.clear();
                let _ = written.send(buffer);
            }
            (file, crc, result)
        });
        Ok(SectionWriter {
            full: Some(full),
            empty,
            writing,
            buffer: Vec::with_capacity(WRITE_BUFFER),
            path,
            at: HEADER_LEN as u64,
            sections: [(0, 0); SECTION_COUNT],
        })
    }

    /// Hands the gathered bytes to the writing thread.
    fn flush(&mut self) -> Result<(), CommonsenseError> {
        if self.buffer.is_empty() {
            return Ok(());
        }
        let next = self
            .empty
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(WRITE_BUFFER));
        let full = std::mem::replace(&mut self.buffer, next);
        match &self.full {
            Some(sender) if sender.send(full).is_ok() => Ok(()),
            _ => Err(CommonsenseError::io(
                self.path,
                std::io::Error::other("the writing thread stopped"),
            )),
        }
    }

    fn bytes(&mut self, mut bytes: &[u8]) -> Result<(), CommonsenseError> {
        self.at += bytes.len() as u64;
        while self.buffer.len() + bytes.len() > WRITE_BUFFER {
            let (now, later) = bytes.split_at(WRITE_BUFFER - self.buffer.len());
            self.buffer.extend_from_slice(now);
            self.flush()?;
            bytes = later;
        }
        self.buffer.extend_from_slice(bytes);
        Ok(())
    }

    fn u32s(&mut self, values: &[u32]) -> Result<(), CommonsenseError> {
        values.iter().try_for_each(|v| self.bytes(&v.to_le_bytes()))
    }

    fn u64s(&mut self, values: &[u64]) -> Result<(), CommonsenseError> {
        values.iter().try_for_each(|v| self.bytes(&v.to_le_bytes()))
    }

    fn section(
        &mut self,
        section: Section,
        write: impl FnOnce(&mut Self) -> Result<(), CommonsenseError>,
    ) -> Result<(), CommonsenseError> {
        let padding = (8 - self.at % 8) % 8;
        self.bytes(&[0u8; 8][..padding as usize])?;
        let start = self.at;
        write(self)?;
        self.sections[section as usize] = (start, self.at - start);
        Ok(())
    }

    fn finish(mut self, header: &mut Header) -> Result<(Sink, u64), CommonsenseError> {
        self.flush()?;
        let SectionWriter {
            full,
            writing,
            path,
            at,
            sections,
            ..
        } = self;
        drop(full);
        let io = |e| CommonsenseError::io(path, e);
        let (mut file, crc, result) = writing
            .join()
            .map_err(|_| io(std::io::Error::other("the writing thread failed")))?;
        result.map_err(io)?;
        header.file_len = at;
        header.data_crc = crc.finalize();
        header.sections = sections;
        header.header_crc = header.compute_crc();
        file.finish(&header.encode()).map_err(io)?;
        Ok((file, header.file_len))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::index::Index;

    fn edge<'a>(start: &'a str, end: &'a str, surface: Option<&'a str>) -> NewEdge<'a> {
        NewEdge {
            relation: "IsA",
            start: ConceptUri::parse(start).unwrap(),
            end: ConceptUri::parse(end).unwrap(),
            weight: 1.0,
            label: "ConceptNet",
            dataset: Some("/d/test"),
            license: None,
            sources: None,
            surface_text: surface,
            surface_start: None,
            surface_end: None,
        }
    }

    #[test]
    fn an_empty_builder_writes_an_index_with_nothing_in_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("empty.idx");
        let stats = IndexBuilder::new().write(&path).unwrap();
        assert_eq!((stats.concepts, stats.edges), (0, 0));
        let index = Index::open(&path).unwrap();
        index.verify().unwrap();
        assert_eq!(index.concept_count(), 0);
        assert_eq!(index.concept_by_key("en/pill"), None);
    }

    #[test]
    fn equal_edges_keep_the_order_they_were_added_in() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("ties.idx");
        let mut builder = IndexBuilder::new();
        for surface in ["first", "second", "third"] {
            builder
                .add(&edge("/c/en/pill/n", "/c/en/medicine/n", Some(surface)))
                .unwrap();
        }
        builder
            .add(&edge("/c/en/pill/n", "/c/en/capsule/n", None))
            .unwrap();
        builder.write(&path).unwrap();
        let index = Index::open(&path).unwrap();
        let pill = index.concept_by_key("en/pill").unwrap();
        let surfaces: Vec<Option<String>> = index
            .out_edges(pill)
            .unwrap()
            .iter()
            .map(|e| index.details(e).unwrap().surface_text.map(str::to_string))
            .collect();
        assert_eq!(
            surfaces,
            [
                None,
                Some("first".into()),
                Some("second".into()),
                Some("third".into())
            ]
        );
    }
}
