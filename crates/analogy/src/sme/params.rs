//! SME's parameters, with SME v4's current defaults and the older `sme3b` set.

use crate::error::AnalogyError;

/// The parameters of a match.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SmeParams {
    /// Local score of a hypothesis between expressions with identical predicates.
    pub same_functor: f64,
    /// Local score of a hypothesis between non-identical functions.
    pub same_function: f64,
    /// How much of a parent's score each of its argument hypotheses inherits.
    pub trickle_down: f64,
    /// The most any one hypothesis may score, if capped.
    pub max_local_score: Option<f64>,
    /// While merging, mappings scoring below this fraction of the best are
    /// dropped (SME v4 applies it to merge-time scores, before rescoring).
    pub greedy_cutoff: f64,
    /// The most mappings a match keeps.
    pub max_mappings: usize,
    /// Whether a base fact tied to the mapping only through entities yields an inference.
    pub entity_supported_inferences: bool,
}

impl Default for SmeParams {
    /// SME v4's current defaults.
    fn default() -> Self {
        SmeParams {
            same_functor: 0.0005,
            same_function: 0.0002,
            trickle_down: 8.0,
            max_local_score: None,
            greedy_cutoff: 0.8,
            max_mappings: 3,
            entity_supported_inferences: true,
        }
    }
}

impl SmeParams {
    /// The older "SME3b" parameters SME v4's regression results were produced under.
    pub fn sme3b() -> SmeParams {
        SmeParams {
            same_functor: 0.005,
            same_function: 0.002,
            trickle_down: 16.0,
            ..SmeParams::default()
        }
    }

    /// The parameter set called `name`: `default` (or `current`, `sme4`) or `sme3b`.
    pub fn named(name: &str) -> Result<SmeParams, AnalogyError> {
        match name {
            "default" | "current" | "sme4" => Ok(SmeParams::default()),
            "sme3b" => Ok(SmeParams::sme3b()),
            other => Err(AnalogyError::UnknownParameters(other.to_owned())),
        }
    }
}
