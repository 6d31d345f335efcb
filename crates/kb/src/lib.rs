//! candor-kb: the knowledge base every part of Candor stands on.
//!
//! It owns terms and interned symbols, the `.krf` reader and the canonical
//! printer, a plain S-expression reader for other systems' Lisp files, the fact store with its indexes and provenance, rules and
//! built-ins, backward chaining with proof trees, forward chaining with
//! justifications, truth maintenance, and layered contexts for
//! hypothetical reasoning.
//!
//! It does not own any domain knowledge (that lives in `knowledge/`), nor
//! planning, commonsense look-ups or language: those crates build on this one.
//!
//! ```
//! use candor_kb::{Context, Term};
//! let mut kb = Context::new();
//! kb.load_str("(isa Levodopa Medication) (genls Medication Drug)", "<doc>").unwrap();
//! let goal = candor_kb::read_term("(isa Levodopa ?class)", "<query>").unwrap();
//! let classes: Vec<String> = kb
//!     .query(&goal)
//!     .unwrap()
//!     .iter()
//!     .map(|a| a.binding("class").unwrap().to_string())
//!     .collect();
//! assert_eq!(classes, ["Medication", "Drug"]);
//! ```

#![warn(missing_docs)]

pub mod builtin;
mod compiled;
mod context;
mod error;
mod forward;
mod graph;
mod knowledge_dir;
mod limits;
mod proof;
mod prove;
mod provenance;
mod reader;
mod rule;
pub mod sexpr;
pub mod source;
mod store;
mod symbol;
mod term;

pub use builtin::{Builtin, Comparison, Operation};
pub use context::{Checkpoint, Context, LoadSummary};
pub use error::{KbError, Location, ParseError};
pub use forward::{DeriveReport, Justified, WhyNot};
pub use knowledge_dir::{KnowledgeDir, ManifestEntry, MANIFEST_FILE, MANIFEST_PREDICATE};
pub use limits::{resident_memory, Limit, Limits};
pub use proof::{Proof, Step, Trace};
pub use prove::{Answer, Query, QueryOptions};
pub use provenance::{FactRef, Justification, Source, Support, RULE_FIRED};
pub use reader::{read_knowledge, read_term, read_terms, Item, Spanned, Statement, DEFAULT_SOURCE};
pub use rule::{Goal, Pred, Rule};
pub use store::{FactIndex, FactStore};
pub use symbol::Symbol;
pub use term::{Decimal, Term};
