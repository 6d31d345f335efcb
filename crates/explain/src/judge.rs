//! Reasonableness: a verdict on a placement the person made, with the facts
//! for it and against it.

use std::sync::Arc;

use candor_kb::{Context, Proof, Step, Symbol, Term};

use crate::error::ExplainError;
use crate::explainer::{missing_premise, Explainer, MissingPremise};
use crate::plan::PlanContext;
use crate::rules::ExplanationRules;
use crate::session::case_under;

/// A verdict on one placement.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// The placement judged, as `(inSlot MED DAY SLOT)`.
    pub placement: Term,
    /// Whether it is reasonable.
    pub reasonable: bool,
    /// The facts that speak for it.
    pub facts_for: Vec<Term>,
    /// The facts that speak against it.
    pub facts_against: Vec<Term>,
    /// Where the pill is right that day instead, when the placement is not.
    pub right_instead: Vec<Term>,
    /// What would have to be known for it to be right, when nothing on that day is.
    pub missing: Option<MissingPremise>,
    /// The verdict in English.
    pub english: String,
}

impl Explainer {
    /// Judges a placement the person made: `(pillAt MED DAY SLOT)`,
    /// `(inSlot MED DAY SLOT)` or `(addPill MED DAY-INDEX SLOT-INDEX)`.
    pub fn judge_placement(
        &self,
        kb: &Arc<Context>,
        placement: &Term,
        plan: &PlanContext,
    ) -> Result<Verdict, ExplainError> {
        let (med, day, slot) = self.placement_parts(placement)?;
        let placement = Term::app("inSlot", [Term::Sym(med), Term::Sym(day), Term::Sym(slot)]);
        let case = case_under(kb, &self.rules, plan.deciding.as_ref())?;
        let right =
            |slot: Term| Term::app("rightPlacement", [Term::Sym(med), Term::Sym(day), slot]);

        if let Some(answer) = case.first_answer(&right(Term::Sym(slot)))? {
            let facts_for = said_facts(&answer.proofs, &self.rules);
            let reasons = candor_dialogue::explain(&self.lexicon, &facts_for, &placement)?.text;
            let english = self.verdict_sentence("reasonable", med, day, slot, &reasons)?;
            return Ok(Verdict {
                placement,
                reasonable: true,
                facts_for,
                facts_against: Vec::new(),
                right_instead: Vec::new(),
                missing: None,
                english,
            });
        }

        let others = case.query(&right(Term::var("slot")))?;
        let Some(first) = others.first() else {
            let missing = missing_premise(&case, &right(Term::Sym(slot)))?;
            let english =
                self.verdict_sentence("unreasonableMissing", med, day, slot, &missing.reason)?;
            return Ok(Verdict {
                placement,
                reasonable: false,
                facts_for: Vec::new(),
                facts_against: Vec::new(),
                right_instead: Vec::new(),
                missing: Some(missing),
                english,
            });
        };
        let right_instead: Vec<Term> = others
            .iter()
            .filter_map(|a| a.binding("slot"))
            .map(|s| Term::app("inSlot", [Term::Sym(med), Term::Sym(day), s.clone()]))
            .collect();
        // What puts the pill on this day speaks for the placement; what puts
        // it in another slot of the day speaks against it.
        let evidence = said_facts(&first.proofs, &self.rules);
        let day_term = Term::Sym(day);
        let (facts_for, facts_against): (Vec<Term>, Vec<Term>) =
            evidence.iter().cloned().partition(|f| {
                f.functor().map(Symbol::as_str) == Some("onDay")
                    && f.args().get(1) == Some(&day_term)
            });
        let reasons = candor_dialogue::explain(&self.lexicon, &evidence, &right_instead[0])?.text;
        let english = self.verdict_sentence("unreasonable", med, day, slot, &reasons)?;
        Ok(Verdict {
            placement,
            reasonable: false,
            facts_for,
            facts_against,
            right_instead,
            missing: None,
            english,
        })
    }

    fn placement_parts(&self, placement: &Term) -> Result<(Symbol, Symbol, Symbol), ExplainError> {
        let bad = || {
            ExplainError::BadQuery {
            query: placement.to_string(),
            why: "a placement is (pillAt MED DAY SLOT), (inSlot MED DAY SLOT) or (addPill MED DAY-INDEX SLOT-INDEX)".into(),
        }
        };
        match (placement.functor().map(Symbol::as_str), placement.args()) {
            (Some("pillAt" | "inSlot"), [Term::Sym(m), Term::Sym(d), Term::Sym(s)]) => {
                Ok((*m, *d, *s))
            }
            (Some("addPill"), [Term::Sym(m), Term::Int(d), Term::Int(s)]) => {
                match (self.lexicon.day(*d), self.lexicon.slot(*s)) {
                    (Some(d), Some(s)) => Ok((*m, d, s)),
                    _ => Err(bad()),
                }
            }
            _ => Err(bad()),
        }
    }

    fn verdict_sentence(
        &self,
        kind: &str,
        med: Symbol,
        day: Symbol,
        slot: Symbol,
        reasons: &str,
    ) -> Result<String, ExplainError> {
        Ok(self.rules.sentence(kind)?.fill(&|p| match p {
            "med" => Some(self.lexicon.spoken(med)),
            "day" => Some(self.lexicon.spoken(day)),
            "slot" => Some(slot.as_str().to_string()),
            "reasons" | "reason" => Some(reasons.to_string()),
            _ => None,
        })?)
    }
}

/// The stored facts a backward proof rests on, each once, leaving out the
/// predicates that go without saying.
pub(crate) fn said_facts(proofs: &[Proof], rules: &ExplanationRules) -> Vec<Term> {
    fn walk(proof: &Proof, rules: &ExplanationRules, out: &mut Vec<Term>) {
        match &proof.step {
            Step::Fact { .. } => {
                let said = proof
                    .goal
                    .functor()
                    .is_some_and(|f| !rules.unsaid.contains(&f));
                if said && !out.contains(&proof.goal) {
                    out.push(proof.goal.clone());
                }
            }
            _ => {
                for premise in proof.premises() {
                    walk(premise, rules, out);
                }
            }
        }
    }
    let mut out = Vec::new();
    for proof in proofs {
        walk(proof, rules, &mut out);
    }
    out
}
