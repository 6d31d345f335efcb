//! The session's hooks into the planner, the Hint Engine and the
//! Explanation Synthesizer. The session asks through these traits so that
//! each component can be swapped in as its crate lands; a component that is
//! not part of this build answers with [`AgentError::Unavailable`], never
//! with a made-up answer.

use std::ops::ControlFlow;
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use candor_assist::{AssistState, Assistance, Cues, HintEngine};
use candor_htn::pill::{load_pill_domain, plan_pills, plan_with_alternatives, PillPlan};
use candor_htn::{Domain, Options};
use candor_kb::{Context, Pred, Symbol, Term};

use crate::error::AgentError;

/// A plan for the rest of the task, with the plans the other values of the
/// deciding preference would give.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanOutcome {
    /// `(planFor CASE ((preference ...)) (ACTION ...))`.
    pub plan: Term,
    /// The person's preference that decided it, such as
    /// `(prefers user (medicationBeforeActivityBy Levodopa 1))`.
    pub deciding: Option<Term>,
    /// `(alternativePlanFor CASE ((preference ...)) (ACTION ...))`, one per
    /// other value, with the preference it was made under.
    pub alternatives: Vec<(Term, Term)>,
    /// The plan's actions in order, such as `(removePill Levodopa 3 1)`.
    pub actions: Vec<Term>,
}

impl PlanOutcome {
    /// The action the person should do next, if any is left.
    pub fn first_action(&self) -> Option<&Term> {
        self.actions.first()
    }
}

/// The source label of the person's preferences.
const GIVEN_PREFERENCE: &str = "Given preference";

/// Plans the pill-sorting task from a knowledge base holding the domain,
/// the case, the person's preferences and the grid.
pub trait Planner {
    /// The plan from the current state under the person's preferences, or
    /// why there is none; its `alternatives` may be left empty.
    fn plan(&self, kb: &Context) -> Result<PlanOutcome, AgentError>;
    /// The plan with the plans under the other values of the deciding
    /// preference, which explanations need and hints do not.
    fn plan_with_alternatives(&self, kb: &Context) -> Result<PlanOutcome, AgentError>;
}

/// The HTN planner (candor-htn) with the pill-sorting domain of `sorting.shop`.
pub struct HtnPlanner {
    domain: Domain,
    options: Options,
}

/// The longest one plan may take before the session gives up on it.
const PLAN_TIME_LIMIT: Duration = Duration::from_secs(5);

impl HtnPlanner {
    /// Reads the HTN from the domain folder `knowledge_dir`.
    pub fn load(knowledge_dir: &Path) -> Result<HtnPlanner, AgentError> {
        let pill = load_pill_domain(knowledge_dir).map_err(|e| AgentError::Hook {
            hook: "planner",
            why: e.to_string(),
        })?;
        Ok(HtnPlanner {
            domain: pill.domain,
            options: Options {
                max_time: Some(PLAN_TIME_LIMIT),
                ..Options::default()
            },
        })
    }
}

fn planner_error(e: candor_htn::HtnError) -> AgentError {
    AgentError::Hook {
        hook: "planner",
        why: e.to_string(),
    }
}

/// Every visible `pred` fact of `arity` arguments.
fn facts_of(kb: &Context, pred: &str, arity: usize) -> Vec<Term> {
    let mut out = Vec::new();
    let _ = kb.for_each_fact(
        Pred {
            name: Symbol::new(pred),
            arity,
        },
        &[],
        &mut |_, fact| {
            out.push(fact.clone());
            ControlFlow::Continue(())
        },
    );
    out
}

/// The deciding preference in force: the person's `(prefers user (F ...
/// VALUE))` for a `(decidingPreference F LABEL)`, with LABEL.
fn deciding_preference(kb: &Context) -> Option<(Term, Symbol)> {
    let preferences = facts_of(kb, "prefers", 2);
    facts_of(kb, "decidingPreference", 2)
        .iter()
        .find_map(|deciding| {
            let [Term::Sym(kind), Term::Sym(label)] = deciding.args() else {
                return None;
            };
            preferences.iter().find_map(|p| {
                let inner = p.args().get(1)?;
                (inner.functor() == Some(*kind)).then(|| (p.clone(), *label))
            })
        })
}

