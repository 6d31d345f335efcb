//! The Preference Reasoner inside the session: a confirmed correction, and a
//! stated or confirmed preference, becomes a labelled analogy case in the person's pools, and a new week's
//! preferences are inferred from those cases (AToM), all kept in the user
//! database through candor-prefs' `PreferenceStore`.

use std::path::Path;

use candor_kb::{Context, Term};
use candor_prefs::{Episode, Hypothesis, PrefsKnowledge, Reasoner, Situation};

use crate::error::AgentError;
use crate::store::UserStore;

/// Seconds since the Unix epoch: preferences and cases are dated by the
/// wall clock, so that "you told me on Monday" names the right day.
pub(crate) fn wall_clock() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

/// One person's Preference Reasoner over the user database.
pub struct Learning {
    reasoner: Reasoner<UserStore>,
    person: String,
}

impl Learning {
    /// Opens the reasoner on its own connection to the user database.
    pub fn open(
        knowledge: PrefsKnowledge,
        db: &Path,
        person: &str,
    ) -> Result<Learning, AgentError> {
        Ok(Learning {
            reasoner: Reasoner::new(knowledge, UserStore::open(db)?),
            person: person.to_owned(),
        })
    }

    /// Learns from a confirmed correction: the episode it shows joins the
    /// person's and the population's pools, and the preference it implies is
    /// committed with the correction behind it. Returns false when the
    /// reasoner cannot place the correction (no activity after the wanted
    /// slot): it then teaches nothing and commits nothing.
    pub fn learn_correction(
        &mut self,
        kb: &Context,
        correction: &Term,
    ) -> Result<bool, AgentError> {
        let situation = Situation::from_context(kb)?;
        let at = wall_clock();
        let name = format!("{}-correction-{}", self.person, at as u64);
        let episode = Episode::from_correction(
            self.reasoner.knowledge(),
            &situation,
            correction,
            (&name, &self.person, at),
        )?;
        let Some(episode) = episode else {
            return Ok(false);
        };
        self.reasoner.learn(&episode)?;
        Ok(true)
    }

    /// Learns from a stated or confirmed preference, such as
    /// `(prefers user (medicationBeforeActivityBy Levodopa 0))`: the episode
    /// it shows in this week's situation joins the person's and the
    /// population's pools, so a new medication next week is placed by
    /// analogy with it. The preference itself is not committed here: the
    /// session commits it with its own provenance (stated or confirmed).
    /// Returns false when the preference is not a medication's distance
    /// before an activity of this week, which a case cannot carry over.
    pub fn learn_statement(&mut self, kb: &Context, preference: &Term) -> Result<bool, AgentError> {
        let situation = Situation::from_context(kb)?;
        let at = wall_clock();
        let name = format!("{}-statement-{}", self.person, at as u64);
        let Some(episode) =
            Episode::from_statement(&situation, preference, (&name, &self.person, at))?
        else {
            return Ok(false);
        };
        self.reasoner.learn(&episode)?;
        Ok(true)
    }

    /// The preferences a week's situation suggests by analogy with the
    /// person's past cases (and the population's), but none the week's
    /// knowledge refuses (`preferenceRefused`): another person's Levodopa
    /// statement never becomes a distance before activity for Metformin.
    pub fn infer(&mut self, kb: &Context) -> Result<Vec<Hypothesis>, AgentError> {
        let situation = Situation::from_context(kb)?;
        let admissible = |preference: &Term| {
            let Some(inner) = preference.args().get(1) else {
                return false;
            };
            let refused = Term::app("preferenceRefused", [inner.clone(), Term::var("reason")]);
            matches!(kb.first_answer(&refused), Ok(None))
        };
        Ok(self
            .reasoner
            .infer_admissible(&self.person, &situation, wall_clock(), &admissible)?)
    }
}
