//! The HDDL reader: the total-order fragment of the IPC 2020 HTN track.
//! Types become `(:type T x)` facts; a method's parameters that nothing
//! else binds range over the objects of their type.

use candor_kb::{Builtin, Pred, Symbol, Term};
use rustc_hash::{FxHashMap, FxHashSet};

use crate::compile::check_effect_vars;
use crate::domain::{Branch, Cond, Domain, Effect, Expr, Method, Operator, Problem, TaskTree};
use crate::error::{HtnError, Result, Span};
use crate::lift::VarTypes;
use crate::pattern::{Pat, VarTable};
use crate::sexpr::{read_all, Case, Sx};
use crate::validate::validate_tasks;

/// The name of the facts that give objects their types.
pub const TYPE_PRED: &str = ":type";

/// An HDDL domain with what its problems need from it.
#[derive(Debug, Clone)]
pub struct HddlDomain {
    /// The compiled domain.
    pub domain: Domain,
    /// The declared argument types of each task and action.
    call_types: FxHashMap<Symbol, Vec<Symbol>>,
    /// Each type's supertypes (itself included).
    supertypes: FxHashMap<Symbol, Vec<Symbol>>,
    /// The constants, with their types.
    constants: Vec<(Symbol, Symbol)>,
}

fn bad(sx: &Sx, msg: impl Into<String>) -> HtnError {
    sx.invalid(msg)
}

/// `?a ?b - t c - u` as (name, type) pairs; untyped names are `object`.
fn typed_list(items: &[Sx]) -> Result<Vec<(Sx, Symbol)>> {
    let mut out = Vec::new();
    let mut pending: Vec<Sx> = Vec::new();
    let mut i = 0;
    while i < items.len() {
        if items[i].is("-") {
            let Some(t) = items.get(i + 1) else {
                return Err(bad(&items[i], "a type name must follow `-`"));
            };
            let ty = match t.list() {
                Some(members) => either_type(t, members)?.0,
                None => Symbol::new(t.sym().unwrap_or("object")),
            };
            out.extend(pending.drain(..).map(|n| (n, ty)));
            i += 2;
        } else {
            pending.push(items[i].clone());
            i += 1;
        }
    }
    out.extend(pending.into_iter().map(|n| (n, Symbol::new("object"))));
    Ok(out)
}

/// `(either a b …)` as a type of its own, named by its members, with
/// those members.
fn either_type(sx: &Sx, members: &[Sx]) -> Result<(Symbol, Vec<Symbol>)> {
    let ok = members.first().is_some_and(|m| m.is("either"))
        && members.len() > 1
        && members[1..].iter().all(|m| m.sym().is_some());
    if !ok {
        return Err(bad(sx, "a list type must be (either t1 t2 …)"));
    }
    let names: Vec<Symbol> = members[1..]
        .iter()
        .filter_map(Sx::sym)
        .map(Symbol::new)
        .collect();
    let shown: Vec<&str> = names.iter().map(|n| n.as_str()).collect();
    Ok((Symbol::new(&format!("(either {})", shown.join(" "))), names))
}

/// Every `- (either …)` type written anywhere in `sx`, as parent links from
/// each member to the union, so that an object of a member type is of the union.
fn collect_either_types(sx: &Sx, parents: &mut FxHashMap<Symbol, Vec<Symbol>>) -> Result<()> {
    let Some(items) = sx.list() else {
        return Ok(());
    };
    for (i, item) in items.iter().enumerate() {
        if let (true, Some(members)) = (i > 0 && items[i - 1].is("-"), item.list()) {
            let (union, names) = either_type(item, members)?;
            for n in names {
                let ps = parents.entry(n).or_default();
                if !ps.contains(&union) {
                    ps.push(union);
                }
            }
            parents.entry(union).or_default();
        } else {
            collect_either_types(item, parents)?;
        }
    }
    Ok(())
}

fn keyword_args(items: &[Sx]) -> FxHashMap<String, &Sx> {
    let mut out = FxHashMap::default();
    let mut i = 0;
    while i + 1 < items.len() {
        if let Some(k) = items[i].sym().filter(|s| s.starts_with(':')) {
            out.insert(k.to_ascii_lowercase(), &items[i + 1]);
            i += 2;
        } else {
            i += 1;
        }
    }
    out
}

fn type_atom(ty: Symbol, var: Pat) -> Cond {
    Cond::Atom {
        pred: Pred {
            name: Symbol::new(TYPE_PRED),
            arity: 2,
        },
        args: vec![Pat::Const(Term::Sym(ty)), var].into(),
    }
}

struct Formulas<'a> {
    vars: VarTable,
    types: FxHashMap<u32, Symbol>,
    predicates: &'a FxHashMap<Symbol, usize>,
}

