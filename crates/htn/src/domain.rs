//! The planning domain and problem, compiled: operators, methods with their
//! branches, axioms, conditions, effects and task networks. The SHOP and HDDL
//! readers both produce these.

use std::sync::Arc;

use candor_kb::{Builtin, Pred, Symbol, Term};
use rustc_hash::FxHashMap;

use crate::error::Span;
use crate::pattern::{Pat, VarTable};

/// A precondition, compiled.
#[derive(Clone, Debug)]
pub enum Cond {
    /// Always holds.
    True,
    /// A state atom or an axiom's head.
    Atom {
        /// Its predicate.
        pred: Pred,
        /// Its arguments.
        args: Arc<[Pat]>,
    },
    /// All, left to right.
    And(Vec<Cond>),
    /// Any, each in turn.
    Or(Vec<Cond>),
    /// Negation as failure.
    Not(Box<Cond>),
    /// Every answer of the guard satisfies the consequent.
    Forall(Box<Cond>, Box<Cond>),
    /// Only the first answer.
    First(Box<Cond>),
    /// The answers sorted by the key.
    SortBy {
        /// The key each answer is sorted on.
        key: Pat,
        /// Largest first.
        descending: bool,
        /// What to answer.
        inner: Box<Cond>,
    },
    /// Binds a variable to the value of an expression.
    Assign(u32, Expr),
    /// Holds when the expression is not `nil`.
    Test(Expr),
    /// A knowledge-base built-in such as `difference` or `isa`.
    Builtin(Builtin, Arc<[Pat]>),
    /// `(count n goal)`: n is how many distinct instances of the goal hold.
    Count(Pat, Pat, Box<Cond>),
}

/// A Lisp-style expression for `eval`, `call` and `assign`.
#[derive(Clone, Debug)]
pub enum Expr {
    /// A value.
    Pat(Pat),
    /// A function applied to arguments.
    Call(Fun, Vec<Expr>),
}

/// The functions `eval` and `call` know.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fun {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `eq`, `eql`, `equal`, `=`
    Equal,
    /// `not`, `null`
    Not,
    /// `and`
    And,
    /// `or`
    Or,
    /// `max`
    Max,
    /// `min`
    Min,
    /// `abs`
    Abs,
}

impl Fun {
    /// The function a Lisp name stands for.
    pub fn named(name: &str) -> Option<Fun> {
        Some(match name.to_ascii_lowercase().as_str() {
            "+" => Fun::Add,
            "-" => Fun::Sub,
            "*" => Fun::Mul,
            "/" => Fun::Div,
            "<" => Fun::Lt,
            "<=" => Fun::Le,
            ">" => Fun::Gt,
            ">=" => Fun::Ge,
            "eq" | "eql" | "equal" | "=" | "equalp" => Fun::Equal,
            "not" | "null" => Fun::Not,
            "and" => Fun::And,
            "or" => Fun::Or,
            "max" => Fun::Max,
            "min" => Fun::Min,
            "abs" => Fun::Abs,
            _ => return None,
        })
    }
}

/// An operator effect.
#[derive(Clone, Debug)]
pub enum Effect {
    /// Adds an atom.
    Add(Pat),
    /// Deletes an atom.
    Del(Pat),
    /// Protects an atom from deletion (SHOP `:protection` in the add list).
    Protect(Pat),
    /// Ends a protection (SHOP `:protection` in the delete list).
    Unprotect(Pat),
    /// Adds every atom of a list a variable is bound to (SHOP `?g` as an add list).
    AddAll(Pat),
    /// Deletes every atom of a list a variable is bound to.
    DelAll(Pat),
    /// The effects for every answer of the guard, evaluated in the state before the operator.
    Forall(Cond, Vec<Effect>),
    /// The effects when the condition holds before the operator.
    When(Cond, Vec<Effect>),
}

