//! Collects edges from any number of sources and writes them as one index file.

use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::Path;

use rustc_hash::FxHashMap;

use crate::concept::{ConceptUri, PartOfSpeech};
use crate::error::CommonsenseError;
use crate::format::{EdgeRecord, Header, Section, HEADER_LEN, NONE, SECTION_COUNT, VERSION};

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

/// The hash interning uses: the same in every thread, so importers can
/// hash strings off the thread that builds the index.
pub(crate) fn text_hash(text: &str) -> u64 {
    let mut hasher = rustc_hash::FxHasher::default();
    std::hash::Hasher::write(&mut hasher, text.as_bytes());
    std::hash::Hasher::finish(&hasher)
}

/// Strings numbered by id and stored once each in one arena. The dedup
/// table keeps only a hash per string and compares against the arena on a
/// hit, so it costs a few bytes per string rather than a second copy.
#[derive(Default)]
struct StringArena {
    bytes: Vec<u8>,
    starts: Vec<u64>,
    by_hash: FxHashMap<u64, u32>,
}

impl StringArena {
    fn len(&self) -> usize {
        self.starts.len()
    }

    /// Stores `text` without looking for an earlier copy.
    fn push(&mut self, text: &str, limit: u32, what: &str) -> Result<u32, CommonsenseError> {
        let id = u32::try_from(self.starts.len())
            .ok()
            .filter(|&id| id < limit)
            .ok_or_else(|| CommonsenseError::TooLarge(format!("more than {limit} {what}")))?;
        self.starts.push(self.bytes.len() as u64);
        self.bytes.extend_from_slice(text.as_bytes());
        Ok(id)
    }

    /// The id of the string already stored with this hash and text, if any;
    /// `Err(())` when the hash is taken by a different text.
    fn find(&self, text: &str, hash: u64) -> Option<Result<u32, ()>> {
        self.by_hash.get(&hash).map(|&id| {
            if self.get(id) == text.as_bytes() {
                Ok(id)
            } else {
                Err(())
            }
        })
    }

    /// The bytes of a stored string.
    fn get(&self, id: u32) -> &[u8] {
        let start = self.starts.get(id as usize).map_or(0, |&s| s as usize);
        let end = self
            .starts
            .get(id as usize + 1)
            .map_or(self.bytes.len(), |&e| e as usize);
        self.bytes.get(start..end).unwrap_or(&[])
    }
}

/// The pool of edge strings (datasets, licences, sources, surface text). On
/// the rare hash collision between different strings, the newcomer is simply
/// stored again.
#[derive(Default)]
struct StringPool {
    arena: StringArena,
}

impl StringPool {
    fn intern(&mut self, text: &str, hash: u64) -> Result<u32, CommonsenseError> {
        match self.arena.find(text, hash) {
            Some(Ok(id)) => Ok(id),
            Some(Err(())) => self.arena.push(text, NONE, "pooled strings"),
            None => {
                let id = self.arena.push(text, NONE, "pooled strings")?;
                self.arena.by_hash.insert(hash, id);
                Ok(id)
            }
        }
    }
}

/// Concept keys numbered in order of first use; unlike pooled strings a key
/// must never get two ids, so hash collisions go to a small exact table.
#[derive(Default)]
struct ConceptTable {
    arena: StringArena,
    collided: FxHashMap<Box<str>, u32>,
}

impl ConceptTable {
    fn id(&mut self, key: &str, hash: u64) -> Result<u32, CommonsenseError> {
        match self.arena.find(key, hash) {
            Some(Ok(id)) => Ok(id),
            Some(Err(())) => {
                if let Some(&id) = self.collided.get(key) {
                    return Ok(id);
                }
                let id = self.arena.push(key, u32::MAX - 1, "concepts")?;
                self.collided.insert(key.into(), id);
                Ok(id)
            }
            None => {
                let id = self.arena.push(key, u32::MAX - 1, "concepts")?;
                self.arena.by_hash.insert(hash, id);
                Ok(id)
            }
        }
    }