impl Formulas<'_> {
    fn params(&mut self, sx: Option<&&Sx>) -> Result<Vec<Pat>> {
        let Some(sx) = sx else { return Ok(Vec::new()) };
        let items = sx.list().ok_or_else(|| bad(sx, ":parameters is a list"))?;
        let mut out = Vec::new();
        for (name, ty) in typed_list(items)? {
            let p = self.vars.pat(&name.to_term());
            if let Pat::Var(v) = p {
                self.types.insert(v, ty);
            }
            out.push(p);
        }
        Ok(out)
    }

    /// The parameters that are variables, with their declared types.
    fn typed(&self, params: &[Pat]) -> Vec<(u32, Symbol)> {
        params
            .iter()
            .filter_map(|p| match p {
                Pat::Var(v) => Some((*v, self.types.get(v).copied()?)),
                _ => None,
            })
            .collect()
    }

    fn quantified(&mut self, vars: &Sx) -> Result<Vec<Cond>> {
        let items = vars
            .list()
            .ok_or_else(|| bad(vars, "quantified variables are a list"))?;
        let mut guards = Vec::new();
        for (name, ty) in typed_list(items)? {
            let p = self.vars.pat(&name.to_term());
            if let Pat::Var(v) = p {
                self.types.insert(v, ty);
            }
            guards.push(type_atom(ty, p));
        }
        Ok(guards)
    }

    fn atom(&mut self, sx: &Sx, items: &[Sx]) -> Result<Cond> {
        let Some(name) = items.first().and_then(Sx::sym) else {
            return Err(bad(sx, "an atom starts with a predicate name"));
        };
        let name = Symbol::new(name);
        let args: Vec<Pat> = items[1..]
            .iter()
            .map(|a| self.vars.pat(&a.to_term()))
            .collect();
        if let Some(&n) = self.predicates.get(&name) {
            if n != args.len() {
                return Err(HtnError::Arity {
                    at: sx.span.clone(),
                    name: name.to_string(),
                    expected: n,
                    got: args.len(),
                });
            }
        }
        Ok(Cond::Atom {
            pred: Pred {
                name,
                arity: args.len(),
            },
            args: args.into(),
        })
    }

    /// A method's or task network's `:constraints`: a conjunction of
    /// `(= a b)`, `(not (= a b))`, `(typeof ?v - t)` and `(not (typeof ?v - t))`
    /// (`sortof` is the same), as pandaPIparser reads them.
    fn constraint(&mut self, sx: &Sx) -> Result<Cond> {
        let Some(items) = sx.list() else {
            return Err(bad(sx, "a constraint is a list"));
        };
        let Some(head) = items.first().and_then(Sx::sym) else {
            return Ok(Cond::True);
        };
        let rest = &items[1..];
        match head.to_ascii_lowercase().as_str() {
            "and" => Ok(Cond::And(
                rest.iter()
                    .map(|c| self.constraint(c))
                    .collect::<Result<_>>()?,
            )),
            "=" => self.cond(sx),
            "not" => match rest {
                [inner] => Ok(Cond::Not(Box::new(self.constraint(inner)?))),
                _ => Err(bad(sx, "not takes one constraint")),
            },
            "typeof" | "sortof" => match typed_list(rest)?.as_slice() {
                [(v, ty)] => Ok(type_atom(*ty, self.vars.pat(&v.to_term()))),
                _ => Err(bad(
                    sx,
                    "typeof takes one typed variable, as (typeof ?v - t)",
                )),
            },
            other => Err(bad(
                sx,
                format!("`{other}` is not a constraint (=, not =, typeof, and)"),
            )),
        }
    }

    fn cond(&mut self, sx: &Sx) -> Result<Cond> {
        let Some(items) = sx.list() else {
            return Err(bad(sx, "a condition is a list"));
        };
        let Some(head) = items.first().and_then(Sx::sym) else {
            return Ok(Cond::True);
        };
        let rest = &items[1..];
        Ok(match head.to_ascii_lowercase().as_str() {
            "and" => Cond::And(rest.iter().map(|c| self.cond(c)).collect::<Result<_>>()?),
            "or" => Cond::Or(rest.iter().map(|c| self.cond(c)).collect::<Result<_>>()?),
            "not" => match rest {
                [c] => Cond::Not(Box::new(self.cond(c)?)),
                _ => return Err(bad(sx, "not takes one condition")),
            },
            "imply" => match rest {
                [a, b] => Cond::Or(vec![Cond::Not(Box::new(self.cond(a)?)), self.cond(b)?]),
                _ => return Err(bad(sx, "imply takes two conditions")),
            },
            "forall" => match rest {
                [vars, body] => {
                    let guard = Cond::And(self.quantified(vars)?);
                    Cond::Forall(Box::new(guard), Box::new(self.cond(body)?))
                }
                _ => return Err(bad(sx, "forall takes variables and a condition")),
            },
            "exists" => match rest {
                [vars, body] => {
                    let mut all = self.quantified(vars)?;
                    all.push(self.cond(body)?);
                    Cond::And(all)
                }
                _ => return Err(bad(sx, "exists takes variables and a condition")),
            },
            "=" => match rest {
                [a, b] => Cond::Builtin(
                    Builtin::Equal,
                    vec![self.vars.pat(&a.to_term()), self.vars.pat(&b.to_term())].into(),
                ),
                _ => return Err(bad(sx, "= takes two terms")),
            },
            "when" => return Err(sx.unsupported("`when` outside an effect")),
            "<" | ">" | "<=" | ">=" => return Err(sx.unsupported("numeric conditions")),
            _ => self.atom(sx, items)?,
        })
    }

    fn effects(&mut self, sx: &Sx, out: &mut Vec<Effect>) -> Result<()> {
        let Some(items) = sx.list() else {
            return Err(bad(sx, "an effect is a list"));
        };
        let Some(head) = items.first().and_then(Sx::sym) else {
            return Ok(());
        };
        let rest = &items[1..];
        match head.to_ascii_lowercase().as_str() {
            "and" => {
                for e in rest {
                    self.effects(e, out)?;
                }
            }
            "not" => match rest {
                [atom] => {
                    let a = atom.list().ok_or_else(|| bad(atom, "not takes an atom"))?;
                    let Cond::Atom { pred, args } = self.atom(atom, a)? else {
                        return Err(bad(atom, "not takes an atom"));
                    };
                    out.push(Effect::Del(atom_pat(pred, &args)));
                }
                _ => return Err(bad(sx, "not takes one atom")),
            },
            "forall" => match rest {
                [vars, body] => {
                    let guard = Cond::And(self.quantified(vars)?);
                    let mut inner = Vec::new();
                    self.effects(body, &mut inner)?;
                    out.push(Effect::Forall(guard, inner));
                }
                _ => return Err(bad(sx, "forall takes variables and an effect")),
            },
            "when" => match rest {
                [c, body] => {
                    let c = self.cond(c)?;
                    let mut inner = Vec::new();
                    self.effects(body, &mut inner)?;
                    out.push(Effect::When(c, inner));
                }
                _ => return Err(bad(sx, "when takes a condition and an effect")),
            },
            "increase" | "decrease" | "assign" | "scale-up" | "scale-down" => {
                return Err(sx.unsupported("numeric effects"))
            }
            _ => {
                let Cond::Atom { pred, args } = self.atom(sx, items)? else {
                    return Err(bad(sx, "an effect is an atom"));
                };
                out.push(Effect::Add(atom_pat(pred, &args)));
            }
        }
        Ok(())
    }
}

