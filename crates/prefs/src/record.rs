//! Preference records: a `(prefers user X)` term with where it came from and
//! when, as the store keeps them.

use candor_kb::{Symbol, Term};

use crate::error::PrefsError;

/// The source label of preferences the person gave: stated, corrected or confirmed.
pub const GIVEN_PREFERENCE: &str = "Given preference";
/// The source label of preferences inferred from an analogous case.
pub const INFERRED_BY_ANALOGY: &str = "Inferred by analogy";
/// The source label of preferences read off the person's placements.
pub const OBSERVED: &str = "Observed";

/// Where a preference came from.
#[derive(Clone, Debug, PartialEq)]
pub enum Provenance {
    /// The person said it.
    Stated {
        /// What they said, as heard.
        said: String,
    },
    /// The person corrected the robot; the correction's terms show the preference.
    Corrected {
        /// The correction, such as `(correction (pillAt Levodopa Wednesday morning) (pillAt Levodopa Wednesday noon))`.
        correction: Term,
    },
    /// Inferred by analogy with a stored case.
    Analogy {
        /// The case (or SAGE generalization) it came from.
        case: String,
        /// The inference's confidence: the mapping's coverage of the probe, weighted.
        score: f64,
    },
    /// Read off the person's first placements (a sorting order).
    Observed {
        /// The placements, as `(placed MED DAY SLOT)` terms.
        placements: Vec<Term>,
    },
}

impl Provenance {
    /// The provenance's kind: `stated`, `corrected`, `analogy` or `observed`.
    pub fn kind(&self) -> &'static str {
        match self {
            Provenance::Stated { .. } => "stated",
            Provenance::Corrected { .. } => "corrected",
            Provenance::Analogy { .. } => "analogy",
            Provenance::Observed { .. } => "observed",
        }
    }

    /// True for what the person said or did to the robot directly.
    pub fn is_given(&self) -> bool {
        matches!(
            self,
            Provenance::Stated { .. } | Provenance::Corrected { .. }
        )
    }
}

/// One preference as stored: the term, its provenance and its times (Unix seconds).
#[derive(Clone, Debug, PartialEq)]
pub struct PreferenceRecord {
    /// The preference, `(prefers user X)`.
    pub term: Term,
    /// Where it came from.
    pub provenance: Provenance,
    /// When it was stated, shown or inferred.
    pub at: f64,
    /// When the person confirmed it, if they did.
    pub confirmed_at: Option<f64>,
    /// When it stopped holding (overridden or forgotten), if it did.
    pub retired_at: Option<f64>,
}

impl PreferenceRecord {
    /// A new, current, unconfirmed record.
    pub fn new(term: Term, provenance: Provenance, at: f64) -> PreferenceRecord {
        PreferenceRecord {
            term,
            provenance,
            at,
            confirmed_at: None,
            retired_at: None,
        }
    }

    /// The source label the preference enters a kb context with.
    pub fn source_label(&self) -> &'static str {
        match (&self.provenance, self.confirmed_at) {
            (_, Some(_)) => GIVEN_PREFERENCE,
            (p, None) if p.is_given() => GIVEN_PREFERENCE,
            (Provenance::Analogy { .. }, None) => INFERRED_BY_ANALOGY,
            _ => OBSERVED,
        }
    }

    /// True while the record holds.
    pub fn is_current(&self) -> bool {
        self.retired_at.is_none()
    }

    /// True when the person gave it (stated, corrected or confirmed).
    pub fn is_given(&self) -> bool {
        self.confirmed_at.is_some() || self.provenance.is_given()
    }
}

/// The parts of a `(prefers WHO (PRED ARGS...))` term.
#[derive(Clone, Debug, PartialEq)]
pub struct PreferenceParts<'a> {
    /// Whose preference.
    pub who: &'a Term,
    /// The preference's predicate, such as `medicationBeforeActivityBy`.
    pub pred: Symbol,
    /// Its arguments.
    pub args: &'a [Term],
}

/// Splits a `(prefers WHO (PRED ARGS...))` term.
pub fn preference_parts(term: &Term) -> Result<PreferenceParts<'_>, PrefsError> {
    let bad = |why: &str| PrefsError::NotAPreference {
        term: term.to_string(),
        why: why.to_owned(),
    };
    if term.functor().map(Symbol::as_str) != Some("prefers") {
        return Err(bad("it does not start with prefers"));
    }
    let [who, inner] = term.args() else {
        return Err(bad("prefers takes a person and a preference"));
    };
    let pred = inner
        .functor()
        .ok_or_else(|| bad("the preference is not (PRED ARGS...)"))?;
    if !term.is_ground() {
        return Err(bad("a preference is ground"));
    }
    Ok(PreferenceParts {
        who,
        pred,
        args: inner.args(),
    })
}
