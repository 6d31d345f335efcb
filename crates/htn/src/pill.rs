//! The pill-sorting domain bound to the knowledge base: the HTN of
//! `knowledge/pill-sorting/sorting.shop` planned over a kb context (domain
//! knowledge, the case and the grid), its rules taking part as axioms, and
//! alternative plans from child contexts with the deciding preference
//! replaced. This is the API the Hint Engine calls.

use std::path::Path;
use std::sync::Arc;

use candor_kb::{Context, KbError, KnowledgeDir, Limits, Pred, Source, Symbol, Term};
use rustc_hash::FxHashSet;

use crate::compile::Compiler;
use crate::domain::{Axiom, Cond, Domain, Problem, TaskTree};
use crate::error::{HtnError, Result, Span};
use crate::pattern::VarTable;
use crate::plan::Plan;
use crate::planner::{plan, Options};
use crate::sexpr::Case;
use crate::shop::read_shop;
use crate::state::State;
use crate::tables::{mentions, static_left_recursive};

/// The role, in a knowledge folder's `manifest.krf`, of the SHOP domain file.
pub const HTN_ROLE: &str = "htn";

/// The role of the files whose facts and rules planning reasons over.
pub const TASK_ROLE: &str = "task";

/// A plan for one case under one value of the deciding preference.
#[derive(Clone, Debug)]
pub struct PillPlan {
    /// The case's name, such as `state8`.
    pub case: String,
    /// The preference as the plan names it, and its value: `(beforeActivity, 1)`.
    pub preference: Option<(Symbol, Term)>,
    /// The person's preference fact the plan was made under, such as
    /// `(prefers user (medicationBeforeActivityBy Levodopa 1))`.
    pub deciding: Option<Term>,
    /// The plan with its decomposition tree.
    pub plan: Plan,
}

impl PillPlan {
    /// The steps without SHOP's `!` and `!!` bookkeeping: `(removePill Levodopa 3 1)`.
    pub fn steps(&self) -> Vec<Term> {
        self.plan
            .actions()
            .into_iter()
            .map(|a| {
                let items = a.items().unwrap_or_default();
                let name = items
                    .first()
                    .map(|n| Term::sym(n.to_string().trim_start_matches('!')))
                    .unwrap_or_else(|| Term::sym("?"));
                Term::list(std::iter::once(name).chain(items.iter().skip(1).cloned()))
            })
            .collect()
    }

    /// The plan as the paper prints it, headed by `planFor` or `alternativePlanFor`.
    pub fn to_term(&self, head: &str) -> Term {
        let prefs = match &self.preference {
            Some((label, value)) => Term::list([Term::list([
                Term::sym("preference"),
                Term::Sym(*label),
                value.clone(),
            ])]),
            None => Term::list([]),
        };
        Term::list([
            Term::sym(head),
            Term::sym(&self.case),
            prefs,
            Term::list(self.steps()),
        ])
    }
}

/// The plan for a case and the plans under the other values of the deciding preference.
#[derive(Clone, Debug)]
pub struct PillPlans {
    /// The plan under the person's own preferences.
    pub main: PillPlan,
    /// The plans with the deciding preference replaced, one per other value.
    pub alternatives: Vec<PillPlan>,
}

impl PillPlans {
    /// The lines `(planFor …)` and `(alternativePlanFor …)`.
    pub fn lines(&self) -> Vec<String> {
        std::iter::once(self.main.to_term("planFor").to_string())
            .chain(
                self.alternatives
                    .iter()
                    .map(|a| a.to_term("alternativePlanFor").to_string()),
            )
            .collect()
    }
}

/// The pill-sorting HTN and the knowledge folder's facts and rules.
pub struct PillDomain {
    /// The HTN, without the knowledge base's rules.
    pub domain: Domain,
    /// The knowledge folder's task files, loaded.
    pub knowledge: Context,
}

