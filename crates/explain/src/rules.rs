//! The explanation rules file (`knowledge/pill-sorting/explanation-rules.krf`)
//! read into the rules chained forward, the rules asked backward, background
//! facts, and the settings and sentences of the explainer.

use std::path::Path;

use candor_dialogue::Template;
use candor_kb::{read_knowledge, Item, Rule, Source, Statement, Symbol, Term};
use rustc_hash::{FxHashMap, FxHashSet};

use crate::error::ExplainError;

/// The explanation rules bundled with Candor, for the pill-sorting domain.
pub const BUNDLED_RULES: &str =
    include_str!("../../../knowledge/pill-sorting/explanation-rules.krf");

/// Where the bundled rules come from, as errors name them.
pub const BUNDLED_ORIGIN: &str = "knowledge/pill-sorting/explanation-rules.krf";

/// The role of the explanation rules file in a knowledge folder's `manifest.krf`.
pub const RULES_ROLE: &str = "explanation";

/// The role of the files a case is explained over (the task's facts and
/// rules) in a knowledge folder's `manifest.krf`: `candor explain` and the
/// agent's "Why?" both load these, so they reason over the same facts.
pub const TASK_ROLE: &str = "task";

/// The task knowledge of a knowledge folder (the files of [`TASK_ROLE`]) in
/// one new context, for a case to be loaded into a child of.
pub fn task_knowledge(dir: &candor_kb::KnowledgeDir) -> Result<candor_kb::Context, ExplainError> {
    Ok(dir.context(&[TASK_ROLE])?)
}

/// The microtheory of rules that restate case facts in the explanation vocabulary.
const VOCABULARY: &str = "ExplanationVocabulary";
/// The microtheory of commonsense rules and constraints chained forward.
const INFERENCES: &str = "ExplanationInferences";
/// The microtheory of rules asked backward.
const QUERIES: &str = "ExplanationQueries";
/// The microtheory of settings and sentences.
const SETTINGS: &str = "ExplanationSettings";

/// The explanation rules and settings, read once and used for every explanation.
#[derive(Clone, Debug)]
pub struct ExplanationRules {
    /// Where the rules came from.
    pub origin: String,
    /// Rules chained forward: restatements and inferences, in file order.
    pub(crate) forward: Vec<Rule>,
    /// The `origin` of each restatement rule: its conclusions keep their first premise's source.
    pub(crate) restatements: FxHashSet<String>,
    /// Rules asked backward over the case and domain.
    pub(crate) queries: Vec<Rule>,
    /// Background facts (such as `(partOfDay afternoon)`) with their sources.
    pub(crate) background: Vec<(Term, Source)>,
    /// The bounds of the commonsense look-up.
    pub(crate) lookup: LookupBounds,
    /// How much each source label is trusted.
    pub(crate) reliability: FxHashMap<Symbol, f64>,
    /// Source labels whose trust is scaled by the fact's weight.
    pub(crate) weighted: FxHashSet<Symbol>,
    /// Predicates left out of the final triples.
    pub(crate) unsaid: FxHashSet<Symbol>,
    /// Sentences by name.
    pub(crate) sentences: FxHashMap<Symbol, Template>,
    /// Phrases for the Hint Engine's cues, by the cue's name.
    pub(crate) cue_phrases: FxHashMap<Symbol, Template>,
    /// For cue predicates such as `needCue`, which argument (from 1) names the cue.
    pub(crate) cue_name_at: FxHashMap<Symbol, usize>,
}

/// How far step 1 reaches into the case and the commonsense index.
#[derive(Clone, Debug, PartialEq)]
pub struct LookupBounds {
    /// Case predicates followed from the query's constants to key concepts.
    pub links: FxHashSet<Symbol>,
    /// How many steps over those facts.
    pub hops: usize,
    /// The most key concepts looked up.
    pub concept_limit: usize,
    /// The commonsense relations looked up.
    pub relations: Vec<String>,
    /// The least weight of an edge taken.
    pub min_weight: f32,
    /// The most edges taken per concept.
    pub per_concept: usize,
    /// How many looked-up facts the trace shows beside a query constant's line.
    pub trace_context: usize,
}

impl ExplanationRules {
    /// The rules bundled with Candor.
    pub fn bundled() -> Result<ExplanationRules, ExplainError> {
        ExplanationRules::from_krf(BUNDLED_RULES, BUNDLED_ORIGIN)
    }