fn atom_pat(pred: Pred, args: &[Pat]) -> Pat {
    let mut items = vec![Pat::Const(Term::Sym(pred.name))];
    items.extend(args.iter().cloned());
    if items.iter().all(|p| matches!(p, Pat::Const(_))) {
        Pat::Const(Term::list(items.into_iter().map(|p| match p {
            Pat::Const(t) => t,
            _ => Term::list([]),
        })))
    } else {
        Pat::List(items.into())
    }
}

/// The task network of a method or of a problem's `:htn`: its
/// `:ordered-subtasks`, or its `:subtasks` ordered by `:ordering`.
fn network_of(vars: &mut VarTable, owner: &Sx, kw: &FxHashMap<String, &Sx>) -> Result<TaskTree> {
    match kw.get(":ordered-subtasks").or(kw.get(":ordered-tasks")) {
        Some(t) => subtasks(vars, owner, Some(t), None, true),
        None => subtasks(
            vars,
            owner,
            kw.get(":subtasks").or(kw.get(":tasks")),
            kw.get(":ordering"),
            false,
        ),
    }
}

/// The subtasks of `:ordered-subtasks`, or of `:subtasks` ordered by
/// `:ordering`, in their one total order.
fn subtasks(
    vars: &mut VarTable,
    owner: &Sx,
    tasks: Option<&&Sx>,
    ordering: Option<&&Sx>,
    ordered: bool,
) -> Result<TaskTree> {
    let Some(tasks) = tasks else {
        return Ok(TaskTree::Ordered(Vec::new()));
    };
    let items = tasks
        .list()
        .ok_or_else(|| bad(tasks, "subtasks are a list"))?;
    let entries: Vec<&Sx> = match items.first() {
        None => Vec::new(),
        Some(h) if h.is("and") => items[1..].iter().collect(),
        Some(_) => vec![*tasks],
    };
    let mut labelled: Vec<(Option<Symbol>, TaskTree)> = Vec::new();
    for e in entries {
        let parts = e.list().ok_or_else(|| bad(e, "a subtask is a list"))?;
        let (label, task) = match parts {
            [id, inner] if id.sym().is_some() && inner.list().is_some() => {
                (Some(Symbol::new(id.sym().unwrap_or(""))), inner)
            }
            _ => (None, e),
        };
        let term = task.to_term();
        if term.functor().is_none() {
            return Err(bad(task, "a subtask starts with its name"));
        }
        labelled.push((
            label,
            TaskTree::Task {
                pat: vars.pat(&term),
                immediate: false,
                span: task.span.clone(),
            },
        ));
    }
    if ordered || labelled.len() <= 1 {
        return Ok(TaskTree::Ordered(
            labelled.into_iter().map(|(_, t)| t).collect(),
        ));
    }
    // A total order: each step exactly one task has nothing left before it.
    let mut before: Vec<(Symbol, Symbol)> = Vec::new();
    if let Some(o) = ordering {
        let items = o.list().ok_or_else(|| bad(o, ":ordering is a list"))?;
        let constraints: Vec<&Sx> = match items.first() {
            None => Vec::new(),
            Some(h) if h.is("and") => items[1..].iter().collect(),
            Some(_) => vec![*o],
        };
        for c in constraints {
            match c.list() {
                Some([lt, a, b]) if lt.is("<") => before.push((
                    Symbol::new(a.sym().unwrap_or("")),
                    Symbol::new(b.sym().unwrap_or("")),
                )),
                _ => return Err(bad(c, "an ordering constraint is (< a b)")),
            }
        }
    }
    let mut left = labelled;
    let mut out = Vec::new();
    while !left.is_empty() {
        let free: Vec<usize> = (0..left.len())
            .filter(|&i| {
                let me = left[i].0;
                !before
                    .iter()
                    .any(|(a, b)| Some(*b) == me && left.iter().any(|(l, _)| *l == Some(*a)))
            })
            .collect();
        if free.len() != 1 {
            return Err(owner.unsupported(
                "partially ordered subtasks (only the total-order fragment is planned)",
            ));
        }
        out.push(left.remove(free[0]).1);
    }
    Ok(TaskTree::Ordered(out))
}

