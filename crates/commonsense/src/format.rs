//! The on-disk layout of an index file, shared by the writer and the reader.
//!
//! ```text
//! header (HEADER_LEN bytes, little-endian)
//!   0  magic "CANDORCS"        8  version u32        12 reserved
//!   16 file length u64         24 data crc32 u32     28 header crc32 u32
//!   32 concepts u32  36 relations u32  40 labels u32  44 edges u32  48 pool strings u32
//!   56 SECTION_COUNT x (offset u64, length u64)
//! sections, each 8-byte aligned, where the section table says
//! ```
//! Readers take every section from the table, in whatever order. The writer
//! puts them in `Section` order except the concept map, which it builds
//! while the edge tables are written and so places just before the string
//! pool's bytes.
//! The header crc covers the header with its own crc field zeroed; the data
//! crc covers every byte after the header. String tables are `u64` offsets
//! (count + 1 of them) into a byte section. An edge record is EDGE_LEN bytes:
//! start u32, end u32, relation u16, parts of speech u8 (start low nibble, end
//! high nibble), label u8, weight f32, then the pool ids (u32, NONE when
//! absent) of dataset, license, sources, surface text, surface start and
//! surface end. Records are sorted by (start, relation, end); the in-edge
//! table lists record numbers sorted by (end, relation, start).

/// The first eight bytes of every index file.
pub(crate) const MAGIC: [u8; 8] = *b"CANDORCS";
/// The version of the layout this build writes and reads.
pub(crate) const VERSION: u32 = 1;
/// The number of sections.
pub(crate) const SECTION_COUNT: usize = 13;
/// Where the section table starts in the header.
const SECTION_TABLE: usize = 56;
/// The header's length.
pub(crate) const HEADER_LEN: usize = 320;
/// The length of one edge record.
pub(crate) const EDGE_LEN: usize = 40;
/// The pool id that means "absent".
pub(crate) const NONE: u32 = u32::MAX;

/// The sections of an index file, in file order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Section {
    ConceptFst,
    ConceptOffsets,
    ConceptBytes,
    RelationOffsets,
    RelationBytes,
    LabelOffsets,
    LabelBytes,
    OutOffsets,
    Edges,
    InOffsets,
    InEdges,
    PoolOffsets,
    PoolBytes,
}

impl Section {
    /// Every section, in file order.
    pub(crate) const ALL: [Section; SECTION_COUNT] = [
        Section::ConceptFst,
        Section::ConceptOffsets,
        Section::ConceptBytes,
        Section::RelationOffsets,
        Section::RelationBytes,
        Section::LabelOffsets,
        Section::LabelBytes,
        Section::OutOffsets,
        Section::Edges,
        Section::InOffsets,
        Section::InEdges,
        Section::PoolOffsets,
        Section::PoolBytes,
    ];

    /// The name errors use.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Section::ConceptFst => "concept map",
            Section::ConceptOffsets => "concept offsets",
            Section::ConceptBytes => "concept names",
            Section::RelationOffsets => "relation offsets",
            Section::RelationBytes => "relation names",
            Section::LabelOffsets => "label offsets",
            Section::LabelBytes => "label names",
            Section::OutOffsets => "out-edge offsets",
            Section::Edges => "edge records",
            Section::InOffsets => "in-edge offsets",
            Section::InEdges => "in-edge table",
            Section::PoolOffsets => "string pool offsets",
            Section::PoolBytes => "string pool",
        }
    }
}

/// The fixed-size header.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Header {
    pub(crate) version: u32,
    pub(crate) file_len: u64,
    pub(crate) data_crc: u32,
    pub(crate) header_crc: u32,
    pub(crate) concepts: u32,
    pub(crate) relations: u32,
    pub(crate) labels: u32,
    pub(crate) edges: u32,
    pub(crate) pool: u32,
    pub(crate) sections: [(u64, u64); SECTION_COUNT],
}

impl Header {
    /// The header's bytes, with `header_crc` as stored.
    pub(crate) fn encode(&self) -> [u8; HEADER_LEN] {
        let mut out = [0u8; HEADER_LEN];
        out[0..8].copy_from_slice(&MAGIC);
        out[8..12].copy_from_slice(&self.version.to_le_bytes());
        out[16..24].copy_from_slice(&self.file_len.to_le_bytes());
        out[24..28].copy_from_slice(&self.data_crc.to_le_bytes());
        out[28..32].copy_from_slice(&self.header_crc.to_le_bytes());
        out[32..36].copy_from_slice(&self.concepts.to_le_bytes());
        out[36..40].copy_from_slice(&self.relations.to_le_bytes());
        out[40..44].copy_from_slice(&self.labels.to_le_bytes());
        out[44..48].copy_from_slice(&self.edges.to_le_bytes());
        out[48..52].copy_from_slice(&self.pool.to_le_bytes());
        for (i, (offset, len)) in self.sections.iter().enumerate() {
            let at = SECTION_TABLE + i * 16;
            out[at..at + 8].copy_from_slice(&offset.to_le_bytes());
            out[at + 8..at + 16].copy_from_slice(&len.to_le_bytes());
        }
        out
    }

