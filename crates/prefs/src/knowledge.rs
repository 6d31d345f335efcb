//! The knowledge the reasoner reads: thresholds, which preferences are
//! single-valued, how sorting orders show, and the words it speaks with, all
//! facts of `knowledge/pill-sorting/preferences.krf` and the lexicon.

use std::ops::ControlFlow;
use std::path::Path;
use std::sync::Arc;

use candor_kb::{Context, KnowledgeDir, Pred, Symbol, Term};
use rustc_hash::FxHashMap;

use crate::error::PrefsError;

/// The role, in a knowledge folder's `manifest.krf`, of the files the
/// reasoner loads (the vocabulary, the lexicon, the medication and HTN rules
/// and `preferences.krf`, in the pill-sorting folder).
pub const KNOWLEDGE_ROLE: &str = "preferences";

/// The pill-sorting folder's files of [`KNOWLEDGE_ROLE`], for callers not yet
/// reading the manifest (`candor prefs`, the learning tests); a test keeps
/// it equal to the manifest. New code asks [`KnowledgeDir::files`].
pub const DOMAIN_FILES: [&str; 5] = [
    "vocabulary.krf",
    "lexicon.krf",
    "medication-rules.krf",
    "htn-rules.krf",
    "preferences.krf",
];

/// Which placements show a sorting order: those that keep `same` fixed and vary `different`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SortOrderSign {
    /// The order shown, such as `byMedication`.
    pub order: Symbol,
    /// What stays the same across the placements: `medication` or `day`.
    pub same: Symbol,
    /// What differs between every two of them.
    pub different: Symbol,
}

/// The reasoner's knowledge, read once from a kb context.
#[derive(Clone, Debug)]
pub struct PrefsKnowledge {
    kb: Arc<Context>,
    /// Analogical inferences at least this confident are used; below, the robot asks.
    pub confidence_threshold: f64,
    /// Scales the confidence of inferences drawn from the population pool.
    pub population_weight: f64,
    /// SAGE merges cases at least this similar.
    pub assimilation_threshold: f64,
    /// How many first placements decide the sorting order.
    pub sort_order_evidence: usize,
    /// The placement patterns that show each sorting order.
    pub sort_order_signs: Vec<SortOrderSign>,
    exclusive: FxHashMap<Symbol, usize>,
}

impl PrefsKnowledge {
    /// Loads the files of the knowledge folder `dir` whose manifest role is
    /// [`KNOWLEDGE_ROLE`].
    pub fn load_dir(dir: impl AsRef<Path>) -> Result<PrefsKnowledge, PrefsError> {
        PrefsKnowledge::load(&KnowledgeDir::open(dir)?)
    }

    /// Loads the files of an open knowledge folder whose role is [`KNOWLEDGE_ROLE`].
    pub fn load(dir: &KnowledgeDir) -> Result<PrefsKnowledge, PrefsError> {
        PrefsKnowledge::from_context(Arc::new(dir.context(&[KNOWLEDGE_ROLE])?))
    }

    /// Reads the reasoner's facts from a context that holds the domain knowledge.
    pub fn from_context(kb: Arc<Context>) -> Result<PrefsKnowledge, PrefsError> {
        let number = |name: &str| -> Result<f64, PrefsError> {
            first_args(&kb, name, 1)
                .first()
                .and_then(|args| args[0].as_number())
                .ok_or_else(|| PrefsError::Knowledge {
                    what: format!("no ({name} NUMBER) fact"),
                })
        };
        let confidence_threshold = number("analogyConfidenceThreshold")?;
        let population_weight = number("populationPoolWeight")?;
        let assimilation_threshold = number("sageAssimilationThreshold")?;
        let evidence = number("sortOrderEvidence")?;
        if evidence < 1.0 || evidence.fract() != 0.0 {
            return Err(PrefsError::Knowledge {
                what: format!(
                    "(sortOrderEvidence {evidence}) must be a whole number of placements"
                ),
            });
        }
        let mut sort_order_signs = Vec::new();
        for args in first_args(&kb, "sortOrderShownBy", 3) {
            match (args[0].as_sym(), args[1].as_sym(), args[2].as_sym()) {
                (Some(order), Some(same), Some(different)) => {
                    sort_order_signs.push(SortOrderSign {
                        order,
                        same,
                        different,
                    })
                }
                _ => {
                    return Err(PrefsError::Knowledge {
                        what: "(sortOrderShownBy ORDER SAME DIFFERENT) takes three symbols".into(),
                    })
                }
            }
        }
        let mut exclusive = FxHashMap::default();
        for args in first_args(&kb, "exclusivePreference", 2) {
            let (Some(pred), Some(pos)) = (args[0].as_sym(), args[1].as_number()) else {
                return Err(PrefsError::Knowledge {
                    what: "(exclusivePreference PRED POSITION) takes a name and a number".into(),
                });
            };
            if pos < 1.0 || pos.fract() != 0.0 {
                return Err(PrefsError::Knowledge {
                    what: format!("(exclusivePreference {pred} {pos}): positions count from 1"),
                });
            }
            exclusive.insert(pred, pos as usize);
        }
        Ok(PrefsKnowledge {
            kb,
            confidence_threshold,
            population_weight,
            assimilation_threshold,
            sort_order_evidence: evidence as usize,
            sort_order_signs,
            exclusive,
        })
    }

