//! Step 1, parsing and aggregation: the query's constants, the key concepts
//! they lead to over the case's facts, and what the commonsense index says
//! about them, as facts with source `ConceptNet` or `WordNet`.

use candor_commonsense::{symbol_text, CommonsenseFact, ConceptNames, Index};
use candor_kb::{Symbol, Term};
use rustc_hash::FxHashSet;

use crate::error::ExplainError;
use crate::rules::LookupBounds;

/// What step 1 found.
#[derive(Clone, Debug, Default)]
pub(crate) struct Aggregation {
    /// The commonsense facts, each once, in the order they were looked up.
    pub facts: Vec<CommonsenseFact>,
    /// The query's constants that the index has a concept for.
    pub known: FxHashSet<Term>,
}

/// The constants of a term below its functors, each once, in order.
pub(crate) fn constants(term: &Term) -> Vec<Term> {
    fn walk(term: &Term, out: &mut Vec<Term>) {
        match term {
            Term::List(items) => {
                for item in items.iter().skip(1) {
                    walk(item, out);
                }
            }
            Term::Sym(_) | Term::Str(_) => {
                if !out.contains(term) {
                    out.push(term.clone());
                }
            }
            Term::Var(_) | Term::Int(_) | Term::Dec(_) => {}
        }
    }
    let mut out = Vec::new();
    walk(term, &mut out);
    out
}

/// Looks up the query's key concepts in `index`.
pub(crate) fn aggregate(
    index: &Index,
    bounds: &LookupBounds,
    query: &Term,
    case_facts: &[Term],
) -> Result<Aggregation, ExplainError> {
    let asked = constants(query);
    // A variable may be bound to any constant the linking facts name, so a
    // query with variables starts from all of them.
    let mut seeds = asked.clone();
    if !query.is_ground() {
        for fact in case_facts {
            if fact.functor().is_some_and(|f| bounds.links.contains(&f)) {
                for arg in fact.args() {
                    if matches!(arg, Term::Sym(_) | Term::Str(_)) && !seeds.contains(arg) {
                        seeds.push(arg.clone());
                    }
                }
            }
        }
    }
    let concepts = key_concepts(bounds, &seeds, case_facts);
    let names = concept_names(&concepts, case_facts);
    let relations: Vec<&str> = bounds.relations.iter().map(String::as_str).collect();

    let mut found = Aggregation::default();
    let mut seen_facts = FxHashSet::default();
    let mut looked_up = FxHashSet::default();
    let mut parents = Vec::new();
    let mut look_up = |text: String,
                       found: &mut Aggregation,
                       parents: Option<&mut Vec<String>>|
     -> Result<bool, ExplainError> {
        if !looked_up.insert(text.clone()) {
            return Ok(false);
        }
        let Some(concept) = index.concept(&text) else {
            return Ok(false);
        };
        let facts = index.facts_about(
            concept,
            &relations,
            bounds.min_weight,
            bounds.per_concept,
            &names,
        )?;
        if let Some(parents) = parents {
            for fact in &facts {
                if fact.term.functor().map(Symbol::as_str) == Some("IsA") {
                    if let Some(parent) = fact.term.args().get(1).and_then(|t| names.text_of(t)) {
                        parents.push(parent);
                    }
                }
            }
        }
        for fact in facts {
            if seen_facts.insert(fact.term.clone()) {
                found.facts.push(fact);
            }
        }
        Ok(true)
    };
    for concept in &concepts {
        let Some(text) = names.text_of(concept) else {
            continue;
        };
        let is_asked = asked.contains(concept);
        let hit = look_up(text, &mut found, is_asked.then_some(&mut parents))?;
        if hit && is_asked {
            found.known.insert(concept.clone());
        }
    }
    // The index's own IsA parents of what was asked: Wednesday -> weekday.
    for parent in parents.into_iter().take(bounds.concept_limit) {
        look_up(parent, &mut found, None)?;
    }
    Ok(found)
}

