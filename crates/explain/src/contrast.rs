//! Contrastive answers: "Why not at noon?" from the alternative plans, which
//! preference would make the contrast right and which stated preference rules it out.

use std::sync::Arc;

use candor_kb::{Context, Term};

use crate::error::ExplainError;
use crate::explainer::{conclusion_of, missing_premise, Explainer, MissingPremise};
use crate::judge::said_facts;
use crate::plan::{Alternative, PlanContext};
use crate::session::{case_under, preferences_like};

/// The answer to "why not …?".
#[derive(Clone, Debug, PartialEq)]
pub struct WhyNotAnswer {
    /// The contrast asked about, such as `(inSlot Levodopa Wednesday noon)`.
    pub query: Term,
    /// True when the contrast is right after all, under the preference in force.
    pub right_now: bool,
    /// The alternatives under whose preference the contrast would be right.
    pub right_under: Vec<Alternative>,
    /// The stated preferences that rule it out: those about the same choice as the alternatives'.
    pub ruled_out_by: Vec<Term>,
    /// Where the pill goes instead, under the preference in force.
    pub instead: Option<Term>,
    /// What would have to be known, when no alternative makes the contrast right.
    pub missing: Option<MissingPremise>,
    /// The answer in English.
    pub english: String,
}

impl Explainer {
    /// Answers "why not QUERY?", where QUERY is `(inSlot MED DAY SLOT)`,
    /// `(pillAt MED DAY SLOT)` or `(onDate MED DAY)`.
    pub fn explain_why_not(
        &self,
        kb: &Arc<Context>,
        query: &Term,
        plan: &PlanContext,
    ) -> Result<WhyNotAnswer, ExplainError> {
        let is_right = Term::app("isRight", [query.clone()]);
        let stated = case_under(kb, &self.rules, plan.deciding.as_ref())?;
        if let Some(answer) = stated.first_answer(&is_right)? {
            let facts = said_facts(&answer.proofs, &self.rules);
            let conclusion = conclusion_of(&stated, query)?;
            let reasons = match &conclusion {
                Some(c) => candor_dialogue::explain(&self.lexicon, &facts, c)?.text,
                None => facts
                    .iter()
                    .map(Term::to_string)
                    .collect::<Vec<_>>()
                    .join(", "),
            };
            let english = self
                .rules
                .sentence("whyNotRight")?
                .fill(&|p| (p == "reasons").then(|| reasons.clone()))?;
            return Ok(WhyNotAnswer {
                query: query.clone(),
                right_now: true,
                right_under: Vec::new(),
                ruled_out_by: Vec::new(),
                instead: conclusion,
                missing: None,
                english,
            });
        }

        let mut right_under = Vec::new();
        for alternative in &plan.alternatives {
            let case = case_under(kb, &self.rules, Some(&alternative.preference))?;
            if case.holds(&is_right)? {
                right_under.push(alternative.clone());
            }
        }
        let mut ruled_out_by: Vec<Term> = Vec::new();
        for alternative in &right_under {
            for preference in preferences_like(&stated, &alternative.preference) {
                if !ruled_out_by.contains(&preference) {
                    ruled_out_by.push(preference);
                }
            }
        }
        let instead_goal = Term::app("insteadOf", [query.clone(), Term::var("instead")]);
        let instead = stated
            .first_answer(&instead_goal)?
            .and_then(|a| a.binding("instead").cloned());
        let conclusion = match &instead {
            Some(c) => Some(candor_dialogue::explain(&self.lexicon, &[], c)?.text),
            None => None,
        };

        let (english, missing) = match (right_under.first(), ruled_out_by.first()) {
            (Some(alternative), Some(stated_preference)) => (
                self.contrast_sentence(&alternative.preference, stated_preference, conclusion)?,
                None,
            ),
            _ => {
                let missing = missing_premise(&stated, &is_right)?;
                let english = self
                    .rules
                    .sentence("whyNotUnsupported")?
                    .fill(&|p| match p {
                        "reason" => Some(missing.reason.clone()),
                        "conclusion" => conclusion.clone(),
                        _ => None,
                    })?;
                (english, Some(missing))
            }
        };
        Ok(WhyNotAnswer {
            query: query.clone(),
            right_now: false,
            right_under,
            ruled_out_by,
            instead,
            missing,
            english,
        })
    }

    fn contrast_sentence(
        &self,
        alternative: &Term,
        stated: &Term,
        conclusion: Option<String>,
    ) -> Result<String, ExplainError> {
        let conclusion = conclusion.unwrap_or_default();
        // Two preferences that differ in a distance before an activity are
        // contrasted in words; any others by their terms.
        let distance = |preference: &Term| {
            let what = preference.args().get(1)?;
            self.lexicon.argument_words(what, "distance")
        };
        let filled = match (distance(alternative), distance(stated)) {
            (Some(alternative), Some(stated)) => {
                self.rules.sentence("whyNot")?.fill(&|p| match p {
                    "alternative" => Some(alternative.clone()),
                    "stated" => Some(stated.clone()),
                    "conclusion" => Some(conclusion.clone()),
                    _ => None,
                })?
            }
            _ => self.rules.sentence("whyNotPlain")?.fill(&|p| match p {
                "alternative" => Some(alternative.to_string()),
                "stated" => Some(stated.to_string()),
                "conclusion" => Some(conclusion.clone()),
                _ => None,
            })?,
        };
        Ok(filled.trim_end().to_string())
    }
}
