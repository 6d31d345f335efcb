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

/// Strings that edges refer to by id, each stored once. The dedup table keeps
/// only a hash per string and compares against the pool on a hit, so it costs
/// a few bytes per string rather than a second copy; on the rare hash
/// collision between different strings the newcomer is simply stored again.
#[derive(Default)]
struct StringPool {
    bytes: Vec<u8>,
    offsets: Vec<u64>,
    interned: FxHashMap<u64, u32>,
}

impl StringPool {
    /// Stores `text` without looking for an earlier copy.
    fn push(&mut self, text: &str) -> Result<u32, CommonsenseError> {
        let id = u32::try_from(self.offsets.len())
            .ok()
            .filter(|&id| id != NONE)
            .ok_or_else(|| CommonsenseError::TooLarge("more than 2^32-1 pooled strings".into()))?;
        self.offsets.push(self.bytes.len() as u64);
        self.bytes.extend_from_slice(text.as_bytes());
        Ok(id)
    }

    /// Stores `text` once, returning the earlier copy's id when there is one.
    fn intern(&mut self, text: &str) -> Result<u32, CommonsenseError> {
        let hash = {
            let mut hasher = rustc_hash::FxHasher::default();
            std::hash::Hasher::write(&mut hasher, text.as_bytes());
            std::hash::Hasher::finish(&hasher)
        };
        if let Some(&id) = self.interned.get(&hash) {
            if self.get(id) == text.as_bytes() {
                return Ok(id);
            }
            return self.push(text);
        }
        let id = self.push(text)?;
        self.interned.insert(hash, id);
        Ok(id)
    }

    /// The bytes of a stored string (ids come from `push`, so they are in range).
    fn get(&self, id: u32) -> &[u8] {
        let start = self.offsets[id as usize] as usize;
        let end = self
            .offsets
            .get(id as usize + 1)
            .map_or(self.bytes.len(), |&e| e as usize);
        &self.bytes[start..end]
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
    concepts: FxHashMap<Box<str>, u32>,
    relations: NameTable,
    labels: NameTable,
    pool: StringPool,
    edges: Vec<EdgeRecord>,
    key: String,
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

    fn concept(&mut self, uri: &ConceptUri<'_>) -> Result<u32, CommonsenseError> {
        uri.write_key(&mut self.key);
        if let Some(&id) = self.concepts.get(self.key.as_str()) {
            return Ok(id);
        }
        let id = u32::try_from(self.concepts.len())
            .ok()
            .filter(|&id| id < u32::MAX - 1)
            .ok_or_else(|| CommonsenseError::TooLarge("more than 2^32-2 concepts".into()))?;
        self.concepts.insert(self.key.as_str().into(), id);
        Ok(id)
    }

    /// Adds one edge.
    pub fn add(&mut self, edge: &NewEdge<'_>) -> Result<(), CommonsenseError> {
        if self.edges.len() >= (u32::MAX - 1) as usize {
            return Err(CommonsenseError::TooLarge("more than 2^32-2 edges".into()));
        }
        let start = self.concept(&edge.start)?;
        let end = self.concept(&edge.end)?;
        let relation = self
            .relations
            .id(edge.relation, u16::MAX as usize, "relations")? as u16;
        let label = self
            .labels
            .id(edge.label, u8::MAX as usize, "source labels")? as u8;
        let pool = &mut self.pool;
        let mut interned = |text: Option<&str>| text.map_or(Ok(NONE), |t| pool.intern(t));
        let dataset = interned(edge.dataset)?;
        let license = interned(edge.license)?;
        let sources = interned(edge.sources)?;
        let surface_start = interned(edge.surface_start)?;
        let surface_end = interned(edge.surface_end)?;
        let surface_text = interned(edge.surface_text)?;
        self.edges.push(EdgeRecord {
            start,
            end,
            relation,
            pos: PartOfSpeech::to_bits(edge.start.pos) | (PartOfSpeech::to_bits(edge.end.pos) << 4),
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
        let mut keys: Vec<(Box<str>, u32)> = concepts.into_iter().collect();
        keys.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        let mut rank = vec![0u32; keys.len()];
        for (new, (_, old)) in keys.iter().enumerate() {
            rank[*old as usize] = new as u32;
        }
        for edge in &mut edges {
            edge.start = rank[edge.start as usize];
            edge.end = rank[edge.end as usize];
        }
        drop(rank);
        edges.sort_unstable_by_key(|e| (e.start, e.relation, e.end));

        let concept_count = keys.len();
        let mut fst = fst::MapBuilder::memory();
        for (id, (key, _)) in keys.iter().enumerate() {
            fst.insert(key.as_bytes(), id as u64)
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
        let (key_offsets, key_bytes) = string_table(keys.iter().map(|(k, _)| k.as_ref()));
        drop(keys);
        out.section(Section::ConceptOffsets, |w| w.u64s(&key_offsets))?;
        out.section(Section::ConceptBytes, |w| w.bytes(&key_bytes))?;
        drop((key_offsets, key_bytes));
        let (rel_offsets, rel_bytes) = string_table(relations.names.iter().map(String::as_str));
        out.section(Section::RelationOffsets, |w| w.u64s(&rel_offsets))?;
        out.section(Section::RelationBytes, |w| w.bytes(&rel_bytes))?;
        let (label_offsets, label_bytes) = string_table(labels.names.iter().map(String::as_str));
        out.section(Section::LabelOffsets, |w| w.u64s(&label_offsets))?;
        out.section(Section::LabelBytes, |w| w.bytes(&label_bytes))?;
        out.section(Section::OutOffsets, |w| w.u32s(&out_offsets))?;
        out.section(Section::Edges, |w| {
            edges.iter().try_for_each(|e| w.bytes(&e.encode()))
        })?;
        out.section(Section::InOffsets, |w| w.u32s(&in_offsets))?;
        out.section(Section::InEdges, |w| w.u32s(&in_edges))?;
        let mut pool_offsets = pool.offsets;
        pool_offsets.push(pool.bytes.len() as u64);
        out.section(Section::PoolOffsets, |w| w.u64s(&pool_offsets))?;
        out.section(Section::PoolBytes, |w| w.bytes(&pool.bytes))?;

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
fn string_table<'a>(names: impl Iterator<Item = &'a str>) -> (Vec<u64>, Vec<u8>) {
    let mut offsets = vec![0u64];
    let mut bytes = Vec::new();
    for name in names {
        bytes.extend_from_slice(name.as_bytes());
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
