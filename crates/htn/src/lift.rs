//! Preconditions lifted from subtasks into their method (HDDL domains).
//!
//! A positive atom that a method's subtask is sure to need, and that nothing
//! done before that subtask in the method can add or delete, must already hold
//! when the method is chosen. Checking it there binds the method's free
//! parameters from the state instead of trying every object of their type,
//! and cuts at once the branches that would fail later. Only branches that
//! cannot succeed are left out, so the same plans exist; the order choices
//! are tried in can change (a free parameter now follows the state's facts
//! rather than the list of objects), and with it which plan comes first.
//!
//! "Sure to need": the precondition of an operator subtask, or what a compound
//! subtask with a single method needs at its start (found the same way,
//! recursively). "Can add or delete": an effect of some operator reachable
//! from an earlier subtask with the same predicate, where every argument could
//! be the same object, judging by constants and declared types.
//!
//! SHOP domains are left as written: their authors order preconditions on
//! purpose and may rely on side effects of evaluation order.

use candor_kb::{Symbol, Term};
use rustc_hash::{FxHashMap, FxHashSet};

use crate::domain::{Cond, Domain, Effect, Method, TaskTree};
use crate::hddl::TYPE_PRED;
use crate::pattern::Pat;

/// The declared types of one compiled unit's variables, by variable number.
pub type VarTypes = FxHashMap<u32, Symbol>;

/// What the analysis needs to know about types.
pub struct Typing<'a> {
    /// Each type's supertypes, itself included.
    pub supertypes: &'a FxHashMap<Symbol, Vec<Symbol>>,
    /// Each operator's variable types.
    pub operators: &'a FxHashMap<Symbol, VarTypes>,
    /// Each method's variable types, by task and position among its methods.
    pub methods: &'a FxHashMap<(Symbol, usize), VarTypes>,
}

impl Typing<'_> {
    /// True when some object could have both types.
    fn overlap(&self, a: Symbol, b: Symbol) -> bool {
        a == b
            || self
                .supertypes
                .values()
                .any(|sup| sup.contains(&a) && sup.contains(&b))
    }
}

/// One argument as far as "could it be the same object" goes.
#[derive(Clone, Copy, PartialEq)]
enum Arg<'t> {
    Const(&'t Term),
    Typed(Symbol),
    Unknown,
}

fn arg_of<'t>(p: &'t Pat, types: &VarTypes) -> Arg<'t> {
    match p {
        Pat::Const(t) => Arg::Const(t),
        Pat::Var(v) => types
            .get(v)
            .map_or(Arg::Typed(Symbol::new("object")), |t| Arg::Typed(*t)),
        Pat::List(_) | Pat::Cons(..) => Arg::Unknown,
    }
}

/// An atom's predicate name and argument patterns, whichever way it is written.
pub(crate) fn atom_parts(p: &Pat) -> Option<AtomPat> {
    let name = p.functor()?;
    let args = match p {
        Pat::Const(t) => t.args().iter().cloned().map(Pat::Const).collect(),
        Pat::List(items) => items[1..].to_vec(),
        _ => return None,
    };
    Some((name, args))
}

/// An atom as a predicate name and its argument patterns.
pub(crate) type AtomPat = (Symbol, Vec<Pat>);

struct Lifter<'a, 'd> {
    domain: &'d Domain,
    typing: &'a Typing<'a>,
    /// What each operator adds or deletes.
    touches: FxHashMap<Symbol, Vec<AtomPat>>,
    /// Operators reachable from each task name.
    reach: FxHashMap<Symbol, FxHashSet<Symbol>>,
    /// What a single-method task needs at its start, in its method's variables
    /// (None while being computed, so recursion stops).
    needs: FxHashMap<Symbol, Option<Vec<AtomPat>>>,
}

fn collect_touches(effects: &[Effect], out: &mut Vec<AtomPat>) {
    for e in effects {
        match e {
            Effect::Add(p) | Effect::Del(p) => out.extend(atom_parts(p)),
            Effect::Forall(_, inner) | Effect::When(_, inner) => collect_touches(inner, out),
            Effect::Protect(_) | Effect::Unprotect(_) | Effect::AddAll(_) | Effect::DelAll(_) => {}
        }
    }
}

/// The top-level positive atoms of a precondition, type guards left out.
fn top_atoms(c: &Cond, out: &mut Vec<AtomPat>) {
    match c {
        Cond::Atom { pred, args } if pred.name.as_str() != TYPE_PRED => {
            out.push((pred.name, args.to_vec()))
        }
        Cond::And(cs) => cs.iter().for_each(|c| top_atoms(c, out)),
        _ => {}
    }
}

/// The subtasks of a totally ordered network, in order; None if any part is unordered.
fn ordered_tasks(tree: &TaskTree, out: &mut Vec<Pat>) -> Option<()> {
    match tree {
        TaskTree::Task { pat, .. } => out.push(pat.clone()),
        TaskTree::Ordered(ts) => {
            for t in ts {
                ordered_tasks(t, out)?;
            }
        }
        TaskTree::Unordered(ts) if ts.len() <= 1 => {
            for t in ts {
                ordered_tasks(t, out)?;
            }
        }
        TaskTree::Unordered(_) => return None,
    }
    Some(())
}

/// An atom written over `params` rewritten over the call's arguments; None
/// when it mentions a variable the call does not give.
fn rename(atom: &AtomPat, params: &[Pat], call: &[Pat]) -> Option<AtomPat> {
    let args = atom
        .1
        .iter()
        .map(|a| match a {
            Pat::Const(_) => Some(a.clone()),
            Pat::Var(_) => params
                .iter()
                .position(|p| p == a)
                .and_then(|i| call.get(i).cloned()),
            Pat::List(_) | Pat::Cons(..) => None,
        })
        .collect::<Option<Vec<_>>>()?;
    Some((atom.0, args))
}

