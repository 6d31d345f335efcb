//! The planner's entry point: SHOP-style total-order forward
//! decomposition. Methods' branches are an if-then-else, separate methods
//! for one task are all tried on backtracking, every answer of a branch's
//! precondition is a reduction, operators change the state and are undone
//! on backtracking. The search itself (an explicit stack of choice points)
//! is in `search`.

use std::time::Duration;

use candor_kb::Term;

use crate::domain::{Domain, Effect, Operator, Problem, TaskTree};
use crate::limits::{defaults, Budget, StopReason};
use crate::network::{group, sequence, tops, Ancestor, Item, Seq, TaskNode};
use crate::pattern::Env;
use crate::plan::Plan;
use crate::prover::{Prover, Support};
use crate::search::{Search, Setting};
use crate::state::State;
use crate::tables::Tables;

use std::sync::Arc;

/// Which plans to look for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// The first plan found.
    First,
    /// Every plan, up to this many.
    All(usize),
    /// The plan of least cost (branch and bound).
    Cheapest,
}

/// How the search runs, and the limits that stop it (see `limits::defaults`).
#[derive(Clone, Debug)]
pub struct Options {
    /// Which plans.
    pub mode: Mode,
    /// The most search nodes to expand.
    pub max_nodes: u64,
    /// The longest to search, proofs inside preconditions included.
    pub max_time: Option<Duration>,
    /// The most proof steps (goals tried) inside preconditions, in all.
    pub max_proof_steps: u64,
    /// The most resident memory of the process, in bytes, before the search
    /// stops (looked at where the system says; Linux).
    pub max_memory: Option<u64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            mode: Mode::First,
            max_nodes: defaults::NODES,
            max_time: Some(defaults::TIME),
            max_proof_steps: defaults::PROOF_STEPS,
            max_memory: Some(defaults::MEMORY),
        }
    }
}

impl Options {
    /// The limits of the knowledge base's own queries made for a plan (the
    /// pill binding's rules the kb answers before the search): the search's
    /// time, proof steps and memory, and the kb's defaults for the rest.
    pub fn knowledge_limits(&self) -> candor_kb::Limits {
        let kb = candor_kb::Limits::default();
        candor_kb::Limits {
            time: self.max_time.unwrap_or(kb.time),
            steps: self.max_proof_steps.min(kb.steps),
            memory: self.max_memory.unwrap_or(kb.memory),
            ..kb
        }
    }

    /// These options with `spent` taken off the time limit, for the search
    /// that follows work done under the same limit.
    pub fn after(&self, spent: Duration) -> Options {
        Options {
            max_time: self.max_time.map(|t| t.saturating_sub(spent)),
            ..self.clone()
        }
    }

    /// A budget for one search under these limits, starting now.
    pub fn budget(&self) -> Budget {
        Budget::new(
            self.max_time,
            self.max_nodes,
            self.max_proof_steps,
            self.max_memory,
        )
    }
}

/// What a search found.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The plans, in the order found (cheapest mode: the cheapest only).
    pub plans: Vec<Plan>,
    /// Search nodes expanded.
    pub nodes: u64,
    /// Proof steps inside preconditions.
    pub proof_steps: u64,
    /// Why the search stopped.
    pub stop: StopReason,
}

impl Outcome {
    fn new(plans: Vec<Plan>, nodes: u64, proof_steps: u64, stop: StopReason) -> Outcome {
        Outcome {
            plans,
            nodes,
            proof_steps,
            stop,
        }
    }

    /// "no plan", "no plan within the limits: …", or nothing when there are plans.
    pub fn failure_message(&self) -> Option<String> {
        self.plans.is_empty().then(|| self.stop.to_string())
    }
}

/// Plans `problem`'s network from `state`. The search keeps its choice
/// points on an explicit stack, so its memory is the search's own, whatever
/// the depth of the decomposition.
pub fn plan(domain: &Domain, problem: &Problem, state: State, options: &Options) -> Outcome {
    plan_here(domain, problem, state, options)
}

/// Plans on the calling thread (the same as `plan`).
pub fn plan_here(domain: &Domain, problem: &Problem, state: State, options: &Options) -> Outcome {
    let env = Env::default();
    let mut next = 0;
    let Some(net) = instantiate(&problem.tasks, &env, 0, &mut next, &mut Vec::new(), &None) else {
        return Outcome::new(Vec::new(), 0, 0, StopReason::NotGround);
    };
    let budget = options.budget();
    let tables = Tables::for_domain(domain);
    let mut top = Vec::new();
    tops(&net, &mut top);
    let setting = Setting {
        domain,
        goal: problem.goal.as_ref(),
        options,
        budget: &budget,
        tables: &tables,
    };
    let search = Search::new(setting, state, next, root_ids(&net));
    let (plans, stop) = search.run(net, top);
    Outcome::new(plans, budget.nodes(), budget.steps(), stop)
}

fn root_ids(seq: &Seq) -> Vec<u32> {
    let mut out = Vec::new();
    fn walk(seq: &Seq, out: &mut Vec<u32>) {
        let mut at = seq;
        while let Some(cell) = at {
            match cell_head(cell) {
                Item::Task(t) => out.push(t.id),
                Item::Unordered(ms) => ms.iter().for_each(|m| walk(m, out)),
            }
            at = cell_tail(cell);
        }
    }
    walk(seq, &mut out);
    out
}

fn cell_head(cell: &crate::network::Cons) -> &Item {
    crate::network::head(cell)
}

fn cell_tail(cell: &crate::network::Cons) -> &Seq {
    crate::network::tail(cell)
}

