//! The memory-mapped index: opening it safely and reading concepts and edges.
//!
//! Opening checks the header (magic, version, crc, length, section bounds and
//! sizes) and the concept map's own checksum, which touches the header and
//! the concept map only. Every later read goes through a bounds-checked
//! accessor, so a damaged file yields `CommonsenseError::Corrupt`, never a
//! panic or an out-of-bounds read; `Index::verify` checks every byte's crc.

use std::fs::File;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use memmap2::Mmap;

use crate::concept::{concept_key, split_key, PartOfSpeech};
use crate::error::CommonsenseError;
use crate::format::{
    EdgeRecord, Header, Section, EDGE_LEN, HEADER_LEN, MAGIC, NONE, SECTION_COUNT, VERSION,
};

/// The error for bytes too short to hold a header: a truncated index when
/// they start like one.
fn short(path: PathBuf, start: &[u8], len: u64) -> CommonsenseError {
    if start.len() >= 8 && start[..8] == MAGIC {
        CommonsenseError::Truncated {
            path,
            expected: HEADER_LEN as u64,
            found: len,
        }
    } else {
        CommonsenseError::NotAnIndex { path }
    }
}

/// A concept's number in one index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ConceptId(pub u32);

/// A relation's number in one index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RelationId(pub u16);

/// An edge as the index stores it; names are resolved through the index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeRef {
    /// The edge's record number.
    pub id: u32,
    /// The start concept.
    pub start: ConceptId,
    /// The end concept.
    pub end: ConceptId,
    /// The relation.
    pub relation: RelationId,
    /// The start's part of speech, when the source gave one.
    pub start_pos: Option<PartOfSpeech>,
    /// The end's part of speech, when the source gave one.
    pub end_pos: Option<PartOfSpeech>,
    /// The edge's weight.
    pub weight: f32,
    label: u8,
    record: EdgeRecord,
}

impl EdgeRef {
    /// The weight as the decimal the source wrote (2.83, not 2.8299999237).
    pub fn weight_decimal(&self) -> f64 {
        self.weight
            .to_string()
            .parse()
            .unwrap_or(f64::from(self.weight))
    }
}

/// Where an edge came from and how it was stated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeDetails<'i> {
    /// The source label (`ConceptNet`, `WordNet`).
    pub label: &'i str,
    /// The dataset.
    pub dataset: Option<&'i str>,
    /// The licence.
    pub license: Option<&'i str>,
    /// The sources, as the JSON array the dump wrote.
    pub sources: Option<&'i str>,
    /// The surface sentence (for WordNet, the start synset's gloss).
    pub surface_text: Option<&'i str>,
    /// The words naming the start.
    pub surface_start: Option<&'i str>,
    /// The words naming the end.
    pub surface_end: Option<&'i str>,
}

/// An index's bytes: a read-only mapping of its file, or bytes built in memory.
enum Bytes {
    Mapped(Mmap),
    Owned(Vec<u8>),
}

impl std::ops::Deref for Bytes {
    type Target = [u8];

    fn deref(&self) -> &[u8] {
        match self {
            Bytes::Mapped(map) => map,
            Bytes::Owned(bytes) => bytes,
        }
    }
}

/// The concept map's bytes, shared with the index's.
struct FstBytes {
    map: Arc<Bytes>,
    range: Range<usize>,
}

impl AsRef<[u8]> for FstBytes {
    fn as_ref(&self) -> &[u8] {
        self.map.get(self.range.clone()).unwrap_or(&[])
    }
}

/// An open index: a mapped file, or bytes in memory.
pub struct Index {
    path: PathBuf,
    map: Arc<Bytes>,
    header: Header,
    sections: [Range<usize>; SECTION_COUNT],
    concepts: fst::Map<FstBytes>,
    relations: Vec<String>,
    labels: Vec<String>,
}

impl std::fmt::Debug for Index {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Index")
            .field("path", &self.path)
            .field("concepts", &self.header.concepts)
            .field("edges", &self.header.edges)
            .finish()
    }
}

