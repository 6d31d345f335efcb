//! Backward chaining: answers one at a time, each with its bindings and
//! proof tree. Recursive predicates are tabled, so left recursion terminates.
//!
//! The prover works by continuation passing over compiled goals: each goal,
//! once solved, calls the rest of the conjunction, and undoes its bindings
//! when that returns. Variables live in frames of one environment, so rules
//! are never copied to be renamed.

use std::cell::RefCell;
use std::ops::{ControlFlow, Range};
use std::sync::Arc;

use rustc_hash::{FxHashMap, FxHashSet};
use smallvec::SmallVec;

use crate::builtin::{clock_hour, genls_closure, solve_arithmetic, Builtin, Number, Solved};
use crate::compiled::{CGoal, PTerm, VarTable};
use crate::context::Context;
use crate::error::KbError;
use crate::graph::RuleGraph;
use crate::limits::{Budget, Limit, Limits};
use crate::proof::{Proof, Step};
use crate::provenance::{FactRef, Justification};
use crate::rule::{Goal, Pred, Rule};
use crate::store::FactIndex;
use crate::symbol::Symbol;
use crate::term::Term;

type Flow = ControlFlow<()>;

/// Limits and switches for one query.
#[derive(Clone, Debug)]
pub struct QueryOptions {
    /// How many answers `query` collects before it fails with an error.
    pub max_answers: usize,
    /// Time, steps, tabled answers, memory and depth: see [`Limits`].
    pub limits: Limits,
    /// Whether answers carry proof trees.
    pub proofs: bool,
    /// Whether answers with the same bindings are given once.
    pub distinct: bool,
}

impl Default for QueryOptions {
    fn default() -> Self {
        QueryOptions {
            max_answers: 100_000,
            limits: Limits::default(),
            proofs: true,
            distinct: true,
        }
    }
}

/// A goal compiled for repeated solving.
#[derive(Clone, Debug)]
pub struct Query {
    goal: CGoal,
    vars: Vec<Symbol>,
    text: Term,
}

impl Query {
    /// Compiles a goal term: an atom, a built-in call, or `and`/`or`/`not`.
    pub fn new(goal: &Term) -> Result<Query, KbError> {
        let parsed = Goal::from_term(goal)?;
        let mut vars = VarTable::default();
        let compiled = vars.goal(&parsed);
        Ok(Query {
            goal: compiled,
            vars: vars.names,
            text: goal.clone(),
        })
    }

    /// The query's variables, in order of first appearance.
    pub fn vars(&self) -> &[Symbol] {
        &self.vars
    }

    /// The goal as written.
    pub fn goal(&self) -> &Term {
        &self.text
    }
}

/// One answer: a value for each of the query's variables, and the proofs of
/// the query's goals.
#[derive(Clone, Debug)]
pub struct Answer {
    /// Each variable of the query with its value.
    pub bindings: Vec<(Symbol, Term)>,
    /// A proof for each top-level goal proved, in order.
    pub proofs: Vec<Proof>,
}

impl Answer {
    /// The value bound to the variable `name` (without `?`).
    pub fn binding(&self, name: &str) -> Option<&Term> {
        let name = Symbol::new(name.trim_start_matches('?'));
        self.bindings
            .iter()
            .find(|(v, _)| *v == name)
            .map(|(_, t)| t)
    }
}

impl Context {
    /// Every answer to `goal`, with proofs, under the default limits.
    pub fn query(&self, goal: &Term) -> Result<Vec<Answer>, KbError> {
        self.query_with(goal, &QueryOptions::default())
    }

    /// Every answer to `goal` under `options`. More answers than
    /// `options.max_answers` is an error.
    pub fn query_with(&self, goal: &Term, options: &QueryOptions) -> Result<Vec<Answer>, KbError> {
        let query = Query::new(goal)?;
        let mut answers = Vec::new();
        let mut over = false;
        self.solve(&query, &[], options, &mut |answer| {
            if answers.len() >= options.max_answers {
                over = true;
                return ControlFlow::Break(());
            }
            answers.push(answer);
            ControlFlow::Continue(())
        })?;
        if over {
            return Err(KbError::LimitReached {
                limit: Limit::Answers(options.max_answers),
                task: format!("query {goal}"),
                growing: None,
                goal: None,
            });
        }
        Ok(answers)
    }

    /// The first answer to `goal`, if there is one, under the default limits.
    pub fn first_answer(&self, goal: &Term) -> Result<Option<Answer>, KbError> {
        self.first_answer_with(goal, &Limits::default())
    }

    /// The first answer to `goal`, if there is one, under `limits`.
    pub fn first_answer_with(
        &self,
        goal: &Term,
        limits: &Limits,
    ) -> Result<Option<Answer>, KbError> {
        self.first_answer_in(goal, &mut Budget::new(limits))
    }

    /// The first answer to `goal`, spending from a budget shared with the
    /// caller's other queries.
    pub(crate) fn first_answer_in(
        &self,
        goal: &Term,
        budget: &mut Budget,
    ) -> Result<Option<Answer>, KbError> {
        let query = Query::new(goal)?;
        let mut first = None;
        let task = format!("query {goal}");
        self.solve_in(
            &query,
            &[],
            &QueryOptions::default(),
            budget,
            &task,
            &mut |answer| {
                first = Some(answer);
                ControlFlow::Break(())
            },
        )?;
        Ok(first)
    }

    /// True when `goal` has a proof, under the default limits.
    pub fn holds(&self, goal: &Term) -> Result<bool, KbError> {
        Ok(self.first_answer(goal)?.is_some())
    }

    /// Solves a compiled query with some variables given, calling `visit`
    /// with each answer until it breaks, under `options.limits`.
    pub fn solve(
        &self,
        query: &Query,
        given: &[(Symbol, Term)],
        options: &QueryOptions,
        visit: &mut dyn FnMut(Answer) -> ControlFlow<()>,
    ) -> Result<(), KbError> {
        let task = format!("query {}", query.text);
        let mut budget = Budget::new(&options.limits);
        self.solve_in(query, given, options, &mut budget, &task, visit)
    }

