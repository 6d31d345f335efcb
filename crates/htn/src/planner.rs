//! The search: SHOP-style total-order forward decomposition. Methods'
//! branches are an if-then-else, separate methods for one task are all
//! tried on backtracking, every answer of a branch's precondition is a
//! reduction, operators change the state and are undone on backtracking.

use std::ops::ControlFlow;
use std::sync::Arc;
use std::time::{Duration, Instant};

use candor_kb::{Symbol, Term};
use rustc_hash::{FxHashMap, FxHashSet};

use crate::domain::{Cond, Domain, Effect, Operator, Problem, TaskTree};
use crate::network::{
    force_immediate, group, hash_network, replace, sequence, tops, Ancestor, Item, Seq, TaskNode,
};
use crate::pattern::{Env, VarTable};
use crate::plan::{NodeKind, Plan, Step, TreeNode};
use crate::prover::{Prover, Support};
use crate::state::State;
use crate::tables::Tables;

type Flow = ControlFlow<()>;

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

/// How the search runs.
#[derive(Clone, Debug)]
pub struct Options {
    /// Which plans.
    pub mode: Mode,
    /// The most search nodes to expand.
    pub max_nodes: u64,
    /// The longest to search.
    pub max_time: Option<Duration>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            mode: Mode::First,
            max_nodes: 50_000_000,
            max_time: Some(Duration::from_secs(60)),
        }
    }
}

/// What a search found.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The plans, in the order found (cheapest mode: the cheapest only).
    pub plans: Vec<Plan>,
    /// Search nodes expanded.
    pub nodes: u64,
    /// True when a node or time limit stopped the search.
    pub limit_hit: bool,
    /// The deepest point where the search failed, when it failed.
    pub deepest_failure: Option<String>,
}

impl Outcome {
    /// "no plan", "no plan within the limits", or nothing when there are plans.
    pub fn failure_message(&self) -> Option<String> {
        if !self.plans.is_empty() {
            return None;
        }
        let head = if self.limit_hit {
            "no plan within the limits"
        } else {
            "no plan"
        };
        Some(match &self.deepest_failure {
            Some(f) => format!("{head}; deepest failure: {f}"),
            None => head.to_string(),
        })
    }
}

/// Where the search failed, kept cheap until it is printed.
enum Failure<'a> {
    Goal,
    NotATask(Term),
    NoMethod(Term),
    Operator(Term),
    Branch {
        task: Term,
        method: &'a crate::domain::Method,
        branch: usize,
        conjunct: Option<usize>,
    },
}

impl std::fmt::Display for Failure<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Goal => write!(f, "the goal does not hold after the tasks"),
            Failure::NotATask(t) => write!(f, "{t} is not a task"),
            Failure::NoMethod(t) => write!(f, "no method or operator for task {t}"),
            Failure::Operator(t) => write!(f, "operator {t}: precondition does not hold"),
            Failure::Branch {
                task,
                method,
                branch,
                conjunct,
            } => {
                let b = &method.branches[*branch];
                let shown = match (&b.pre, conjunct) {
                    (Cond::And(cs), Some(i)) if *i < cs.len() => &cs[*i],
                    (pre, _) => pre,
                };
                let mut env = Env::default();
                let base = env.alloc(method.vars.len());
                env.unify_args(&method.params, base, task.args());
                write!(
                    f,
                    "task {task}: method {} branch {}: precondition {} does not hold",
                    method.name,
                    b.name,
                    crate::plan::show_cond(shown, &env, base, &method.vars)
                )
            }
        }
    }
}

enum Event {
    Reduce {
        task: Arc<TaskNode>,
        method: Symbol,
        branch: Symbol,
        children: Vec<u32>,
        support: Vec<Support>,
        at: usize,
    },
    Apply {
        task: Arc<TaskNode>,
    },
}

/// Plans `problem`'s network from `state`. The search recurses once per
/// decomposition step; its stack grows on the heap as deep plans need it.
pub fn plan(domain: &Domain, problem: &Problem, state: State, options: &Options) -> Outcome {
    plan_here(domain, problem, state, options)
}