impl Index {
    /// Opens and checks an index file.
    pub fn open(path: impl AsRef<Path>) -> Result<Index, CommonsenseError> {
        let path = path.as_ref().to_path_buf();
        let file = File::open(&path).map_err(|e| CommonsenseError::io(&path, e))?;
        let len = file
            .metadata()
            .map_err(|e| CommonsenseError::io(&path, e))?
            .len();
        if len < HEADER_LEN as u64 {
            let mut start = Vec::new();
            std::io::Read::read_to_end(&mut std::io::Read::take(&file, 8), &mut start)
                .map_err(|e| CommonsenseError::io(&path, e))?;
            return Err(short(path, &start, len));
        }
        // SAFETY: the mapping is read-only and every read of it is bounds-checked;
        // like any mmap reader, we rely on nobody truncating the file while it is open.
        let map = unsafe { Mmap::map(&file) }.map_err(|e| CommonsenseError::io(&path, e))?;
        Index::from_storage(path, Bytes::Mapped(map))
    }

    /// Opens and checks an index held in memory, such as
    /// [`IndexBuilder::to_bytes`](crate::IndexBuilder::to_bytes) gives or
    /// [`bundled_index`](crate::bundled_index) builds. Errors name it as
    /// `<commonsense index in memory>`.
    pub fn from_bytes(bytes: Vec<u8>) -> Result<Index, CommonsenseError> {
        let path = PathBuf::from(crate::builder::MEMORY_NAME);
        if bytes.len() < HEADER_LEN {
            return Err(short(path, &bytes, bytes.len() as u64));
        }
        Index::from_storage(path, Bytes::Owned(bytes))
    }

    /// Checks the header and sections of an index's bytes.
    fn from_storage(path: PathBuf, bytes: Bytes) -> Result<Index, CommonsenseError> {
        let len = bytes.len() as u64;
        let map = Arc::new(bytes);
        let header_bytes: &[u8; HEADER_LEN] = map
            .get(..HEADER_LEN)
            .and_then(|b| b.try_into().ok())
            .ok_or_else(|| CommonsenseError::NotAnIndex { path: path.clone() })?;
        if header_bytes[..8] != MAGIC {
            return Err(CommonsenseError::NotAnIndex { path });
        }
        let header = Header::decode(header_bytes);
        if header.version != VERSION {
            return Err(CommonsenseError::WrongVersion {
                path,
                found: header.version,
                expected: VERSION,
            });
        }
        let corrupt = |what: String| CommonsenseError::Corrupt {
            path: path.clone(),
            what,
        };
        if header.compute_crc() != header.header_crc {
            return Err(corrupt("header checksum mismatch".into()));
        }
        if len < header.file_len {
            return Err(CommonsenseError::Truncated {
                path,
                expected: header.file_len,
                found: len,
            });
        }
        if len > header.file_len {
            return Err(corrupt(format!(
                "{} bytes after the end the header records ({})",
                len - header.file_len,
                header.file_len
            )));
        }
        let mut sections: [Range<usize>; SECTION_COUNT] = Default::default();
        for section in Section::ALL {
            let (offset, size) = header.sections[section as usize];
            let end = offset.checked_add(size).filter(|&end| end <= len);
            let (Some(end), true) = (end, offset >= HEADER_LEN as u64) else {
                return Err(corrupt(format!("{} lies outside the file", section.name())));
            };
            sections[section as usize] = offset as usize..end as usize;
        }
        let n = header.concepts as usize;
        let m = header.edges as usize;
        let expected = [
            (Section::ConceptOffsets, 8 * (n + 1)),
            (
                Section::RelationOffsets,
                8 * (header.relations as usize + 1),
            ),
            (Section::LabelOffsets, 8 * (header.labels as usize + 1)),
            (Section::OutOffsets, 4 * (n + 1)),
            (Section::Edges, EDGE_LEN * m),
            (Section::InOffsets, 4 * (n + 1)),
            (Section::InEdges, 4 * m),
            (Section::PoolOffsets, 8 * (header.pool as usize + 1)),
        ];
        for (section, size) in expected {
            if sections[section as usize].len() != size {
                return Err(corrupt(format!(
                    "{} has {} bytes, expected {size}",
                    section.name(),
                    sections[section as usize].len()
                )));
            }
        }
        let fst_bytes = FstBytes {
            map: Arc::clone(&map),
            range: sections[Section::ConceptFst as usize].clone(),
        };
        let concepts =
            fst::Map::new(fst_bytes).map_err(|e| corrupt(format!("concept map: {e}")))?;
        concepts
            .as_fst()
            .verify()
            .map_err(|e| corrupt(format!("concept map: {e}")))?;
        if concepts.len() != n {
            return Err(corrupt(format!(
                "concept map has {} entries, header says {n}",
                concepts.len()
            )));
        }
        let mut index = Index {
            path,
            map,
            header,
            sections,
            concepts,
            relations: Vec::new(),
            labels: Vec::new(),
        };
        index.relations = (0..index.header.relations as usize)
            .map(|i| {
                index
                    .string(Section::RelationOffsets, Section::RelationBytes, i)
                    .map(str::to_string)
            })
            .collect::<Result<_, _>>()?;
        index.labels = (0..index.header.labels as usize)
            .map(|i| {
                index
                    .string(Section::LabelOffsets, Section::LabelBytes, i)
                    .map(str::to_string)
            })
            .collect::<Result<_, _>>()?;
        Ok(index)
    }