    /// Solves a compiled query spending from `budget`; a limit reached is
    /// reported as stopping `task`.
    pub(crate) fn solve_in(
        &self,
        query: &Query,
        given: &[(Symbol, Term)],
        options: &QueryOptions,
        budget: &mut Budget,
        task: &str,
        visit: &mut dyn FnMut(Answer) -> ControlFlow<()>,
    ) -> Result<(), KbError> {
        let graph = self.rule_graph()?;
        let mut solver = Solver::new(self, &graph, options, budget, task, &query.vars, visit);
        for (name, value) in given {
            if let Some(slot) = query.vars.iter().position(|v| v == name) {
                solver.env.slots[slot] = Some((PTerm::Ground(value.clone()), 0));
            }
        }
        let _ = solver.goal(&query.goal, 0, &Cont::Done, 0)?;
        Ok(())
    }
}

/// Runs `f` with at least 256 KiB of stack, growing it first if needed: for
/// the recursion over nested bindings, which can be as deep as the proof.
fn grow<R>(f: impl FnOnce() -> R) -> R {
    stacker::maybe_grow(256 * 1024, 4 * 1024 * 1024, f)
}

/// Variable bindings: each slot is unbound or bound to a term in some frame.
#[derive(Default)]
struct Env {
    slots: Vec<Option<(PTerm, u32)>>,
    trail: Vec<u32>,
}

impl Env {
    fn deref(&self, term: &PTerm, base: u32) -> (PTerm, u32) {
        let mut term = term;
        let mut base = base;
        loop {
            match term {
                PTerm::Var(v) => match self.slots.get((base + v) as usize) {
                    Some(Some((t, b))) => {
                        term = t;
                        base = *b;
                    }
                    _ => return (term.clone(), base),
                },
                _ => return (term.clone(), base),
            }
        }
    }

    fn bind(&mut self, slot: u32, value: PTerm, base: u32) {
        self.slots[slot as usize] = Some((value, base));
        self.trail.push(slot);
    }

    fn undo_to(&mut self, mark: usize) {
        while self.trail.len() > mark {
            if let Some(slot) = self.trail.pop() {
                self.slots[slot as usize] = None;
            }
        }
    }

    fn unify(&mut self, a: &PTerm, ab: u32, b: &PTerm, bb: u32) -> bool {
        let (a, ab) = self.deref(a, ab);
        let (b, bb) = self.deref(b, bb);
        match (&a, &b) {
            (PTerm::Var(x), PTerm::Var(y)) if ab + x == bb + y => true,
            (PTerm::Var(x), _) => {
                self.bind(ab + x, b, bb);
                true
            }
            (_, PTerm::Var(y)) => {
                self.bind(bb + y, a, ab);
                true
            }
            (PTerm::Ground(s), PTerm::Ground(t)) => s == t,
            (PTerm::Ground(Term::List(items)), PTerm::List(parts))
            | (PTerm::List(parts), PTerm::Ground(Term::List(items))) => {
                let base = if matches!(a, PTerm::List(_)) { ab } else { bb };
                items.len() == parts.len()
                    && items
                        .iter()
                        .zip(parts.iter())
                        .all(|(item, part)| self.unify(&PTerm::Ground(item.clone()), 0, part, base))
            }
            (PTerm::List(xs), PTerm::List(ys)) => grow(|| {
                xs.len() == ys.len()
                    && xs
                        .iter()
                        .zip(ys.iter())
                        .all(|(x, y)| self.unify(x, ab, y, bb))
            }),
            _ => false,
        }
    }

    /// The term with every bound variable replaced; unbound ones print as `?_N`.
    fn resolve(&self, term: &PTerm, base: u32) -> Term {
        match self.deref(term, base) {
            (PTerm::Ground(t), _) => t,
            (PTerm::Var(v), b) => Term::Var(Symbol::new(&format!("_{}", b + v))),
            // Bindings can nest as deeply as the proof: grow the stack on demand.
            (PTerm::List(items), b) => {
                grow(|| Term::List(items.iter().map(|t| self.resolve(t, b)).collect()))
            }
        }
    }

    /// The term if it is ground once bindings are applied.
    fn ground(&self, term: &PTerm, base: u32) -> Option<Term> {
        match self.deref(term, base) {
            (PTerm::Ground(t), _) => Some(t),
            (PTerm::Var(_), _) => None,
            (PTerm::List(items), b) => grow(|| {
                items
                    .iter()
                    .map(|t| self.ground(t, b))
                    .collect::<Option<Vec<_>>>()
                    .map(|items| Term::List(items.into()))
            }),
        }
    }
}

/// A proof step recorded on the way to an answer, in postfix order.
#[derive(Clone)]
enum Item {
    Fact(FactRef),
    /// A rule whose premises are the items from `start` on.
    Rule {
        rule: Arc<Rule>,
        base: u32,
        start: usize,
    },
    Inherited {
        goal: Term,
        start: usize,
    },
    /// A built-in that held, resolved only if a proof is built.
    Builtin {
        builtin: Builtin,
        args: Arc<[PTerm]>,
        base: u32,
    },
    Absent(Term),
    Tabled(Arc<Proof>),
}

/// What to do once a goal is solved.
enum Cont<'c> {
    /// Report an answer.
    Done,
    /// Stop at the first solution (for negation).
    Stop,
    /// Solve the remaining goals of a conjunction.
    Seq {
        goals: &'c [CGoal],
        base: u32,
        next: &'c Cont<'c>,
    },
    /// A rule's body is solved: record the rule step.
    CloseRule {
        rule: &'c Arc<Rule>,
        base: u32,
        start: usize,
        next: &'c Cont<'c>,
    },
    /// A direct `isa` is solved: climb `genls` from the class found.
    IsaUp {
        /// The frame holding the instance (slot 0) and the direct class (slot 1).
        frame: u32,
        class: &'c PTerm,
        class_base: u32,
        start: usize,
        seen: &'c RefCell<FxHashSet<(Term, Term)>>,
        next: &'c Cont<'c>,
    },
    /// A rule body is satisfied in forward chaining: record the conclusion.
    Derive { rule: &'c Arc<Rule>, start: usize },
    /// Record the solved goal as an answer of a table.
    Collect {
        key: &'c Term,
        pred: Pred,
        args: &'c [PTerm],
        base: u32,
        start: usize,
    },
}

