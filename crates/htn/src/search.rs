//! The search itself: depth-first over an explicit stack of choice points
//! (the first tasks of a network, a compound task's methods and answers,
//! an applied operator), so that its memory is the choice points it keeps
//! and nothing else, and every limit is looked at between two of them.

use std::sync::Arc;

use candor_kb::{Symbol, Term};
use rustc_hash::{FxHashMap, FxHashSet};

use crate::domain::{Cond, Domain, Method};
use crate::limits::{Budget, StopReason};
use crate::network::{force_immediate, hash_network, replace, tops, Ancestor, Seq, TaskNode};
use crate::pattern::{Env, VarTable};
use crate::plan::{NodeKind, Plan, Step, TreeNode};
use crate::planner::{apply_operator_with, instantiate, Mode, Options};
use crate::prover::{Answer, Prover, Support};
use crate::state::{State, StateMark};
use crate::tables::Tables;

/// Where the search failed, kept cheap until it is printed.
pub(crate) enum Failure<'a> {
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

pub(crate) enum Event {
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

/// A network to plan, with its first tasks and the cost so far.
struct Node {
    net: Seq,
    top: Vec<Arc<TaskNode>>,
    cost: f64,
}

/// A choice point on the search stack.
enum Frame<'a> {
    /// A network whose first tasks are each tried in turn.
    Tops { node: Node, next: usize },
    /// A compound task's methods, branches and answers, tried in turn.
    Expand(Box<Expansion<'a>>),
    /// An operator applied; its effects are undone when the search comes back.
    Applied(StateMark),
}

/// Where the expansion of one compound task has got to.
struct Expansion<'a> {
    net: Seq,
    top: Vec<Arc<TaskNode>>,
    task: Arc<TaskNode>,
    cost: f64,
    methods: &'a [Method],
    method: usize,
    branch: usize,
    /// Whether the branch being tried has had an answer: then it is the
    /// method's only choice (the branches are an if-then-else).
    applied: bool,
    /// Whether the branch's answers have been asked for yet.
    started: bool,
    /// Answers are fetched in growing batches, so that a branch with very
    /// many answers is not enumerated in full before the first is tried;
    /// the state is the same each time the batch is asked for.
    skip: usize,
    batch: usize,
    complete: bool,
    answers: std::vec::IntoIter<Answer>,
    env: Option<(Env, u32)>,
    /// Reductions already tried for this branch (by their tasks).
    seen: FxHashSet<u64>,
    variants: std::vec::IntoIter<Seq>,
    ids: Vec<u32>,
    support: Vec<Support>,
    path_key: u64,
    task_key: u64,
    ancestry: Option<Arc<Ancestor>>,
    /// Whether a reduction of this task is on the event list now.
    child_open: bool,
}

/// What a search plans with and under: fixed while it runs.
pub(crate) struct Setting<'a> {
    pub domain: &'a Domain,
    pub goal: Option<&'a (Cond, VarTable)>,
    pub options: &'a Options,
    pub budget: &'a Budget,
    pub tables: &'a Tables,
}

pub(crate) struct Search<'a> {
    domain: &'a Domain,
    goal: Option<&'a (Cond, VarTable)>,
    options: &'a Options,
    budget: &'a Budget,
    tables: &'a Tables,
    state: State,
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
    next_id: u32,
    roots: Vec<u32>,
    stack: Vec<Frame<'a>>,
}

/// What visiting a node asks of the loop.
enum Visit {
    /// Go on with the stack.
    Continue,
    /// Stop: enough plans, or a limit.
    Stop,
}

