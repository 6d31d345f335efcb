//! The agent's own sentences: confirmations, acknowledgements and
//! clarifying questions, from the `agentSays` templates of the knowledge,
//! with words for medications, slots, orders and activities from the
//! lexicon's facts.

use std::ops::ControlFlow;

use candor_dialogue::Template;
use candor_kb::{Context, Pred, Symbol, Term};
use rustc_hash::FxHashMap;

use crate::error::AgentError;

/// The agent's templates, and the knowledge base it takes words from.
pub struct Phrases {
    templates: FxHashMap<Symbol, Template>,
}

/// The string of the fact `(pred KEY "TEXT")`, if there is one.
pub fn text_of(kb: &Context, pred: &str, key: &Term) -> Option<String> {
    let mut found = None;
    let _ = kb.for_each_fact(
        Pred {
            name: Symbol::new(pred),
            arity: 2,
        },
        &[(0, key)],
        &mut |_, fact| {
            if let Some(Term::Str(s)) = fact.args().get(1) {
                found = Some(s.to_string());
                return ControlFlow::Break(());
            }
            ControlFlow::Continue(())
        },
    );
    found
}

impl Phrases {
    /// Reads every `(agentSays KIND "TEXT")` fact of `kb`.
    pub fn from_kb(kb: &Context) -> Result<Phrases, AgentError> {
        let mut templates = FxHashMap::default();
        let mut bad = None;
        let _ = kb.for_each_fact(
            Pred {
                name: Symbol::new("agentSays"),
                arity: 2,
            },
            &[],
            &mut |_, fact| {
                if let [Term::Sym(kind), Term::Str(text)] = fact.args() {
                    match Template::parse(text, &format!("agentSays {kind}")) {
                        Ok(t) => {
                            templates.insert(*kind, t);
                        }
                        Err(why) => {
                            bad = Some(why);
                            return ControlFlow::Break(());
                        }
                    }
                }
                ControlFlow::Continue(())
            },
        );
        if let Some(why) = bad {
            return Err(AgentError::Missing {
                what: format!("well-formed template: {why}"),
            });
        }
        Ok(Phrases { templates })
    }

    /// True when the knowledge has a template for `kind`.
    pub fn has(&self, kind: &str) -> bool {
        self.templates.contains_key(&Symbol::new(kind))
    }

    /// The sentence of template `kind`, with `values` for its placeholders.
    pub fn say(&self, kind: &str, values: &[(&str, String)]) -> Result<String, AgentError> {
        let template =
            self.templates
                .get(&Symbol::new(kind))
                .ok_or_else(|| AgentError::Missing {
                    what: format!("(agentSays {kind} \"...\") template"),
                })?;
        Ok(template.fill(&|name| {
            values
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| v.clone())
        })?)
    }
}