#[derive(Default)]
struct Table {
    answers: Vec<(Term, Arc<Proof>)>,
    known: FxHashSet<Term>,
    state: TableState,
    iteration: u64,
}

#[derive(Default, PartialEq, Eq, Clone, Copy)]
enum TableState {
    #[default]
    Incomplete,
    InProgress,
    Complete,
}

struct Fixpoint {
    iteration: u64,
    changed: bool,
}

struct Solver<'k, 'b, 'v> {
    kb: &'k Context,
    graph: &'k RuleGraph,
    options: &'k QueryOptions,
    /// The run's spending against its limits, shared with nested solvers.
    budget: &'b mut Budget,
    /// What a limit stops, for its message: `query GOAL` or `derive`.
    task: &'b str,
    /// How often each rule was applied (its head unified), by address, to
    /// name the rule growing fastest when a limit stops the run.
    applied: FxHashMap<usize, (Arc<Rule>, u64)>,
    /// How many table answers each rule added, by address.
    tabled_by: FxHashMap<usize, (Arc<Rule>, u64)>,
    /// How many rule applications enclose the goal being solved.
    nesting: usize,
    env: Env,
    items: Vec<Item>,
    tables: FxHashMap<Term, Table>,
    fixpoint: Option<Fixpoint>,
    query_vars: u32,
    names: &'k [Symbol],
    visit: &'v mut dyn FnMut(Answer) -> ControlFlow<()>,
    seen: FxHashSet<Vec<Term>>,
    /// Set when evaluating rule bodies for forward chaining.
    forward: Option<Forward>,
}

/// Forward-chaining mode: body atoms match stored facts only, one body goal
/// may be restricted to the newest facts, and conclusions are collected.
struct Forward {
    delta: Option<(*const CGoal, Range<FactIndex>)>,
    derived: Vec<(Term, Justification)>,
}

/// Evaluates one rule's body over the stored facts of `kb` and returns each
/// conclusion with its justification. With `delta`, body goal `i` matches
/// only this layer's facts in the range: the semi-naive step.
pub(crate) fn fire_rule(
    kb: &Context,
    graph: &RuleGraph,
    rule: &Arc<Rule>,
    delta: Option<(usize, Range<FactIndex>)>,
    budget: &mut Budget,
) -> Result<Vec<(Term, Justification)>, KbError> {
    let options = QueryOptions::default();
    let mut ignore = |_: Answer| ControlFlow::Continue(());
    let mut solver = Solver::new(kb, graph, &options, budget, "derive", &[], &mut ignore);
    solver.forward = Some(Forward {
        delta: delta.map(|(i, range)| (&rule.compiled.body[i] as *const CGoal, range)),
        derived: Vec::new(),
    });
    solver.env.slots.resize(rule.compiled.slots as usize, None);
    let k = Cont::Derive { rule, start: 0 };
    let _ = solver.seq(&rule.compiled.body, 0, &k, 0)?;
    Ok(solver.forward.map(|f| f.derived).unwrap_or_default())
}

fn call_term(name: Symbol, args: Vec<Term>) -> Term {
    Term::List(std::iter::once(Term::Sym(name)).chain(args).collect())
}

impl<'k, 'b, 'v> Solver<'k, 'b, 'v> {
    fn new(
        kb: &'k Context,
        graph: &'k RuleGraph,
        options: &'k QueryOptions,
        budget: &'b mut Budget,
        task: &'b str,
        names: &'k [Symbol],
        visit: &'v mut dyn FnMut(Answer) -> ControlFlow<()>,
    ) -> Self {
        let mut env = Env::default();
        env.slots.resize(names.len(), None);
        Solver {
            kb,
            graph,
            options,
            budget,
            task,
            applied: FxHashMap::default(),
            tabled_by: FxHashMap::default(),
            nesting: 0,
            env,
            items: Vec::new(),
            tables: FxHashMap::default(),
            fixpoint: None,
            query_vars: names.len() as u32,
            names,
            visit,
            seen: FxHashSet::default(),
            forward: None,
        }
    }

    /// Solves one goal. Continuation passing nests the Rust stack as deeply
    /// as the proof, so the stack grows on demand instead of overflowing.
    fn goal(
        &mut self,
        goal: &CGoal,
        base: u32,
        next: &Cont,
        depth: usize,
    ) -> Result<Flow, KbError> {
        stacker::maybe_grow(1024 * 1024, 8 * 1024 * 1024, || {
            self.solve_goal(goal, base, next, depth)
        })
    }