/// The `(define (KIND name) …)` form of a file: its name and its items.
fn define_form<'f>(forms: &'f [Sx], file: &str, kind: &str) -> Result<(String, &'f [Sx])> {
    let define = forms
        .iter()
        .find(|f| {
            f.list()
                .is_some_and(|i| i.first().is_some_and(|h| h.is("define")))
        })
        .ok_or_else(|| HtnError::Invalid {
            at: Span {
                file: file.into(),
                line: 1,
                column: 1,
            },
            message: format!("no (define ({kind} …)) in the file"),
        })?;
    let items = define.list().unwrap_or_default();
    let name = items
        .get(1)
        .and_then(|d| d.list())
        .and_then(|d| d.get(1))
        .and_then(Sx::sym)
        .unwrap_or(kind)
        .to_string();
    Ok((name, items))
}

/// Reads an HDDL domain.
pub fn read_hddl_domain(text: &str, file: &str) -> Result<HddlDomain> {
    let forms = read_all(text, file, Case::Fold)?;
    let (name, items) = define_form(&forms, file, "domain")?;
    let mut predicates: FxHashMap<Symbol, usize> = FxHashMap::default();
    let mut parents: FxHashMap<Symbol, Vec<Symbol>> = FxHashMap::default();
    let mut constants = Vec::new();
    let mut declared = Declarations::default();
    let mut dom = Domain {
        name,
        ..Domain::default()
    };
    let sections: Vec<&Sx> = items.iter().skip(2).collect();
    for s in &sections {
        collect_either_types(s, &mut parents)?;
    }
    for s in &sections {
        let parts = s.list().unwrap_or_default();
        let Some(kind) = parts.first().and_then(Sx::sym) else {
            continue;
        };
        match kind {
            ":types" => {
                for (t, sup) in typed_list(&parts[1..])? {
                    parents
                        .entry(Symbol::new(t.sym().unwrap_or("")))
                        .or_default()
                        .push(sup);
                }
            }
            ":constants" => {
                for (c, t) in typed_list(&parts[1..])? {
                    constants.push((Symbol::new(c.sym().unwrap_or("")), t));
                }
            }
            ":predicates" => {
                for p in &parts[1..] {
                    let pi = p.list().unwrap_or_default();
                    if let Some(n) = pi.first().and_then(Sx::sym) {
                        let types: Vec<Symbol> =
                            typed_list(&pi[1..])?.into_iter().map(|(_, t)| t).collect();
                        predicates.insert(Symbol::new(n), types.len());
                        declared.predicates.insert(Symbol::new(n), types);
                    }
                }
            }
            ":task" => {
                let n = parts
                    .get(1)
                    .and_then(Sx::sym)
                    .ok_or_else(|| bad(s, "a task needs a name"))?;
                let kw = keyword_args(&parts[2..]);
                let types: Vec<Symbol> = match kw.get(":parameters") {
                    Some(p) => typed_list(p.list().unwrap_or_default())?
                        .into_iter()
                        .map(|(_, t)| t)
                        .collect(),
                    None => Vec::new(),
                };
                dom.task_arity.insert(Symbol::new(n), types.len());
                declared.calls.insert(Symbol::new(n), types);
            }
            ":requirements" | ":method" | ":action" => {}
            ":functions" => return Err(s.unsupported("numeric fluents (:functions)")),
            ":durative-action" => return Err(s.unsupported("durative actions")),
            other => return Err(s.unsupported(format!("domain section `{other}`"))),
        }
    }
    for s in &sections {
        let parts = s.list().unwrap_or_default();
        let Some(kind) = parts.first().and_then(Sx::sym) else {
            continue;
        };
        let mut f = Formulas {
            vars: VarTable::default(),
            types: FxHashMap::default(),
            predicates: &predicates,
        };
        match kind {
            ":action" => {
                let n = parts
                    .get(1)
                    .and_then(Sx::sym)
                    .ok_or_else(|| bad(s, "an action needs a name"))?;
                let kw = keyword_args(&parts[2..]);
                let params = f.params(kw.get(":parameters"))?;
                // Arranged with type checks once every method is read.
                let pre = match kw.get(":precondition") {
                    Some(p) => f.cond(p)?,
                    None => Cond::True,
                };
                let mut effects = Vec::new();
                if let Some(e) = kw.get(":effect") {
                    f.effects(e, &mut effects)?;
                }
                // Deletions first, so that an atom both deleted and added holds.
                effects.sort_by_key(|e| !matches!(e, Effect::Del(_)));
                check_effect_vars(n, &params, &pre, &effects, &f.vars, &s.span)?;
                let name = Symbol::new(n);
                declared.op_params.insert(name, f.typed(&params));
                declared.op_vars.insert(name, std::mem::take(&mut f.types));
                dom.operators.insert(
                    name,
                    Operator {
                        name,
                        params,
                        vars: f.vars,
                        pre,
                        effects,
                        cost: Expr::Pat(Pat::Const(Term::Int(1))),
                        internal: false,
                        span: s.span.clone(),
                    },
                );
            }
            ":method" => {
                let n = parts
                    .get(1)
                    .and_then(Sx::sym)
                    .ok_or_else(|| bad(s, "a method needs a name"))?;
                let kw = keyword_args(&parts[2..]);
                let params = f.params(kw.get(":parameters"))?;
                let task = kw
                    .get(":task")
                    .ok_or_else(|| bad(s, "a method needs a :task"))?;
                let tparts = task.list().unwrap_or_default();
                let tname = tparts
                    .first()
                    .and_then(Sx::sym)
                    .ok_or_else(|| bad(task, "a task starts with its name"))?;
                let head: Vec<Pat> = tparts[1..]
                    .iter()
                    .map(|a| f.vars.pat(&a.to_term()))
                    .collect();
                let pre = match kw.get(":precondition") {
                    Some(p) => f.cond(p)?,
                    None => Cond::True,
                };
                // Constraints on the method's variables hold like its
                // precondition; arranging puts them after what binds them.
                let pre = match kw.get(":constraints") {
                    Some(c) => Cond::And(vec![pre, f.constraint(c)?]),
                    None => pre,
                };
                let tree = network_of(&mut f.vars, s, &kw)?;
                // Typed when its precondition is arranged, once atoms are
                // lifted into it from its subtasks.
                let typed = f.typed(&params);
                let tsym = Symbol::new(tname);
                match dom.task_arity.get(&tsym) {
                    Some(&a) if a != head.len() => {
                        return Err(HtnError::Arity {
                            at: task.span.clone(),
                            name: tname.into(),
                            expected: a,
                            got: head.len(),
                        })
                    }
                    None => {
                        return Err(HtnError::UndefinedTask {
                            at: task.span.clone(),
                            task: tname.into(),
                        })
                    }
                    _ => {}
                }
                let name = Symbol::new(n);
                let methods = dom.methods.entry(tsym).or_default();
                declared.method_params.insert((tsym, methods.len()), typed);
                declared
                    .method_vars
                    .insert((tsym, methods.len()), std::mem::take(&mut f.types));
                methods.push(Method {
                    task: tsym,
                    name,
                    params: head,
                    vars: f.vars,
                    branches: vec![Branch {
                        name,
                        pre,
                        tasks: tree,
                    }],
                    span: s.span.clone(),
                });
            }
            _ => {}
        }
    }
    for ms in dom.methods.values() {
        for m in ms {
            validate_tasks(&dom, &m.branches[0].tasks)?;
        }
    }
    let mut supertypes = FxHashMap::default();
    let all_types: Vec<Symbol> = parents
        .keys()
        .copied()
        .chain([Symbol::new("object")])
        .collect();
    for t in all_types {
        let mut seen = vec![t];
        let mut i = 0;
        while i < seen.len() {
            for p in parents.get(&seen[i]).cloned().unwrap_or_default() {
                if !seen.contains(&p) {
                    seen.push(p);
                }
            }
            i += 1;
        }
        supertypes.insert(t, seen);
    }
    let call_types = declared.finish_preconditions(&mut dom, &supertypes);
    Ok(HddlDomain {
        domain: dom,
        call_types,
        supertypes,
        constants,
    })
}

