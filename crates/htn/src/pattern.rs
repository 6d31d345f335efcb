//! Compiled terms and the binding environment: variables are numbered per
//! method, operator or axiom, and live in frames of one environment, so
//! nothing is copied to be renamed.

use std::sync::Arc;

use candor_kb::{Symbol, Term};

/// A term with its variables numbered within one compiled unit.
#[derive(Clone, Debug, PartialEq)]
pub enum Pat {
    /// A ground term.
    Const(Term),
    /// Variable number `n` of the unit.
    Var(u32),
    /// A compound term with variables inside.
    List(Arc<[Pat]>),
    /// A Lisp dotted list `(a b . ?rest)`: these items, then the rest.
    Cons(Arc<[Pat]>, Arc<Pat>),
}

/// The variables of one compiled unit, by name.
#[derive(Clone, Debug, Default)]
pub struct VarTable {
    names: Vec<Symbol>,
}

impl VarTable {
    /// The number of a variable, adding it if new.
    pub fn index(&mut self, name: Symbol) -> u32 {
        match self.names.iter().position(|n| *n == name) {
            Some(i) => i as u32,
            None => {
                self.names.push(name);
                (self.names.len() - 1) as u32
            }
        }
    }

    /// The number of a variable already seen.
    pub fn get(&self, name: Symbol) -> Option<u32> {
        self.names.iter().position(|n| *n == name).map(|i| i as u32)
    }

    /// How many variables there are.
    pub fn len(&self) -> u32 {
        self.names.len() as u32
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The name of variable `n`.
    pub fn name(&self, n: u32) -> Symbol {
        self.names[n as usize]
    }

    /// Compiles a term, numbering its variables.
    pub fn pat(&mut self, term: &Term) -> Pat {
        if term.is_ground() {
            return Pat::Const(term.clone());
        }
        match term {
            Term::Var(v) => Pat::Var(self.index(*v)),
            Term::List(items) if items.len() >= 3 && items[items.len() - 2] == Term::sym(".") => {
                let n = items.len() - 2;
                Pat::Cons(
                    items[..n].iter().map(|t| self.pat(t)).collect(),
                    Arc::new(self.pat(&items[n + 1])),
                )
            }
            Term::List(items) => Pat::List(items.iter().map(|t| self.pat(t)).collect()),
            other => Pat::Const(other.clone()),
        }
    }
}

impl Pat {
    /// Calls `visit` with every variable number in the pattern.
    pub fn visit_vars(&self, visit: &mut impl FnMut(u32)) {
        match self {
            Pat::Const(_) => {}
            Pat::Var(v) => visit(*v),
            Pat::List(items) => items.iter().for_each(|p| p.visit_vars(visit)),
            Pat::Cons(items, rest) => {
                items.iter().for_each(|p| p.visit_vars(visit));
                rest.visit_vars(visit);
            }
        }
    }

    /// The functor of a compound pattern.
    pub fn functor(&self) -> Option<Symbol> {
        match self {
            Pat::Const(t) => t.functor(),
            Pat::List(items) => match items.first() {
                Some(Pat::Const(Term::Sym(s))) => Some(*s),
                _ => None,
            },
            Pat::Var(_) | Pat::Cons(..) => None,
        }
    }

    /// The argument count of a compound pattern.
    pub fn arity(&self) -> usize {
        match self {
            Pat::Const(t) => t.args().len(),
            Pat::List(items) => items.len().saturating_sub(1),
            Pat::Var(_) | Pat::Cons(..) => 0,
        }
    }
}

/// What a variable slot holds.
#[derive(Clone, Debug)]
pub enum Slot {
    /// Nothing yet.
    Unbound,
    /// A ground value.
    Val(Term),
    /// The same as another (older) slot.
    Ref(u32),
}

/// Variable slots in frames, with a trail for undoing bindings.
#[derive(Clone, Debug, Default)]
pub struct Env {
    slots: Vec<Slot>,
    trail: Vec<u32>,
}

impl Env {
    /// A frame of `n` fresh slots; returns its base.
    pub fn alloc(&mut self, n: u32) -> u32 {
        let base = self.slots.len() as u32;
        self.slots
            .resize(self.slots.len() + n as usize, Slot::Unbound);
        base
    }