    fn solve_goal(
        &mut self,
        goal: &CGoal,
        base: u32,
        next: &Cont,
        depth: usize,
    ) -> Result<Flow, KbError> {
        if let Err(limit) = self.budget.step() {
            return Err(self.stopped(limit, Some((goal, base))));
        }
        match goal {
            CGoal::And(goals) => self.seq(goals, base, next, depth),
            CGoal::Or(goals) => {
                for g in goals {
                    if self.goal(g, base, next, depth + 1)?.is_break() {
                        return Ok(ControlFlow::Break(()));
                    }
                }
                Ok(ControlFlow::Continue(()))
            }
            CGoal::Not(inner) => {
                let mark = self.env.trail.len();
                let items = self.items.len();
                let found = self.goal(inner, base, &Cont::Stop, depth + 1)?;
                self.env.undo_to(mark);
                self.items.truncate(items);
                if found.is_break() {
                    return Ok(ControlFlow::Continue(()));
                }
                let absent = self.goal_term(inner, base);
                self.items.push(Item::Absent(absent));
                let flow = self.cont(next, depth + 1);
                self.items.truncate(items);
                flow
            }
            CGoal::Builtin(builtin, args) => self.builtin(*builtin, args, base, next, depth),
            CGoal::Atom(pred, args) => {
                // Forward chaining matches stored facts, except for predicates
                // whose rules only run backward.
                if let Some(forward) = self
                    .forward
                    .as_ref()
                    .filter(|_| !self.graph.backward.contains_key(pred))
                {
                    let window = match &forward.delta {
                        Some((restricted, range)) if std::ptr::eq(*restricted, goal) => {
                            Some(range.clone())
                        }
                        _ => None,
                    };
                    return self.facts(*pred, args, base, next, depth, window);
                }
                if self.graph.recursive.contains(pred) {
                    self.tabled(*pred, args, base, next, depth)
                } else {
                    self.atom(*pred, args, base, next, depth)
                }
            }
        }
    }

    /// The error for a limit reached while proving `goal`, naming the rule
    /// that added the most table answers, or else the one applied most.
    fn stopped(&self, limit: Limit, goal: Option<(&CGoal, u32)>) -> KbError {
        let busiest = |counts: &FxHashMap<usize, (Arc<Rule>, u64)>| {
            counts
                .values()
                .max_by_key(|(rule, n)| (*n, std::cmp::Reverse(rule.origin.clone())))
                .map(|(rule, _)| describe_rule(rule))
        };
        KbError::LimitReached {
            limit,
            task: self.task.to_string(),
            growing: busiest(&self.tabled_by).or_else(|| busiest(&self.applied)),
            goal: goal.map(|(goal, base)| self.goal_term(goal, base).to_string()),
        }
    }

    /// The goal as a term, with bindings applied.
    fn goal_term(&self, goal: &CGoal, base: u32) -> Term {
        let named = |name: &str, goals: &[CGoal]| {
            Term::List(
                std::iter::once(Term::sym(name))
                    .chain(goals.iter().map(|g| self.goal_term(g, base)))
                    .collect(),
            )
        };
        match goal {
            CGoal::Atom(pred, args) => self.instance(pred.name, args, base),
            CGoal::Builtin(builtin, args) => self.instance(builtin_name(*builtin), args, base),
            CGoal::And(goals) => named("and", goals),
            CGoal::Or(goals) => named("or", goals),
            CGoal::Not(inner) => Term::app("not", [self.goal_term(inner, base)]),
        }
    }

    fn instance(&self, name: Symbol, args: &[PTerm], base: u32) -> Term {
        call_term(
            name,
            args.iter().map(|a| self.env.resolve(a, base)).collect(),
        )
    }

    fn seq(
        &mut self,
        goals: &[CGoal],
        base: u32,
        next: &Cont,
        depth: usize,
    ) -> Result<Flow, KbError> {
        match goals.split_first() {
            None => self.cont(next, depth),
            Some((first, [])) => self.goal(first, base, next, depth + 1),
            Some((first, rest)) => {
                let k = Cont::Seq {
                    goals: rest,
                    base,
                    next,
                };
                self.goal(first, base, &k, depth + 1)
            }
        }
    }

    fn cont(&mut self, k: &Cont, depth: usize) -> Result<Flow, KbError> {
        match k {
            Cont::Done => self.emit(),
            Cont::Stop => Ok(ControlFlow::Break(())),
            Cont::Seq { goals, base, next } => self.seq(goals, *base, next, depth),
            Cont::CloseRule {
                rule,
                base,
                start,
                next,
            } => {
                self.items.push(Item::Rule {
                    rule: Arc::clone(rule),
                    base: *base,
                    start: *start,
                });
                let flow = self.cont(next, depth + 1);
                self.items.pop();
                flow
            }
            Cont::IsaUp {
                frame,
                class,
                class_base,
                start,
                seen,
                next,
            } => self.isa_up(*frame, class, *class_base, *start, seen, next, depth),
            Cont::Derive { rule, start } => {
                let head = call_term(
                    rule.pred().name,
                    rule.compiled
                        .head
                        .iter()
                        .map(|a| self.env.resolve(a, 0))
                        .collect(),
                );
                let mut premises = SmallVec::new();
                let mut absent = Vec::new();
                for item in &self.items[*start..] {
                    match item {
                        Item::Fact(fact) => premises.push(*fact),
                        Item::Absent(term) => absent.push(term.clone()),
                        _ => {}
                    }
                }
                if !head.is_ground() {
                    return Err(KbError::BadRule {
                        rule: rule.to_string(),
                        why: format!("it concludes {head}, which is not ground: every head variable must be bound by the body"),
                    });
                }
                if let Some(forward) = &mut self.forward {
                    forward.derived.push((
                        head,
                        Justification {
                            rule: Arc::clone(rule),
                            premises,
                            absent: absent.into(),
                        },
                    ));
                }
                Ok(ControlFlow::Continue(()))
            }
            Cont::Collect {
                key,
                pred,
                args,
                base,
                start,
            } => {
                // Building a tabled answer's proof copies the proofs it rests
                // on, work that grows with the answers: check the limits first.
                if let Err(limit) = self.budget.check() {
                    return Err(self.stopped(limit, None));
                }
                let answer = self.instance(pred.name, args, *base);
                let proof = self.build(*start).pop();
                let mut added = None;
                if let (Some(table), Some(proof)) = (self.tables.get_mut(*key), proof) {
                    if table.known.insert(answer.clone()) {
                        if let Step::Rule { rule, .. } = &proof.step {
                            added = Some(Arc::clone(rule));
                        }
                        table.answers.push((answer, Arc::new(proof)));
                        if let Some(fix) = &mut self.fixpoint {
                            fix.changed = true;
                        }
                        if let Err(limit) = self.budget.add_facts(1) {
                            return Err(self.stopped(limit, None));
                        }
                    }
                }
                if let Some(rule) = added {
                    count_use(&mut self.tabled_by, rule);
                }
                Ok(ControlFlow::Continue(()))
            }
        }
    }