/// What an HDDL domain declares about types, gathered while it is read.
#[derive(Default)]
struct Declarations {
    /// Argument types of each predicate.
    predicates: FxHashMap<Symbol, Vec<Symbol>>,
    /// Argument types of each task, and (once finished) each action.
    calls: FxHashMap<Symbol, Vec<Symbol>>,
    /// Every variable's type, per action.
    op_vars: FxHashMap<Symbol, VarTypes>,
    /// Every variable's type, per method (task, position among its methods).
    method_vars: FxHashMap<(Symbol, usize), VarTypes>,
    /// The typed parameters of each action.
    op_params: FxHashMap<Symbol, Vec<(u32, Symbol)>>,
    /// The typed parameters of each method.
    method_params: FxHashMap<(Symbol, usize), Vec<(u32, Symbol)>>,
}

impl Declarations {
    /// Gives every action and method its final precondition: the atoms
    /// lifted into it from its subtasks, and the type checks its
    /// declarations do not already guarantee, in the order `arrange` sets.
    /// Returns the argument types of every task and action.
    fn finish_preconditions(
        mut self,
        dom: &mut Domain,
        supertypes: &FxHashMap<Symbol, Vec<Symbol>>,
    ) -> FxHashMap<Symbol, Vec<Symbol>> {
        let mut lifted = crate::lift::lifted_atoms(
            dom,
            &crate::lift::Typing {
                supertypes,
                operators: &self.op_vars,
                methods: &self.method_vars,
            },
        );
        let typing = Arranging {
            supertypes,
            signatures: &self.predicates,
        };
        // An action's parameter needs no check when every method calling it
        // passes a variable declared of its type or narrower.
        let mut op_checked: FxHashMap<Symbol, Vec<bool>> = FxHashMap::default();
        for (task, methods) in &dom.methods {
            for (at, m) in methods.iter().enumerate() {
                let types = self.method_vars.get(&(*task, at));
                m.branches[0].tasks.visit_tasks(&mut |call, _| {
                    let Some(op) = call.functor().and_then(|n| dom.operators.get(&n)) else {
                        return;
                    };
                    let typed = self.op_params.get(&op.name);
                    let args = crate::lift::atom_parts(call)
                        .map(|(_, a)| a)
                        .unwrap_or_default();
                    let known = op_checked
                        .entry(op.name)
                        .or_insert_with(|| vec![true; op.params.len()]);
                    for (i, ok) in known.iter_mut().enumerate() {
                        let want = op.params.get(i).and_then(|p| match p {
                            Pat::Var(v) => typed?.iter().find(|(w, _)| w == v).map(|(_, t)| *t),
                            _ => None,
                        });
                        let given = match args.get(i) {
                            Some(Pat::Var(w)) => types.and_then(|t| t.get(w)).copied(),
                            _ => None,
                        };
                        *ok &= match (given, want) {
                            (Some(g), Some(w)) => typing.within(g, w),
                            (_, None) => true,
                            (None, Some(_)) => false,
                        };
                    }
                });
            }
        }
        for op in dom.operators.values_mut() {
            let typed = self.op_params.remove(&op.name).unwrap_or_default();
            let declared: Option<Vec<Symbol>> = op
                .params
                .iter()
                .map(|p| match p {
                    Pat::Var(v) => typed.iter().find(|(w, _)| w == v).map(|(_, t)| *t),
                    _ => None,
                })
                .collect();
            self.calls
                .entry(op.name)
                .or_insert(declared.unwrap_or_default());
            let known = op_checked.get(&op.name);
            let arriving: Vec<(u32, bool)> = op
                .params
                .iter()
                .enumerate()
                .filter_map(|(i, p)| match p {
                    Pat::Var(v) => Some((*v, known.is_some_and(|k| k[i]))),
                    _ => None,
                })
                .collect();
            let written = std::mem::replace(&mut op.pre, Cond::True);
            op.pre = typing.arrange(written, Vec::new(), &arriving, &typed);
        }
        for (task, methods) in dom.methods.iter_mut() {
            let declared = self.calls.get(task);
            for (at, m) in methods.iter_mut().enumerate() {
                let key = (*task, at);
                let typed = self.method_params.remove(&key).unwrap_or_default();
                let arriving: Vec<(u32, bool)> = m
                    .params
                    .iter()
                    .enumerate()
                    .filter_map(|(i, p)| match p {
                        Pat::Var(v) => {
                            let mine = typed.iter().find(|(w, _)| w == v).map(|(_, t)| *t);
                            let theirs = declared.and_then(|d| d.get(i)).copied();
                            Some((
                                *v,
                                match (theirs, mine) {
                                    (Some(t), Some(m)) => typing.within(t, m),
                                    (_, None) => true,
                                    (None, Some(_)) => false,
                                },
                            ))
                        }
                        _ => None,
                    })
                    .collect();
                let branch = &mut m.branches[0];
                let written = std::mem::replace(&mut branch.pre, Cond::True);
                branch.pre = typing.arrange(
                    written,
                    lifted.remove(&key).unwrap_or_default(),
                    &arriving,
                    &typed,
                );
            }
        }
        self.calls
    }
}