    /// Drops the frames from `base` up.
    pub fn free(&mut self, base: u32) {
        self.slots.truncate(base as usize);
    }

    /// Forgets every frame and binding, keeping the memory.
    pub fn clear(&mut self) {
        self.slots.clear();
        self.trail.clear();
    }

    /// The current trail position.
    pub fn mark(&self) -> usize {
        self.trail.len()
    }

    /// Unbinds everything bound since `mark`.
    pub fn undo(&mut self, mark: usize) {
        while self.trail.len() > mark {
            if let Some(i) = self.trail.pop() {
                if let Some(slot) = self.slots.get_mut(i as usize) {
                    *slot = Slot::Unbound;
                }
            }
        }
    }

    /// The bindings made since `mark`, to replay later with `restore`.
    pub fn since(&self, mark: usize) -> Vec<(u32, Slot)> {
        self.trail[mark..]
            .iter()
            .map(|&i| (i, self.slots[i as usize].clone()))
            .collect()
    }

    /// Replays bindings taken with `since`.
    pub fn restore(&mut self, bindings: &[(u32, Slot)]) {
        for (i, slot) in bindings {
            if let Some(s) = self.slots.get_mut(*i as usize) {
                *s = slot.clone();
                self.trail.push(*i);
            }
        }
    }

    fn deref(&self, mut i: u32) -> u32 {
        while let Some(Slot::Ref(j)) = self.slots.get(i as usize) {
            i = *j;
        }
        i
    }

    fn bind(&mut self, i: u32, slot: Slot) {
        self.slots[i as usize] = slot;
        self.trail.push(i);
    }

    /// The ground value of variable `var` of the frame at `base`.
    pub fn value(&self, var: u32, base: u32) -> Option<&Term> {
        match self.slots.get(self.deref(base + var) as usize) {
            Some(Slot::Val(t)) => Some(t),
            _ => None,
        }
    }

    /// The pattern as a ground term, if all its variables are bound.
    pub fn ground(&self, pat: &Pat, base: u32) -> Option<Term> {
        match pat {
            Pat::Const(t) => Some(t.clone()),
            Pat::Var(v) => self.value(*v, base).cloned(),
            Pat::List(items) => items
                .iter()
                .map(|p| self.ground(p, base))
                .collect::<Option<Vec<_>>>()
                .map(Term::list),
            Pat::Cons(items, rest) => {
                let mut out = items
                    .iter()
                    .map(|p| self.ground(p, base))
                    .collect::<Option<Vec<_>>>()?;
                out.extend(self.ground(rest, base)?.items()?.iter().cloned());
                Some(Term::list(out))
            }
        }
    }

    /// The pattern with its bound variables filled in, unbound ones kept as
    /// `?name` through `names`, for messages.
    pub fn show(&self, pat: &Pat, base: u32, names: &VarTable) -> Term {
        match pat {
            Pat::Const(t) => t.clone(),
            Pat::Var(v) => match self.value(*v, base) {
                Some(t) => t.clone(),
                None if (*v) < names.len() => Term::Var(names.name(*v)),
                None => Term::var("_"),
            },
            Pat::List(items) => Term::list(items.iter().map(|p| self.show(p, base, names))),
            Pat::Cons(items, rest) => Term::list(
                items
                    .iter()
                    .map(|p| self.show(p, base, names))
                    .chain([Term::sym("."), self.show(rest, base, names)]),
            ),
        }
    }

