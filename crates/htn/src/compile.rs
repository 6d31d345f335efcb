//! Compiling conditions, expressions, effects and task lists from their
//! written form (SHOP S-expressions and knowledge-base rule bodies).

use candor_kb::{Goal, Pred, Symbol, Term};
use rustc_hash::FxHashSet;

use crate::domain::{builtin_named, Cond, Effect, Expr, Fun, TaskTree};
use crate::error::{HtnError, Result, Span};
use crate::pattern::{Pat, VarTable};
use crate::sexpr::{Sx, SxKind};

/// Compiles the parts of one method, operator or axiom, numbering its variables.
pub struct Compiler<'a> {
    /// Predicates defined by axioms or rules: these shadow built-ins of the same name.
    pub defined: &'a FxHashSet<Pred>,
    /// The unit's variables.
    pub vars: VarTable,
}

impl<'a> Compiler<'a> {
    /// A compiler for one unit.
    pub fn new(defined: &'a FxHashSet<Pred>) -> Compiler<'a> {
        Compiler {
            defined,
            vars: VarTable::default(),
        }
    }

    /// A pattern from a written form.
    pub fn pat(&mut self, sx: &Sx) -> Pat {
        self.vars.pat(&sx.to_term())
    }

    /// An atom or built-in call from a term.
    pub fn atom(&mut self, term: &Term) -> Cond {
        let Some(name) = term.functor() else {
            return Cond::True;
        };
        let pred = Pred {
            name,
            arity: term.args().len(),
        };
        let args: Vec<Pat> = term.args().iter().map(|t| self.vars.pat(t)).collect();
        if !self.defined.contains(&pred) {
            if let Some(b) = builtin_named(name, pred.arity, term) {
                if b == candor_kb::Builtin::Count {
                    let inner = match Goal::from_term(&term.args()[1]) {
                        Ok(g) => self.goal(&g),
                        Err(_) => self.atom(&term.args()[1]),
                    };
                    return Cond::Count(args[0].clone(), args[1].clone(), Box::new(inner));
                }
                return Cond::Builtin(b, args.into());
            }
        }
        Cond::Atom {
            pred,
            args: args.into(),
        }
    }

    /// A condition from a knowledge-base goal.
    pub fn goal(&mut self, goal: &Goal) -> Cond {
        match goal {
            Goal::Atom(t) | Goal::Builtin(_, t) => self.atom(t),
            Goal::And(gs) => Cond::And(gs.iter().map(|g| self.goal(g)).collect()),
            Goal::Or(gs) => Cond::Or(gs.iter().map(|g| self.goal(g)).collect()),
            Goal::Not(g) => Cond::Not(Box::new(self.goal(g))),
        }
    }

    /// A SHOP precondition: a list of literals, or one logical expression.
    pub fn shop_cond(&mut self, sx: &Sx) -> Result<Cond> {
        let Some(items) = sx.list() else {
            return Err(sx.invalid(format!("a precondition is a list, not `{}`", sx.to_term())));
        };
        let Some(first) = items.first() else {
            return Ok(Cond::True);
        };
        if first.list().is_some() && first.sym().is_none() {
            return Ok(Cond::And(
                items
                    .iter()
                    .map(|i| self.shop_cond(i))
                    .collect::<Result<_>>()?,
            ));
        }
        let Some(head) = first.sym() else {
            return Err(first.invalid("a literal starts with a predicate name"));
        };
        let rest = &items[1..];
        Ok(match head.to_ascii_lowercase().as_str() {
            "and" => Cond::And(
                rest.iter()
                    .map(|i| self.shop_cond(i))
                    .collect::<Result<_>>()?,
            ),
            "or" => Cond::Or(
                rest.iter()
                    .map(|i| self.shop_cond(i))
                    .collect::<Result<_>>()?,
            ),
            "not" => match rest {
                [inner] => Cond::Not(Box::new(self.shop_cond(inner)?)),
                _ => return Err(sx.invalid("not takes one condition")),
            },
            "imply" => match rest {
                [a, b] => Cond::Or(vec![
                    Cond::Not(Box::new(self.shop_cond(a)?)),
                    self.shop_cond(b)?,
                ]),
                _ => return Err(sx.invalid("imply takes two conditions")),
            },
            "forall" => match rest {
                [vars, guard, then] => {
                    for v in vars.list().unwrap_or_default() {
                        self.pat(v);
                    }
                    Cond::Forall(
                        Box::new(self.shop_cond(guard)?),
                        Box::new(self.shop_cond(then)?),
                    )
                }
                _ => return Err(sx.invalid("forall takes (vars) guard consequent")),
            },
            ":first" => Cond::First(Box::new(Cond::And(
                rest.iter()
                    .map(|i| self.shop_cond(i))
                    .collect::<Result<_>>()?,
            ))),
            ":sort-by" => {
                let (key, descending, inner) = match rest {
                    [key, inner] => (key, false, inner),
                    [key, order, inner] => (key, order.is(">"), inner),
                    _ => return Err(sx.invalid(":sort-by takes ?var [#'<|#'>] conditions")),
                };
                Cond::SortBy {
                    key: self.pat(key),
                    descending,
                    inner: Box::new(self.shop_cond(inner)?),
                }
            }
            "assign" => match rest {
                [var, expr] => match var.to_term() {
                    Term::Var(v) => {
                        let slot = self.vars.index(v);
                        Cond::Assign(slot, self.expr(expr)?)
                    }
                    _ => return Err(var.invalid("assign binds a variable")),
                },
                _ => return Err(sx.invalid("assign takes a variable and an expression")),
            },
            "eval" => match rest {
                [expr] => Cond::Test(self.expr(expr)?),
                _ => return Err(sx.invalid("eval takes one expression")),
            },
            "call" => Cond::Test(self.call(sx, rest)?),
            "enforce" | "setof" | "bagof" | ":external" | "exists" => {
                return Err(sx.unsupported(format!("SHOP precondition `{head}`")))
            }
            _ => self.atom(&sx.to_term()),
        })
    }

    fn call(&mut self, at: &Sx, items: &[Sx]) -> Result<Expr> {
        let Some((f, args)) = items.split_first() else {
            return Err(at.invalid("call needs a function"));
        };
        let Some(fun) = f.sym().and_then(Fun::named) else {
            return Err(f.unsupported(format!("Lisp function `{}`", f.to_term())));
        };
        Ok(Expr::Call(
            fun,
            args.iter().map(|a| self.expr(a)).collect::<Result<_>>()?,
        ))
    }

    /// A Lisp expression.
    pub fn expr(&mut self, sx: &Sx) -> Result<Expr> {
        match &sx.kind {
            SxKind::List(items) if !items.is_empty() => {
                if items[0].is("call") {
                    self.call(sx, &items[1..])
                } else if items[0].is("list") || items[0].is("quote") {
                    Ok(Expr::Pat(self.pat(&items[1.min(items.len())])))
                } else {
                    self.call(sx, items)
                }
            }
            _ => Ok(Expr::Pat(self.pat(sx))),
        }
    }

    /// A SHOP delete or add list; `adding` says which.
    pub fn shop_effects(&mut self, sx: &Sx, adding: bool) -> Result<Vec<Effect>> {
        if sx.sym().is_some_and(|s| s.starts_with('?')) {
            let p = self.pat(sx);
            return Ok(vec![if adding {
                Effect::AddAll(p)
            } else {
                Effect::DelAll(p)
            }]);
        }
        let Some(items) = sx.list() else {
            return Err(sx.invalid("an add or delete list is a list of atoms"));
        };
        let mut out = Vec::new();
        for item in items {
            let Some(parts) = item.list() else {
                return Err(item.invalid("an effect is an atom"));
            };
            match parts.first() {
                Some(h) if h.is(":protection") => {
                    let Some(atom) = parts.get(1) else {
                        return Err(item.invalid(":protection needs an atom"));
                    };
                    let p = self.pat(atom);
                    out.push(if adding {
                        Effect::Protect(p)
                    } else {
                        Effect::Unprotect(p)
                    });
                }
                Some(h) if h.is("forall") => match &parts[1..] {
                    [vars, guard, effects] => {
                        for v in vars.list().unwrap_or_default() {
                            self.pat(v);
                        }
                        let guard = self.shop_cond(guard)?;
                        out.push(Effect::Forall(guard, self.shop_effects(effects, adding)?));
                    }
                    _ => return Err(item.invalid("forall takes (vars) guard effects")),
                },
                _ => {
                    let p = self.pat(item);
                    out.push(if adding {
                        Effect::Add(p)
                    } else {
                        Effect::Del(p)
                    });
                }
            }
        }
        Ok(out)
    }

    /// A SHOP task list: `(:ordered …)`, `(:unordered …)`, one task, or a list of tasks.
    pub fn shop_tasks(&mut self, sx: &Sx) -> Result<TaskTree> {
        let Some(items) = sx.list() else {
            return Err(sx.invalid("a task list is a list"));
        };
        match items.first() {
            None => Ok(TaskTree::Ordered(Vec::new())),
            Some(h) if h.is(":ordered") => Ok(TaskTree::Ordered(
                items[1..]
                    .iter()
                    .map(|i| self.shop_tasks(i))
                    .collect::<Result<_>>()?,
            )),
            Some(h) if h.is(":unordered") => Ok(TaskTree::Unordered(
                items[1..]
                    .iter()
                    .map(|i| self.shop_tasks(i))
                    .collect::<Result<_>>()?,
            )),
            Some(h) if h.is(":task") => self.task(sx, &items[1..]),
            Some(h) if h.is(":immediate") => self.task(sx, items),
            Some(h) if h.sym().is_some() => self.task(sx, items),
            Some(_) => Ok(TaskTree::Ordered(
                items
                    .iter()
                    .map(|i| self.shop_tasks(i))
                    .collect::<Result<_>>()?,
            )),
        }
    }

    fn task(&mut self, sx: &Sx, items: &[Sx]) -> Result<TaskTree> {
        let (immediate, body) = match items.first() {
            Some(h) if h.is(":immediate") => (true, &items[1..]),
            _ => (false, items),
        };
        if body.first().and_then(Sx::sym).is_none() {
            return Err(sx.invalid("a task starts with its name"));
        }
        let term = Term::list(body.iter().map(Sx::to_term));
        Ok(TaskTree::Task {
            pat: self.vars.pat(&term),
            immediate,
            span: sx.span.clone(),
        })
    }
}

/// An operator's effects may use only the variables its parameters or its
/// precondition bind: the first one neither binds is an error.
pub fn check_effect_vars(
    operator: &str,
    params: &[Pat],
    pre: &Cond,
    effects: &[Effect],
    vars: &VarTable,
    at: &Span,
) -> Result<()> {
    let mut bound = FxHashSet::default();
    params.iter().for_each(|p| {
        p.visit_vars(&mut |v| {
            bound.insert(v);
        })
    });
    cond_vars(pre, &mut bound);
    match unbound_in_effects(effects, &bound) {
        Some(v) => Err(HtnError::UnboundEffect {
            at: at.clone(),
            operator: operator.into(),
            var: vars.name(v).to_string(),
        }),
        None => Ok(()),
    }
}

/// The variables a condition can bind, approximately: every variable in it.
fn cond_vars(cond: &Cond, out: &mut FxHashSet<u32>) {
    match cond {
        Cond::True => {}
        Cond::Atom { args, .. } | Cond::Builtin(_, args) => args.iter().for_each(|p| {
            p.visit_vars(&mut |v| {
                out.insert(v);
            })
        }),
        Cond::And(cs) | Cond::Or(cs) => cs.iter().for_each(|c| cond_vars(c, out)),
        Cond::Not(c) | Cond::First(c) => cond_vars(c, out),
        Cond::Forall(a, b) => {
            cond_vars(a, out);
            cond_vars(b, out);
        }
        Cond::SortBy { inner, .. } => cond_vars(inner, out),
        Cond::Assign(v, _) => {
            out.insert(*v);
        }
        Cond::Test(_) => {}
        Cond::Count(n, _, _) => n.visit_vars(&mut |v| {
            out.insert(v);
        }),
    }
}

/// The variables of effects that neither the head nor the precondition binds.
fn unbound_in_effects(effects: &[Effect], bound: &FxHashSet<u32>) -> Option<u32> {
    for e in effects {
        let found = match e {
            Effect::Add(p)
            | Effect::Del(p)
            | Effect::Protect(p)
            | Effect::Unprotect(p)
            | Effect::AddAll(p)
            | Effect::DelAll(p) => {
                let mut missing = None;
                p.visit_vars(&mut |v| {
                    if !bound.contains(&v) && missing.is_none() {
                        missing = Some(v);
                    }
                });
                missing
            }
            Effect::Forall(c, inner) | Effect::When(c, inner) => {
                let mut more = bound.clone();
                cond_vars(c, &mut more);
                unbound_in_effects(inner, &more)
            }
        };
        if found.is_some() {
            return found;
        }
    }
    None
}

/// An error for a symbol used as an operator or task that is neither.
pub fn undefined(sx_span: &crate::error::Span, name: Symbol) -> HtnError {
    HtnError::UndefinedTask {
        at: sx_span.clone(),
        task: name.to_string(),
    }
}