impl<'a> Search<'a> {
    /// A search from `state`; `next_id` is the first free task identity,
    /// `roots` the identities of the problem's tasks.
    pub(crate) fn new(
        setting: Setting<'a>,
        state: State,
        next_id: u32,
        roots: Vec<u32>,
    ) -> Search<'a> {
        let Setting {
            domain,
            goal,
            options,
            budget,
            tables,
        } = setting;
        Search {
            domain,
            goal,
            options,
            budget,
            tables,
            state,
            plans: Vec::new(),
            best: f64::INFINITY,
            events: Vec::new(),
            steps: Vec::new(),
            path: FxHashSet::default(),
            open_tasks: FxHashMap::default(),
            envs: Vec::new(),
            failure: None,
            next_id,
            roots,
            stack: Vec::new(),
        }
    }

    /// Searches from the network `net` (first tasks `top`) until the plans
    /// asked for are found, the space is exhausted or a limit stops it.
    pub(crate) fn run(mut self, net: Seq, top: Vec<Arc<TaskNode>>) -> (Vec<Plan>, StopReason) {
        let mut stopped = matches!(
            self.visit(Node {
                net,
                top,
                cost: 0.0
            }),
            Visit::Stop
        );
        while !stopped {
            let Some(frame) = self.stack.pop() else { break };
            stopped = match frame {
                Frame::Tops { node, next } => self.next_top(node, next),
                Frame::Expand(e) => self.next_reduction(e),
                Frame::Applied(mark) => {
                    self.events.pop();
                    self.steps.pop();
                    self.state.undo(mark);
                    false
                }
            };
        }
        let stop = if let Some(limit) = self.budget.hit() {
            StopReason::Limit {
                limit,
                growing: self.budget.growing().or_else(|| self.growing_method()),
                deepest_failure: self.deepest_failure(),
            }
        } else if stopped {
            StopReason::Enough
        } else {
            StopReason::Exhausted {
                deepest_failure: if self.plans.is_empty() {
                    self.deepest_failure()
                } else {
                    None
                },
            }
        };
        (self.plans, stop)
    }

    fn deepest_failure(&self) -> Option<String> {
        self.failure.as_ref().map(|(_, f)| f.to_string())
    }

    /// The method with the most expansions open on the stack, with the task
    /// of the deepest: what was growing when a limit stopped the search.
    fn growing_method(&self) -> Option<String> {
        let mut counts: FxHashMap<Symbol, (usize, &Term)> = FxHashMap::default();
        let mut open = 0;
        for f in &self.stack {
            if let Frame::Expand(e) = f {
                if let Some(m) = e.methods.get(e.method) {
                    open += 1;
                    let c = counts.entry(m.name).or_insert((0, &e.task.term));
                    c.0 += 1;
                    c.1 = &e.task.term;
                }
            }
        }
        let (name, (n, task)) = counts.into_iter().max_by_key(|(_, (n, _))| *n)?;
        Some(format!(
            "method `{}` ({n} of {open} open decompositions; the deepest for task {task})",
            name.as_str()
        ))
    }

    /// Arrives at a network: a plan when it is empty, else a choice point
    /// over its first tasks.
    fn visit(&mut self, node: Node) -> Visit {
        if self.budget.node() {
            return Visit::Stop;
        }
        if node.net.is_none() {
            return self.found(node.cost);
        }
        self.stack.push(Frame::Tops { node, next: 0 });
        Visit::Continue
    }

    /// Tries the next of a network's first tasks (an immediate one alone).
    fn next_top(&mut self, node: Node, next: usize) -> bool {
        let task = match node.top.iter().find(|t| t.immediate) {
            Some(t) if next == 0 => Arc::clone(t),
            Some(_) => return false,
            None => match node.top.get(next) {
                Some(t) => Arc::clone(t),
                None => return false,
            },
        };
        let net = node.net.clone();
        let top = node.top.clone();
        let cost = node.cost;
        self.stack.push(Frame::Tops {
            node,
            next: next + 1,
        });
        matches!(self.expand(net, top, task, cost), Visit::Stop)
    }

    fn fail(&mut self, why: impl FnOnce() -> Failure<'a>) {
        let depth = self.events.len();
        if self.failure.as_ref().is_none_or(|(d, _)| depth > *d) {
            self.failure = Some((depth, why()));
        }
    }

    fn found(&mut self, cost: f64) -> Visit {
        if let Some((goal, vars)) = self.goal {
            let mut p =
                Prover::with_tables(self.domain, &self.state, self.tables).with_budget(self.budget);
            let base = p.env.alloc(vars.len());
            let holds = p.holds(goal, base);
            if p.stopped() {
                return Visit::Stop;
            }
            if !holds {
                self.fail(|| Failure::Goal);
                return Visit::Continue;
            }
        }
        let plan = self.snapshot(cost);
        match self.options.mode {
            Mode::First => {
                self.plans.push(plan);
                Visit::Stop
            }
            Mode::All(n) => {
                self.plans.push(plan);
                if self.plans.len() >= n {
                    Visit::Stop
                } else {
                    Visit::Continue
                }
            }
            Mode::Cheapest => {
                if cost < self.best {
                    self.best = cost;
                    self.plans = vec![plan];
                }
                Visit::Continue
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

    /// Keeps a binding environment's memory for the next precondition.
    fn recycle(&mut self, mut env: Env) {
        env.clear();
        self.envs.push(env);
    }

    /// Decomposes or applies `task`, the first task of `net`.
    fn expand(
        &mut self,
        net: Seq,
        top: Vec<Arc<TaskNode>>,
        task: Arc<TaskNode>,
        cost: f64,
    ) -> Visit {
        let Some(name) = task.term.functor() else {
            self.fail(|| Failure::NotATask(task.term.clone()));
            return Visit::Continue;
        };
        let domain = self.domain;
        if let Some(op) = domain.operators.get(&name) {
            return self.apply(op, net, top, task, cost);
        }
        let Some(methods) = domain.methods.get(&name) else {
            self.fail(|| Failure::NoMethod(task.term.clone()));
            return Visit::Continue;
        };
        // A network seen before on this path in the same state, or a task
        // that one of its ancestors is decomposing in the same state, is a
        // loop: expanding it again cannot find anything new.
        let path_key = hash_network(&net) ^ self.state.hash().rotate_left(17);
        let task_key = {
            use std::hash::{Hash, Hasher};
            let mut h = rustc_hash::FxHasher::default();
            task.term.hash(&mut h);
            h.finish() ^ self.state.hash().rotate_left(29)
        };
        if self.path.contains(&path_key)
            || (self.open_tasks.contains_key(&task_key) && task.repeats_ancestor(self.state.hash()))
        {
            return Visit::Continue;
        }
        self.path.insert(path_key);
        *self.open_tasks.entry(task_key).or_default() += 1;
        let ancestry = Some(Arc::new(Ancestor {
            term: task.term.clone(),
            state: self.state.hash(),
            up: task.ancestry.clone(),
        }));
        let expansion = Box::new(Expansion {
            net,
            top,
            task,
            cost,
            methods,
            method: 0,
            branch: 0,
            applied: false,
            started: false,
            skip: 0,
            batch: 4,
            complete: false,
            answers: Vec::new().into_iter(),
            env: None,
            seen: FxHashSet::default(),
            variants: Vec::new().into_iter(),
            ids: Vec::new(),
            support: Vec::new(),
            path_key,
            task_key,
            ancestry,
            child_open: false,
        });
        if self.next_reduction(expansion) {
            Visit::Stop
        } else {
            Visit::Continue
        }
    }

    /// Goes on with a compound task's next reduction; true when the search
    /// must stop.
    fn next_reduction(&mut self, mut e: Box<Expansion<'a>>) -> bool {
        if e.child_open {
            self.events.pop();
            e.child_open = false;
        }
        let methods: &'a [Method] = e.methods;
        loop {
            if let Some(variant) = e.variants.next() {
                let Some(new_net) = replace(&e.net, e.task.id, &variant) else {
                    continue;
                };
                let new_top = Self::next_tops(&e.top, e.task.id, &new_net, true, &variant);
                let method = &methods[e.method];
                self.events.push(Event::Reduce {
                    task: Arc::clone(&e.task),
                    method: method.name,
                    branch: method.branches[e.branch].name,
                    children: e.ids.clone(),
                    support: e.support.clone(),
                    at: self.steps.len(),
                });
                e.child_open = true;
                let cost = e.cost;
                self.stack.push(Frame::Expand(e));
                let node = Node {
                    net: new_net,
                    top: new_top,
                    cost,
                };
                return matches!(self.visit(node), Visit::Stop);
            }
            if let Some(answer) = e.answers.next() {
                let Some((env, base)) = e.env.as_mut() else {
                    continue;
                };
                let branch = &methods[e.method].branches[e.branch];
                let m = env.mark();
                env.restore(&answer.bindings);
                let mut ids = Vec::new();
                let made = instantiate(
                    &branch.tasks,
                    env,
                    *base,
                    &mut self.next_id,
                    &mut ids,
                    &e.ancestry,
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
                if !e.seen.insert(h) {
                    continue;
                }
                e.ids = ids;
                e.support = answer.support;
                e.variants = force_immediate(&seq).into_iter();
                continue;
            }
            if let Some((env, _)) = e.env.take() {
                self.recycle(env);
            }
            if e.started && !e.complete {
                if self.fetch(&mut e) {
                    return true;
                }
                continue;
            }
            if e.started {
                // The first applicable branch is the method's only choice.
                if e.applied {
                    e.method += 1;
                    e.branch = 0;
                } else {
                    e.branch += 1;
                }
                e.started = false;
                e.applied = false;
                e.seen.clear();
                e.skip = 0;
                e.batch = 4;
                e.complete = false;
            }
            while e.method < methods.len() && e.branch >= methods[e.method].branches.len() {
                e.method += 1;
                e.branch = 0;
            }
            if e.method >= methods.len() {
                self.finish(&e);
                return false;
            }
            e.started = true;
            if self.fetch(&mut e) {
                return true;
            }
        }
    }

    /// Asks for the next batch of the current branch's answers; true when
    /// a limit stopped the proof.
    fn fetch(&mut self, e: &mut Expansion<'a>) -> bool {
        let methods: &'a [Method] = e.methods;
        let method = &methods[e.method];
        let branch = &method.branches[e.branch];
        let mut p =
            Prover::with_tables(self.domain, &self.state, self.tables).with_budget(self.budget);
        p.env = self.envs.pop().unwrap_or_default();
        let base = p.env.alloc(method.vars.len());
        if !p.env.unify_args(&method.params, base, e.task.term.args()) {
            let env = std::mem::take(&mut p.env);
            self.recycle(env);
            e.complete = true;
            return false;
        }
        let answers = if e.skip == 0 {
            let (answers, blocked) = p.answers_or_blocker(&branch.pre, base, e.batch);
            if answers.is_empty() && !p.stopped() {
                let depth = self.events.len();
                if self.failure.as_ref().is_none_or(|(d, _)| depth > *d) {
                    self.failure = Some((
                        depth,
                        Failure::Branch {
                            task: e.task.term.clone(),
                            method,
                            branch: e.branch,
                            conjunct: blocked,
                        },
                    ));
                }
            }
            answers
        } else {
            p.answers_after(&branch.pre, base, e.skip, e.batch)
        };
        let stopped = p.stopped();
        let env = std::mem::take(&mut p.env);
        if stopped {
            self.recycle(env);
            return true;
        }
        if answers.is_empty() {
            self.recycle(env);
            e.complete = true;
            return false;
        }
        e.complete = answers.len() < e.batch;
        e.skip += answers.len();
        e.batch = e.batch.saturating_mul(4);
        e.applied = true;
        e.answers = answers.into_iter();
        e.env = Some((env, base));
        false
    }

    /// A compound task's expansion is over: it is no longer on the path.
    fn finish(&mut self, e: &Expansion<'a>) {
        self.path.remove(&e.path_key);
        if let Some(n) = self.open_tasks.get_mut(&e.task_key) {
            *n -= 1;
            if *n == 0 {
                self.open_tasks.remove(&e.task_key);
            }
        }
    }

    fn apply(
        &mut self,
        op: &crate::domain::Operator,
        net: Seq,
        top: Vec<Arc<TaskNode>>,
        task: Arc<TaskNode>,
        cost: f64,
    ) -> Visit {
        let mark = self.state.mark();
        let applied = apply_operator_with(
            self.domain,
            &mut self.state,
            op,
            &task.term,
            Some(self.tables),
            Some(self.budget),
        );
        if self.budget.stopped() {
            return Visit::Stop;
        }
        let Some((action, step_cost, support)) = applied else {
            self.fail(|| Failure::Operator(task.term.clone()));
            return Visit::Continue;
        };
        if self.options.mode == Mode::Cheapest && cost + step_cost >= self.best {
            self.state.undo(mark);
            return Visit::Continue;
        }
        let Some(new_net) = replace(&net, task.id, &None) else {
            self.state.undo(mark);
            return Visit::Continue;
        };
        let new_top = Self::next_tops(&top, task.id, &new_net, false, &None);
        self.steps.push(Step {
            action,
            cost: step_cost,
            internal: op.internal,
            support,
        });
        self.events.push(Event::Apply { task });
        self.stack.push(Frame::Applied(mark));
        self.visit(Node {
            net: new_net,
            top: new_top,
            cost: cost + step_cost,
        })
    }
}
