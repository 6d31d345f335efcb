//! The Explanation Synthesizer: a query in, ranked explanations out, each as
//! symbolic triples, a trace with sources, a justification and English.

use std::ops::ControlFlow;
use std::sync::Arc;

use candor_commonsense::Index;
use candor_dialogue::Lexicon;
use candor_kb::{Context, Query, QueryOptions, Symbol, Term, Trace, WhyNot};

use crate::aggregate::constants;
use crate::chain::{score, Chain, ChainBuilder, LineKind, Score};
use crate::error::ExplainError;
use crate::plan::PlanContext;
use crate::rules::ExplanationRules;
use crate::session::{substitute, Session};

/// How many bindings a query with variables is answered for at most.
const MAX_BINDINGS: usize = 64;

/// Explains queries over a kb with a commonsense index and a lexicon.
pub struct Explainer {
    pub(crate) index: Arc<Index>,
    pub(crate) lexicon: Lexicon,
    pub(crate) rules: ExplanationRules,
}

/// One ranked explanation of a ground query.
#[derive(Clone, Debug, PartialEq)]
pub struct Explanation {
    /// The fact explained.
    pub query: Term,
    /// The final explanation as symbolic triples: the facts the justification rests on.
    pub triples: Vec<Term>,
    /// Every fact of the chain with its source, premises first, in the paper's format.
    pub trace: Trace,
    /// The conclusions the query rests on directly, such as
    /// `(onDay pill Wednesday) (beforeTime pill afternoon)`.
    pub justification: Vec<Term>,
    /// The case facts the chain rests on, in the case's own vocabulary.
    pub grounds: Vec<Term>,
    /// The placement the query comes to, such as `(inSlot Levodopa Wednesday morning)`.
    pub conclusion: Option<Term>,
    /// The explanation in English.
    pub english: String,
    /// How it ranks.
    pub score: Score,
}

/// A premise that would justify the query but is not known.
#[derive(Clone, Debug, PartialEq)]
pub struct MissingPremise {
    /// The deepest premise with no proof, as bound when it was tried.
    pub missing: Term,
    /// The goals from the query down to it.
    pub chain: Vec<Term>,
    /// What is missing, in words.
    pub reason: String,
}

/// What the explainer can say about one query or one binding of it.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The ranked explanations, best first.
    Justified(Vec<Explanation>),
    /// The query does not hold; the premise it lacks.
    Unjustified(MissingPremise),
    /// The query names constants neither the kb nor commonsense knows.
    Unknown(Vec<Term>),
}

/// The answer to a query, or to one binding of a query with variables.
#[derive(Clone, Debug, PartialEq)]
pub struct Explained {
    /// The query as answered: ground for a binding.
    pub query: Term,
    /// The values of the asked query's variables, for a binding.
    pub bindings: Vec<(Symbol, Term)>,
    /// What can be said.
    pub outcome: Outcome,
    /// The answer in English: the best explanation's, the missing premise, or what is unknown.
    pub english: String,
}

impl Explainer {
    /// An explainer with the bundled explanation rules.
    pub fn new(index: Arc<Index>, lexicon: Lexicon) -> Result<Explainer, ExplainError> {
        Ok(Explainer::with_rules(
            index,
            lexicon,
            ExplanationRules::bundled()?,
        ))
    }

    /// An explainer with the given explanation rules.
    pub fn with_rules(index: Arc<Index>, lexicon: Lexicon, rules: ExplanationRules) -> Explainer {
        Explainer {
            index,
            lexicon,
            rules,
        }
    }

    /// The explanation rules in use.
    pub fn rules(&self) -> &ExplanationRules {
        &self.rules
    }

