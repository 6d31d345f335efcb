//! Merging: an existing index's edges added to a builder, so indexes built
//! separately (the dump, WordNet, the bundled subset) become one.

use crate::builder::{IndexBuilder, NewEdge};
use crate::concept::{split_key, ConceptUri, PartOfSpeech};
use crate::error::CommonsenseError;
use crate::index::Index;

impl IndexBuilder {
    /// Adds every edge of an existing index, so indexes merge into one.
    pub fn add_index(&mut self, index: &Index) -> Result<u64, CommonsenseError> {
        let mut added = 0;
        for edge in index.edges() {
            let edge = edge?;
            let details = index.details(&edge)?;
            let start = node_uri(index.concept_key(edge.start)?, edge.start_pos);
            let end = node_uri(index.concept_key(edge.end)?, edge.end_pos);
            self.add(&NewEdge {
                relation: index.relation_name(edge.relation)?,
                start,
                end,
                weight: edge.weight,
                label: details.label,
                dataset: details.dataset,
                license: details.license,
                sources: details.sources,
                surface_text: details.surface_text,
                surface_start: details.surface_start,
                surface_end: details.surface_end,
            })?;
            added += 1;
        }
        Ok(added)
    }
}

/// The node an index key names, as an importer would have given it.
fn node_uri(key: &str, pos: Option<PartOfSpeech>) -> ConceptUri<'_> {
    let (language, text) = split_key(key);
    ConceptUri {
        language,
        text,
        pos,
    }
}
