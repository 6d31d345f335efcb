//! "Why did you help me?": the Hint Engine's justification, the need level
//! and the cues that raised it, in words.

use candor_kb::Term;

use crate::error::ExplainError;
use crate::explainer::Explainer;
use crate::plan::{HelpJustification, PlanContext};

/// The answer to "why did you help me?".
#[derive(Clone, Debug, PartialEq)]
pub struct HelpAnswer {
    /// The Hint Engine's justification, when it gave one.
    pub justification: Option<HelpJustification>,
    /// The answer in English.
    pub english: String,
}

impl Explainer {
    /// Answers "why did you help me?" from the plan context's help justification.
    pub fn explain_help(&self, plan: &PlanContext) -> Result<HelpAnswer, ExplainError> {
        let Some(help) = &plan.help else {
            return Ok(HelpAnswer {
                justification: None,
                english: self.rules.sentence("helpUnknown")?.fill(&|_| None)?,
            });
        };
        let level = help.need.args().last().map(|l| self.words_of(l));
        let hint = help.hint_level.map(|l| l.as_str().to_string());
        let mut cues = Vec::new();
        for cue in &help.cues {
            cues.push(self.cue_words(cue)?);
        }
        let english = if cues.is_empty() {
            self.rules.sentence("helpNoCues")?.fill(&|p| match p {
                "level" => level.clone(),
                _ => None,
            })?
        } else {
            let cues = join_with_and(&cues);
            self.rules.sentence("help")?.fill(&|p| match p {
                "cues" => Some(cues.clone()),
                "level" => level.clone(),
                "hint" => hint.clone(),
                _ => None,
            })?
        };
        Ok(HelpAnswer {
            justification: Some(help.clone()),
            english,
        })
    }

    /// A cue by its `cuePhrase` (looked up by the argument `cueNameAt` names,
    /// else by its predicate), `{1}`, `{2}` … its arguments; a cue with no
    /// phrase is said as its term.
    fn cue_words(&self, cue: &Term) -> Result<String, ExplainError> {
        let name = cue
            .functor()
            .and_then(|f| match self.rules.cue_name_at.get(&f) {
                Some(at) => cue.args().get(at - 1).and_then(Term::as_sym),
                None => Some(f),
            });
        let Some(template) = name.and_then(|n| self.rules.cue_phrases.get(&n)) else {
            return Ok(cue.to_string());
        };
        let args: Vec<String> = cue.args().iter().map(|a| self.words_of(a)).collect();
        Ok(template.fill(&|p| {
            p.parse::<usize>()
                .ok()
                .and_then(|i| i.checked_sub(1))
                .and_then(|i| args.get(i).cloned())
        })?)
    }

    /// A term as said: symbols by the lexicon, strings without quotes.
    fn words_of(&self, term: &Term) -> String {
        match term {
            Term::Sym(symbol) => self.lexicon.spoken(*symbol),
            Term::Str(text) => text.to_string(),
            other => other.to_string(),
        }
    }
}

fn join_with_and(parts: &[String]) -> String {
    match parts {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}