/// Reads the HTN of a knowledge folder: the one file of [`HTN_ROLE`].
pub fn load_task_network(dir: &KnowledgeDir) -> Result<Domain> {
    let shop = dir.file(HTN_ROLE)?;
    let text = std::fs::read_to_string(&shop).map_err(|source| HtnError::Io {
        path: shop.display().to_string(),
        source,
    })?;
    let mut file = read_shop(&text, &shop.display().to_string(), Case::Preserve)?;
    if file.domains.is_empty() {
        return Err(HtnError::Invalid {
            at: Span {
                file: shop.display().to_string(),
                line: 1,
                column: 1,
            },
            message: "no defdomain in the file".into(),
        });
    }
    Ok(file.domains.remove(0))
}

/// Reads the HTN and the task's facts and rules (the files of
/// [`TASK_ROLE`]) of a knowledge folder, through its manifest.
pub fn load_pill_domain(dir: &Path) -> Result<PillDomain> {
    let dir = KnowledgeDir::open(dir)?;
    Ok(PillDomain {
        domain: load_task_network(&dir)?,
        knowledge: dir.context(&[TASK_ROLE])?,
    })
}

/// The predicates planning in `domain` can ask about: those its operators and
/// methods name, and those of the context's rules for them, transitively.
pub fn relevant_preds(domain: &Domain, ctx: &Context) -> FxHashSet<Pred> {
    let mut asked = Vec::new();
    for op in domain.operators.values() {
        mentions(&op.pre, &mut asked);
        effect_preds(&op.effects, &mut asked);
    }
    for ms in domain.methods.values() {
        for m in ms {
            m.branches.iter().for_each(|b| mentions(&b.pre, &mut asked));
        }
    }
    for axs in domain.axioms.values() {
        for a in axs {
            a.branches.iter().for_each(|b| mentions(b, &mut asked));
        }
    }
    let rules = ctx.rules();
    let defined: FxHashSet<Pred> = rules.iter().map(|r| r.pred()).collect();
    let mut out: FxHashSet<Pred> = FxHashSet::default();
    while let Some(p) = asked.pop() {
        if out.insert(p) {
            for rule in rules.iter().filter(|r| r.pred() == p) {
                let mut c = Compiler::new(&defined);
                rule.body
                    .iter()
                    .for_each(|g| mentions(&c.goal(g), &mut asked));
            }
        }
    }
    out
}

fn effect_preds(effects: &[crate::domain::Effect], out: &mut Vec<Pred>) {
    use crate::domain::Effect;
    for e in effects {
        match e {
            Effect::Add(p) | Effect::Del(p) => {
                if let Some(name) = p.functor() {
                    out.push(Pred {
                        name,
                        arity: p.arity(),
                    });
                }
            }
            Effect::Forall(c, inner) | Effect::When(c, inner) => {
                mentions(c, out);
                effect_preds(inner, out);
            }
            _ => {}
        }
    }
}

/// The domain with the context's rules for the `relevant` predicates added as axioms.
pub fn with_rules(domain: &Domain, ctx: &Context, relevant: &FxHashSet<Pred>) -> Domain {
    let mut out = domain.clone();
    let rules = ctx.rules();
    let defined: FxHashSet<Pred> = rules.iter().map(|r| r.pred()).collect();
    for rule in rules.into_iter().filter(|r| relevant.contains(&r.pred())) {
        let mut c = Compiler::new(&defined);
        let params = rule.head.args().iter().map(|t| c.vars.pat(t)).collect();
        let body = Cond::And(rule.body.iter().map(|g| c.goal(g)).collect());
        out.axioms.entry(rule.pred()).or_default().push(Axiom {
            params,
            vars: c.vars,
            branches: vec![body],
            label: Symbol::new(candor_kb::RULE_FIRED),
        });
    }
    out
}