    /// Checks the crc of every byte after the header.
    pub fn verify(&self) -> Result<(), CommonsenseError> {
        let data = self.map.get(HEADER_LEN..).unwrap_or(&[]);
        let found = crc32fast::hash(data);
        if found != self.header.data_crc {
            return Err(self.corrupt(format!(
                "data checksum mismatch (stored {:08x}, computed {found:08x})",
                self.header.data_crc
            )));
        }
        Ok(())
    }

    /// The file this index was opened from (`<commonsense index in memory>`
    /// for one opened from bytes).
    pub fn file(&self) -> &Path {
        &self.path
    }

    /// The number of concepts.
    pub fn concept_count(&self) -> usize {
        self.header.concepts as usize
    }

    /// The number of edges.
    pub fn edge_count(&self) -> usize {
        self.header.edges as usize
    }

    /// The relations the index holds, numbered by `RelationId`.
    pub fn relations(&self) -> &[String] {
        &self.relations
    }

    /// The number of a relation, if any edge has it.
    pub fn relation(&self, name: &str) -> Option<RelationId> {
        self.relations
            .iter()
            .position(|r| r == name)
            .map(|i| RelationId(i as u16))
    }

    /// A relation's name.
    pub fn relation_name(&self, relation: RelationId) -> Result<&str, CommonsenseError> {
        self.relations
            .get(relation.0 as usize)
            .map(String::as_str)
            .ok_or_else(|| self.corrupt(format!("relation {} does not exist", relation.0)))
    }

    /// The concept a query names: a URI, an external node or English text (see `concept_key`).
    pub fn concept(&self, query: &str) -> Option<ConceptId> {
        self.concept_by_key(&concept_key(query))
    }

    /// The concept stored under an exact index key (`en/business day`).
    pub fn concept_by_key(&self, key: &str) -> Option<ConceptId> {
        self.concepts.get(key).map(|id| ConceptId(id as u32))
    }

    /// A concept's index key (`en/business day`).
    pub fn concept_key(&self, concept: ConceptId) -> Result<&str, CommonsenseError> {
        if concept.0 >= self.header.concepts {
            return Err(self.corrupt(format!("concept {} does not exist", concept.0)));
        }
        self.string(
            Section::ConceptOffsets,
            Section::ConceptBytes,
            concept.0 as usize,
        )
    }

    /// A concept's text without its language (`business day`).
    pub fn concept_text(&self, concept: ConceptId) -> Result<&str, CommonsenseError> {
        self.concept_key(concept).map(|key| split_key(key).1)
    }

    /// The edges that start at `concept`, sorted by relation then end.
    pub fn out_edges(&self, concept: ConceptId) -> Result<Vec<EdgeRef>, CommonsenseError> {
        self.out_edges_iter(concept)?.collect()
    }

    /// The edges that start at `concept`, sorted by relation then end, each
    /// read from the file as the iterator reaches it (nothing allocated).
    pub fn out_edges_iter(
        &self,
        concept: ConceptId,
    ) -> Result<
        impl ExactSizeIterator<Item = Result<EdgeRef, CommonsenseError>> + '_,
        CommonsenseError,
    > {
        let run = self.run(Section::OutOffsets, concept)?;
        Ok(run.map(|id| self.edge(id)))
    }

    /// The edges that end at `concept`, sorted by relation then start.
    pub fn in_edges(&self, concept: ConceptId) -> Result<Vec<EdgeRef>, CommonsenseError> {
        let run = self.run(Section::InOffsets, concept)?;
        run.map(|slot| self.in_edge(slot)).collect()
    }