    fn emit(&mut self) -> Result<Flow, KbError> {
        let bindings: Vec<(Symbol, Term)> = (0..self.query_vars)
            .map(|slot| {
                (
                    self.names[slot as usize],
                    self.env.resolve(&PTerm::Var(slot), 0),
                )
            })
            .collect();
        if self.options.distinct {
            let key: Vec<Term> = bindings.iter().map(|(_, t)| t.clone()).collect();
            if !self.seen.insert(key) {
                return Ok(ControlFlow::Continue(()));
            }
        }
        let proofs = if self.options.proofs {
            if let Err(limit) = self.budget.check() {
                return Err(self.stopped(limit, None));
            }
            self.build(0)
        } else {
            Vec::new()
        };
        Ok((self.visit)(Answer { bindings, proofs }))
    }

    /// Builds the proof trees recorded from item `from` on.
    fn build(&self, from: usize) -> Vec<Proof> {
        let mut stack: Vec<Proof> = Vec::new();
        let mut heights: Vec<usize> = Vec::with_capacity(self.items.len().saturating_sub(from));
        for (offset, item) in self.items[from..].iter().enumerate() {
            heights.push(stack.len());
            let premises_from = |start: usize, stack: &mut Vec<Proof>| {
                let at = start
                    .checked_sub(from)
                    .and_then(|i| heights.get(i).copied())
                    .filter(|_| start < from + offset)
                    .unwrap_or(stack.len());
                stack.split_off(at.min(stack.len()))
            };
            match item {
                Item::Fact(fact) => {
                    let (goal, supports) = match self.kb.fact(*fact) {
                        Some((term, supports)) => (term.clone(), supports.to_vec()),
                        None => continue,
                    };
                    stack.push(Proof {
                        goal,
                        step: Step::Fact {
                            fact: *fact,
                            supports,
                        },
                    });
                }
                Item::Rule { rule, base, start } => {
                    let premises = premises_from(*start, &mut stack);
                    let goal = call_term(
                        rule.pred().name,
                        rule.compiled
                            .head
                            .iter()
                            .map(|a| self.env.resolve(a, *base))
                            .collect(),
                    );
                    stack.push(Proof {
                        goal,
                        step: Step::Rule {
                            rule: Arc::clone(rule),
                            premises,
                        },
                    });
                }
                Item::Inherited { goal, start } => {
                    let premises = premises_from(*start, &mut stack);
                    stack.push(Proof {
                        goal: goal.clone(),
                        step: Step::Inherited { premises },
                    });
                }
                Item::Builtin {
                    builtin,
                    args,
                    base,
                } => stack.push(Proof {
                    goal: self.instance(builtin_name(*builtin), args, *base),
                    step: Step::Builtin,
                }),
                Item::Absent(goal) => stack.push(Proof {
                    goal: goal.clone(),
                    step: Step::Absent,
                }),
                Item::Tabled(proof) => stack.push((**proof).clone()),
            }
        }
        stack
    }

    /// The ground arguments of a goal, by position, for index look-ups.
    fn bound_args(&self, args: &[PTerm], base: u32) -> SmallVec<[(usize, Term); 4]> {
        args.iter()
            .enumerate()
            .filter_map(|(i, a)| self.env.ground(a, base).map(|t| (i, t)))
            .collect()
    }

    /// Tries every fact, then every rule, for an atom.
    fn atom(
        &mut self,
        pred: Pred,
        args: &[PTerm],
        base: u32,
        next: &Cont,
        depth: usize,
    ) -> Result<Flow, KbError> {
        if self.facts(pred, args, base, next, depth, None)?.is_break() {
            return Ok(ControlFlow::Break(()));
        }
        self.rules(pred, args, base, next, depth)
    }

    fn facts(
        &mut self,
        pred: Pred,
        args: &[PTerm],
        base: u32,
        next: &Cont,
        depth: usize,
        window: Option<Range<FactIndex>>,
    ) -> Result<Flow, KbError> {
        let bound = self.bound_args(args, base);
        let bound_refs: SmallVec<[(usize, &Term); 4]> =
            bound.iter().map(|(i, t)| (*i, t)).collect();
        let kb = self.kb;
        let mut error = None;
        let mut visit = |fact: FactRef, term: &Term| {
            let mark = self.env.trail.len();
            let unified =
                term.args().iter().zip(args.iter()).all(|(value, arg)| {
                    self.env.unify(&PTerm::Ground(value.clone()), 0, arg, base)
                });
            let mut flow = ControlFlow::Continue(());
            if unified {
                // Each match is a step, so a goal with many matches spends
                // its budget even when what follows is cheap.
                if let Err(limit) = self.budget.step() {
                    error = Some(self.stopped(limit, None));
                    self.env.undo_to(mark);
                    return ControlFlow::Break(());
                }
                self.items.push(Item::Fact(fact));
                match self.cont(next, depth + 1) {
                    Ok(f) => flow = f,
                    Err(e) => {
                        error = Some(e);
                        flow = ControlFlow::Break(());
                    }
                }
                self.items.pop();
            }
            self.env.undo_to(mark);
            flow
        };
        let flow = match window {
            Some(range) => kb.for_each_own_fact_in(pred, &bound_refs, range, &mut visit),
            None => kb.for_each_fact(pred, &bound_refs, &mut visit),
        };
        match error {
            Some(e) => Err(e),
            None => Ok(flow),
        }
    }