/// The planning state of a context: its facts of the `relevant` predicates,
/// with their source labels.
pub fn state_of(ctx: &Context, relevant: &FxHashSet<Pred>) -> State {
    State::new(facts_of(ctx, relevant))
}

fn facts_of(ctx: &Context, relevant: &FxHashSet<Pred>) -> Vec<(Term, Symbol)> {
    let given = Symbol::new("Given");
    let mut preds: Vec<Pred> = ctx
        .preds()
        .into_iter()
        .filter(|p| relevant.contains(p))
        .collect();
    preds.sort();
    let mut facts = Vec::new();
    for pred in preds {
        let _ = ctx.for_each_fact(pred, &[], &mut |r, t| {
            let label = ctx
                .fact(r)
                .and_then(|(_, supports)| supports.first().map(|s| s.label()))
                .unwrap_or(given);
            facts.push((t.clone(), label));
            std::ops::ControlFlow::Continue(())
        });
    }
    facts
}

/// What planning in a context starts from: the domain with the context's
/// rules, and the state.
pub struct PlanningInput {
    /// The domain, the context's rules for what it asks about added as axioms.
    pub domain: Domain,
    /// The context's facts of what the domain asks about.
    pub state: State,
}

/// The domain and state for planning in `ctx`. A rule-defined predicate that
/// no operator can change and whose rules ask about it again before binding
/// anything (the explanation rules' `atTime` is one) is answered once by the
/// knowledge base, whose prover tables recursion, and its answers join the
/// state as derived facts: the planner's own prover does not table recursion
/// and would re-derive them, as deep as its depth limit, at every question.
/// Those queries run under `limits`: a rule whose answers grow without end
/// (`(<- (maxPerDay ?m ?n) (maxPerDay ?m ?k) (sum ?k 1 ?n))`) stops them
/// with the kb's `LimitReached`, naming that rule.
pub fn planning_input(domain: &Domain, ctx: &Context, limits: &Limits) -> Result<PlanningInput> {
    let relevant = relevant_preds(domain, ctx);
    let mut domain = with_rules(domain, ctx, &relevant);
    let mut facts = facts_of(ctx, &relevant);
    let mut known: FxHashSet<Term> = facts.iter().map(|(t, _)| t.clone()).collect();
    for pred in static_left_recursive(&domain) {
        let Some(derived) = all_answers(ctx, pred, limits)? else {
            continue;
        };
        domain.axioms.remove(&pred);
        for fact in derived {
            if known.insert(fact.clone()) {
                facts.push((fact, Symbol::new(candor_kb::RULE_FIRED)));
            }
        }
    }
    Ok(PlanningInput {
        domain,
        state: State::new(facts),
    })
}

/// Every ground instance of `pred` the context proves within `limits`;
/// `None` when the question cannot be asked with every argument open, or
/// gives an answer that is not ground (the planner's prover asks it then);
/// a limit reached is an error.
fn all_answers(ctx: &Context, pred: Pred, limits: &Limits) -> Result<Option<Vec<Term>>> {
    let vars: Vec<Term> = (0..pred.arity)
        .map(|i| Term::var(&format!("a{i}")))
        .collect();
    let goal = Term::list(std::iter::once(Term::Sym(pred.name)).chain(vars.iter().cloned()));
    let Ok(query) = candor_kb::Query::new(&goal) else {
        return Ok(None);
    };
    let options = candor_kb::QueryOptions {
        proofs: false,
        distinct: true,
        limits: limits.clone(),
        ..candor_kb::QueryOptions::default()
    };
    let mut out = Vec::new();
    let mut ground = true;
    let solved = ctx.solve(&query, &[], &options, &mut |answer| {
        let args: Option<Vec<Term>> = (0..pred.arity)
            .map(|i| {
                answer
                    .binding(&format!("a{i}"))
                    .filter(|t| t.is_ground())
                    .cloned()
            })
            .collect();
        match args {
            Some(args) => {
                out.push(Term::list(
                    std::iter::once(Term::Sym(pred.name)).chain(args),
                ));
                std::ops::ControlFlow::Continue(())
            }
            None => {
                ground = false;
                std::ops::ControlFlow::Break(())
            }
        }
    });
    match solved {
        Ok(_) => Ok(ground.then_some(out)),
        Err(e @ KbError::LimitReached { .. }) => Err(e.into()),
        Err(_) => Ok(None),
    }
}

