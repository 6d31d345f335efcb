//! The plan checker: re-applies a plan's steps to its problem, and checks
//! that its decomposition tree is one the domain's methods license, in the
//! order the methods demand.

use candor_kb::{Symbol, Term};
use rustc_hash::FxHashMap;

use crate::domain::{Cond, Domain, Problem, TaskTree};
use crate::error::{HtnError, Result};
use crate::pattern::Env;
use crate::plan::{NodeKind, Plan, TreeNode};
use crate::planner::apply_operator;
use crate::prover::Prover;
use crate::state::State;

fn bad(why: String) -> HtnError {
    HtnError::PlanRejected(why)
}

fn flat_terms(tree: &TaskTree, env: &Env, base: u32, out: &mut Vec<Term>) -> Option<()> {
    match tree {
        TaskTree::Task { pat, .. } => out.push(env.ground(pat, base)?),
        TaskTree::Ordered(ts) | TaskTree::Unordered(ts) => {
            for t in ts {
                flat_terms(t, env, base, out)?;
            }
        }
    }
    Some(())
}

/// Checks `plan` against `problem`, starting from the problem's own facts.
pub fn check_plan(domain: &Domain, problem: &Problem, plan: &Plan) -> Result<()> {
    let state = State::new(
        problem
            .facts
            .iter()
            .map(|f| (f.clone(), Symbol::new("Given"))),
    );
    check_plan_from(domain, problem, plan, state)
}

/// Checks `plan` against `problem` from the given initial state.
pub fn check_plan_from(
    domain: &Domain,
    problem: &Problem,
    plan: &Plan,
    mut state: State,
) -> Result<()> {
    // The roots are the problem's tasks.
    let mut want = Vec::new();
    flat_terms(&problem.tasks, &Env::default(), 0, &mut want)
        .ok_or_else(|| bad("the problem's tasks are not ground".into()))?;
    let node = |id: u32| plan.node(id).ok_or_else(|| bad(format!("no node {id}")));
    let roots: Vec<Term> = plan
        .roots
        .iter()
        .map(|&r| node(r).map(|n| n.task.clone()))
        .collect::<Result<_>>()?;
    if roots != want {
        return Err(bad("the root tasks are not the problem's tasks".into()));
    }
    // Every step is done by exactly one primitive node reachable from the roots.
    let mut used = vec![false; plan.steps.len()];
    let mut stack: Vec<u32> = plan.roots.clone();
    let mut seen = 0usize;
    while let Some(id) = stack.pop() {
        seen += 1;
        if seen > plan.nodes.len() {
            return Err(bad("the decomposition is not a tree".into()));
        }
        match &node(id)?.kind {
            NodeKind::Primitive { step } => match used.get_mut(*step) {
                Some(u) if !*u => *u = true,
                _ => return Err(bad(format!("step {step} is done twice or does not exist"))),
            },
            NodeKind::Compound { children, .. } => stack.extend(children.iter().copied()),
        }
    }
    if let Some(i) = used.iter().position(|u| !u) {
        return Err(bad(format!(
            "step {i} ({}) is in no task's decomposition",
            plan.steps[i].action
        )));
    }
    // Replay: reductions are checked in the state they were made in.
    let compounds: Vec<&TreeNode> = plan
        .reductions
        .iter()
        .map(|&id| node(id))
        .collect::<Result<_>>()?;
    if compounds.len()
        != plan
            .nodes
            .iter()
            .filter(|n| matches!(n.kind, NodeKind::Compound { .. }))
            .count()
    {
        return Err(bad(
            "the reduction order does not list every compound task".into()
        ));
    }
    let leaves = plan.leaves();
    let mut next = 0;
    for i in 0..=plan.steps.len() {
        while next < compounds.len() {
            let NodeKind::Compound { at_step, .. } = compounds[next].kind else {
                break;
            };
            if at_step != i {
                break;
            }
            check_reduction(domain, &state, plan, compounds[next])?;
            next += 1;
        }
        let Some(step) = plan.steps.get(i) else {
            break;
        };
        let leaf = leaves
            .get(i)
            .copied()
            .flatten()
            .and_then(|id| plan.node(id))
            .ok_or_else(|| bad(format!("step {i} has no task")))?;
        let name = leaf.task.functor().unwrap_or(Symbol::new("?"));
        let op = domain
            .operators
            .get(&name)
            .ok_or_else(|| bad(format!("step {i}: no operator {name}")))?;
        match apply_operator(domain, &mut state, op, &leaf.task) {
            Some((action, _, _)) if action == step.action => {}
            Some((action, _, _)) => {
                return Err(bad(format!("step {i}: {action} is not {}", step.action)))
            }
            None => return Err(bad(format!("step {i}: {} does not apply", step.action))),
        }
    }
    if next < compounds.len() {
        return Err(bad(format!(
            "task {} is reduced after the plan ends",
            compounds[next].task
        )));
    }
    if let Some((goal, vars)) = &problem.goal {
        let mut p = Prover::new(domain, &state);
        let base = p.env.alloc(vars.len());
        if !p.holds(goal, base) {
            return Err(bad("the goal does not hold at the end".into()));
        }
    }
    check_order(domain, plan, &spans(plan), &problem.tasks, &plan.roots)
}

