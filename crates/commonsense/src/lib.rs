//! candor-commonsense: the commonsense knowledge the Explanation Synthesizer
//! looks concepts up in.
//!
//! It owns the ConceptNet 5 assertion importer (`conceptnet`), the WordNet 3.0
//! importer (`wordnet`), the single-file index (`IndexBuilder`
//! writes it, `Index` reads it), look-ups of a concept's edges, its `IsA`
//! closure and paths between concepts (`search`), merging indexes
//! (`IndexBuilder::add_index`), and the mapping of edges to kb facts with
//! source `ConceptNet`/`WordNet` and their weight (`facts`).
//!
//! It does not own reasoning over those facts (candor-kb, candor-explain) nor
//! the bundled subset's content (`knowledge/commonsense/conceptnet-core.csv`).
//!
//! An index opens from its file (`Index::open`, memory-mapped) or from bytes
//! (`Index::from_bytes`, such as `IndexBuilder::to_bytes` gives);
//! `bundled_index` builds the bundled subset in memory, with no file.
//!
//! ```
//! let index = candor_commonsense::bundled_index().unwrap();
//! let wednesday = index.concept("Wednesday").unwrap();
//! let weekday = index.concept("weekday").unwrap();
//! assert!(index.isa_closure(wednesday, 2).unwrap().iter().any(|(c, _)| *c == weekday));
//! ```

mod builder;
mod concept;
mod conceptnet;
mod edge_json;
mod error;
mod facts;
mod format;
mod index;
mod merge;
mod progress;
mod search;
mod strings;
mod wordnet;
mod writeback;

pub use builder::{IndexBuilder, IndexStats, NewEdge};
pub use concept::{concept_key, split_key, ConceptUri, PartOfSpeech};
pub use conceptnet::{
    bundled_index, import_bundled, import_conceptnet, import_conceptnet_reader, ImportOptions,
    ImportSummary, Languages, LineProblem, BUNDLED_CONCEPTNET, CONCEPTNET_LABEL,
};
pub use error::CommonsenseError;
pub use facts::{assert_facts, symbol_text, CommonsenseFact, ConceptNames};
pub use index::{ConceptId, EdgeDetails, EdgeRef, Index, RelationId};
pub use search::{ConceptPath, ISA_RELATIONS};
pub use wordnet::{import_wordnet, WORDNET_LABEL};
