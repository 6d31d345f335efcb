//! Plans with their decomposition trees, and their printed forms: SHOP
//! lists, the IPC 2020 plan format, an indented tree and JSON.

use std::fmt::Write;

use candor_kb::{Symbol, Term};

use crate::domain::Cond;
use crate::pattern::{Env, VarTable};
use crate::prover::Support;

/// A primitive step of a plan.
#[derive(Clone, Debug)]
pub struct Step {
    /// The ground operator, such as `(!drive-truck truck1 loc1 loc2)`.
    pub action: Term,
    /// Its cost.
    pub cost: f64,
    /// SHOP `!!` bookkeeping, left out of printed plans.
    pub internal: bool,
    /// The facts its precondition used.
    pub support: Vec<Support>,
}

/// What a node of the decomposition tree is.
#[derive(Clone, Debug)]
pub enum NodeKind {
    /// A primitive task, done by plan step `step`.
    Primitive {
        /// Index into `Plan::steps`.
        step: usize,
    },
    /// A compound task, reduced by a method's branch.
    Compound {
        /// The method.
        method: Symbol,
        /// The branch of the method that applied.
        branch: Symbol,
        /// The subtasks, by node id, as the method wrote them.
        children: Vec<u32>,
        /// The facts the branch's precondition used.
        support: Vec<Support>,
        /// How many steps came before the reduction.
        at_step: usize,
    },
}

/// A node of the decomposition tree.
#[derive(Clone, Debug)]
pub struct TreeNode {
    /// Its id: unique within the plan.
    pub id: u32,
    /// The ground task.
    pub task: Term,
    /// How it was accomplished.
    pub kind: NodeKind,
}

/// A plan: its steps and the decomposition that produced them.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The primitive steps, in order.
    pub steps: Vec<Step>,
    /// The sum of the step costs.
    pub cost: f64,
    /// Every task node, by id.
    pub nodes: Vec<TreeNode>,
    /// The problem's tasks, by node id.
    pub roots: Vec<u32>,
    /// The compound tasks, by node id, in the order they were reduced.
    pub reductions: Vec<u32>,
}

/// A precondition as a term, with the bindings it has in `env`.
pub fn show_cond(c: &Cond, env: &Env, base: u32, vars: &VarTable) -> Term {
    let list = |name: &str, cs: &[Cond]| {
        Term::list(
            std::iter::once(Term::sym(name))
                .chain(cs.iter().map(|c| show_cond(c, env, base, vars))),
        )
    };
    match c {
        Cond::True => Term::list([]),
        Cond::Atom { pred, args } => Term::list(
            std::iter::once(Term::Sym(pred.name))
                .chain(args.iter().map(|a| env.show(a, base, vars))),
        ),
        Cond::Builtin(_, args) => Term::list(args.iter().map(|a| env.show(a, base, vars))),
        Cond::And(cs) => list("and", cs),
        Cond::Or(cs) => list("or", cs),
        Cond::Not(inner) => list("not", std::slice::from_ref(inner)),
        Cond::Forall(a, b) => Term::list([
            Term::sym("forall"),
            show_cond(a, env, base, vars),
            show_cond(b, env, base, vars),
        ]),
        Cond::First(inner) => list(":first", std::slice::from_ref(inner)),
        Cond::SortBy { inner, .. } => list(":sort-by", std::slice::from_ref(inner)),
        Cond::Assign(v, _) => Term::list([Term::sym("assign"), Term::Var(vars.name(*v))]),
        Cond::Test(_) => Term::sym("(eval ...)"),
        Cond::Count(n, goal, _) => Term::list([
            Term::sym("count"),
            env.show(n, base, vars),
            env.show(goal, base, vars),
        ]),
    }
}

impl Plan {
    /// The steps a person would read: without SHOP's `!!` bookkeeping.
    pub fn actions(&self) -> Vec<&Term> {
        self.steps
            .iter()
            .filter(|s| !s.internal)
            .map(|s| &s.action)
            .collect()
    }

    /// The node with this id.
    pub fn node(&self, id: u32) -> Option<&TreeNode> {
        self.nodes
            .binary_search_by_key(&id, |n| n.id)
            .ok()
            .map(|i| &self.nodes[i])
    }

    /// For each step, the id of the primitive task node it does.
    pub fn leaves(&self) -> Vec<Option<u32>> {
        let mut out = vec![None; self.steps.len()];
        for n in &self.nodes {
            if let NodeKind::Primitive { step } = n.kind {
                if let Some(slot) = out.get_mut(step) {
                    *slot = Some(n.id);
                }
            }
        }
        out
    }

    /// The tasks above action `action` (counted as in `actions`), from the
    /// root down to the action's own task.
    pub fn chain(&self, action: usize) -> Vec<&TreeNode> {
        let Some(step) = (0..self.steps.len())
            .filter(|&i| !self.steps[i].internal)
            .nth(action)
        else {
            return Vec::new();
        };
        let Some(leaf) = self
            .nodes
            .iter()
            .find(|n| matches!(n.kind, NodeKind::Primitive { step: s } if s == step))
        else {
            return Vec::new();
        };
        let mut out = vec![leaf];
        let mut at = leaf.id;
        while let Some(parent) = self.nodes.iter().find(|n| match &n.kind {
            NodeKind::Compound { children, .. } => children.contains(&at),
            NodeKind::Primitive { .. } => false,
        }) {
            out.push(parent);
            at = parent.id;
        }
        out.reverse();
        out
    }