    /// Reads the rules of a knowledge folder: its file with the manifest role
    /// [`RULES_ROLE`].
    pub fn load_dir(dir: &candor_kb::KnowledgeDir) -> Result<ExplanationRules, ExplainError> {
        ExplanationRules::load_file(dir.file(RULES_ROLE)?)
    }

    /// Reads the rules from a `.krf` file.
    pub fn load_file(path: impl AsRef<Path>) -> Result<ExplanationRules, ExplainError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ExplainError::BadSetting {
            origin: path.display().to_string(),
            fact: "(the file)".into(),
            why: format!("cannot be read: {e}"),
        })?;
        ExplanationRules::from_krf(&text, &path.display().to_string())
    }

    /// Reads the rules from `.krf` text; `origin` names it in errors.
    pub fn from_krf(text: &str, origin: &str) -> Result<ExplanationRules, ExplainError> {
        let items = read_knowledge(text, origin)?;
        let mut rules = ExplanationRules {
            origin: origin.to_string(),
            forward: Vec::new(),
            restatements: FxHashSet::default(),
            queries: Vec::new(),
            background: Vec::new(),
            lookup: LookupBounds {
                links: FxHashSet::default(),
                hops: 0,
                concept_limit: 0,
                relations: Vec::new(),
                min_weight: 0.0,
                per_concept: 0,
                trace_context: 0,
            },
            reliability: FxHashMap::default(),
            weighted: FxHashSet::default(),
            unsaid: FxHashSet::default(),
            sentences: FxHashMap::default(),
            cue_phrases: FxHashMap::default(),
            cue_name_at: FxHashMap::default(),
        };
        let mut seen = FxHashSet::default();
        for item in items {
            let microtheory = item.microtheory.map(Symbol::as_str);
            match (item.statement.clone(), microtheory) {
                (Statement::Rule(rule), Some(VOCABULARY)) => {
                    rules
                        .restatements
                        .insert(rule.origin.clone().unwrap_or_default());
                    rules.forward.push(rule);
                }
                (Statement::Rule(rule), Some(INFERENCES)) => rules.forward.push(rule),
                (Statement::Rule(rule), Some(QUERIES)) => rules.queries.push(rule),
                (Statement::Rule(rule), _) => {
                    return Err(rules.bad(
                        &item,
                        &rule.head,
                        "a rule belongs in ExplanationVocabulary, ExplanationInferences or ExplanationQueries",
                    ))
                }
                (Statement::Fact(fact), Some(SETTINGS)) => {
                    rules.setting(&item, &fact, &mut seen)?;
                }
                (Statement::Fact(fact), _) => {
                    let mut source = Source::labelled(item.source.as_str());
                    source.microtheory = item.microtheory;
                    source.origin = Some(item.location.to_string().into());
                    rules.background.push((fact, source));
                }
            }
        }
        for needed in [
            "conceptHops",
            "conceptLimit",
            "lookupMinWeight",
            "lookupPerConcept",
            "traceContextLines",
        ] {
            if !seen.contains(needed) {
                return Err(ExplainError::Missing {
                    origin: origin.to_string(),
                    what: format!("({needed} N) setting"),
                });
            }
        }
        Ok(rules)
    }

    fn bad(&self, item: &Item, fact: &Term, why: &str) -> ExplainError {
        ExplainError::BadSetting {
            origin: item.location.to_string(),
            fact: fact.to_string(),
            why: why.to_string(),
        }
    }

    fn setting(
        &mut self,
        item: &Item,
        fact: &Term,
        seen: &mut FxHashSet<&'static str>,
    ) -> Result<(), ExplainError> {
        let name = fact.functor().map(Symbol::as_str).unwrap_or_default();
        let args = fact.args();
        let count = |arg: Option<&Term>| match arg {
            Some(Term::Int(n)) if *n >= 0 => usize::try_from(*n).ok(),
            _ => None,
        };
        match (name, args) {
            ("conceptLink", [Term::Sym(pred)]) => {
                self.lookup.links.insert(*pred);
            }
            ("lookupRelation", [Term::Sym(relation)]) => {
                self.lookup.relations.push(relation.as_str().to_string());
            }
            ("conceptHops" | "conceptLimit" | "lookupPerConcept" | "traceContextLines", [n]) => {
                let Some(n) = count(Some(n)) else {
                    return Err(self.bad(item, fact, "takes one whole number, 0 or more"));
                };
                let (key, slot) = match name {
                    "conceptHops" => ("conceptHops", &mut self.lookup.hops),
                    "conceptLimit" => ("conceptLimit", &mut self.lookup.concept_limit),
                    "lookupPerConcept" => ("lookupPerConcept", &mut self.lookup.per_concept),
                    _ => ("traceContextLines", &mut self.lookup.trace_context),
                };
                *slot = n;
                seen.insert(key);
            }
            ("lookupMinWeight", [w]) => {
                let Some(w) = w.as_number() else {
                    return Err(self.bad(item, fact, "takes one number"));
                };
                self.lookup.min_weight = w as f32;
                seen.insert("lookupMinWeight");
            }
            ("sourceReliability", [Term::Str(label), r]) => {
                let Some(r) = r.as_number().filter(|r| (0.0..=1.0).contains(r)) else {
                    return Err(self.bad(item, fact, "the reliability is a number from 0 to 1"));
                };
                self.reliability.insert(Symbol::new(label), r);
            }
            ("weightedSource", [Term::Str(label)]) => {
                self.weighted.insert(Symbol::new(label));
            }
            ("cueNameAt", [Term::Sym(pred), n]) => {
                let Some(n) = count(Some(n)).filter(|n| *n > 0) else {
                    return Err(self.bad(item, fact, "the argument position counts from 1"));
                };
                self.cue_name_at.insert(*pred, n);
            }
            ("unsaidPredicate", [Term::Sym(pred)]) => {
                self.unsaid.insert(*pred);
            }
            ("sentence" | "cuePhrase", [Term::Sym(key), Term::Str(text)]) => {
                let template = Template::parse(text, &format!("{name} {key}"))
                    .map_err(|why| self.bad(item, fact, &why))?;
                let table = if name == "sentence" {
                    &mut self.sentences
                } else {
                    &mut self.cue_phrases
                };
                table.insert(*key, template);
            }
            _ => return Err(self.bad(item, fact, "is not a setting the explainer knows")),
        }
        Ok(())
    }

    /// The sentence template called `name`.
    pub(crate) fn sentence(&self, name: &str) -> Result<&Template, ExplainError> {
        self.sentences
            .get(&Symbol::new(name))
            .ok_or_else(|| ExplainError::Missing {
                origin: self.origin.clone(),
                what: format!("(sentence {name} \"…\")"),
            })
    }

    /// How far a fact from `label` with `weight` is trusted, 0 to 1.
    pub(crate) fn reliability_of(&self, label: Symbol, weight: Option<f64>) -> f64 {
        let base = self.reliability.get(&label).copied().unwrap_or(0.5);
        match weight {
            Some(w) if self.weighted.contains(&label) && w > 0.0 => base * w / (w + 1.0),
            _ => base,
        }
    }

    /// True when a restatement rule, by its origin, made this conclusion.
    pub(crate) fn is_restatement(&self, rule: &Rule) -> bool {
        rule.origin
            .as_ref()
            .is_some_and(|o| self.restatements.contains(o))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundled_rules_read() {
        let rules = ExplanationRules::bundled().unwrap();
        assert_eq!(rules.restatements.len(), 3);
        assert!(rules.forward.len() > rules.restatements.len());
        assert!(!rules.queries.is_empty());
        assert_eq!(rules.lookup.relations[0], "IsA");
        assert!(rules.sentence("whyNot").is_ok());
        assert!(
            rules.reliability_of(Symbol::new("Given"), None)
                > rules.reliability_of(Symbol::new("Rule fired"), None)
        );
        assert!(
            rules.reliability_of(Symbol::new("Rule fired"), None)
                > rules.reliability_of(Symbol::new("ConceptNet"), Some(3.46))
        );
    }

    #[test]
    fn a_bad_setting_names_its_line() {
        let text = "(in-microtheory ExplanationSettings)\n(conceptHops -1)\n";
        let err = ExplanationRules::from_krf(text, "x.krf")
            .unwrap_err()
            .to_string();
        assert!(err.contains("x.krf:2"), "{err}");
        assert!(err.contains("whole number"), "{err}");
    }

    #[test]
    fn a_missing_setting_is_named() {
        let err = ExplanationRules::from_krf("", "x.krf")
            .unwrap_err()
            .to_string();
        assert!(err.contains("conceptHops"), "{err}");
    }
}