    /// The context holding the domain knowledge.
    pub fn kb(&self) -> &Arc<Context> {
        &self.kb
    }

    /// The 1-based argument position at which `pred` preferences are single-valued.
    pub fn exclusive_position(&self, pred: Symbol) -> Option<usize> {
        self.exclusive.get(&pred).copied()
    }

    /// The text of the fact `(pred KEY... "TEXT")`, if the knowledge holds one.
    pub fn text(&self, pred: &str, key: &[Term]) -> Option<String> {
        let arity = key.len() + 1;
        let bound: Vec<(usize, &Term)> = key.iter().enumerate().collect();
        let mut found = None;
        let _ = self.kb.for_each_fact(
            Pred {
                name: Symbol::new(pred),
                arity,
            },
            &bound,
            &mut |_, fact| match fact.args().last() {
                Some(Term::Str(text)) => {
                    found = Some(text.to_string());
                    ControlFlow::Break(())
                }
                _ => ControlFlow::Continue(()),
            },
        );
        found
    }

    /// The facts `(pred KEY... VALUE)`: each value for the key.
    pub fn values(&self, pred: &str, key: &[Term]) -> Vec<Term> {
        let bound: Vec<(usize, &Term)> = key.iter().enumerate().collect();
        let mut out = Vec::new();
        let _ = self.kb.for_each_fact(
            Pred {
                name: Symbol::new(pred),
                arity: key.len() + 1,
            },
            &bound,
            &mut |_, fact| {
                if let Some(v) = fact.args().last() {
                    out.push(v.clone());
                }
                ControlFlow::Continue(())
            },
        );
        out
    }

    /// The first argument of a two-place `(pred X value)` fact, such as the day of `(dayIndex DAY 3)`.
    pub fn subject(&self, pred: &str, value: &Term) -> Option<Term> {
        let mut found = None;
        let _ = self.kb.for_each_fact(
            Pred {
                name: Symbol::new(pred),
                arity: 2,
            },
            &[(1, value)],
            &mut |_, fact| {
                found = fact.args().first().cloned();
                ControlFlow::Break(())
            },
        );
        found
    }

    /// Every `(pred N "TEXT")` fact as (N, TEXT), smallest N first.
    pub fn numbered_texts(&self, pred: &str) -> Vec<(f64, String)> {
        let mut out: Vec<(f64, String)> = first_args(&self.kb, pred, 2)
            .into_iter()
            .filter_map(|args| match (&args[0].as_number(), &args[1]) {
                (Some(n), Term::Str(s)) => Some((*n, s.to_string())),
                _ => None,
            })
            .collect();
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        out
    }
}

/// The arguments of every `(name ...)` fact of `arity` arguments.
fn first_args(kb: &Context, name: &str, arity: usize) -> Vec<Vec<Term>> {
    let mut out = Vec::new();
    let _ = kb.for_each_fact(
        Pred {
            name: Symbol::new(name),
            arity,
        },
        &[],
        &mut |_, fact| {
            out.push(fact.args().to_vec());
            ControlFlow::Continue(())
        },
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn knowledge(text: &str) -> Result<PrefsKnowledge, PrefsError> {
        let mut kb = Context::new();
        kb.load_str(text, "<test>")?;
        PrefsKnowledge::from_context(Arc::new(kb))
    }

    #[test]
    fn the_domain_files_are_the_manifests_preferences_files() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");
        let folder = KnowledgeDir::open(dir).unwrap();
        let listed: Vec<std::path::PathBuf> =
            DOMAIN_FILES.iter().map(|f| folder.dir().join(f)).collect();
        assert_eq!(folder.files(KNOWLEDGE_ROLE).unwrap(), listed);
    }

    const BASE: &str = "(analogyConfidenceThreshold 0.6) (populationPoolWeight 0.8)
        (sageAssimilationThreshold 0.8) (sortOrderEvidence 3)
        (exclusivePreference sortOrder 1)";

    #[test]
    fn thresholds_come_from_the_facts() {
        let k = knowledge(BASE).unwrap();
        assert_eq!(k.confidence_threshold, 0.6);
        assert_eq!(k.sort_order_evidence, 3);
        assert_eq!(k.exclusive_position(Symbol::new("sortOrder")), Some(1));
        assert_eq!(k.exclusive_position(Symbol::new("takenAt")), None);
    }

    #[test]
    fn a_missing_threshold_is_named() {
        let err = knowledge("(sortOrderEvidence 3)").unwrap_err();
        assert!(
            err.to_string().contains("analogyConfidenceThreshold"),
            "{err}"
        );
        let err = knowledge(&BASE.replace("(sortOrderEvidence 3)", "(sortOrderEvidence 2.5)"))
            .unwrap_err();
        assert!(err.to_string().contains("whole number"), "{err}");
    }
}