    /// Explains `query` over `kb` (domain and case) in the light of `plan`,
    /// with at most `top_k` explanations for each answer. A ground query
    /// gives one answer; a query with variables one for each binding (or one
    /// saying what is missing when nothing binds).
    pub fn explain(
        &self,
        kb: &Arc<Context>,
        query: &Term,
        plan: &PlanContext,
        top_k: usize,
    ) -> Result<Vec<Explained>, ExplainError> {
        if query.functor().is_none() {
            return Err(ExplainError::BadQuery {
                query: query.to_string(),
                why: "a query is a list that starts with a predicate name, such as (onDate Levodopa Wednesday)".into(),
            });
        }
        let session = Session::open(kb, &self.index, &self.rules, query, plan.deciding.as_ref())?;
        let unknown: Vec<Term> = constants(query)
            .into_iter()
            .filter(|c| !session.knows(c))
            .collect();
        if !unknown.is_empty() {
            return Ok(vec![self.unknown(query, unknown)?]);
        }
        if query.is_ground() {
            return Ok(vec![self.explain_ground(
                &session,
                query,
                &[],
                plan,
                top_k,
            )?]);
        }
        let options = QueryOptions {
            proofs: false,
            ..QueryOptions::default()
        };
        let mut answers = Vec::new();
        session
            .derived
            .solve(&Query::new(query)?, &[], &options, &mut |answer| {
                answers.push(answer);
                if answers.len() >= MAX_BINDINGS {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })?;
        if answers.is_empty() {
            return Ok(vec![self.unjustified(&session.derived, query, &[])?]);
        }
        let mut out = Vec::new();
        for answer in answers {
            let ground = substitute(query, &answer.bindings);
            if out.iter().any(|e: &Explained| e.query == ground) {
                continue;
            }
            out.push(self.explain_ground(&session, &ground, &answer.bindings, plan, top_k)?);
        }
        Ok(out)
    }

    fn explain_ground(
        &self,
        session: &Session,
        query: &Term,
        bindings: &[(Symbol, Term)],
        plan: &PlanContext,
        top_k: usize,
    ) -> Result<Explained, ExplainError> {
        let mut builder = ChainBuilder::new(&session.derived, &self.rules);
        let mut chains = if session.derived.contains(query) {
            builder.of_fact(query)
        } else {
            let mut chains = Vec::new();
            if let Some(answer) = session.derived.first_answer(query)? {
                for proof in &answer.proofs {
                    chains.extend(builder.of_proof(proof));
                }
            }
            chains
        };
        let mut bridge = None;
        if chains.is_empty() {
            let bridged = session.bridge()?;
            if let Some(answer) = bridged.first_answer(query)? {
                for proof in &answer.proofs {
                    chains.extend(builder.of_proof(proof));
                }
            }
            bridge = Some(bridged);
        }
        if chains.is_empty() {
            let pred = candor_kb::Pred::of(query);
            let context = match &bridge {
                Some(b) if !pred.is_some_and(|p| session.derived.has_rules_for(p)) => b,
                _ => &session.derived,
            };
            return self.unjustified(context, query, bindings);
        }
        let deciding = plan
            .deciding
            .clone()
            .or_else(|| stated_preference(session, &chains));
        let mut scored: Vec<(Score, Chain)> = chains
            .drain(..)
            .map(|c| (score(&c, &self.rules, deciding.as_ref()), c))
            .collect();
        scored.sort_by(|a, b| a.0.rank(&b.0));
        scored.dedup_by(|a, b| same_facts(&a.1, &b.1));
        let conclusion = conclusion_of(&session.case, query)?;
        let mut explanations = Vec::new();
        for (score, chain) in scored.into_iter().take(top_k.max(1)) {
            explanations.push(self.explanation(
                session,
                query,
                &chain,
                score,
                conclusion.clone(),
            )?);
        }
        let english = explanations
            .first()
            .map(|e| e.english.clone())
            .unwrap_or_default();
        Ok(Explained {
            query: query.clone(),
            bindings: bindings.to_vec(),
            outcome: Outcome::Justified(explanations),
            english,
        })
    }

    fn explanation(
        &self,
        session: &Session,
        query: &Term,
        chain: &Chain,
        score: Score,
        conclusion: Option<Term>,
    ) -> Result<Explanation, ExplainError> {
        let justification = justification_of(chain);
        let mut leaves: Vec<Term> = Vec::new();
        let roots: Vec<Term> = if justification.is_empty() {
            chain.root().map(|r| r.fact.clone()).into_iter().collect()
        } else {
            justification.clone()
        };
        for root in &roots {
            let mut below: Vec<&crate::chain::Line> = chain.below(root);
            below.sort_by_key(|l| chain.lines.iter().position(|x| x.fact == l.fact));
            for line in below {
                let said = line
                    .fact
                    .functor()
                    .is_some_and(|f| !self.rules.unsaid.contains(&f));
                if line.kind != LineKind::Derived && said && !leaves.contains(&line.fact) {
                    leaves.push(line.fact.clone());
                }
            }
        }
        let grounds = chain.grounds();
        // candor-dialogue speaks what it has words for and leaves the rest:
        // the grounds, then what rules concluded of predicates no ground has
        // (`(takenAt Metformin evening)`), so nothing is said twice in other
        // words (`(isa appt PhysicalActivity)` beside `(isa appt PhysicalTherapy)`).
        let mut spoken = grounds.clone();
        spoken.extend(
            chain
                .lines
                .iter()
                .filter(|l| {
                    l.kind == LineKind::Derived
                        && l.fact != *query
                        && !grounds.iter().any(|g| g.functor() == l.fact.functor())
                })
                .map(|l| l.fact.clone()),
        );
        let source = chain.root().map(|r| r.label);
        let english = self.english(&spoken, &leaves, query, conclusion.as_ref(), source)?;
        Ok(Explanation {
            query: query.clone(),
            triples: leaves,
            trace: self.trace(session, query, chain),
            justification,
            grounds,
            conclusion,
            english,
            score,
        })
    }

    /// The chain's lines, with the looked-up commonsense about each of the
    /// query's constants beside the line that first names it, as the paper shows.
    fn trace(&self, session: &Session, query: &Term, chain: &Chain) -> Trace {
        let asked = constants(query);
        let mut trace = Trace::default();
        let mut shown = Vec::new();
        for line in &chain.lines {
            trace.lines.push((line.fact.clone(), line.label));
            shown.push(line.fact.clone());
            let [subject, object] = line.fact.args() else {
                continue;
            };
            if line.fact.functor().map(Symbol::as_str) != Some("IsA") || !asked.contains(subject) {
                continue;
            }
            let context = session
                .aggregation
                .facts
                .iter()
                .filter(|f| {
                    let about = f.term.args().first();
                    (about == Some(subject) || about == Some(object))
                        && !chain.lines.iter().any(|l| l.fact == f.term)
                        && !shown.contains(&f.term)
                })
                .take(self.rules.lookup.trace_context)
                .collect::<Vec<_>>();
            for fact in context {
                trace.lines.push((fact.term.clone(), fact.source.label));
                shown.push(fact.term.clone());
            }
        }
        trace
    }

    fn english(
        &self,
        grounds: &[Term],
        triples: &[Term],
        query: &Term,
        conclusion: Option<&Term>,
        source: Option<Symbol>,
    ) -> Result<String, ExplainError> {
        if let Some(conclusion) = conclusion {
            return Ok(candor_dialogue::explain(&self.lexicon, grounds, conclusion)?.text);
        }
        let reasons: Vec<String> = triples
            .iter()
            .filter(|t| *t != query)
            .map(Term::to_string)
            .collect();
        if reasons.is_empty() {
            let source = source.map(Symbol::as_str).unwrap_or_default().to_string();
            return Ok(self.rules.sentence("givenFact")?.fill(&|name| match name {
                "query" => Some(query.to_string()),
                "source" => Some(source.clone()),
                _ => None,
            })?);
        }
        Ok(self
            .rules
            .sentence("noConclusion")?
            .fill(&|name| match name {
                "reasons" => Some(reasons.join(", ")),
                "query" => Some(query.to_string()),
                _ => None,
            })?)
    }

    fn unknown(&self, query: &Term, unknown: Vec<Term>) -> Result<Explained, ExplainError> {
        let template = self.rules.sentence("unknownConstant")?;
        let mut sentences = Vec::new();
        for constant in &unknown {
            let name = match constant {
                Term::Str(text) => text.to_string(),
                other => other.to_string(),
            };
            sentences.push(template.fill(&|p| (p == "name").then(|| name.clone()))?);
        }
        Ok(Explained {
            query: query.clone(),
            bindings: Vec::new(),
            outcome: Outcome::Unknown(unknown),
            english: sentences.join(" "),
        })
    }

    fn unjustified(
        &self,
        context: &Context,
        query: &Term,
        bindings: &[(Symbol, Term)],
    ) -> Result<Explained, ExplainError> {
        let missing = missing_premise(context, query)?;
        let english = self
            .rules
            .sentence("missingPremise")?
            .fill(&|p| (p == "reason").then(|| missing.reason.clone()))?;
        Ok(Explained {
            query: query.clone(),
            bindings: bindings.to_vec(),
            outcome: Outcome::Unjustified(missing),
            english,
        })
    }
}

/// Why `goal` has no proof in `context`, or that it has none for a reason the kb cannot trace.
pub(crate) fn missing_premise(
    context: &Context,
    goal: &Term,
) -> Result<MissingPremise, ExplainError> {
    Ok(match context.why_not(goal)? {
        Some(WhyNot {
            failed,
            chain,
            reason,
            ..
        }) => MissingPremise {
            missing: failed,
            chain,
            reason,
        },
        None => MissingPremise {
            missing: goal.clone(),
            chain: vec![goal.clone()],
            reason: format!("{goal} holds, but no chain of reasons for it was found"),
        },
    })
}

/// The derived facts the chain's conclusion rests on directly, leaving out
/// those that already lie beneath another: `(onDay pill Wednesday)
/// (beforeTime pill afternoon)`, not `(atTime appt afternoon)` below the latter.
fn justification_of(chain: &Chain) -> Vec<Term> {
    let Some(root) = chain.root().filter(|r| r.kind == LineKind::Derived) else {
        return Vec::new();
    };
    let derived: Vec<&Term> = root
        .premises
        .iter()
        .filter(|p| chain.line(p).is_some_and(|l| l.kind == LineKind::Derived))
        .collect();
    derived
        .iter()
        .filter(|p| {
            !derived
                .iter()
                .any(|other| other != *p && chain.below(other).iter().any(|l| l.fact == ***p))
        })
        .map(|p| (*p).clone())
        .collect()
}

/// With no deciding preference given, the case's stated preference a chain
/// rests on decides: the first `Given preference` ground of any chain.
fn stated_preference(session: &Session, chains: &[Chain]) -> Option<Term> {
    chains.iter().flat_map(|c| c.grounds()).find(|g| {
        g.functor().map(Symbol::as_str) == Some("prefers")
            && session
                .case
                .supports(g)
                .iter()
                .any(|s| s.label().as_str() == candor_kb::source::GIVEN_PREFERENCE)
    })
}

fn same_facts(a: &Chain, b: &Chain) -> bool {
    a.lines.len() == b.lines.len() && a.lines.iter().all(|l| b.line(&l.fact).is_some())
}

/// The placement `query` comes to in the case, by the `conclusionFor` rules.
pub(crate) fn conclusion_of(case: &Context, query: &Term) -> Result<Option<Term>, ExplainError> {
    let goal = Term::app("conclusionFor", [query.clone(), Term::var("conclusion")]);
    Ok(case
        .first_answer(&goal)?
        .and_then(|a| a.binding("conclusion").cloned()))
}