/// A primitive task's operator.
#[derive(Clone, Debug)]
pub struct Operator {
    /// Its name, such as `!drive-truck` or HDDL `drive`.
    pub name: Symbol,
    /// Its parameters.
    pub params: Vec<Pat>,
    /// Its variables.
    pub vars: VarTable,
    /// Its precondition.
    pub pre: Cond,
    /// Its effects, deletions before additions.
    pub effects: Vec<Effect>,
    /// Its cost.
    pub cost: Expr,
    /// SHOP `!!` bookkeeping operators are left out of printed plans.
    pub internal: bool,
    /// Where it is defined.
    pub span: Span,
}

/// One branch of a method: tried only when the branches before it do not apply.
#[derive(Clone, Debug)]
pub struct Branch {
    /// Its name.
    pub name: Symbol,
    /// Its precondition.
    pub pre: Cond,
    /// The subtasks it reduces the task to.
    pub tasks: TaskTree,
}

/// A method: how a compound task is reduced.
#[derive(Clone, Debug)]
pub struct Method {
    /// The task it reduces.
    pub task: Symbol,
    /// The method's own name.
    pub name: Symbol,
    /// The task's parameters.
    pub params: Vec<Pat>,
    /// Its variables.
    pub vars: VarTable,
    /// Its branches, as an if-then-else.
    pub branches: Vec<Branch>,
    /// Where it is defined.
    pub span: Span,
}

/// An axiom or knowledge-base rule: the head holds when one of its branches does.
#[derive(Clone, Debug)]
pub struct Axiom {
    /// The head's arguments.
    pub params: Vec<Pat>,
    /// Its variables.
    pub vars: VarTable,
    /// Its bodies, as an if-then-else.
    pub branches: Vec<Cond>,
    /// The provenance label of what it concludes.
    pub label: Symbol,
}

/// A task network: tasks in order or in any order.
#[derive(Clone, Debug)]
pub enum TaskTree {
    /// One task.
    Task {
        /// The task term, `(name args...)`.
        pat: Pat,
        /// SHOP `:immediate`: done before any task that is not.
        immediate: bool,
        /// Where it is written.
        span: Span,
    },
    /// In this order.
    Ordered(Vec<TaskTree>),
    /// In any order.
    Unordered(Vec<TaskTree>),
}

impl TaskTree {
    /// Calls `visit` with every task pattern and where it is written.
    pub fn visit_tasks(&self, visit: &mut impl FnMut(&Pat, &Span)) {
        match self {
            TaskTree::Task { pat, span, .. } => visit(pat, span),
            TaskTree::Ordered(ts) | TaskTree::Unordered(ts) => {
                ts.iter().for_each(|t| t.visit_tasks(visit))
            }
        }
    }

    /// True when the tasks can only be done in the order written.
    pub fn is_total(&self) -> bool {
        match self {
            TaskTree::Task { .. } => true,
            TaskTree::Ordered(ts) => ts.iter().all(TaskTree::is_total),
            TaskTree::Unordered(ts) => ts.len() <= 1 && ts.iter().all(TaskTree::is_total),
        }
    }
}

/// A planning domain.
#[derive(Clone, Debug, Default)]
pub struct Domain {
    /// Its name.
    pub name: String,
    /// Operators by name.
    pub operators: FxHashMap<Symbol, Operator>,
    /// Methods by task name, in the order written.
    pub methods: FxHashMap<Symbol, Vec<Method>>,
    /// Axioms by predicate, in the order written.
    pub axioms: FxHashMap<Pred, Vec<Axiom>>,
    /// Declared arities of tasks (HDDL `:task`, or the first method's head).
    pub task_arity: FxHashMap<Symbol, usize>,
}

/// A planning problem.
#[derive(Clone, Debug)]
pub struct Problem {
    /// Its name.
    pub name: String,
    /// The domain it is for.
    pub domain: String,
    /// The initial state.
    pub facts: Vec<Term>,
    /// The task network to accomplish.
    pub tasks: TaskTree,
    /// A state condition the final state must meet (HDDL `:goal`).
    pub goal: Option<(Cond, VarTable)>,
}

/// Which built-ins a condition compiler knows.
pub fn builtin_named(name: Symbol, arity: usize, call: &Term) -> Option<Builtin> {
    Builtin::lookup(name, arity, call).ok().flatten()
}