/// A task tree with the frame's bindings filled in, as a network; `ids`
/// collects the new tasks' identities in order.
pub(crate) fn instantiate(
    tree: &TaskTree,
    env: &Env,
    base: u32,
    next: &mut u32,
    ids: &mut Vec<u32>,
    ancestry: &Option<Arc<Ancestor>>,
) -> Option<Seq> {
    fn items(
        tree: &TaskTree,
        env: &Env,
        base: u32,
        next: &mut u32,
        ids: &mut Vec<u32>,
        ancestry: &Option<Arc<Ancestor>>,
        out: &mut Vec<Item>,
    ) -> Option<()> {
        match tree {
            TaskTree::Task { pat, immediate, .. } => {
                let term = env.ground(pat, base)?;
                let id = *next;
                *next += 1;
                ids.push(id);
                out.push(Item::Task(Arc::new(TaskNode {
                    id,
                    term,
                    immediate: *immediate,
                    ancestry: ancestry.clone(),
                })));
            }
            TaskTree::Ordered(ts) => {
                for t in ts {
                    items(t, env, base, next, ids, ancestry, out)?;
                }
            }
            TaskTree::Unordered(ts) => {
                let mut members = Vec::new();
                for t in ts {
                    let mut inner = Vec::new();
                    items(t, env, base, next, ids, ancestry, &mut inner)?;
                    members.push(sequence(inner, None));
                }
                match group(members, None) {
                    None => {}
                    Some(cell) => {
                        let mut at = &Some(cell);
                        while let Some(c) = at {
                            out.push(crate::network::head(c).clone());
                            at = crate::network::tail(c);
                        }
                    }
                }
            }
        }
        Some(())
    }
    let mut out = Vec::new();
    items(tree, env, base, next, ids, ancestry, &mut out)?;
    Some(sequence(out, None))
}

/// Applies an operator to a ground task: checks its precondition, applies
/// its effects and protections. Returns the ground action, its cost and the
/// facts that licensed it; `None` (state unchanged) when it does not apply.
pub fn apply_operator(
    domain: &Domain,
    state: &mut State,
    op: &Operator,
    task: &Term,
) -> Option<(Term, f64, Vec<Support>)> {
    apply_operator_with(domain, state, op, task, None, None)
}

/// `apply_operator` with the search's tables, its proofs counted against `budget`.
pub(crate) fn apply_operator_with(
    domain: &Domain,
    state: &mut State,
    op: &Operator,
    task: &Term,
    tables: Option<&Tables>,
    budget: Option<&Budget>,
) -> Option<(Term, f64, Vec<Support>)> {
    let (action, cost, support, dels, adds, unprotect, protect) = {
        let mut p = match tables {
            Some(t) => Prover::with_tables(domain, state, t),
            None => Prover::new(domain, state),
        };
        if let Some(b) = budget {
            p = p.with_budget(b);
        }
        let base = p.env.alloc(op.vars.len());
        if !p.env.unify_args(&op.params, base, task.args()) {
            return None;
        }
        let answer = p.answers(&op.pre, base, 1).into_iter().next()?;
        p.env.restore(&answer.bindings);
        let mut lists = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
        collect_effects(&mut p, &op.effects, base, &mut lists)?;
        if p.stopped() {
            return None;
        }
        let cost = match p.eval(&op.cost, base) {
            Some(Term::Int(i)) => i as f64,
            Some(Term::Dec(d)) => d.get(),
            _ => 1.0,
        };
        let params: Vec<Term> = op
            .params
            .iter()
            .map(|pat| p.env.ground(pat, base))
            .collect::<Option<_>>()?;
        let action = Term::list(std::iter::once(Term::Sym(op.name)).chain(params));
        let [dels, adds, unprotect, protect] = lists;
        (action, cost, answer.support, dels, adds, unprotect, protect)
    };
    let mark = state.mark();
    for u in &unprotect {
        state.unprotect(u);
    }
    for d in &dels {
        state.remove(d);
    }
    for a in adds {
        state.add(a);
    }
    if !state.protections_hold() {
        state.undo(mark);
        return None;
    }
    for p in protect {
        state.protect(p);
    }
    Some((action, cost, support))
}

fn collect_effects(
    p: &mut Prover,
    effects: &[Effect],
    base: u32,
    lists: &mut [Vec<Term>; 4],
) -> Option<()> {
    for e in effects {
        match e {
            Effect::Del(pat) => lists[0].push(p.env.ground(pat, base)?),
            Effect::Add(pat) => lists[1].push(p.env.ground(pat, base)?),
            Effect::Unprotect(pat) => lists[2].push(p.env.ground(pat, base)?),
            Effect::Protect(pat) => lists[3].push(p.env.ground(pat, base)?),
            Effect::DelAll(pat) | Effect::AddAll(pat) => {
                let all = p.env.ground(pat, base)?;
                let index = usize::from(matches!(e, Effect::AddAll(_)));
                for atom in all.items()? {
                    match atom.items() {
                        Some([head, inner]) if *head == Term::sym(":protection") => {
                            lists[index + 2].push(inner.clone())
                        }
                        _ => lists[index].push(atom.clone()),
                    }
                }
            }
            Effect::Forall(guard, inner) => {
                for a in p.answers(guard, base, usize::MAX) {
                    let m = p.env.mark();
                    p.env.restore(&a.bindings);
                    let r = collect_effects(p, inner, base, lists);
                    p.env.undo(m);
                    r?;
                }
            }
            Effect::When(cond, inner) => {
                if let Some(a) = p.answers(cond, base, 1).into_iter().next() {
                    let m = p.env.mark();
                    p.env.restore(&a.bindings);
                    let r = collect_effects(p, inner, base, lists);
                    p.env.undo(m);
                    r?;
                }
            }
        }
    }
    Some(())
}
