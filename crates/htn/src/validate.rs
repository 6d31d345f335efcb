//! Checks that every task a network names has an operator or a method, with
//! the right number of arguments.

use crate::domain::{Domain, TaskTree};
use crate::error::{HtnError, Result};

/// Checks the tasks of a network against the domain.
pub fn validate_tasks(domain: &Domain, tree: &TaskTree) -> Result<()> {
    let mut result = Ok(());
    tree.visit_tasks(&mut |pat, span| {
        if result.is_err() {
            return;
        }
        let Some(name) = pat.functor() else {
            result = Err(HtnError::Invalid {
                at: span.clone(),
                message: "a task starts with its name".into(),
            });
            return;
        };
        let got = pat.arity();
        let expected = if let Some(op) = domain.operators.get(&name) {
            Some(op.params.len())
        } else {
            domain.task_arity.get(&name).copied()
        };
        result = match expected {
            None => Err(HtnError::UndefinedTask {
                at: span.clone(),
                task: name.to_string(),
            }),
            Some(e) if e != got => Err(HtnError::Arity {
                at: span.clone(),
                name: name.to_string(),
                expected: e,
                got,
            }),
            _ => Ok(()),
        };
    });
    result
}