impl<'a, 'd> Lifter<'a, 'd> {
    fn reach(&mut self, task: Symbol) -> FxHashSet<Symbol> {
        if let Some(r) = self.reach.get(&task) {
            return r.clone();
        }
        let domain = self.domain;
        let mut seen = FxHashSet::default();
        let mut todo = vec![task];
        let mut out = FxHashSet::default();
        while let Some(t) = todo.pop() {
            if !seen.insert(t) {
                continue;
            }
            if domain.operators.contains_key(&t) {
                out.insert(t);
            }
            for m in domain.methods.get(&t).into_iter().flatten() {
                for b in &m.branches {
                    b.tasks.visit_tasks(&mut |p, _| todo.extend(p.functor()));
                }
            }
        }
        self.reach.insert(task, out.clone());
        out
    }

    /// What the task called as `call` is sure to need at its start, over the caller's variables.
    fn needs_of_call(&mut self, call: &Pat) -> Vec<AtomPat> {
        let Some((name, args)) = atom_parts(call) else {
            return Vec::new();
        };
        let domain = self.domain;
        if let Some(op) = domain.operators.get(&name) {
            let mut atoms = Vec::new();
            top_atoms(&op.pre, &mut atoms);
            return atoms
                .iter()
                .filter_map(|a| rename(a, &op.params, &args))
                .collect();
        }
        match domain.methods.get(&name).map(Vec::as_slice) {
            Some([method]) if method.branches.len() == 1 => {
                let needs = match self.needs.get(&name) {
                    Some(Some(n)) => n.clone(),
                    Some(None) => return Vec::new(),
                    None => {
                        self.needs.insert(name, None);
                        let n = self.method_start(name, 0, method);
                        self.needs.insert(name, Some(n.clone()));
                        n
                    }
                };
                needs
                    .iter()
                    .filter_map(|a| rename(a, &method.params, &args))
                    .collect()
            }
            _ => Vec::new(),
        }
    }

    /// A method's own precondition atoms followed by those lifted from its subtasks.
    fn method_start(&mut self, task: Symbol, at: usize, m: &Method) -> Vec<AtomPat> {
        let mut out = Vec::new();
        top_atoms(&m.branches[0].pre, &mut out);
        out.extend(self.lifted(task, at, m));
        out
    }

    /// The atoms lifted into a method from its subtasks, not already in its precondition.
    fn lifted(&mut self, task: Symbol, at: usize, m: &Method) -> Vec<AtomPat> {
        let mut own = Vec::new();
        top_atoms(&m.branches[0].pre, &mut own);
        let mut calls = Vec::new();
        if m.branches.len() != 1 || ordered_tasks(&m.branches[0].tasks, &mut calls).is_none() {
            return Vec::new();
        }
        let empty = VarTypes::default();
        let typing = self.typing;
        let types = typing.methods.get(&(task, at)).unwrap_or(&empty);
        let mut before: FxHashSet<Symbol> = FxHashSet::default();
        let mut out: Vec<AtomPat> = Vec::new();
        for call in &calls {
            for atom in self.needs_of_call(call) {
                if own.contains(&atom) || out.contains(&atom) {
                    continue;
                }
                if !self.touched(&atom, types, &before) {
                    out.push(atom);
                }
            }
            if let Some(name) = call.functor() {
                before.extend(self.reach(name));
            }
        }
        out
    }

    /// True when an operator among `ops` could add or delete an instance of `atom`.
    fn touched(&self, atom: &AtomPat, types: &VarTypes, ops: &FxHashSet<Symbol>) -> bool {
        let typing = self.typing;
        let want: Vec<Arg<'_>> = atom.1.iter().map(|p| arg_of(p, types)).collect();
        let empty = VarTypes::default();
        ops.iter().any(|op| {
            let op_types = typing.operators.get(op).unwrap_or(&empty);
            self.touches
                .get(op)
                .into_iter()
                .flatten()
                .any(|(name, args)| {
                    *name == atom.0
                        && args.len() == want.len()
                        && args
                            .iter()
                            .zip(&want)
                            .all(|(a, b)| match (arg_of(a, op_types), *b) {
                                (Arg::Const(x), Arg::Const(y)) => x == y,
                                (Arg::Typed(x), Arg::Typed(y)) => typing.overlap(x, y),
                                _ => true,
                            })
                })
        })
    }
}

/// The atoms lifted into each method of an HDDL domain from its subtasks, by
/// task and position among its methods; methods with none are left out.
pub fn lifted_atoms(domain: &Domain, typing: &Typing<'_>) -> FxHashMap<(Symbol, usize), Vec<Cond>> {
    let mut touches = FxHashMap::default();
    for (name, op) in &domain.operators {
        let mut out = Vec::new();
        collect_touches(&op.effects, &mut out);
        touches.insert(*name, out);
    }
    let mut lifter = Lifter {
        domain,
        typing,
        touches,
        reach: FxHashMap::default(),
        needs: FxHashMap::default(),
    };
    let mut out = FxHashMap::default();
    for (task, methods) in &domain.methods {
        for (at, m) in methods.iter().enumerate() {
            let lifted: Vec<Cond> = lifter
                .lifted(*task, at, m)
                .into_iter()
                .map(|(name, args)| Cond::Atom {
                    pred: candor_kb::Pred {
                        name,
                        arity: args.len(),
                    },
                    args: args.into(),
                })
                .collect();
            if !lifted.is_empty() {
                out.insert((*task, at), lifted);
            }
        }
    }
    out
}