impl Planner for HtnPlanner {
    fn plan(&self, kb: &Context) -> Result<PlanOutcome, AgentError> {
        let plan = plan_pills(&self.domain, kb, &self.options).map_err(planner_error)?;
        let case = facts_of(kb, "caseName", 1)
            .first()
            .and_then(|f| f.args().first().map(Term::to_string))
            .unwrap_or_else(|| "case".into());
        let deciding = deciding_preference(kb);
        let main = PillPlan {
            case,
            preference: deciding.as_ref().and_then(|(fact, label)| {
                Some((*label, fact.args().get(1)?.args().last()?.clone()))
            }),
            plan,
        };
        Ok(PlanOutcome {
            plan: main.to_term("planFor"),
            deciding: deciding.map(|(fact, _)| fact),
            alternatives: Vec::new(),
            actions: main.steps(),
        })
    }

    fn plan_with_alternatives(&self, kb: &Context) -> Result<PlanOutcome, AgentError> {
        let view = Arc::new(kb.clone());
        let plans =
            plan_with_alternatives(&self.domain, &view, &self.options).map_err(planner_error)?;
        let deciding = deciding_preference(kb).map(|(fact, _)| fact);
        // Each alternative was made with the deciding preference's value replaced.
        let under = |value: &Term| -> Option<Term> {
            let fact = deciding.as_ref()?;
            let inner = fact.args().get(1)?;
            let mut items = inner.items()?.to_vec();
            *items.last_mut()? = value.clone();
            Some(Term::app(
                "prefers",
                [fact.args()[0].clone(), Term::list(items)],
            ))
        };
        Ok(PlanOutcome {
            plan: plans.main.to_term("planFor"),
            alternatives: plans
                .alternatives
                .iter()
                .filter_map(|a| {
                    let preference = under(&a.preference.as_ref()?.1)?;
                    Some((a.to_term("alternativePlanFor"), preference))
                })
                .collect(),
            deciding,
            actions: plans.main.steps(),
        })
    }
}

/// The Hint Engine: from the need cues and the plan to the help to give.
pub trait Advisor {
    /// The help for the plan's first action at session time `now`, or
    /// `None` when the person needs none; with the need level it came from.
    fn advise(
        &self,
        cues: &Cues,
        state: &AssistState,
        plan: &[Term],
        now: f64,
    ) -> Result<(u8, Option<Assistance>), AgentError>;
    /// The index of the first of `steps` the safety guard accepts in the
    /// organizer `grid`, or why none is: what the first refused step would break.
    fn first_safe_step(
        &self,
        grid: &Arc<Context>,
        steps: &[Term],
    ) -> Result<Result<usize, String>, AgentError>;
}

impl Advisor for HintEngine {
    fn advise(
        &self,
        cues: &Cues,
        state: &AssistState,
        plan: &[Term],
        now: f64,
    ) -> Result<(u8, Option<Assistance>), AgentError> {
        let hook = |e: candor_assist::AssistError| AgentError::Hook {
            hook: "hint engine",
            why: e.to_string(),
        };
        let need = self.assess_need(cues).map_err(hook)?;
        let help = self.choose(&need, plan, state, now).map_err(hook)?;
        Ok((need.level, help))
    }