/// The knowledge's names for what the binding reads: `(planningPredicate
/// ROLE PREDICATE)` facts (in the pill-sorting folder, `vocabulary.krf`), so
/// that the code knows the roles and the knowledge the names.
pub const PLANNING_PREDICATE: &str = "planningPredicate";

/// The predicates the binding reads, by role.
struct BindingNames {
    /// `(P TASK)`: the task a case is planned for.
    root_task: Symbol,
    /// `(P F LABEL)`: preferences `(F … VALUE)` that decide a plan, named LABEL in it.
    deciding: Symbol,
    /// `(P F VALUE)`: a value a deciding preference may take.
    choice: Symbol,
    /// `(P PERSON PREFERENCE)`: a preference the person holds.
    preferred: Symbol,
}

impl BindingNames {
    fn of(ctx: &Context) -> Result<BindingNames> {
        let names = ctx.symbol_pairs(PLANNING_PREDICATE);
        let name = |role: &str| {
            names
                .iter()
                .find(|(r, _)| r.as_str() == role)
                .map(|(_, p)| *p)
                .ok_or_else(|| HtnError::MissingBinding {
                    role: role.to_string(),
                })
        };
        Ok(BindingNames {
            root_task: name("rootTask")?,
            deciding: name("deciding")?,
            choice: name("choice")?,
            preferred: name("preferred")?,
        })
    }
}

fn root_task(ctx: &Context, names: &BindingNames) -> Result<Term> {
    let pred = Pred {
        name: names.root_task,
        arity: 1,
    };
    let mut found = None;
    let _ = ctx.for_each_fact(pred, &[], &mut |_, t| {
        found = Some(t.args()[0].clone());
        std::ops::ControlFlow::Break(())
    });
    found.ok_or(HtnError::NoRootTask {
        predicate: names.root_task.as_str().to_string(),
    })
}

fn case_name(ctx: &Context) -> String {
    let pred = Pred {
        name: Symbol::new("caseName"),
        arity: 1,
    };
    let mut found = String::from("case");
    let _ = ctx.for_each_fact(pred, &[], &mut |_, t| {
        found = t.args()[0].to_string();
        std::ops::ControlFlow::Break(())
    });
    found
}

/// The problem for a context: its root task, from its facts.
pub fn problem_of(ctx: &Context) -> Result<Problem> {
    let task = root_task(ctx, &BindingNames::of(ctx)?)?;
    Ok(Problem {
        name: case_name(ctx),
        domain: "pill-sorting".into(),
        facts: Vec::new(),
        tasks: TaskTree::Ordered(vec![TaskTree::Task {
            pat: VarTable::default().pat(&task),
            immediate: false,
            span: Span::default(),
        }]),
        goal: None,
    })
}

/// Plans the pill domain over a context holding the domain knowledge, the
/// case and the grid. The knowledge base's queries for the planning input
/// run under `options.knowledge_limits()`, and their time counts against
/// the search's.
pub fn plan_pills(domain: &Domain, ctx: &Context, options: &Options) -> Result<Plan> {
    let started = std::time::Instant::now();
    let input = planning_input(domain, ctx, &options.knowledge_limits())?;
    let problem = problem_of(ctx)?;
    let options = options.after(started.elapsed());
    let outcome = plan(&input.domain, &problem, input.state, &options);
    outcome
        .plans
        .into_iter()
        .next()
        .ok_or(HtnError::NoPlan(outcome.stop))
}