    fn rules(
        &mut self,
        pred: Pred,
        args: &[PTerm],
        base: u32,
        next: &Cont,
        depth: usize,
    ) -> Result<Flow, KbError> {
        let mut rules: Vec<Arc<Rule>> = Vec::new();
        let _ = self.kb.for_each_rule(pred, &mut |rule| {
            rules.push(Arc::clone(rule));
            ControlFlow::Continue(())
        });
        for rule in &rules {
            let frame = self.env.slots.len() as u32;
            self.env
                .slots
                .resize(self.env.slots.len() + rule.compiled.slots as usize, None);
            let mark = self.env.trail.len();
            let unified = rule
                .compiled
                .head
                .iter()
                .zip(args.iter())
                .all(|(h, a)| self.env.unify(h, frame, a, base));
            let flow = if unified {
                count_use(&mut self.applied, Arc::clone(rule));
                // Depth counts rules applied inside rules: what nests terms
                // and proofs. A right-recursive chain nests one rule a link.
                self.nesting += 1;
                let flow = if self.nesting > self.budget.limits.depth {
                    let mut error = self.stopped(Limit::Depth(self.budget.limits.depth), None);
                    if let KbError::LimitReached { goal, .. } = &mut error {
                        *goal = Some(self.instance(pred.name, args, base).to_string());
                    }
                    Err(error)
                } else {
                    let k = Cont::CloseRule {
                        rule,
                        base: frame,
                        start: self.items.len(),
                        next,
                    };
                    self.seq(&rule.compiled.body, frame, &k, depth + 1)
                };
                self.nesting -= 1;
                flow
            } else {
                Ok(ControlFlow::Continue(()))
            };
            self.env.undo_to(mark);
            self.env.slots.truncate(frame as usize);
            if flow?.is_break() {
                return Ok(ControlFlow::Break(()));
            }
        }
        Ok(ControlFlow::Continue(()))
    }

    /// A call to a recursive predicate: answered from its table, which is
    /// filled to a fixpoint first.
    fn tabled(
        &mut self,
        pred: Pred,
        args: &[PTerm],
        base: u32,
        next: &Cont,
        depth: usize,
    ) -> Result<Flow, KbError> {
        let key = variant_key(&self.instance(pred.name, args, base));
        self.fill_table(&key, pred, args, base, depth)?;
        let count = self.tables.get(&key).map_or(0, |t| t.answers.len());
        for i in 0..count {
            let Some((answer, proof)) = self
                .tables
                .get(&key)
                .and_then(|t| t.answers.get(i))
                .cloned()
            else {
                break;
            };
            let mark = self.env.trail.len();
            let unified =
                answer.args().iter().zip(args.iter()).all(|(value, arg)| {
                    self.env.unify(&PTerm::Ground(value.clone()), 0, arg, base)
                });
            let flow = if unified {
                if let Err(limit) = self.budget.step() {
                    self.env.undo_to(mark);
                    return Err(self.stopped(limit, None));
                }
                self.items.push(Item::Tabled(proof));
                let flow = self.cont(next, depth + 1);
                self.items.pop();
                flow
            } else {
                Ok(ControlFlow::Continue(()))
            };
            self.env.undo_to(mark);
            if flow?.is_break() {
                return Ok(ControlFlow::Break(()));
            }
        }
        Ok(ControlFlow::Continue(()))
    }

    fn fill_table(
        &mut self,
        key: &Term,
        pred: Pred,
        args: &[PTerm],
        base: u32,
        depth: usize,
    ) -> Result<(), KbError> {
        let current = self.fixpoint.as_ref().map(|f| f.iteration);
        match self.tables.get(key) {
            Some(t) if t.state == TableState::Complete || t.state == TableState::InProgress => {
                return Ok(())
            }
            Some(t) if Some(t.iteration) == current => return Ok(()),
            Some(_) => {}
            None => {
                self.tables.insert(key.clone(), Table::default());
            }
        }
        let leader = self.fixpoint.is_none();
        if leader {
            self.fixpoint = Some(Fixpoint {
                iteration: 0,
                changed: false,
            });
        }
        loop {
            if leader {
                if let Some(fix) = &mut self.fixpoint {
                    fix.iteration += 1;
                    fix.changed = false;
                }
            }
            let iteration = self.fixpoint.as_ref().map_or(0, |f| f.iteration);
            if let Some(table) = self.tables.get_mut(key) {
                table.state = TableState::InProgress;
                table.iteration = iteration;
            }
            let collect = Cont::Collect {
                key,
                pred,
                args,
                base,
                start: self.items.len(),
            };
            let pass = self
                .facts(pred, args, base, &collect, depth + 1, None)
                .and_then(|_| self.rules(pred, args, base, &collect, depth + 1));
            if let Some(table) = self.tables.get_mut(key) {
                table.state = TableState::Incomplete;
            }
            if let Err(e) = pass {
                if leader {
                    self.fixpoint = None;
                }
                return Err(e);
            }
            if !leader || !self.fixpoint.as_ref().is_some_and(|f| f.changed) {
                break;
            }
        }
        if leader {
            self.fixpoint = None;
            for table in self.tables.values_mut() {
                table.state = TableState::Complete;
            }
        }
        Ok(())
    }

    /// Succeeds when two terms unify, undoing the bindings afterwards.
    #[allow(clippy::too_many_arguments)]
    fn succeed_if_unified(
        &mut self,
        a: &PTerm,
        a_base: u32,
        b: &PTerm,
        b_base: u32,
        builtin: Builtin,
        args: &Arc<[PTerm]>,
        base: u32,
        next: &Cont,
        depth: usize,
    ) -> Result<Flow, KbError> {
        let mark = self.env.trail.len();
        let flow = if self.env.unify(a, a_base, b, b_base) {
            self.succeed(builtin, args, base, next, depth)
        } else {
            Ok(ControlFlow::Continue(()))
        };
        self.env.undo_to(mark);
        flow
    }

    fn succeed(
        &mut self,
        builtin: Builtin,
        args: &Arc<[PTerm]>,
        base: u32,
        next: &Cont,
        depth: usize,
    ) -> Result<Flow, KbError> {
        self.items.push(Item::Builtin {
            builtin,
            args: Arc::clone(args),
            base,
        });
        let flow = self.cont(next, depth + 1);
        self.items.pop();
        flow
    }