    /// The edges of one relation that start at `concept`.
    pub fn out_edges_by(
        &self,
        concept: ConceptId,
        relation: RelationId,
    ) -> Result<Vec<EdgeRef>, CommonsenseError> {
        let run = self.run(Section::OutOffsets, concept)?;
        let run = self.relation_run(run, relation, |id| self.edge(id))?;
        run.map(|id| self.edge(id)).collect()
    }

    /// The edges of one relation that end at `concept`.
    pub fn in_edges_by(
        &self,
        concept: ConceptId,
        relation: RelationId,
    ) -> Result<Vec<EdgeRef>, CommonsenseError> {
        let run = self.run(Section::InOffsets, concept)?;
        let run = self.relation_run(run, relation, |slot| self.in_edge(slot))?;
        run.map(|slot| self.in_edge(slot)).collect()
    }

    /// Where an edge came from and how it was stated.
    pub fn details(&self, edge: &EdgeRef) -> Result<EdgeDetails<'_>, CommonsenseError> {
        let r = &edge.record;
        Ok(EdgeDetails {
            label: self.label(edge)?,
            dataset: self.pooled(r.dataset)?,
            license: self.pooled(r.license)?,
            sources: self.pooled(r.sources)?,
            surface_text: self.pooled(r.surface_text)?,
            surface_start: self.pooled(r.surface_start)?,
            surface_end: self.pooled(r.surface_end)?,
        })
    }

    /// The source label of an edge (`ConceptNet`, `WordNet`).
    pub fn label(&self, edge: &EdgeRef) -> Result<&str, CommonsenseError> {
        self.labels
            .get(edge.label as usize)
            .map(String::as_str)
            .ok_or_else(|| {
                self.corrupt(format!("edge {} has unknown label {}", edge.id, edge.label))
            })
    }

    /// Every edge, in record order.
    pub fn edges(&self) -> impl Iterator<Item = Result<EdgeRef, CommonsenseError>> + '_ {
        (0..self.header.edges as usize).map(|id| self.edge(id))
    }

    fn corrupt(&self, what: String) -> CommonsenseError {
        CommonsenseError::Corrupt {
            path: self.path.clone(),
            what,
        }
    }

    fn section(&self, section: Section) -> &[u8] {
        self.map
            .get(self.sections[section as usize].clone())
            .unwrap_or(&[])
    }

    fn u32_at(&self, section: Section, i: usize) -> Result<u32, CommonsenseError> {
        self.section(section)
            .get(i * 4..i * 4 + 4)
            .and_then(|b| b.try_into().ok())
            .map(u32::from_le_bytes)
            .ok_or_else(|| self.corrupt(format!("{} has no entry {i}", section.name())))
    }

    fn string(&self, offsets: Section, bytes: Section, i: usize) -> Result<&str, CommonsenseError> {
        // Both offsets from one read: this runs for every edge a look-up returns.
        let (start, end) = self
            .section(offsets)
            .get(i * 8..i * 8 + 16)
            .map(|pair| pair.split_at(8))
            .map(|(start, end)| (le_u64(start), le_u64(end)))
            .ok_or_else(|| self.corrupt(format!("{} has no entry {}", offsets.name(), i + 1)))?;
        let text = usize::try_from(start)
            .ok()
            .zip(usize::try_from(end).ok())
            .and_then(|(s, e)| self.section(bytes).get(s..e))
            .ok_or_else(|| {
                self.corrupt(format!(
                    "{} entry {i} lies outside its section",
                    bytes.name()
                ))
            })?;
        std::str::from_utf8(text)
            .map_err(|_| self.corrupt(format!("{} entry {i} is not UTF-8", bytes.name())))
    }

    fn pooled(&self, id: u32) -> Result<Option<&str>, CommonsenseError> {
        if id == NONE {
            return Ok(None);
        }
        if id >= self.header.pool {
            return Err(self.corrupt(format!("string {id} does not exist")));
        }
        self.string(Section::PoolOffsets, Section::PoolBytes, id as usize)
            .map(Some)
    }

    /// The run of a concept in a CSR offset table.
    fn run(&self, offsets: Section, concept: ConceptId) -> Result<Range<usize>, CommonsenseError> {
        let i = concept.0 as usize;
        let lo = self.u32_at(offsets, i)? as usize;
        let hi = self.u32_at(offsets, i + 1)? as usize;
        if lo > hi || hi > self.header.edges as usize {
            return Err(self.corrupt(format!(
                "{} of concept {i} are out of order",
                offsets.name()
            )));
        }
        Ok(lo..hi)
    }

    /// The part of a run (sorted by relation) that has `relation`.
    fn relation_run(
        &self,
        run: Range<usize>,
        relation: RelationId,
        edge_at: impl Fn(usize) -> Result<EdgeRef, CommonsenseError>,
    ) -> Result<Range<usize>, CommonsenseError> {
        let first_not_below = |target: u16| -> Result<usize, CommonsenseError> {
            let (mut lo, mut hi) = (run.start, run.end);
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if edge_at(mid)?.relation.0 < target {
                    lo = mid + 1;
                } else {
                    hi = mid;
                }
            }
            Ok(lo)
        };
        let start = first_not_below(relation.0)?;
        let end = match relation.0.checked_add(1) {
            Some(next) => first_not_below(next)?,
            None => run.end,
        };
        Ok(start..end.max(start))
    }

    fn edge(&self, id: usize) -> Result<EdgeRef, CommonsenseError> {
        let bytes: &[u8; EDGE_LEN] = self
            .section(Section::Edges)
            .get(id * EDGE_LEN..(id + 1) * EDGE_LEN)
            .and_then(|b| b.try_into().ok())
            .ok_or_else(|| self.corrupt(format!("edge {id} does not exist")))?;
        let record = EdgeRecord::decode(bytes);
        if record.start >= self.header.concepts || record.end >= self.header.concepts {
            return Err(self.corrupt(format!("edge {id} names a concept that does not exist")));
        }
        Ok(EdgeRef {
            id: id as u32,
            start: ConceptId(record.start),
            end: ConceptId(record.end),
            relation: RelationId(record.relation),
            start_pos: PartOfSpeech::from_bits(record.pos & 0x0f),
            end_pos: PartOfSpeech::from_bits(record.pos >> 4),
            weight: record.weight,
            label: record.label,
            record,
        })
    }

    fn in_edge(&self, slot: usize) -> Result<EdgeRef, CommonsenseError> {
        let id = self.u32_at(Section::InEdges, slot)?;
        self.edge(id as usize)
    }
}