/// The person's deciding-preference facts: `(prefers user (F … v))` for
/// every `(decidingPreference F label)`, with the label.
fn deciding_preferences(ctx: &Context, names: &BindingNames) -> Vec<(Term, Symbol, Symbol)> {
    let deciding = Pred {
        name: names.deciding,
        arity: 2,
    };
    let prefers = Pred {
        name: names.preferred,
        arity: 2,
    };
    let mut kinds = Vec::new();
    let _ = ctx.for_each_fact(deciding, &[], &mut |_, t| {
        if let (Some(f), Some(l)) = (t.args()[0].as_sym(), t.args()[1].as_sym()) {
            kinds.push((f, l));
        }
        std::ops::ControlFlow::Continue(())
    });
    let mut out = Vec::new();
    let _ = ctx.for_each_fact(prefers, &[], &mut |_, t| {
        let inner = &t.args()[1];
        if let Some((f, l)) = kinds.iter().find(|(f, _)| inner.functor() == Some(*f)) {
            out.push((t.clone(), *f, *l));
        }
        std::ops::ControlFlow::Continue(())
    });
    out.sort();
    out
}

fn values_of(ctx: &Context, names: &BindingNames, kind: Symbol) -> Vec<Term> {
    let pred = Pred {
        name: names.choice,
        arity: 2,
    };
    let mut out = Vec::new();
    let _ = ctx.for_each_fact(pred, &[(0, &Term::Sym(kind))], &mut |_, t| {
        out.push(t.args()[1].clone());
        std::ops::ControlFlow::Continue(())
    });
    out.sort();
    out
}

fn value_of(fact: &Term) -> Option<Term> {
    fact.args().get(1)?.args().last().cloned()
}

/// The plan for the case in `ctx` under the person's preferences, named
/// with the deciding preference it was made under.
pub fn plan_case(domain: &Domain, ctx: &Context, options: &Options) -> Result<PillPlan> {
    let names = BindingNames::of(ctx)?;
    let deciding = deciding_preferences(ctx, &names).into_iter().next();
    Ok(PillPlan {
        case: case_name(ctx),
        preference: deciding
            .as_ref()
            .and_then(|(fact, _, label)| Some((*label, value_of(fact)?))),
        deciding: deciding.map(|(fact, _, _)| fact),
        plan: plan_pills(domain, ctx, options)?,
    })
}

/// The plan for the case in `ctx`, and for each other value of the deciding
/// preference the plan in a child context where that preference is replaced,
/// all within the one time limit of `options`.
pub fn plan_with_alternatives(
    domain: &Domain,
    ctx: &Arc<Context>,
    options: &Options,
) -> Result<PillPlans> {
    let started = std::time::Instant::now();
    let case = case_name(ctx);
    let names = BindingNames::of(ctx)?;
    let prefs = deciding_preferences(ctx, &names);
    let main = plan_case(domain, ctx, options)?;
    let mut alternatives = Vec::new();
    if let Some((fact, kind, label)) = prefs.first() {
        let current = value_of(fact);
        for value in values_of(ctx, &names, *kind) {
            if Some(&value) == current.as_ref() {
                continue;
            }
            let mut child = Context::child(ctx);
            child.retract(fact);
            let inner = &fact.args()[1];
            let mut items = inner.items().unwrap_or_default().to_vec();
            if let Some(last) = items.last_mut() {
                *last = value.clone();
            }
            let replaced = Term::list([
                Term::Sym(names.preferred),
                fact.args()[0].clone(),
                Term::list(items),
            ]);
            child.assert(replaced.clone(), Source::labelled("Given preference"))?;
            alternatives.push(PillPlan {
                case: case.clone(),
                preference: Some((*label, value)),
                deciding: Some(replaced),
                // Every plan shares the one time limit.
                plan: plan_pills(domain, &child, &options.after(started.elapsed()))?,
            });
        }
    }
    Ok(PillPlans { main, alternatives })
}