/// True when every object of type `a` is of type `b`.
fn within(supertypes: &FxHashMap<Symbol, Vec<Symbol>>, a: Symbol, b: Symbol) -> bool {
    a == b || b.as_str() == "object" || supertypes.get(&a).is_some_and(|s| s.contains(&b))
}

/// What arranging a precondition needs to know of the domain's types.
struct Arranging<'a> {
    supertypes: &'a FxHashMap<Symbol, Vec<Symbol>>,
    /// Declared argument types of predicates.
    signatures: &'a FxHashMap<Symbol, Vec<Symbol>>,
}

impl Arranging<'_> {
    fn within(&self, a: Symbol, b: Symbol) -> bool {
        within(self.supertypes, a, b)
    }

    /// A precondition as one conjunction in an order the left-to-right
    /// prover answers correctly and soon: the type checks of parameters that
    /// arrive bound; each atom (which binds), then the type checks of the
    /// parameters it bound; type guards enumerating the parameters nothing
    /// bound; then the tests (negations, equalities, quantifiers) on what is
    /// bound. HDDL conjunctions mean the same in any order. A parameter's
    /// declared type always holds: its check is left out only where the
    /// declarations already guarantee it (`arriving` says so for parameters
    /// bound on arrival; an atom declared over the type or a narrower one
    /// guarantees it for what it binds).
    fn arrange(
        &self,
        written: Cond,
        lifted: Vec<Cond>,
        arriving: &[(u32, bool)],
        typed: &[(u32, Symbol)],
    ) -> Cond {
        fn flatten(c: Cond, out: &mut Vec<Cond>) {
            match c {
                Cond::And(cs) => cs.into_iter().for_each(|c| flatten(c, out)),
                Cond::True => {}
                c => out.push(c),
            }
        }
        let object = Symbol::new("object");
        let type_of = |v: u32| typed.iter().find(|(w, _)| *w == v).map(|(_, t)| *t);
        let mut all = Vec::new();
        flatten(written, &mut all);
        let (mut atoms, tests): (Vec<Cond>, Vec<Cond>) = all
            .into_iter()
            .partition(|c| matches!(c, Cond::Atom { .. }));
        atoms.extend(lifted);
        let mut out = Vec::new();
        let mut bound: FxHashSet<u32> = FxHashSet::default();
        for &(v, known) in arriving {
            bound.insert(v);
            match type_of(v) {
                Some(t) if !known && t != object => out.push(type_atom(t, Pat::Var(v))),
                _ => {}
            }
        }
        for atom in atoms {
            let mut fresh: Vec<(u32, bool)> = Vec::new();
            if let Cond::Atom { pred, args } = &atom {
                let declared = self.signatures.get(&pred.name);
                for (i, a) in args.iter().enumerate() {
                    let Pat::Var(v) = a else { continue };
                    if bound.contains(v) {
                        continue;
                    }
                    let sure = match (declared.and_then(|d| d.get(i)), type_of(*v)) {
                        (_, None) => true,
                        (Some(d), Some(t)) => self.within(*d, t),
                        (None, Some(t)) => t == object,
                    };
                    match fresh.iter_mut().find(|(w, _)| w == v) {
                        Some(f) => f.1 |= sure,
                        None => fresh.push((*v, sure)),
                    }
                }
            }
            out.push(atom);
            for (v, sure) in fresh {
                bound.insert(v);
                if let (false, Some(t)) = (sure, type_of(v)) {
                    out.push(type_atom(t, Pat::Var(v)));
                }
            }
        }
        for &(v, ty) in typed {
            if !bound.contains(&v) {
                out.push(type_atom(ty, Pat::Var(v)));
            }
        }
        out.extend(tests);
        match out.len() {
            0 => Cond::True,
            1 => out.pop().unwrap_or(Cond::True),
            _ => Cond::And(out),
        }
    }
}