/// A little-endian u64 from exactly eight bytes (0 from any other length).
fn le_u64(bytes: &[u8]) -> u64 {
    bytes.try_into().map_or(0, u64::from_le_bytes)
}

#[cfg(test)]
mod memory_tests {
    use super::*;
    use crate::conceptnet::{bundled_index, import_bundled};
    use crate::IndexBuilder;

    #[test]
    fn the_bundled_index_in_memory_answers_like_its_file() {
        let in_memory = bundled_index().unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("core.idx");
        let mut builder = IndexBuilder::new();
        import_bundled(&mut builder).unwrap();
        builder.write(&path).unwrap();
        let on_disk = Index::open(&path).unwrap();
        in_memory.verify().unwrap();
        assert_eq!(in_memory.concept_count(), on_disk.concept_count());
        assert_eq!(in_memory.edge_count(), on_disk.edge_count());
        assert_eq!(std::fs::read(&path).unwrap(), {
            let mut builder = IndexBuilder::new();
            import_bundled(&mut builder).unwrap();
            builder.to_bytes().unwrap().0
        });
        let wednesday = in_memory.concept("Wednesday").unwrap();
        let weekday = in_memory.concept("weekday").unwrap();
        assert!(in_memory
            .isa_closure(wednesday, 2)
            .unwrap()
            .iter()
            .any(|(c, _)| *c == weekday));
        assert_eq!(in_memory.file(), Path::new("<commonsense index in memory>"));
    }

    #[test]
    fn bad_bytes_are_named_errors() {
        assert!(matches!(
            Index::from_bytes(b"not an index".to_vec()),
            Err(CommonsenseError::NotAnIndex { .. })
        ));
        let mut builder = IndexBuilder::new();
        import_bundled(&mut builder).unwrap();
        let (bytes, _) = builder.to_bytes().unwrap();
        let cut = bytes[..bytes.len() - 1].to_vec();
        assert!(matches!(
            Index::from_bytes(cut),
            Err(CommonsenseError::Truncated { .. })
        ));
        assert!(matches!(
            Index::from_bytes(bytes[..40].to_vec()),
            Err(CommonsenseError::Truncated { .. })
        ));
    }
}