    /// Unifies a pattern with a ground term.
    pub fn unify_term(&mut self, pat: &Pat, base: u32, term: &Term) -> bool {
        match pat {
            Pat::Const(t) => t == term,
            Pat::Var(v) => {
                let i = self.deref(base + v);
                match &self.slots[i as usize] {
                    Slot::Val(t) => t == term,
                    _ => {
                        self.bind(i, Slot::Val(term.clone()));
                        true
                    }
                }
            }
            Pat::List(items) => match term.items() {
                Some(ts) if ts.len() == items.len() => items
                    .iter()
                    .zip(ts.iter())
                    .all(|(p, t)| self.unify_term(p, base, t)),
                _ => false,
            },
            Pat::Cons(items, rest) => match term.items() {
                Some(ts) if ts.len() >= items.len() => {
                    items
                        .iter()
                        .zip(ts.iter())
                        .all(|(p, t)| self.unify_term(p, base, t))
                        && self.unify_term(
                            rest,
                            base,
                            &Term::list(ts[items.len()..].iter().cloned()),
                        )
                }
                _ => false,
            },
        }
    }

    /// Unifies the arguments of a compound pattern (functor already matched)
    /// with the arguments of a ground fact.
    pub fn unify_args(&mut self, args: &[Pat], base: u32, fact_args: &[Term]) -> bool {
        args.len() == fact_args.len()
            && args
                .iter()
                .zip(fact_args)
                .all(|(p, t)| self.unify_term(p, base, t))
    }

    /// Unifies two patterns from two frames.
    pub fn unify(&mut self, a: &Pat, ba: u32, b: &Pat, bb: u32) -> bool {
        match (a, b) {
            (Pat::Const(t), _) => self.unify_term(b, bb, t),
            (_, Pat::Const(t)) => self.unify_term(a, ba, t),
            (Pat::Var(x), _) => {
                let i = self.deref(ba + x);
                if let Slot::Val(t) = &self.slots[i as usize] {
                    let t = t.clone();
                    return self.unify_term(b, bb, &t);
                }
                match b {
                    Pat::Var(y) => {
                        let j = self.deref(bb + y);
                        match &self.slots[j as usize] {
                            Slot::Val(t) => {
                                let t = t.clone();
                                self.bind(i, Slot::Val(t));
                            }
                            _ if i == j => {}
                            _ => {
                                let (young, old) = if i > j { (i, j) } else { (j, i) };
                                self.bind(young, Slot::Ref(old));
                            }
                        }
                        true
                    }
                    _ => match self.ground(b, bb) {
                        Some(t) => {
                            self.bind(i, Slot::Val(t));
                            true
                        }
                        None => false,
                    },
                }
            }
            (_, Pat::Var(_)) => self.unify(b, bb, a, ba),
            (Pat::Cons(..), _) => match self.ground(b, bb) {
                Some(t) => self.unify_term(a, ba, &t),
                None => match self.ground(a, ba) {
                    Some(t) => self.unify_term(b, bb, &t),
                    None => false,
                },
            },
            (_, Pat::Cons(..)) => self.unify(b, bb, a, ba),
            (Pat::List(xs), Pat::List(ys)) => {
                xs.len() == ys.len()
                    && xs
                        .iter()
                        .zip(ys.iter())
                        .all(|(x, y)| self.unify(x, ba, y, bb))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variables_share_through_refs_and_undo() {
        let mut vars = VarTable::default();
        let a = vars.pat(&candor_kb::read_term("(p ?x ?y)", "t").unwrap());
        let mut env = Env::default();
        let base = env.alloc(vars.len());
        let mut other = VarTable::default();
        let b = other.pat(&candor_kb::read_term("(p ?z ?z)", "t").unwrap());
        let base2 = env.alloc(other.len());
        let mark = env.mark();
        assert!(env.unify(&a, base, &b, base2));
        assert!(env.unify_term(&Pat::Var(0), base, &Term::sym("k")));
        assert_eq!(env.value(1, base), Some(&Term::sym("k")));
        env.undo(mark);
        assert_eq!(env.value(1, base), None);
    }
}