/// Plans on the calling thread (the same as `plan`).
pub fn plan_here(domain: &Domain, problem: &Problem, state: State, options: &Options) -> Outcome {
    let mut search = Search {
        domain,
        goal: problem.goal.as_ref(),
        state,
        options,
        nodes: 0,
        start: Instant::now(),
        plans: Vec::new(),
        best: f64::INFINITY,
        events: Vec::new(),
        steps: Vec::new(),
        path: FxHashSet::default(),
        open_tasks: FxHashMap::default(),
        envs: Vec::new(),
        failure: None,
        limit_hit: false,
        next_id: 0,
        roots: Vec::new(),
        tables: Tables::for_domain(domain),
    };
    let env = Env::default();
    let mut next = 0;
    let net = match instantiate(&problem.tasks, &env, 0, &mut next, &mut Vec::new(), &None) {
        Some(n) => n,
        None => {
            return Outcome {
                plans: Vec::new(),
                nodes: 0,
                limit_hit: false,
                deepest_failure: Some("the problem's tasks are not ground".into()),
            }
        }
    };
    search.next_id = next;
    let mut top = Vec::new();
    tops(&net, &mut top);
    search.roots = root_ids(&net);
    let _ = search.seek(&net, &top, 0.0);
    Outcome {
        plans: search.plans,
        nodes: search.nodes,
        limit_hit: search.limit_hit,
        deepest_failure: search.failure.map(|(_, f)| f.to_string()),
    }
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
fn instantiate(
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

struct Search<'a> {
    domain: &'a Domain,
    goal: Option<&'a (Cond, VarTable)>,
    state: State,
    options: &'a Options,
    nodes: u64,
    start: Instant,
    plans: Vec<Plan>,
    best: f64,
    events: Vec<Event>,
    steps: Vec<Step>,
    path: FxHashSet<u64>,
    /// How many tasks being expanded on this path have each (task, state)
    /// hash: a cheap filter before walking a task's ancestors.
    open_tasks: FxHashMap<u64, u32>,
    /// Binding environments kept for reuse, so that each precondition does
    /// not grow a fresh one.
    envs: Vec<Env>,
    failure: Option<(usize, Failure<'a>)>,
    limit_hit: bool,
    next_id: u32,
    roots: Vec<u32>,
    tables: Tables,
}

impl<'a> Search<'a> {
    fn out_of_limits(&mut self) -> bool {
        self.nodes += 1;
        if self.nodes > self.options.max_nodes {
            return true;
        }
        if self.nodes.is_multiple_of(512) {
            if let Some(t) = self.options.max_time {
                if self.start.elapsed() > t {
                    return true;
                }
            }
        }
        false
    }

    /// Keeps a binding environment's memory for the next precondition.
    fn recycle(&mut self, mut env: Env) {
        env.clear();
        self.envs.push(env);
    }

    fn fail(&mut self, why: impl FnOnce() -> Failure<'a>) {
        let depth = self.events.len();
        if self.failure.as_ref().is_none_or(|(d, _)| depth > *d) {
            self.failure = Some((depth, why()));
        }
    }

    fn seek(&mut self, net: &Seq, top: &[Arc<TaskNode>], cost: f64) -> Flow {
        // Deep decompositions continue on a fresh stack segment rather than
        // overflow.
        stacker::maybe_grow(4 << 20, 64 << 20, || self.seek_here(net, top, cost))
    }

    fn seek_here(&mut self, net: &Seq, top: &[Arc<TaskNode>], cost: f64) -> Flow {
        if self.out_of_limits() {
            self.limit_hit = true;
            return Flow::Break(());
        }
        if net.is_none() {
            return self.found(cost);
        }
        if let Some(t) = top.iter().find(|t| t.immediate) {
            return self.expand(net, top, &Arc::clone(t), cost);
        }
        for t in top {
            self.expand(net, top, t, cost)?;
        }
        Flow::Continue(())
    }

    fn found(&mut self, cost: f64) -> Flow {
        if let Some((goal, vars)) = self.goal {
            let mut p = Prover::with_tables(self.domain, &self.state, &self.tables);
            let base = p.env.alloc(vars.len());
            if !p.holds(goal, base) {
                self.fail(|| Failure::Goal);
                return Flow::Continue(());
            }
        }
        let plan = self.snapshot(cost);
        match self.options.mode {
            Mode::First => {
                self.plans.push(plan);
                Flow::Break(())
            }
            Mode::All(n) => {
                self.plans.push(plan);
                if self.plans.len() >= n {
                    Flow::Break(())
                } else {
                    Flow::Continue(())
                }
            }
            Mode::Cheapest => {
                if cost < self.best {
                    self.best = cost;
                    self.plans = vec![plan];
                }
                Flow::Continue(())
            }
        }
    }

    fn snapshot(&self, cost: f64) -> Plan {
        let mut nodes = Vec::new();
        let mut reductions = Vec::new();
        let mut step = 0;
        for e in &self.events {
            match e {
                Event::Reduce {
                    task,
                    method,
                    branch,
                    children,
                    support,
                    at,
                } => {
                    reductions.push(task.id);
                    nodes.push(TreeNode {
                        id: task.id,
                        task: task.term.clone(),
                        kind: NodeKind::Compound {
                            method: *method,
                            branch: *branch,
                            children: children.clone(),
                            support: support.clone(),
                            at_step: *at,
                        },
                    })
                }
                Event::Apply { task } => {
                    nodes.push(TreeNode {
                        id: task.id,
                        task: task.term.clone(),
                        kind: NodeKind::Primitive { step },
                    });
                    step += 1;
                }
            }
        }
        nodes.sort_by_key(|n| n.id);
        Plan {
            steps: self.steps.clone(),
            cost,
            nodes,
            roots: self.roots.clone(),
            reductions,
        }
    }

    fn next_tops(
        top: &[Arc<TaskNode>],
        done: u32,
        net: &Seq,
        added_first: bool,
        reduction: &Seq,
    ) -> Vec<Arc<TaskNode>> {
        let mut out: Vec<Arc<TaskNode>> = top.iter().filter(|t| t.id != done).cloned().collect();
        let mut fresh = Vec::new();
        if added_first {
            tops(reduction, &mut fresh);
        }
        if fresh.is_empty() {
            tops(net, &mut fresh);
        }
        for t in fresh {
            if let Some(old) = out.iter_mut().find(|o| o.id == t.id) {
                // The same task, possibly now marked immediate.
                *old = t;
            } else {
                out.push(t);
            }
        }
        out
    }

    fn expand(
        &mut self,
        net: &Seq,
        top: &[Arc<TaskNode>],
        task: &Arc<TaskNode>,
        cost: f64,
    ) -> Flow {
        let Some(name) = task.term.functor() else {
            self.fail(|| Failure::NotATask(task.term.clone()));
            return Flow::Continue(());
        };
        let domain = self.domain;
        if let Some(op) = domain.operators.get(&name) {
            return self.apply(op, net, top, task, cost);
        }
        let Some(methods) = domain.methods.get(&name) else {
            self.fail(|| Failure::NoMethod(task.term.clone()));
            return Flow::Continue(());
        };
        // A network seen before on this path in the same state, or a task
        // that one of its ancestors is decomposing in the same state, is a
        // loop: expanding it again cannot find anything new.
        let key = hash_network(net) ^ self.state.hash().rotate_left(17);
        let task_key = {
            use std::hash::{Hash, Hasher};
            let mut h = rustc_hash::FxHasher::default();
            task.term.hash(&mut h);
            h.finish() ^ self.state.hash().rotate_left(29)
        };
        if self.path.contains(&key)
            || (self.open_tasks.contains_key(&task_key) && task.repeats_ancestor(self.state.hash()))
        {
            return Flow::Continue(());
        }
        self.path.insert(key);
        *self.open_tasks.entry(task_key).or_default() += 1;
        let ancestry = Some(Arc::new(Ancestor {
            term: task.term.clone(),
            state: self.state.hash(),
            up: task.ancestry.clone(),
        }));
        let mut result = Flow::Continue(());
        'methods: for method in methods {
            for (branch_index, branch) in method.branches.iter().enumerate() {
                let mut applied = false;
                // Answers are fetched in growing batches, so that a branch with
                // very many answers is not enumerated in full before the first
                // is tried; the state is the same each time the batch is asked for.
                let mut seen: FxHashSet<u64> = FxHashSet::default();
                let mut skip = 0usize;
                let mut batch = 4usize;
                loop {
                    let (answers, mut env, base) = {
                        let mut p = Prover::with_tables(domain, &self.state, &self.tables);
                        p.env = self.envs.pop().unwrap_or_default();
                        let base = p.env.alloc(method.vars.len());
                        if !p.env.unify_args(&method.params, base, task.term.args()) {
                            break;
                        }
                        let answers = if skip == 0 {
                            let (answers, blocked) = p.answers_or_blocker(&branch.pre, base, batch);
                            if answers.is_empty() {
                                let depth = self.events.len();
                                if self.failure.as_ref().is_none_or(|(d, _)| depth > *d) {
                                    self.failure = Some((
                                        depth,
                                        Failure::Branch {
                                            task: task.term.clone(),
                                            method,
                                            branch: branch_index,
                                            conjunct: blocked,
                                        },
                                    ));
                                }
                            }
                            answers
                        } else {
                            p.answers_after(&branch.pre, base, skip, batch)
                        };
                        (answers, std::mem::take(&mut p.env), base)
                    };
                    if answers.is_empty() {
                        self.recycle(env);
                        break;
                    }
                    let complete = answers.len() < batch;
                    skip += answers.len();
                    batch = batch.saturating_mul(4);
                    applied = true;
                    for answer in answers {
                        let m = env.mark();
                        env.restore(&answer.bindings);
                        let mut ids = Vec::new();
                        let made = instantiate(
                            &branch.tasks,
                            &env,
                            base,
                            &mut self.next_id,
                            &mut ids,
                            &ancestry,
                        );
                        env.undo(m);
                        let Some(seq) = made else { continue };
                        let mut terms = Vec::new();
                        crate::network::terms(&seq, &mut terms);
                        let h = {
                            use std::hash::{Hash, Hasher};
                            let mut h = rustc_hash::FxHasher::default();
                            terms.hash(&mut h);
                            h.finish()
                        };
                        if !seen.insert(h) {
                            continue;
                        }
                        let support = answer.support;
                        for variant in force_immediate(&seq) {
                            let Some(new_net) = replace(net, task.id, &variant) else {
                                continue;
                            };
                            let new_top = Self::next_tops(top, task.id, &new_net, true, &variant);
                            self.events.push(Event::Reduce {
                                task: Arc::clone(task),
                                method: method.name,
                                branch: branch.name,
                                children: ids.clone(),
                                support: support.clone(),
                                at: self.steps.len(),
                            });
                            let r = self.seek(&new_net, &new_top, cost);
                            self.events.pop();
                            if r.is_break() {
                                result = r;
                                break 'methods;
                            }
                        }
                    }
                    self.recycle(env);
                    if complete {
                        break;
                    }
                }
                if !applied {
                    continue;
                }
                // The first applicable branch is the method's only choice.
                break;
            }
        }
        self.path.remove(&key);
        if let Some(n) = self.open_tasks.get_mut(&task_key) {
            *n -= 1;
            if *n == 0 {
                self.open_tasks.remove(&task_key);
            }
        }
        result
    }

    fn apply(
        &mut self,
        op: &Operator,
        net: &Seq,
        top: &[Arc<TaskNode>],
        task: &Arc<TaskNode>,
        cost: f64,
    ) -> Flow {
        let mark = self.state.mark();
        let Some((action, step_cost, support)) = apply_operator_with(
            self.domain,
            &mut self.state,
            op,
            &task.term,
            Some(&self.tables),
        ) else {
            self.fail(|| Failure::Operator(task.term.clone()));
            return Flow::Continue(());
        };
        if self.options.mode == Mode::Cheapest && cost + step_cost >= self.best {
            self.state.undo(mark);
            return Flow::Continue(());
        }
        let Some(new_net) = replace(net, task.id, &None) else {
            self.state.undo(mark);
            return Flow::Continue(());
        };
        let new_top = Self::next_tops(top, task.id, &new_net, false, &None);
        self.steps.push(Step {
            action,
            cost: step_cost,
            internal: op.internal,
            support,
        });
        self.events.push(Event::Apply {
            task: Arc::clone(task),
        });
        let r = self.seek(&new_net, &new_top, cost + step_cost);
        self.events.pop();
        self.steps.pop();
        self.state.undo(mark);
        r
    }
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
    apply_operator_with(domain, state, op, task, None)
}

fn apply_operator_with(
    domain: &Domain,
    state: &mut State,
    op: &Operator,
    task: &Term,
    tables: Option<&Tables>,
) -> Option<(Term, f64, Vec<Support>)> {
    let (action, cost, support, dels, adds, unprotect, protect) = {
        let mut p = match tables {
            Some(t) => Prover::with_tables(domain, state, t),
            None => Prover::new(domain, state),
        };
        let base = p.env.alloc(op.vars.len());
        if !p.env.unify_args(&op.params, base, task.args()) {
            return None;
        }
        let answer = p.answers(&op.pre, base, 1).into_iter().next()?;
        p.env.restore(&answer.bindings);
        let mut lists = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
        collect_effects(&mut p, &op.effects, base, &mut lists)?;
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
