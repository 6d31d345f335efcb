//! The answer the robot speaks to "Why?" or "Why not ...?": one explanation
//! chosen from the ranked ones, with the facts it stands on and their
//! sources, or a verdict on the person's own placement.

use std::sync::Arc;

use candor_kb::{Context, Term};

use crate::error::ExplainError;
use crate::explainer::{Explainer, Explanation, Outcome};
use crate::plan::PlanContext;

/// How many ranked explanations are asked for; the best fitting one is spoken.
const EXPLANATIONS: usize = 3;

/// The source label of a fact whose support the kb does not record.
const UNRECORDED: &str = "Given preference";

/// An explanation as the robot speaks it.
#[derive(Clone, Debug, PartialEq)]
pub struct SpokenAnswer {
    /// The English text.
    pub text: String,
    /// The facts of the chosen chain.
    pub triples: Vec<Term>,
    /// Every fact the explanation stands on, with its source label.
    pub trace: Vec<(Term, String)>,
}

impl Explainer {
    /// Answers "why `query`?" (or "why not `query`?" when `contrast`) over
    /// `view`, for the plan in `plan`. A placement, `(inSlot MED DAY SLOT)`,
    /// is explained by the day's explanation when that one concludes the
    /// same slot, and is judged as a placement otherwise.
    pub fn answer(
        &self,
        view: &Arc<Context>,
        query: &Term,
        contrast: bool,
        plan: &PlanContext,
    ) -> Result<SpokenAnswer, ExplainError> {
        if contrast {
            let answer = self.explain_why_not(view, query, plan)?;
            // The answer rests on the stated preferences that rule the
            // contrast out: they are its trace, each with its source.
            let trace = answer
                .ruled_out_by
                .iter()
                .map(|fact| {
                    let label = view
                        .supports(fact)
                        .first()
                        .map(|s| s.label().to_string())
                        .unwrap_or_else(|| UNRECORDED.to_string());
                    (fact.clone(), label)
                })
                .collect();
            return Ok(SpokenAnswer {
                text: answer.english,
                triples: answer.ruled_out_by,
                trace,
            });
        }
        // After a hint to take a pill out, "Why?" asks why that pill comes
        // out, when the knowledge can say (crate::removal).
        if let Some(question) = self.step_question(view, query, plan)? {
            let answers = self.explain(view, &question, plan, EXPLANATIONS)?;
            let best = answers.first().and_then(|a| match &a.outcome {
                Outcome::Justified(explanations) => explanations.first(),
                _ => None,
            });
            if let Some(best) = best {
                return Ok(spoken(best));
            }
        }
        let placement = match (query.functor().map(|f| f.as_str()), query.args()) {
            (Some("inSlot"), [med, day, _]) => {
                Some(Term::app("onDate", [med.clone(), day.clone()]))
            }
            _ => None,
        };
        let asked = placement.as_ref().unwrap_or(query);
        let answers = self.explain(view, asked, plan, EXPLANATIONS)?;
        let Some(answer) = answers.into_iter().next() else {
            return Err(ExplainError::NoAnswer {
                query: query.clone(),
            });
        };
        let best = match &answer.outcome {
            Outcome::Justified(explanations) => explanations
                .iter()
                .find(|e| placement.is_none() || e.conclusion.as_ref() == Some(query)),
            _ => None,
        };
        if let Some(best) = best {
            return Ok(spoken(best));
        }
        if placement.is_some() {
            let verdict = self.judge_placement(view, query, plan)?;
            return Ok(SpokenAnswer {
                text: verdict.english,
                triples: verdict.facts_for,
                trace: Vec::new(),
            });
        }
        Ok(SpokenAnswer {
            text: answer.english,
            triples: Vec::new(),
            trace: Vec::new(),
        })
    }
}

/// An explanation as spoken: its English, its facts and their sources.
fn spoken(best: &Explanation) -> SpokenAnswer {
    SpokenAnswer {
        text: best.english.clone(),
        triples: best.triples.clone(),
        trace: best
            .trace
            .lines
            .iter()
            .map(|(fact, label)| (fact.clone(), label.as_str().to_owned()))
            .collect(),
    }
}