    fn key(&self, id: u32) -> &[u8] {
        self.arena.get(id)
    }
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

/// Gathers edges in memory (40 bytes each plus their distinct strings) and
/// writes the index: sources merge simply by adding them to one builder.
#[derive(Default)]
pub struct IndexBuilder {
    concepts: ConceptTable,
    relations: NameTable,
    labels: NameTable,
    pool: StringPool,
    edges: Vec<EdgeRecord>,
    start_key: String,
    end_key: String,
}

/// Where the surface text sits in `PreparedEdge::strings`.
const SURFACE_TEXT_SLOT: usize = 3;

/// An edge whose keys are made and whose strings are hashed: what importers
/// prepare, possibly on other threads, for `IndexBuilder::add_prepared`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PreparedEdge<'a> {
    pub(crate) relation: &'a str,
    pub(crate) start: (&'a str, u64),
    pub(crate) end: (&'a str, u64),
    pub(crate) start_pos: Option<PartOfSpeech>,
    pub(crate) end_pos: Option<PartOfSpeech>,
    pub(crate) weight: f32,
    pub(crate) label: &'a str,
    /// Dataset, licence, sources, surface text, surface start, surface end, with their hashes.
    pub(crate) strings: [Option<(&'a str, u64)>; 6],
    /// Whether surface texts are worth looking up before storing: WordNet's
    /// glosses repeat on every edge of a synset, ConceptNet's sentences are
    /// nearly all distinct, and skipping the look-up saves a cache miss per edge.
    pub(crate) surface_repeats: bool,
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

    /// Adds one edge.
    pub fn add(&mut self, edge: &NewEdge<'_>) -> Result<(), CommonsenseError> {
        let mut start_key = std::mem::take(&mut self.start_key);
        let mut end_key = std::mem::take(&mut self.end_key);
        edge.start.write_key(&mut start_key);
        edge.end.write_key(&mut end_key);
        let result = self.add_prepared(&PreparedEdge {
            relation: edge.relation,
            start: (&start_key, text_hash(&start_key)),
            end: (&end_key, text_hash(&end_key)),
            start_pos: edge.start.pos,
            end_pos: edge.end.pos,
            weight: edge.weight,
            label: edge.label,
            strings: [
                edge.dataset,
                edge.license,
                edge.sources,
                edge.surface_text,
                edge.surface_start,
                edge.surface_end,
            ]
            .map(|text| text.map(|t| (t, text_hash(t)))),
            surface_repeats: true,
        });
        self.start_key = start_key;
        self.end_key = end_key;
        result
    }

    /// Adds one prepared edge.
    pub(crate) fn add_prepared(&mut self, edge: &PreparedEdge<'_>) -> Result<(), CommonsenseError> {
        if self.edges.len() >= (u32::MAX - 1) as usize {
            return Err(CommonsenseError::TooLarge("more than 2^32-2 edges".into()));
        }
        let start = self.concepts.id(edge.start.0, edge.start.1)?;
        let end = self.concepts.id(edge.end.0, edge.end.1)?;
        let relation = self
            .relations
            .id(edge.relation, u16::MAX as usize, "relations")? as u16;
        let label = self
            .labels
            .id(edge.label, u8::MAX as usize, "source labels")? as u8;
        let mut ids = [NONE; 6];
        for (slot, (id, text)) in ids.iter_mut().zip(edge.strings).enumerate() {
            if let Some((text, hash)) = text {
                *id = if slot == SURFACE_TEXT_SLOT && !edge.surface_repeats {
                    self.pool.arena.push(text, NONE, "pooled strings")?
                } else {
                    self.pool.intern(text, hash)?
                };
            }
        }
        let [dataset, license, sources, surface_text, surface_start, surface_end] = ids;
        self.edges.push(EdgeRecord {
            start,
            end,
            relation,
            pos: PartOfSpeech::to_bits(edge.start_pos) | (PartOfSpeech::to_bits(edge.end_pos) << 4),
            label,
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

    fn write_to(self, path: &Path) -> Result<IndexStats, CommonsenseError> {
        let IndexBuilder {
            concepts,
            relations,
            labels,
            pool,
            mut edges,
            ..
        } = self;
        // Concept ids are ranks in byte order, so the fst's values are the ids.
        let concept_count = concepts.arena.len();
        let mut order: Vec<u32> = (0..concept_count as u32).collect();
        order.sort_unstable_by(|&a, &b| concepts.key(a).cmp(concepts.key(b)));
        let mut rank = vec![0u32; concept_count];
        for (new, &old) in order.iter().enumerate() {
            rank[old as usize] = new as u32;
        }
        for edge in &mut edges {
            edge.start = rank[edge.start as usize];
            edge.end = rank[edge.end as usize];
        }
        drop(rank);
        edges.sort_unstable_by_key(|e| (e.start, e.relation, e.end));

        let mut fst = fst::MapBuilder::memory();
        for (id, &old) in order.iter().enumerate() {
            fst.insert(concepts.key(old), id as u64)
                .map_err(|e| CommonsenseError::TooLarge(format!("concept map: {e}")))?;
        }
        let fst = fst
            .into_inner()
            .map_err(|e| CommonsenseError::TooLarge(format!("concept map: {e}")))?;

        let out_offsets = bucket_offsets(concept_count, edges.iter().map(|e| e.start));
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
        for bucket in in_offsets.windows(2) {
            in_edges[bucket[0] as usize..bucket[1] as usize]
                .sort_by_key(|&id| edges[id as usize].relation);
        }

        let file = File::create(path).map_err(|e| CommonsenseError::io(path, e))?;
        let mut out = SectionWriter::new(BufWriter::with_capacity(1 << 20, file), path)?;
        out.section(Section::ConceptFst, |w| w.bytes(&fst))?;
        drop(fst);
        let (key_offsets, key_bytes) = string_table(order.iter().map(|&old| concepts.key(old)));
        drop((order, concepts));
        out.section(Section::ConceptOffsets, |w| w.u64s(&key_offsets))?;
        out.section(Section::ConceptBytes, |w| w.bytes(&key_bytes))?;
        drop((key_offsets, key_bytes));
        let (rel_offsets, rel_bytes) = string_table(relations.names.iter().map(String::as_bytes));
        out.section(Section::RelationOffsets, |w| w.u64s(&rel_offsets))?;
        out.section(Section::RelationBytes, |w| w.bytes(&rel_bytes))?;
        let (label_offsets, label_bytes) = string_table(labels.names.iter().map(String::as_bytes));
        out.section(Section::LabelOffsets, |w| w.u64s(&label_offsets))?;
        out.section(Section::LabelBytes, |w| w.bytes(&label_bytes))?;
        out.section(Section::OutOffsets, |w| w.u32s(&out_offsets))?;
        out.section(Section::Edges, |w| {
            edges.iter().try_for_each(|e| w.bytes(&e.encode()))
        })?;
        out.section(Section::InOffsets, |w| w.u32s(&in_offsets))?;
        out.section(Section::InEdges, |w| w.u32s(&in_edges))?;
        let mut pool_offsets = pool.arena.starts;
        pool_offsets.push(pool.arena.bytes.len() as u64);
        out.section(Section::PoolOffsets, |w| w.u64s(&pool_offsets))?;
        out.section(Section::PoolBytes, |w| w.bytes(&pool.arena.bytes))?;

        let mut header = Header {
            version: VERSION,
            concepts: concept_count as u32,
            relations: relations.names.len() as u32,
            labels: labels.names.len() as u32,
            edges: edges.len() as u32,
            pool: (pool_offsets.len() - 1) as u32,
            ..Header::default()
        };
        let bytes = out.finish(&mut header)?;
        Ok(IndexStats {
            concepts: concept_count as u64,
            edges: edges.len() as u64,
            relations: relations.names.len() as u64,
            bytes,
        })
    }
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

/// Writes sections one after another, keeping the section table and the data crc.
struct SectionWriter<'p> {
    out: BufWriter<File>,
    path: &'p Path,
    at: u64,
    crc: crc32fast::Hasher,
    sections: [(u64, u64); SECTION_COUNT],
}

impl<'p> SectionWriter<'p> {
    fn new(
        mut out: BufWriter<File>,
        path: &'p Path,
    ) -> Result<SectionWriter<'p>, CommonsenseError> {
        out.write_all(&[0u8; HEADER_LEN])
            .map_err(|e| CommonsenseError::io(path, e))?;
        Ok(SectionWriter {
            out,
            path,
            at: HEADER_LEN as u64,
            crc: crc32fast::Hasher::new(),
            sections: [(0, 0); SECTION_COUNT],
        })
    }

    fn bytes(&mut self, bytes: &[u8]) -> Result<(), CommonsenseError> {
        self.out
            .write_all(bytes)
            .map_err(|e| CommonsenseError::io(self.path, e))?;
        self.crc.update(bytes);
        self.at += bytes.len() as u64;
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

    fn finish(mut self, header: &mut Header) -> Result<u64, CommonsenseError> {
        header.file_len = self.at;
        header.data_crc = self.crc.clone().finalize();
        header.sections = self.sections;
        header.header_crc = header.compute_crc();
        let path = self.path;
        let io = |e| CommonsenseError::io(path, e);
        self.out.seek(SeekFrom::Start(0)).map_err(io)?;
        self.out.write_all(&header.encode()).map_err(io)?;
        let file = self.out.into_inner().map_err(|e| io(e.into_error()))?;
        file.sync_all().map_err(io)?;
        Ok(header.file_len)
    }
}