    /// The plan as one SHOP list of steps.
    pub fn to_shop(&self) -> String {
        Term::list(self.actions().into_iter().cloned()).to_string()
    }

    /// The plan in the IPC 2020 HTN plan format. Operator names lose SHOP's `!`.
    pub fn to_ipc(&self) -> String {
        let mut out = String::from("==>\n");
        // Primitive steps get the ids 0..n in plan order; compound tasks follow.
        let mut ids: rustc_hash::FxHashMap<u32, usize> = Default::default();
        let mut next = 0usize;
        let leaves = self.leaves();
        for (i, step) in self.steps.iter().enumerate() {
            if step.internal {
                continue;
            }
            if let Some(Some(node)) = leaves.get(i) {
                ids.insert(*node, next);
                let _ = writeln!(out, "{next} {}", ipc_task(&step.action));
                next += 1;
            }
        }
        for n in &self.nodes {
            if matches!(n.kind, NodeKind::Compound { .. }) {
                ids.insert(n.id, next);
                next += 1;
            }
        }
        let id_of = |node: u32| ids.get(&node).copied();
        let list = |nodes: &[u32]| {
            nodes
                .iter()
                .filter_map(|&c| id_of(c))
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        };
        let _ = writeln!(out, "root {}", list(&self.roots));
        for n in &self.nodes {
            if let NodeKind::Compound {
                branch, children, ..
            } = &n.kind
            {
                let line = format!(
                    "{} {} -> {} {}",
                    id_of(n.id).unwrap_or(0),
                    ipc_task(&n.task),
                    branch,
                    list(children)
                );
                let _ = writeln!(out, "{}", line.trim_end());
            }
        }
        out.push_str("<==\n");
        out
    }

    /// The decomposition tree, indented, with the facts behind each choice.
    pub fn to_tree(&self) -> String {
        let mut out = String::new();
        for &r in &self.roots {
            self.write_node(r, 0, &mut out);
        }
        out
    }

    fn write_node(&self, id: u32, depth: usize, out: &mut String) {
        // Deep decompositions continue on a fresh stack segment.
        stacker::maybe_grow(1 << 20, 16 << 20, || self.write_node_here(id, depth, out))
    }

    fn write_node_here(&self, id: u32, depth: usize, out: &mut String) {
        let Some(n) = self.node(id) else {
            return;
        };
        let pad = "  ".repeat(depth);
        match &n.kind {
            NodeKind::Primitive { step } => {
                let s = &self.steps[*step];
                let _ = writeln!(out, "{pad}{}", s.action);
                write_support(&s.support, depth + 2, out);
            }
            NodeKind::Compound {
                branch,
                children,
                support,
                ..
            } => {
                let _ = writeln!(out, "{pad}{} by {branch}", n.task);
                write_support(support, depth + 2, out);
                for &c in children {
                    self.write_node(c, depth + 1, out);
                }
            }
        }
    }

    /// The plan as JSON: steps, cost and the decomposition tree.
    pub fn to_json(&self) -> serde_json::Value {
        let support = |s: &[Support]| {
            s.iter()
                .map(
                    |x| serde_json::json!({"fact": x.fact.to_string(), "source": x.label.as_str()}),
                )
                .collect::<Vec<_>>()
        };
        let steps: Vec<_> = self
            .steps
            .iter()
            .filter(|s| !s.internal)
            .map(|s| serde_json::json!({"action": s.action.to_string(), "cost": s.cost, "support": support(&s.support)}))
            .collect();
        let nodes: Vec<_> = self
            .nodes
            .iter()
            .map(|n| match &n.kind {
                NodeKind::Primitive { step } => {
                    serde_json::json!({"id": n.id, "task": n.task.to_string(), "step": step})
                }
                NodeKind::Compound {
                    method,
                    branch,
                    children,
                    support: s,
                    ..
                } => serde_json::json!({
                    "id": n.id, "task": n.task.to_string(), "method": method.as_str(),
                    "branch": branch.as_str(), "children": children, "support": support(s)}),
            })
            .collect();
        serde_json::json!({"steps": steps, "cost": self.cost, "roots": self.roots, "tree": nodes})
    }
}

fn write_support(support: &[Support], depth: usize, out: &mut String) {
    let pad = "  ".repeat(depth);
    for s in support {
        let _ = writeln!(out, "{pad}because {} [{}]", s.fact, s.label);
    }
}

fn ipc_task(t: &Term) -> String {
    let mut parts: Vec<String> = Vec::new();
    if let Some(items) = t.items() {
        for (i, item) in items.iter().enumerate() {
            let text = item.to_string();
            parts.push(if i == 0 {
                text.trim_start_matches('!').to_string()
            } else {
                text
            });
        }
    }
    parts.join(" ")
}
