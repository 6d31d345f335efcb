//! Walks over the index: what a concept is (its `IsA` closure) and the
//! shortest path between two concepts.

use rustc_hash::FxHashMap;

use crate::error::CommonsenseError;
use crate::index::{ConceptId, EdgeRef, Index, RelationId};

/// The relations `isa_closure` follows.
pub const ISA_RELATIONS: [&str; 2] = ["IsA", "InstanceOf"];

/// A chain of edges from one concept to another.
#[derive(Clone, Debug, PartialEq)]
pub struct ConceptPath {
    /// The edges in order; empty when start and goal are the same concept.
    pub edges: Vec<EdgeRef>,
    /// The sum of the edges' weights.
    pub weight: f64,
}

/// What a breadth-first search knows about a reached concept.
#[derive(Clone, Copy)]
struct Reached {
    hops: usize,
    weight: f64,
    via: Option<EdgeRef>,
}

impl Index {
    /// Every concept reachable from `concept` over `IsA`/`InstanceOf` edges in
    /// at most `depth` steps, with its distance, nearest first.
    pub fn isa_closure(
        &self,
        concept: ConceptId,
        depth: usize,
    ) -> Result<Vec<(ConceptId, usize)>, CommonsenseError> {
        let relations = self.relation_ids(&ISA_RELATIONS);
        let mut seen = FxHashMap::default();
        seen.insert(concept, 0usize);
        let mut frontier = vec![concept];
        let mut found = Vec::new();
        for hops in 1..=depth {
            let mut next = Vec::new();
            for &from in &frontier {
                for &relation in &relations {
                    for edge in self.out_edges_by(from, relation)? {
                        if let std::collections::hash_map::Entry::Vacant(slot) =
                            seen.entry(edge.end)
                        {
                            slot.insert(hops);
                            found.push((edge.end, hops));
                            next.push(edge.end);
                        }
                    }
                }
            }
            if next.is_empty() {
                break;
            }
            frontier = next;
        }
        Ok(found)
    }

    /// The shortest path from `from` to `to` along edges of `relations` (all
    /// relations when empty), following edges from start to end, of at most
    /// `max_len` edges; among the shortest, the one of greatest total weight.
    pub fn path(
        &self,
        from: ConceptId,
        to: ConceptId,
        max_len: usize,
        relations: &[&str],
    ) -> Result<Option<ConceptPath>, CommonsenseError> {
        let allowed = (!relations.is_empty()).then(|| self.relation_ids(relations));
        let mut reached: FxHashMap<ConceptId, Reached> = FxHashMap::default();
        reached.insert(
            from,
            Reached {
                hops: 0,
                weight: 0.0,
                via: None,
            },
        );
        let mut frontier = vec![from];
        let mut hops = 0;
        // Layer by layer: a concept's best weight is final once the layer
        // before it has been expanded, so the goal's is final after its layer.
        while !reached.contains_key(&to) && hops < max_len && !frontier.is_empty() {
            hops += 1;
            let mut next = Vec::new();
            for &node in &frontier {
                let base = reached.get(&node).map_or(0.0, |r| r.weight);
                let edges = match &allowed {
                    None => self.out_edges(node)?,
                    Some(ids) => {
                        let mut edges = Vec::new();
                        for &relation in ids {
                            edges.extend(self.out_edges_by(node, relation)?);
                        }
                        edges
                    }
                };
                for edge in edges {
                    let weight = base + f64::from(edge.weight);
                    let candidate = Reached {
                        hops,
                        weight,
                        via: Some(edge),
                    };
                    match reached.get_mut(&edge.end) {
                        None => {
                            reached.insert(edge.end, candidate);
                            next.push(edge.end);
                        }
                        Some(known) if known.hops == hops && known.weight < weight => {
                            *known = candidate;
                        }
                        Some(_) => {}
                    }
                }
            }
            frontier = next;
        }
        let Some(goal) = reached.get(&to) else {
            return Ok(None);
        };
        let weight = goal.weight;
        let mut edges = Vec::new();
        let mut at = to;
        while let Some(edge) = reached.get(&at).and_then(|r| r.via) {
            edges.push(edge);
            at = edge.start;
        }
        edges.reverse();
        Ok(Some(ConceptPath { edges, weight }))
    }

    fn relation_ids(&self, names: &[&str]) -> Vec<RelationId> {
        names
            .iter()
            .filter_map(|name| self.relation(name))
            .collect()
    }
}