    fn builtin(
        &mut self,
        builtin: Builtin,
        args: &Arc<[PTerm]>,
        base: u32,
        next: &Cont,
        depth: usize,
    ) -> Result<Flow, KbError> {
        let name = builtin_name(builtin);
        let fail = Ok(ControlFlow::Continue(()));
        match builtin {
            Builtin::Equal => self.succeed_if_unified(
                &args[0], base, &args[1], base, builtin, args, base, next, depth,
            ),
            Builtin::Different => {
                let mut values = Vec::with_capacity(args.len());
                for arg in args.iter() {
                    match self.env.ground(arg, base) {
                        Some(v) => values.push(v),
                        None => {
                            return Err(KbError::Unbound {
                                call: self.instance(name, args, base).to_string(),
                                why: "different compares bound values; bind its arguments first"
                                    .into(),
                            })
                        }
                    }
                }
                let distinct = values
                    .iter()
                    .enumerate()
                    .all(|(i, v)| !values[i + 1..].contains(v));
                if distinct {
                    self.succeed(builtin, args, base, next, depth)
                } else {
                    fail
                }
            }
            Builtin::Compare(how) => {
                let a = self.number_arg(&args[0], base, name, args)?;
                let b = self.number_arg(&args[1], base, name, args)?;
                match (a, b) {
                    (Some(a), Some(b)) if a.compare(b, how) => {
                        self.succeed(builtin, args, base, next, depth)
                    }
                    (Some(_), Some(_)) => fail,
                    _ => Err(KbError::Unbound {
                        call: self.instance(name, args, base).to_string(),
                        why: format!("`{name}` compares two bound numbers"),
                    }),
                }
            }
            Builtin::Arithmetic(op) => {
                let mut values = [None, None, None];
                for (i, arg) in args.iter().enumerate().take(3) {
                    values[i] = self.number_arg(arg, base, name, args)?;
                }
                match solve_arithmetic(op, values) {
                    None => {
                        let unbound: Vec<String> = args
                            .iter()
                            .filter(|a| self.env.ground(a, base).is_none())
                            .map(|a| self.env.resolve(a, base).to_string())
                            .collect();
                        Err(KbError::Unbound {
                            call: self.instance(name, args, base).to_string(),
                            why: format!(
                                "`{name}` needs two of its three arguments bound, but {} unbound",
                                if unbound.len() == 1 {
                                    format!("{} is", unbound[0])
                                } else {
                                    format!("{} are", unbound.join(" and "))
                                }
                            ),
                        })
                    }
                    Some(Solved::Check(true)) => self.succeed(builtin, args, base, next, depth),
                    Some(Solved::Check(false)) | Some(Solved::Fails) => fail,
                    Some(Solved::Bind(i, value)) => {
                        let Some(value) = value.to_term() else {
                            return fail;
                        };
                        self.succeed_if_unified(
                            &args[i],
                            base,
                            &PTerm::Ground(value),
                            0,
                            builtin,
                            args,
                            base,
                            next,
                            depth,
                        )
                    }
                }
            }
            Builtin::Member => {
                let Some(list) = self.env.ground(&args[1], base) else {
                    return Err(KbError::Unbound {
                        call: self.instance(name, args, base).to_string(),
                        why: "member needs its list bound".into(),
                    });
                };
                let Some(items) = list.items() else {
                    return Err(KbError::BadArgument {
                        call: self.instance(name, args, base).to_string(),
                        why: format!("member's second argument must be a list, not {list}"),
                    });
                };
                for item in items.iter().cloned() {
                    let item = PTerm::Ground(item);
                    let flow = self.succeed_if_unified(
                        &args[0], base, &item, 0, builtin, args, base, next, depth,
                    );
                    if flow?.is_break() {
                        return Ok(ControlFlow::Break(()));
                    }
                }
                fail
            }
            Builtin::ClockHour => {
                // A string must be a clock time: anything else there is a typo
                // worth reporting. A symbol such as `afternoon` is simply not a
                // clock time, so the call fails and other rules may apply.
                let hour = match self.env.ground(&args[0], base) {
                    Some(Term::Str(text)) => match clock_hour(&text) {
                        Some(hour) => hour,
                        None => {
                            return Err(KbError::BadArgument {
                                call: self.instance(name, args, base).to_string(),
                                why: format!("\"{text}\" is not a clock time such as \"1pm\", \"8:30pm\" or \"13:00\""),
                            })
                        }
                    },
                    Some(Term::Sym(s)) => match clock_hour(s.as_str()) {
                        Some(hour) => hour,
                        None => return fail,
                    },
                    Some(_) => return fail,
                    None => {
                        return Err(KbError::Unbound {
                            call: self.instance(name, args, base).to_string(),
                            why: "clockHour needs its clock time bound".into(),
                        })
                    }
                };
                self.succeed_if_unified(
                    &args[1],
                    base,
                    &PTerm::Ground(hour),
                    0,
                    builtin,
                    args,
                    base,
                    next,
                    depth,
                )
            }
            Builtin::Isa => self.isa(args, base, next, depth),
            Builtin::Count => {
                // The counted goal's own variables are local to it; those bound
                // outside are fixed by resolving the goal first.
                let inner = self.env.resolve(&args[1], base);
                let query = Query::new(&inner)?;
                let options = QueryOptions {
                    proofs: false,
                    distinct: true,
                    ..self.options.clone()
                };
                let mut solutions: i64 = 0;
                self.kb
                    .solve_in(&query, &[], &options, self.budget, self.task, &mut |_| {
                        solutions += 1;
                        ControlFlow::Continue(())
                    })?;
                let solutions = PTerm::Ground(Term::Int(solutions));
                self.succeed_if_unified(
                    &args[0], base, &solutions, 0, builtin, args, base, next, depth,
                )
            }
        }
    }