impl HddlDomain {
    /// Every initial task's arguments are objects of the types its task or
    /// action declares: the planner relies on declared types.
    fn check_argument_types(&self, tasks: &TaskTree, objects: &[(Symbol, Symbol)]) -> Result<()> {
        let type_of: FxHashMap<Symbol, Symbol> = objects.iter().copied().collect();
        let mut problem = Ok(());
        tasks.visit_tasks(&mut |pat, span| {
            let (Pat::Const(task), Ok(())) = (pat, &problem) else {
                return;
            };
            let Some(declared) = task.functor().and_then(|n| self.call_types.get(&n)) else {
                return;
            };
            for (arg, want) in task.args().iter().zip(declared) {
                let message = match arg.as_sym().map(|o| (o, type_of.get(&o))) {
                    Some((_, Some(&have))) if within(&self.supertypes, have, *want) => continue,
                    Some((o, Some(have))) => format!("in {task}, {o} is a {have}, not a {want}"),
                    Some((o, None)) => format!("in {task}, {o} is not an object of the problem"),
                    None => format!("in {task}, {arg} is not an object"),
                };
                problem = Err(HtnError::Invalid {
                    at: span.clone(),
                    message,
                });
                return;
            }
        });
        problem
    }

    fn type_facts(
        &self,
        object: Symbol,
        ty: Symbol,
        seen: &mut FxHashSet<Term>,
        out: &mut Vec<Term>,
    ) {
        let sups = self
            .supertypes
            .get(&ty)
            .cloned()
            .unwrap_or_else(|| vec![ty, Symbol::new("object")]);
        for t in sups {
            let f = Term::list([Term::sym(TYPE_PRED), Term::Sym(t), Term::Sym(object)]);
            if seen.insert(f.clone()) {
                out.push(f);
            }
        }
    }