    fn first_safe_step(
        &self,
        grid: &Arc<Context>,
        steps: &[Term],
    ) -> Result<Result<usize, String>, AgentError> {
        let (safe, refused) =
            HintEngine::first_safe_step(self, grid, steps).map_err(|e| AgentError::Hook {
                hook: "safety guard",
                why: e.to_string(),
            })?;
        Ok(safe.ok_or_else(|| match refused.first() {
            Some((step, violations)) => format!(
                "{step} would break a prescription: {}",
                violations
                    .iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
            None => "no step is left".to_string(),
        }))
    }
}

/// What the person asked to have explained.
#[derive(Clone, Debug, PartialEq)]
pub struct ExplainRequest {
    /// The query from the dialogue, such as `(onDate Levodopa Wednesday)`.
    pub query: Term,
    /// True for "why not ...?": the contrastive answer is wanted.
    pub contrast: bool,
    /// The hint the question is about, if the robot gave one.
    pub hint: Option<Term>,
    /// The plan the hint came from, if any.
    pub plan: Option<PlanOutcome>,
}

/// An explanation as the session speaks it.
#[derive(Clone, Debug, PartialEq)]
pub struct ExplanationOut {
    /// The English text.
    pub text: String,
    /// The facts of the chosen chain.
    pub triples: Vec<Term>,
    /// Every fact the explanation stands on, with its source label.
    pub trace: Vec<(Term, String)>,
}

/// The Explanation Synthesizer.
pub trait Explainer {
    /// Explains `request` from `kb`.
    fn explain(&self, kb: &Context, request: &ExplainRequest)
        -> Result<ExplanationOut, AgentError>;
}

/// The Explanation Synthesizer (candor-explain) with the bundled commonsense
/// subset and explanation rules.
pub struct Synthesizer {
    explainer: candor_explain::Explainer,
}

/// How many ranked explanations are asked for; the best one is spoken.
const EXPLANATIONS: usize = 3;

fn explainer_error(e: impl std::fmt::Display) -> AgentError {
    AgentError::Hook {
        hook: "explainer",
        why: e.to_string(),
    }
}

impl Synthesizer {
    /// Builds the bundled commonsense index and loads the lexicon of the
    /// domain folder `knowledge_dir`.
    pub fn load(knowledge_dir: &Path) -> Result<Synthesizer, AgentError> {
        let lexicon = candor_dialogue::Lexicon::load_knowledge_dir(knowledge_dir)?;
        let mut builder = candor_commonsense::IndexBuilder::new();
        candor_commonsense::import_bundled(&mut builder).map_err(explainer_error)?;
        // The index is read through a memory map, so the file can go as soon
        // as it is open: nothing is left behind.
        let stamp = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let path = std::env::temp_dir().join(format!(
            "candor-commonsense-{}-{stamp}.idx",
            std::process::id()
        ));
        builder.write(&path).map_err(explainer_error)?;
        let opened = candor_commonsense::Index::open(&path);
        let _ = std::fs::remove_file(&path);
        let index = Arc::new(opened.map_err(explainer_error)?);
        let explainer = candor_explain::Explainer::new(index, lexicon).map_err(explainer_error)?;
        Ok(Synthesizer { explainer })
    }
}

fn plan_context(plan: Option<&PlanOutcome>) -> Result<candor_explain::PlanContext, AgentError> {
    let mut context = candor_explain::PlanContext::new();
    let Some(plan) = plan else {
        return Ok(context);
    };
    context = context
        .with_plan(plan.plan.clone())
        .map_err(explainer_error)?;
    if let Some(deciding) = &plan.deciding {
        context = context
            .with_deciding(deciding.clone())
            .map_err(explainer_error)?;
    }
    for (alternative, preference) in &plan.alternatives {
        context = context
            .with_alternative(alternative.clone(), preference.clone())
            .map_err(explainer_error)?;
    }
    Ok(context)
}

impl Explainer for Synthesizer {
    fn explain(
        &self,
        kb: &Context,
        request: &ExplainRequest,
    ) -> Result<ExplanationOut, AgentError> {
        let view = Arc::new(kb.clone());
        let plan = plan_context(request.plan.as_ref())?;
        if request.contrast {
            let answer = self
                .explainer
                .explain_why_not(&view, &request.query, &plan)
                .map_err(explainer_error)?;
            // The answer rests on the stated preferences that rule the
            // contrast out: they are its trace, each with its source.
            let trace = answer
                .ruled_out_by
                .iter()
                .map(|fact| {
                    let label = kb
                        .supports(fact)
                        .first()
                        .map(|s| s.label().to_string())
                        .unwrap_or_else(|| GIVEN_PREFERENCE.to_string());
                    (fact.clone(), label)
                })
                .collect();
            return Ok(ExplanationOut {
                text: answer.english,
                triples: answer.ruled_out_by,
                trace,
            });
        }
        // A placement, (inSlot MED DAY SLOT), is explained as the day's
        // explanation when that one concludes the same slot, and is judged
        // as a placement otherwise.
        let placement = match (
            request.query.functor().map(|f| f.as_str()),
            request.query.args(),
        ) {
            (Some("inSlot"), [med, day, _]) => {
                Some(Term::app("onDate", [med.clone(), day.clone()]))
            }
            _ => None,
        };
        let asked = placement.as_ref().unwrap_or(&request.query);
        let answers = self
            .explainer
            .explain(&view, asked, &plan, EXPLANATIONS)
            .map_err(explainer_error)?;
        let Some(answer) = answers.into_iter().next() else {
            return Err(explainer_error(format!("no answer for {}", request.query)));
        };
        let best = match &answer.outcome {
            candor_explain::Outcome::Justified(explanations) => explanations
                .iter()
                .find(|e| placement.is_none() || e.conclusion.as_ref() == Some(&request.query)),
            _ => None,
        };
        if let Some(best) = best {
            return Ok(ExplanationOut {
                text: best.english.clone(),
                triples: best.triples.clone(),
                trace: best
                    .trace
                    .lines
                    .iter()
                    .map(|(fact, label)| (fact.clone(), label.as_str().to_owned()))
                    .collect(),
            });
        }
        if placement.is_some() {
            let verdict = self
                .explainer
                .judge_placement(&view, &request.query, &plan)
                .map_err(explainer_error)?;
            return Ok(ExplanationOut {
                text: verdict.english,
                triples: verdict.facts_for,
                trace: Vec::new(),
            });
        }
        Ok(ExplanationOut {
            text: answer.english,
            triples: Vec::new(),
            trace: Vec::new(),
        })
    }
}

/// The three components a session calls.
pub struct Hooks {
    /// The domain model's planner.
    pub planner: Box<dyn Planner>,
    /// The Hint Engine.
    pub advisor: Box<dyn Advisor>,
    /// The Explanation Synthesizer.
    pub explainer: Box<dyn Explainer>,
}

/// A component that is not part of this build: every call says so.
#[derive(Clone, Debug)]
pub struct NotAvailable {
    /// Which component: `planner`, `hint engine` or `explainer`.
    pub hook: &'static str,
    /// Why it is missing.
    pub why: String,
}

impl NotAvailable {
    fn error(&self) -> AgentError {
        AgentError::Unavailable {
            hook: self.hook,
            why: self.why.clone(),
        }
    }
}

impl Planner for NotAvailable {
    fn plan(&self, _kb: &Context) -> Result<PlanOutcome, AgentError> {
        Err(self.error())
    }
    fn plan_with_alternatives(&self, _kb: &Context) -> Result<PlanOutcome, AgentError> {
        Err(self.error())
    }
}

impl Explainer for NotAvailable {
    fn explain(
        &self,
        _kb: &Context,
        _request: &ExplainRequest,
    ) -> Result<ExplanationOut, AgentError> {
        Err(self.error())
    }
}

impl Hooks {
    /// The components, loaded from the domain folder `knowledge_dir`: the
    /// HTN planner, the Hint Engine and the Explanation Synthesizer.
    pub fn available(knowledge_dir: &Path) -> Result<Hooks, AgentError> {
        let engine = HintEngine::load(knowledge_dir).map_err(|e| AgentError::Hook {
            hook: "hint engine",
            why: e.to_string(),
        })?;
        Ok(Hooks {
            planner: Box::new(HtnPlanner::load(knowledge_dir)?),
            advisor: Box::new(engine),
            explainer: Box::new(Synthesizer::load(knowledge_dir)?),
        })
    }
}
