//! Where a fact came from: the source it was given by, or the rule and
//! premises it was derived from.

use std::fmt;
use std::sync::Arc;

use crate::rule::Rule;
use crate::symbol::Symbol;
use crate::term::Term;

/// The source label of facts derived by forward chaining.
pub const RULE_FIRED: &str = crate::source::RULE_FIRED;

/// A source that gave a fact: its label (`Given`, `calendar`, `ConceptNet` …),
/// and optionally a weight, a microtheory and the place it was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    /// The label the trace prints, such as `calendar`.
    pub label: Symbol,
    /// How much the source trusts the fact, for weighted sources such as ConceptNet.
    pub weight: Option<f64>,
    /// The microtheory the fact was stated in.
    pub microtheory: Option<Symbol>,
    /// Where it was written, `file:line`.
    pub origin: Option<Arc<str>>,
}

impl Source {
    /// A source with only a label.
    pub fn labelled(label: &str) -> Source {
        Source {
            label: Symbol::new(label),
            weight: None,
            microtheory: None,
            origin: None,
        }
    }

    /// The same source with a weight.
    pub fn with_weight(mut self, weight: f64) -> Source {
        self.weight = Some(weight);
        self
    }
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.label)
    }
}

/// A fact in a context or one of its ancestors: which layer, and its index there.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FactRef {
    /// The layer's depth: 0 for a root context, 1 for its child, and so on.
    pub layer: u32,
    /// The fact's index in that layer.
    pub index: u32,
}

/// One derivation of a fact: the rule that fired and the facts it used.
#[derive(Clone, Debug)]
pub struct Justification {
    /// The rule.
    pub rule: Arc<Rule>,
    /// The facts that matched the rule's positive premises, in body order.
    pub premises: smallvec::SmallVec<[FactRef; 2]>,
    /// The negated premises, as bound, that had no proof when the rule fired.
    pub absent: Box<[Term]>,
}

/// One reason a fact is in the store.
#[derive(Clone, Debug)]
pub enum Support {
    /// Asserted by a source.
    Given(Arc<Source>),
    /// Derived by forward chaining.
    Derived(Box<Justification>),
}

impl Support {
    /// The label a trace prints for this support.
    pub fn label(&self) -> Symbol {
        match self {
            Support::Given(source) => source.label,
            Support::Derived(_) => Symbol::new(RULE_FIRED),
        }
    }
}