fn check_reduction(domain: &Domain, state: &State, plan: &Plan, n: &TreeNode) -> Result<()> {
    let NodeKind::Compound {
        method,
        branch,
        children,
        ..
    } = &n.kind
    else {
        return Ok(());
    };
    let task = n.task.functor().unwrap_or(Symbol::new("?"));
    let m = domain
        .methods
        .get(&task)
        .and_then(|ms| ms.iter().find(|m| m.name == *method))
        .ok_or_else(|| bad(format!("{}: no method {method}", n.task)))?;
    let index = m
        .branches
        .iter()
        .position(|b| b.name == *branch)
        .ok_or_else(|| {
            bad(format!(
                "{}: method {method} has no branch {branch}",
                n.task
            ))
        })?;
    let kids: Vec<Term> = children
        .iter()
        .map(|&c| plan.node(c).map(|k| k.task.clone()))
        .collect::<Option<_>>()
        .ok_or_else(|| bad(format!("{}: a child is missing", n.task)))?;
    let mut p = Prover::new(domain, state);
    let base = p.env.alloc(m.vars.len());
    if !p.env.unify_args(&m.params, base, n.task.args()) {
        return Err(bad(format!("{}: does not match method {method}", n.task)));
    }
    for earlier in &m.branches[..index] {
        if p.holds(&earlier.pre, base) {
            return Err(bad(format!(
                "{}: branch {} applies, so branch {branch} may not be used",
                n.task, earlier.name
            )));
        }
    }
    let b = &m.branches[index];
    let licensed = if keeps_first_answer(&b.pre) {
        // Only the first answer counts, so every answer is tried as the planner did.
        p.answers(&b.pre, base, usize::MAX).into_iter().any(|a| {
            let mark = p.env.mark();
            p.env.restore(&a.bindings);
            let mut terms = Vec::new();
            let ok = flat_terms(&b.tasks, &p.env, base, &mut terms).is_some() && terms == kids;
            p.env.undo(mark);
            ok
        })
    } else {
        // The subtasks fix the variables they mention; the precondition must
        // then hold for some value of the rest.
        let mut pats = Vec::new();
        b.tasks.visit_tasks(&mut |pat, _| pats.push(pat.clone()));
        pats.len() == kids.len() && p.env.unify_args(&pats, base, &kids) && p.holds(&b.pre, base)
    };
    if licensed {
        Ok(())
    } else {
        Err(bad(format!(
            "{}: method {method} branch {branch} does not license the subtasks {}",
            n.task,
            Term::list(kids)
        )))
    }
}

/// True when a condition keeps only the first answer of some part (`:first`),
/// so which answers it has depends on the order they are found in.
fn keeps_first_answer(c: &Cond) -> bool {
    match c {
        Cond::First(_) => true,
        Cond::And(cs) | Cond::Or(cs) => cs.iter().any(keeps_first_answer),
        Cond::Not(c) | Cond::Count(_, _, c) => keeps_first_answer(c),
        Cond::Forall(a, b) => keeps_first_answer(a) || keeps_first_answer(b),
        Cond::SortBy { inner, .. } => keeps_first_answer(inner),
        Cond::True | Cond::Atom { .. } | Cond::Assign(..) | Cond::Test(_) | Cond::Builtin(..) => {
            false
        }
    }
}

/// The first and last step under each node, worked out once for the tree.
fn spans(plan: &Plan) -> FxHashMap<u32, (usize, usize)> {
    let mut out: FxHashMap<u32, (usize, usize)> = FxHashMap::default();
    // Children have larger ids than their parents, so largest first is bottom-up.
    for n in plan.nodes.iter().rev() {
        let s = match &n.kind {
            NodeKind::Primitive { step } => Some((*step, *step)),
            NodeKind::Compound { children, .. } => children
                .iter()
                .filter_map(|c| out.get(c).copied())
                .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1))),
        };
        if let Some(s) = s {
            out.insert(n.id, s);
        }
    }
    out
}

/// Where a task list is total, its tasks' steps come in its order. Walks the
/// tree with its own stack: decompositions can be hundreds of thousands deep.
fn check_order(
    domain: &Domain,
    plan: &Plan,
    spans: &FxHashMap<u32, (usize, usize)>,
    tree: &TaskTree,
    ids: &[u32],
) -> Result<()> {
    let mut work: Vec<(&TaskTree, &[u32])> = vec![(tree, ids)];
    while let Some((tree, ids)) = work.pop() {
        if tree.is_total() {
            let order: Vec<(usize, usize)> =
                ids.iter().filter_map(|c| spans.get(c).copied()).collect();
            if order.windows(2).any(|w| w[0].1 >= w[1].0) {
                return Err(bad("steps of ordered tasks are interleaved".into()));
            }
        }
        for &id in ids {
            let Some(n) = plan.node(id) else { continue };
            if let NodeKind::Compound {
                method,
                branch,
                children,
                ..
            } = &n.kind
            {
                let b = n
                    .task
                    .functor()
                    .and_then(|t| domain.methods.get(&t))
                    .and_then(|ms| ms.iter().find(|m| m.name == *method))
                    .and_then(|m| m.branches.iter().find(|b| b.name == *branch));
                if let Some(b) = b {
                    work.push((&b.tasks, children));
                }
            }
        }
    }
    Ok(())
}