/// The seeds, then what case facts of the linking predicates join them to,
/// breadth first, up to the bounds.
fn key_concepts(bounds: &LookupBounds, seeds: &[Term], case_facts: &[Term]) -> Vec<Term> {
    let limit = bounds.concept_limit.max(seeds.len());
    let mut concepts: Vec<Term> = seeds.to_vec();
    let mut seen: FxHashSet<Term> = seeds.iter().cloned().collect();
    let mut frontier: FxHashSet<Term> = seen.clone();
    for _ in 0..bounds.hops {
        let mut next = FxHashSet::default();
        for fact in case_facts {
            if !fact.functor().is_some_and(|f| bounds.links.contains(&f)) {
                continue;
            }
            let args = fact.args();
            if !args.iter().any(|a| frontier.contains(a)) {
                continue;
            }
            for arg in args {
                if matches!(arg, Term::Sym(_) | Term::Str(_)) && seen.insert(arg.clone()) {
                    if concepts.len() >= limit {
                        return concepts;
                    }
                    concepts.push(arg.clone());
                    next.insert(arg.clone());
                }
            }
        }
        if next.is_empty() {
            break;
        }
        frontier = next;
    }
    concepts
}

/// Names for the commonsense concepts: the case's individuals (`Wednesday`,
/// `appt`) and strings (`"1pm"`) keep the kb's own terms; classes
/// (`Medication`, `Pill`) do not, so commonsense says `pill`, as the paper does.
fn concept_names(concepts: &[Term], case_facts: &[Term]) -> ConceptNames {
    let mut classes = FxHashSet::default();
    for fact in case_facts {
        match (fact.functor().map(Symbol::as_str), fact.args()) {
            (Some("genls"), [a, b]) => {
                classes.insert(a.clone());
                classes.insert(b.clone());
            }
            (Some("isa"), [_, class]) => {
                classes.insert(class.clone());
            }
            _ => {}
        }
    }
    let mut names = ConceptNames::new();
    for concept in concepts {
        match concept {
            Term::Sym(symbol) if !classes.contains(concept) => {
                names.alias(&symbol_text(symbol.as_str()), concept.clone());
            }
            Term::Str(text) => {
                names.alias(&text.to_lowercase(), concept.clone());
            }
            _ => {}
        }
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;
    use candor_kb::read_term;

    fn term(text: &str) -> Term {
        read_term(text, "<test>").unwrap()
    }

    fn bounds(hops: usize) -> LookupBounds {
        LookupBounds {
            links: [
                Symbol::new("onDay"),
                Symbol::new("atTime"),
                Symbol::new("isa"),
            ]
            .into_iter()
            .collect(),
            hops,
            concept_limit: 10,
            relations: vec!["IsA".into()],
            min_weight: 1.0,
            per_concept: 4,
            trace_context: 2,
        }
    }

    #[test]
    fn constants_skip_functors_variables_and_numbers() {
        let found = constants(&term("(onDate Levodopa (at ?day 3 \"1pm\"))"));
        let printed: Vec<String> = found.iter().map(Term::to_string).collect();
        assert_eq!(printed, ["Levodopa", "\"1pm\""]);
    }

    #[test]
    fn key_concepts_follow_the_case_to_the_appointments_time() {
        let facts = [
            term("(onDay appt Wednesday)"),
            term("(atTime appt \"1pm\")"),
            term("(pillAt VitaminD Wednesday morning)"),
        ];
        let asked = [term("Wednesday")];
        let one = key_concepts(&bounds(1), &asked, &facts);
        assert_eq!(one, [term("Wednesday"), term("appt")]);
        let two = key_concepts(&bounds(2), &asked, &facts);
        assert_eq!(two, [term("Wednesday"), term("appt"), term("\"1pm\"")]);
    }

    #[test]
    fn classes_keep_the_commonsense_word() {
        let facts = [
            term("(isa Levodopa Medication)"),
            term("(genls Medication Pill)"),
        ];
        let names = concept_names(&[term("Levodopa"), term("Pill"), term("\"1pm\"")], &facts);
        assert_eq!(names.term("levodopa").to_string(), "Levodopa");
        assert_eq!(names.term("pill").to_string(), "pill");
        assert_eq!(names.term("1pm").to_string(), "\"1pm\"");
    }
}