    /// Reads an HDDL problem for this domain.
    pub fn read_problem(&self, text: &str, file: &str) -> Result<Problem> {
        let forms = read_all(text, file, Case::Fold)?;
        let (name, items) = define_form(&forms, file, "problem")?;
        let mut facts = Vec::new();
        let mut objects: Vec<(Symbol, Symbol)> = self.constants.clone();
        let mut tasks = TaskTree::Ordered(Vec::new());
        let mut goal = None;
        let no_preds = FxHashMap::default();
        for s in items.iter().skip(2) {
            let parts = s.list().unwrap_or_default();
            let Some(kind) = parts.first().and_then(Sx::sym) else {
                continue;
            };
            match kind {
                ":domain" | ":requirements" => {}
                ":objects" => {
                    for (o, t) in typed_list(&parts[1..])? {
                        objects.push((Symbol::new(o.sym().unwrap_or("")), t));
                    }
                }
                ":init" => {
                    for f in &parts[1..] {
                        let t = f.to_term();
                        if f.list().and_then(|l| l.first()).is_some_and(|h| h.is("=")) {
                            return Err(f.unsupported("numeric initial values"));
                        }
                        if !t.is_ground() || t.functor().is_none() {
                            return Err(bad(f, format!("not a ground atom: {t}")));
                        }
                        facts.push(t);
                    }
                }
                ":htn" => {
                    let kw = keyword_args(&parts[1..]);
                    if kw
                        .get(":parameters")
                        .and_then(|p| p.list())
                        .is_some_and(|p| !p.is_empty())
                    {
                        return Err(s.unsupported("parameters of the initial task network"));
                    }
                    let mut vars = VarTable::default();
                    tasks = network_of(&mut vars, s, &kw)?;
                    if !vars.is_empty() {
                        return Err(bad(s, "the initial tasks must be ground"));
                    }
                }
                ":goal" => {
                    let mut f = Formulas {
                        vars: VarTable::default(),
                        types: FxHashMap::default(),
                        predicates: &no_preds,
                    };
                    let c = f.cond(
                        parts
                            .get(1)
                            .ok_or_else(|| bad(s, ":goal needs a condition"))?,
                    )?;
                    goal = Some((c, f.vars));
                }
                ":constraints" => return Err(s.unsupported("problem :constraints")),
                ":metric" => return Err(s.unsupported(":metric")),
                other => return Err(s.unsupported(format!("problem section `{other}`"))),
            }
        }
        validate_tasks(&self.domain, &tasks)?;
        self.check_argument_types(&tasks, &objects)?;
        let mut typed = Vec::new();
        let mut seen = FxHashSet::default();
        for (o, t) in objects {
            self.type_facts(o, t, &mut seen, &mut typed);
        }
        typed.extend(facts);
        Ok(Problem {
            name,
            domain: self.domain.name.clone(),
            facts: typed,
            tasks,
            goal,
        })
    }
}

/// True when the text looks like HDDL (`(define (domain …))` or `(define (problem …))`).
pub fn looks_like_hddl(text: &str) -> bool {
    let lower = text.to_ascii_lowercase();
    lower.contains("(define") && !lower.contains("defdomain") && !lower.contains("defproblem")
}
