//! Goals and rules compiled for the prover: variables numbered within their
//! rule or query, ground parts kept as shared terms.

use std::sync::Arc;

use crate::builtin::Builtin;
use crate::rule::{Goal, Pred};
use crate::symbol::Symbol;
use crate::term::Term;

/// A term whose variables are slots of a frame.
#[derive(Clone, Debug)]
pub(crate) enum PTerm {
    /// A term with no variables.
    Ground(Term),
    /// The frame's slot of that number.
    Var(u32),
    /// A compound with at least one variable inside.
    List(Arc<[PTerm]>),
}

/// A goal over frame slots.
#[derive(Clone, Debug)]
pub(crate) enum CGoal {
    Atom(Pred, Arc<[PTerm]>),
    Builtin(Builtin, Arc<[PTerm]>),
    And(Vec<CGoal>),
    Or(Vec<CGoal>),
    Not(Box<CGoal>),
}

/// Numbers the variables of one rule or query.
#[derive(Default, Debug, Clone)]
pub(crate) struct VarTable {
    pub(crate) names: Vec<Symbol>,
}

impl VarTable {
    fn slot(&mut self, name: Symbol) -> u32 {
        match self.names.iter().position(|n| *n == name) {
            Some(i) => i as u32,
            None => {
                self.names.push(name);
                (self.names.len() - 1) as u32
            }
        }
    }

    pub(crate) fn term(&mut self, term: &Term) -> PTerm {
        if term.is_ground() {
            return PTerm::Ground(term.clone());
        }
        match term {
            Term::Var(v) => PTerm::Var(self.slot(*v)),
            Term::List(items) => PTerm::List(items.iter().map(|t| self.term(t)).collect()),
            other => PTerm::Ground(other.clone()),
        }
    }

    fn args(&mut self, term: &Term) -> Arc<[PTerm]> {
        term.args().iter().map(|t| self.term(t)).collect()
    }

    pub(crate) fn goal(&mut self, goal: &Goal) -> CGoal {
        match goal {
            Goal::Atom(t) => match Pred::of(t) {
                Some(pred) => CGoal::Atom(pred, self.args(t)),
                // Goal::from_term only builds atoms with a functor.
                None => CGoal::Or(Vec::new()),
            },
            Goal::Builtin(b, t) => CGoal::Builtin(*b, self.args(t)),
            Goal::And(goals) => CGoal::And(goals.iter().map(|g| self.goal(g)).collect()),
            Goal::Or(goals) => CGoal::Or(goals.iter().map(|g| self.goal(g)).collect()),
            Goal::Not(inner) => CGoal::Not(Box::new(self.goal(inner))),
        }
    }
}

/// A rule compiled for resolution.
#[derive(Clone, Debug)]
pub(crate) struct CompiledRule {
    pub(crate) head: Arc<[PTerm]>,
    pub(crate) body: Vec<CGoal>,
    pub(crate) slots: u32,
}

impl CompiledRule {
    pub(crate) fn new(head: &Term, body: &[Goal]) -> CompiledRule {
        let mut vars = VarTable::default();
        let head = vars.args(head);
        let body = body.iter().map(|g| vars.goal(g)).collect();
        CompiledRule {
            head,
            body,
            slots: vars.names.len() as u32,
        }
    }
}
