//! Turning index edges into kb facts: `(IsA Wednesday weekday)` with source
//! `ConceptNet` (or `WordNet`) and the edge's weight.
//!
//! The relation becomes the functor as ConceptNet names it (`IsA`,
//! `AtLocation`). A concept becomes, in order of preference: the term the
//! caller's alias table gives for its text; else a symbol of its text as
//! ConceptNet writes it, lowercase with spaces (`weekday`, `|business day|`).
//! `ConceptNames::for_symbols` builds the alias table from the constants a kb
//! already uses, so `wednesday` comes out as the kb's `Wednesday` and
//! `physical therapy` as its `PhysicalTherapy`; `1pm` can be aliased to the
//! string `"1pm"` the calendar uses.

use candor_kb::{Context, KbError, Source, Symbol, Term};
use rustc_hash::FxHashMap;

use crate::error::CommonsenseError;
use crate::index::{ConceptId, EdgeRef, Index};

/// How concept texts map to kb terms, and back.
#[derive(Clone, Debug, Default)]
pub struct ConceptNames {
    aliases: FxHashMap<String, Term>,
}

/// A fact from the index, ready to assert.
#[derive(Clone, Debug, PartialEq)]
pub struct CommonsenseFact {
    /// The fact, such as `(IsA Wednesday weekday)`.
    pub term: Term,
    /// Its source: the edge's label and weight, the dataset as origin.
    pub source: Source,
}

impl ConceptNames {
    /// No aliases: every concept is a symbol of its own text.
    pub fn new() -> ConceptNames {
        ConceptNames::default()
    }

    /// Maps the concept `text` (as ConceptNet writes it, `physical therapy`) to `term`.
    pub fn alias(&mut self, text: &str, term: Term) -> &mut ConceptNames {
        self.aliases.insert(text.to_string(), term);
        self
    }

    /// Aliases each symbol's concept text (see `symbol_text`) to the symbol:
    /// `Wednesday` for `wednesday`, `PhysicalTherapy` for `physical therapy`.
    pub fn for_symbols(symbols: impl IntoIterator<Item = Symbol>) -> ConceptNames {
        let mut names = ConceptNames::new();
        for symbol in symbols {
            let text = symbol_text(symbol.as_str());
            names.aliases.entry(text).or_insert(Term::Sym(symbol));
        }
        names
    }

    /// The term for a concept text.
    pub fn term(&self, text: &str) -> Term {
        self.aliases
            .get(text)
            .cloned()
            .unwrap_or_else(|| Term::sym(text))
    }

    /// The concept text to look a kb term up by: symbols through `symbol_text`,
    /// strings and numbers lowercased; `None` for lists and variables.
    pub fn text_of(&self, term: &Term) -> Option<String> {
        if let Some((text, _)) = self.aliases.iter().find(|(_, t)| *t == term) {
            return Some(text.clone());
        }
        match term {
            Term::Sym(symbol) => Some(symbol_text(symbol.as_str())),
            Term::Str(text) => Some(text.to_lowercase()),
            Term::Int(_) | Term::Dec(_) => Some(term.to_string()),
            Term::Var(_) | Term::List(_) => None,
        }
    }
}

/// The concept text a kb constant stands for: camel case split into
/// lowercase words (`PhysicalTherapy` → `physical therapy`, `VitaminD` →
/// `vitamin d`), `-` and `_` read as spaces.
pub fn symbol_text(name: &str) -> String {
    let mut text = String::with_capacity(name.len() + 4);
    let mut previous: Option<char> = None;
    for c in name.chars() {
        let boundary =
            c.is_uppercase() && previous.is_some_and(|p| p.is_lowercase() || p.is_ascii_digit());
        if c == '_' || c == '-' {
            text.push(' ');
        } else {
            if boundary {
                text.push(' ');
            }
            text.extend(c.to_lowercase());
        }
        previous = Some(c);
    }
    text
}

impl Index {
    /// The kb fact an edge states.
    pub fn fact(
        &self,
        edge: &EdgeRef,
        names: &ConceptNames,
    ) -> Result<CommonsenseFact, CommonsenseError> {
        let relation = self.relation_name(edge.relation)?;
        let start = names.term(self.concept_text(edge.start)?);
        let end = names.term(self.concept_text(edge.end)?);
        let details = self.details(edge)?;
        let mut source = Source::labelled(details.label).with_weight(edge.weight_decimal());
        source.origin = details.dataset.map(Into::into);
        Ok(CommonsenseFact {
            term: Term::app(relation, [start, end]),
            source,
        })
    }

    /// The facts of a concept's outgoing edges of the given relations (all when
    /// empty) whose weight is at least `min_weight`, heaviest first, at most `limit`.
    pub fn facts_about(
        &self,
        concept: ConceptId,
        relations: &[&str],
        min_weight: f32,
        limit: usize,
        names: &ConceptNames,
    ) -> Result<Vec<CommonsenseFact>, CommonsenseError> {
        let mut edges = if relations.is_empty() {
            self.out_edges(concept)?
        } else {
            let mut edges = Vec::new();
            for relation in relations.iter().filter_map(|r| self.relation(r)) {
                edges.extend(self.out_edges_by(concept, relation)?);
            }
            edges
        };
        edges.retain(|e| e.weight >= min_weight);
        edges.sort_by(|a, b| b.weight.total_cmp(&a.weight));
        edges.truncate(limit);
        edges.iter().map(|e| self.fact(e, names)).collect()
    }
}

impl Index {
    /// `facts_about` for a kb term (`Wednesday`, `"1pm"`), found through
    /// `names.text_of`; no facts when the index does not know the concept.
    pub fn facts_for(
        &self,
        term: &Term,
        relations: &[&str],
        min_weight: f32,
        limit: usize,
        names: &ConceptNames,
    ) -> Result<Vec<CommonsenseFact>, CommonsenseError> {
        match names.text_of(term).and_then(|text| self.concept(&text)) {
            Some(concept) => self.facts_about(concept, relations, min_weight, limit, names),
            None => Ok(Vec::new()),
        }
    }
}

/// Asserts facts into a kb context; returns how many were asserted.
pub fn assert_facts(context: &mut Context, facts: &[CommonsenseFact]) -> Result<usize, KbError> {
    for fact in facts {
        context.assert(fact.term.clone(), fact.source.clone())?;
    }
    Ok(facts.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kb_constants_name_their_concepts() {
        assert_eq!(symbol_text("Wednesday"), "wednesday");
        assert_eq!(symbol_text("PhysicalTherapy"), "physical therapy");
        assert_eq!(symbol_text("VitaminD"), "vitamin d");
        assert_eq!(symbol_text("business_day"), "business day");
    }

    #[test]
    fn aliases_pick_the_kbs_own_terms() {
        let mut names = ConceptNames::for_symbols([Symbol::new("Wednesday")]);
        names.alias("1pm", Term::string("1pm"));
        assert_eq!(names.term("wednesday").to_string(), "Wednesday");
        assert_eq!(names.term("1pm").to_string(), "\"1pm\"");
        assert_eq!(names.term("business day").to_string(), "|business day|");
        assert_eq!(names.text_of(&Term::string("1pm")).as_deref(), Some("1pm"));
        assert_eq!(
            names.text_of(&Term::sym("PhysicalTherapy")).as_deref(),
            Some("physical therapy")
        );
    }
}
