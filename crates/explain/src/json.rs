//! The explainer's answers as JSON, in the shapes of the event protocol's
//! `explain` action: terms as their printed text, the trace as `[fact, label]` pairs.

use candor_kb::{Term, Trace};
use serde_json::{json, Value};

use crate::contrast::WhyNotAnswer;
use crate::explainer::{Explained, Explanation, MissingPremise, Outcome};
use crate::help::HelpAnswer;
use crate::judge::Verdict;

fn terms(terms: &[Term]) -> Value {
    terms.iter().map(Term::to_string).collect()
}

fn trace(trace: &Trace) -> Value {
    trace
        .lines
        .iter()
        .map(|(fact, label)| json!([fact.to_string(), label.as_str()]))
        .collect()
}

fn missing(missing: &MissingPremise) -> Value {
    json!({
        "missing": missing.missing.to_string(),
        "chain": terms(&missing.chain),
        "reason": missing.reason,
    })
}

impl Explanation {
    /// This explanation as JSON.
    pub fn to_json(&self) -> Value {
        json!({
            "query": self.query.to_string(),
            "triples": terms(&self.triples),
            "trace": trace(&self.trace),
            "justification": terms(&self.justification),
            "grounds": terms(&self.grounds),
            "conclusion": self.conclusion.as_ref().map(Term::to_string),
            "text": self.english,
            "score": {
                "throughDecidingPreference": self.score.through_deciding_preference,
                "facts": self.score.facts,
                "reliability": self.score.reliability,
            },
        })
    }
}

impl Explained {
    /// This answer as JSON: `outcome` is `justified`, `unjustified` or `unknown`.
    pub fn to_json(&self) -> Value {
        let bindings: serde_json::Map<String, Value> = self
            .bindings
            .iter()
            .map(|(v, t)| (v.as_str().to_string(), Value::String(t.to_string())))
            .collect();
        let mut out = json!({
            "query": self.query.to_string(),
            "bindings": bindings,
            "text": self.english,
        });
        match &self.outcome {
            Outcome::Justified(explanations) => {
                out["outcome"] = json!("justified");
                out["explanations"] = explanations.iter().map(Explanation::to_json).collect();
            }
            Outcome::Unjustified(premise) => {
                out["outcome"] = json!("unjustified");
                out["missing"] = missing(premise);
            }
            Outcome::Unknown(constants) => {
                out["outcome"] = json!("unknown");
                out["unknown"] = terms(constants);
            }
        }
        out
    }
}

impl WhyNotAnswer {
    /// This answer as JSON.
    pub fn to_json(&self) -> Value {
        json!({
            "query": self.query.to_string(),
            "rightNow": self.right_now,
            "rightUnder": self.right_under.iter().map(|a| json!({
                "plan": a.plan.to_string(),
                "preference": a.preference.to_string(),
            })).collect::<Value>(),
            "ruledOutBy": terms(&self.ruled_out_by),
            "instead": self.instead.as_ref().map(Term::to_string),
            "missing": self.missing.as_ref().map(missing),
            "text": self.english,
        })
    }
}

impl Verdict {
    /// This verdict as JSON.
    pub fn to_json(&self) -> Value {
        json!({
            "placement": self.placement.to_string(),
            "reasonable": self.reasonable,
            "for": terms(&self.facts_for),
            "against": terms(&self.facts_against),
            "rightInstead": terms(&self.right_instead),
            "missing": self.missing.as_ref().map(missing),
            "text": self.english,
        })
    }
}

impl HelpAnswer {
    /// This answer as JSON.
    pub fn to_json(&self) -> Value {
        json!({
            "need": self.justification.as_ref().map(|h| h.need.to_string()),
            "cues": self.justification.as_ref().map(|h| terms(&h.cues)),
            "text": self.english,
        })
    }
}