    /// The crc of the header with its crc field zeroed.
    pub(crate) fn compute_crc(&self) -> u32 {
        let mut zeroed = self.clone();
        zeroed.header_crc = 0;
        crc32fast::hash(&zeroed.encode())
    }

    /// Reads a header from its HEADER_LEN bytes (magic is checked by the caller).
    pub(crate) fn decode(bytes: &[u8; HEADER_LEN]) -> Header {
        let u32_at = |at: usize| {
            u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
        };
        let u64_at = |at: usize| u64::from(u32_at(at)) | (u64::from(u32_at(at + 4)) << 32);
        let mut sections = [(0, 0); SECTION_COUNT];
        for (i, section) in sections.iter_mut().enumerate() {
            let at = SECTION_TABLE + i * 16;
            *section = (u64_at(at), u64_at(at + 8));
        }
        Header {
            version: u32_at(8),
            file_len: u64_at(16),
            data_crc: u32_at(24),
            header_crc: u32_at(28),
            concepts: u32_at(32),
            relations: u32_at(36),
            labels: u32_at(40),
            edges: u32_at(44),
            pool: u32_at(48),
            sections,
        }
    }
}

/// One edge record, decoded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct EdgeRecord {
    pub(crate) start: u32,
    pub(crate) end: u32,
    pub(crate) relation: u16,
    pub(crate) pos: u8,
    pub(crate) label: u8,
    pub(crate) weight: f32,
    pub(crate) dataset: u32,
    pub(crate) license: u32,
    pub(crate) sources: u32,
    pub(crate) surface_text: u32,
    pub(crate) surface_start: u32,
    pub(crate) surface_end: u32,
}

impl EdgeRecord {
    /// The record's bytes.
    pub(crate) fn encode(&self) -> [u8; EDGE_LEN] {
        let mut out = [0u8; EDGE_LEN];
        out[0..4].copy_from_slice(&self.start.to_le_bytes());
        out[4..8].copy_from_slice(&self.end.to_le_bytes());
        out[8..10].copy_from_slice(&self.relation.to_le_bytes());
        out[10] = self.pos;
        out[11] = self.label;
        out[12..16].copy_from_slice(&self.weight.to_le_bytes());
        let ids = [
            self.dataset,
            self.license,
            self.sources,
            self.surface_text,
            self.surface_start,
            self.surface_end,
        ];
        for (i, id) in ids.iter().enumerate() {
            out[16 + i * 4..20 + i * 4].copy_from_slice(&id.to_le_bytes());
        }
        out
    }

    /// Reads a record from exactly EDGE_LEN bytes.
    pub(crate) fn decode(bytes: &[u8; EDGE_LEN]) -> EdgeRecord {
        let u32_at = |at: usize| {
            u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
        };
        EdgeRecord {
            start: u32_at(0),
            end: u32_at(4),
            relation: u16::from_le_bytes([bytes[8], bytes[9]]),
            pos: bytes[10],
            label: bytes[11],
            weight: f32::from_bits(u32_at(12)),
            dataset: u32_at(16),
            license: u32_at(20),
            sources: u32_at(24),
            surface_text: u32_at(28),
            surface_start: u32_at(32),
            surface_end: u32_at(36),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_record_round_trip() {
        let mut header = Header {
            version: VERSION,
            file_len: 1234,
            concepts: 3,
            edges: 9,
            ..Header::default()
        };
        header.sections[4] = (320, 17);
        header.header_crc = header.compute_crc();
        assert_eq!(Header::decode(&header.encode()), header);
        let record = EdgeRecord {
            start: 1,
            end: 2,
            relation: 3,
            pos: 0x21,
            label: 1,
            weight: 2.5,
            dataset: 4,
            license: 5,
            sources: 6,
            surface_text: NONE,
            surface_start: 7,
            surface_end: 8,
        };
        assert_eq!(EdgeRecord::decode(&record.encode()), record);
    }
}