    fn number_arg(
        &self,
        arg: &PTerm,
        base: u32,
        name: Symbol,
        args: &[PTerm],
    ) -> Result<Option<Number>, KbError> {
        match self.env.ground(arg, base) {
            None => Ok(None),
            Some(value) => match Number::of(&value) {
                Some(n) => Ok(Some(n)),
                None => Err(KbError::BadArgument {
                    call: self.instance(name, args, base).to_string(),
                    why: format!("`{name}` works on numbers, and {value} is not one"),
                }),
            },
        }
    }

    /// `(isa x c)`: a direct isa fact or rule for some class, then `genls`
    /// upward from that class to `c`.
    fn isa(
        &mut self,
        args: &[PTerm],
        base: u32,
        next: &Cont,
        depth: usize,
    ) -> Result<Flow, KbError> {
        let isa = Pred {
            name: crate::symbol::isa(),
            arity: 2,
        };
        let frame = self.env.slots.len() as u32;
        self.env.slots.resize(self.env.slots.len() + 2, None);
        let mark = self.env.trail.len();
        let local = [PTerm::Var(0), PTerm::Var(1)];
        let flow = if self.env.unify(&local[0], frame, &args[0], base) {
            // A bound class that has a direct isa fact needs no climbing;
            // otherwise look for any direct class and climb from it.
            let seen = RefCell::new(FxHashSet::default());
            let k = Cont::IsaUp {
                frame,
                class: &args[1],
                class_base: base,
                start: self.items.len(),
                seen: &seen,
                next,
            };
            self.atom(isa, &local, frame, &k, depth + 1)
        } else {
            Ok(ControlFlow::Continue(()))
        };
        self.env.undo_to(mark);
        self.env.slots.truncate(frame as usize);
        flow
    }

    #[allow(clippy::too_many_arguments)]
    fn isa_up(
        &mut self,
        frame: u32,
        class: &PTerm,
        class_base: u32,
        start: usize,
        seen: &RefCell<FxHashSet<(Term, Term)>>,
        next: &Cont,
        depth: usize,
    ) -> Result<Flow, KbError> {
        let instance = self.env.resolve(&PTerm::Var(0), frame);
        let Some(direct) = self.env.ground(&PTerm::Var(1), frame) else {
            return Ok(ControlFlow::Continue(()));
        };
        let genls = Pred {
            name: crate::symbol::genls(),
            arity: 2,
        };
        // Breadth-first up the genls hierarchy, remembering how each class was reached.
        let kb = self.kb;
        let reached = genls_closure(direct, |from, add| {
            let _ = kb.for_each_fact(genls, &[(0, from)], &mut |fact, term| {
                add(term.args()[1].clone(), fact);
                ControlFlow::Continue(())
            });
        });
        for (index, (ancestor, _)) in reached.iter().enumerate() {
            if !seen
                .borrow_mut()
                .insert((instance.clone(), ancestor.clone()))
            {
                continue;
            }
            let mark = self.env.trail.len();
            let items = self.items.len();
            let flow = if self
                .env
                .unify(class, class_base, &PTerm::Ground(ancestor.clone()), 0)
            {
                if index > 0 {
                    let mut chain = Vec::new();
                    let mut at = index;
                    while let Some((prev, fact)) = reached[at].1 {
                        chain.push(fact);
                        at = prev;
                    }
                    for fact in chain.into_iter().rev() {
                        self.items.push(Item::Fact(fact));
                    }
                    self.items.push(Item::Inherited {
                        goal: Term::app("isa", [instance.clone(), ancestor.clone()]),
                        start,
                    });
                }
                self.cont(next, depth + 1)
            } else {
                Ok(ControlFlow::Continue(()))
            };
            self.items.truncate(items);
            self.env.undo_to(mark);
            if flow?.is_break() {
                return Ok(ControlFlow::Break(()));
            }
        }
        Ok(ControlFlow::Continue(()))
    }
}

/// Counts one more use of `rule` in `counts`.
fn count_use(counts: &mut FxHashMap<usize, (Arc<Rule>, u64)>, rule: Arc<Rule>) {
    counts
        .entry(Arc::as_ptr(&rule) as usize)
        .or_insert_with(|| (rule, 0))
        .1 += 1;
}

/// A rule as a limit's message names it: `pred at file:line:col`.
pub(crate) fn describe_rule(rule: &Rule) -> String {
    match &rule.origin {
        Some(origin) => format!("{} at {origin}", rule.pred().name),
        None => format!("{} ({})", rule.pred().name, rule.head),
    }
}

fn builtin_name(builtin: Builtin) -> Symbol {
    use crate::builtin::{Comparison, Operation};
    Symbol::new(match builtin {
        Builtin::Equal => "=",
        Builtin::Different => "different",
        Builtin::Compare(Comparison::Less) => "<",
        Builtin::Compare(Comparison::LessOrEqual) => "<=",
        Builtin::Compare(Comparison::Greater) => ">",
        Builtin::Compare(Comparison::GreaterOrEqual) => ">=",
        Builtin::Arithmetic(Operation::Difference) => "difference",
        Builtin::Arithmetic(Operation::Sum) => "sum",
        Builtin::Arithmetic(Operation::Product) => "product",
        Builtin::Arithmetic(Operation::Quotient) => "quotient",
        Builtin::Member => "member",
        Builtin::Isa => "isa",
        Builtin::ClockHour => "clockHour",
        Builtin::Count => "count",
    })
}

/// The call with its variables renamed by order of appearance, so that calls
/// differing only in variable names share a table.
fn variant_key(call: &Term) -> Term {
    fn rename(term: &Term, names: &mut Vec<Symbol>) -> Term {
        match term {
            Term::Var(v) => {
                let i = names.iter().position(|n| n == v).unwrap_or_else(|| {
                    names.push(*v);
                    names.len() - 1
                });
                Term::Var(Symbol::new(&format!("_{i}")))
            }
            Term::List(items) if !term.is_ground() => {
                Term::List(items.iter().map(|t| rename(t, names)).collect())
            }
            other => other.clone(),
        }
    }
    rename(call, &mut Vec::new())
}
