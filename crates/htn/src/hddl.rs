//! The HDDL reader: the total-order fragment of the IPC 2020 HTN track.
//! Types become `(:type T x)` facts; a method's parameters that nothing
//! else binds range over the objects of their type.

use candor_kb::{Builtin, Pred, Symbol, Term};
use rustc_hash::{FxHashMap, FxHashSet};

use crate::compile::{cond_vars, unbound_in_effects};
use crate::domain::{Branch, Cond, Domain, Effect, Expr, Method, Operator, Problem, TaskTree};
use crate::error::{HtnError, Result, Span};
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
            if t.list().is_some() {
                return Err(t.unsupported("`either` types"));
            }
            let ty = Symbol::new(t.sym().unwrap_or("object"));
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

    fn quantified(&mut self, vars: &Sx) -> Result<Vec<Cond>> {
        let items = vars
            .list()
            .ok_or_else(|| bad(vars, "quantified variables are a list"))?;
        let mut guards = Vec::new();
        for (name, ty) in typed_list(items)? {
            let p = self.vars.pat(&name.to_term());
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

/// Reads an HDDL domain.
pub fn read_hddl_domain(text: &str, file: &str) -> Result<HddlDomain> {
    let forms = read_all(text, file, Case::Fold)?;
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
            message: "no (define (domain …)) in the file".into(),
        })?;
    let items = define.list().unwrap_or_default();
    let name = items
        .get(1)
        .and_then(|d| d.list())
        .and_then(|d| d.get(1))
        .and_then(Sx::sym)
        .unwrap_or("domain")
        .to_string();
    let mut predicates: FxHashMap<Symbol, usize> = FxHashMap::default();
    let mut parents: FxHashMap<Symbol, Vec<Symbol>> = FxHashMap::default();
    let mut constants = Vec::new();
    let mut dom = Domain {
        name,
        ..Domain::default()
    };
    let sections: Vec<&Sx> = items.iter().skip(2).collect();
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
                        predicates.insert(Symbol::new(n), typed_list(&pi[1..])?.len());
                    }
                }
            }
            ":task" => {
                let n = parts
                    .get(1)
                    .and_then(Sx::sym)
                    .ok_or_else(|| bad(s, "a task needs a name"))?;
                let kw = keyword_args(&parts[2..]);
                let count = match kw.get(":parameters") {
                    Some(p) => typed_list(p.list().unwrap_or_default())?.len(),
                    None => 0,
                };
                dom.task_arity.insert(Symbol::new(n), count);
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
                let pre = match kw.get(":precondition") {
                    Some(p) => order_conjunction(Vec::new(), f.cond(p)?),
                    None => Cond::True,
                };
                let mut effects = Vec::new();
                if let Some(e) = kw.get(":effect") {
                    f.effects(e, &mut effects)?;
                }
                // Deletions first, so that an atom both deleted and added holds.
                effects.sort_by_key(|e| !matches!(e, Effect::Del(_)));
                let mut bound = FxHashSet::default();
                params.iter().for_each(|p| {
                    p.visit_vars(&mut |v| {
                        bound.insert(v);
                    })
                });
                cond_vars(&pre, &mut bound);
                if let Some(v) = unbound_in_effects(&effects, &bound) {
                    return Err(HtnError::UnboundEffect {
                        at: s.span.clone(),
                        operator: n.into(),
                        var: f.vars.name(v).to_string(),
                    });
                }
                let name = Symbol::new(n);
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
                if kw.contains_key(":constraints") {
                    return Err(s.unsupported("method :constraints"));
                }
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
                let (tasks, ordering, ordered) =
                    if let Some(t) = kw.get(":ordered-subtasks").or(kw.get(":ordered-tasks")) {
                        (Some(t), None, true)
                    } else {
                        (
                            kw.get(":subtasks").or(kw.get(":tasks")),
                            kw.get(":ordering"),
                            false,
                        )
                    };
                let tree = subtasks(&mut f.vars, s, tasks, ordering, ordered)?;
                // Parameters that neither the task nor a positive atom binds range over their type.
                let mut bound = FxHashSet::default();
                head.iter().for_each(|p| {
                    p.visit_vars(&mut |v| {
                        bound.insert(v);
                    })
                });
                positive_vars(&pre, &mut bound);
                let mut guards = Vec::new();
                for p in &params {
                    if let Pat::Var(v) = p {
                        if !bound.contains(v) {
                            guards.push(type_atom(
                                f.types.get(v).copied().unwrap_or(Symbol::new("object")),
                                p.clone(),
                            ));
                        }
                    }
                }
                let pre = order_conjunction(guards, pre);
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
                dom.methods.entry(tsym).or_default().push(Method {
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
    Ok(HddlDomain {
        domain: dom,
        supertypes,
        constants,
    })
}

/// A precondition as one conjunction in an order the left-to-right prover
/// answers correctly: atoms (which bind), then type guards for what they
/// leave unbound, then the tests
/// (negations, equalities, quantifiers) on what they bound. HDDL
/// conjunctions mean the same in any order.
fn order_conjunction(guards: Vec<Cond>, pre: Cond) -> Cond {
    fn flatten(c: Cond, out: &mut Vec<Cond>) {
        match c {
            Cond::And(cs) => cs.into_iter().for_each(|c| flatten(c, out)),
            Cond::True => {}
            c => out.push(c),
        }
    }
    let mut all = Vec::new();
    flatten(pre, &mut all);
    let (binding, tests): (Vec<Cond>, Vec<Cond>) = all
        .into_iter()
        .partition(|c| matches!(c, Cond::Atom { .. }));
    let mut out = binding;
    out.extend(guards);
    out.extend(tests);
    match out.len() {
        0 => Cond::True,
        1 => out.pop().unwrap_or(Cond::True),
        _ => Cond::And(out),
    }
}

fn positive_vars(c: &Cond, out: &mut FxHashSet<u32>) {
    match c {
        Cond::Atom { args, .. } => args.iter().for_each(|p| {
            p.visit_vars(&mut |v| {
                out.insert(v);
            })
        }),
        Cond::And(cs) => cs.iter().for_each(|c| positive_vars(c, out)),
        _ => {}
    }
}

impl HddlDomain {
    fn type_facts(&self, object: Symbol, ty: Symbol, out: &mut Vec<Term>) {
        let sups = self
            .supertypes
            .get(&ty)
            .cloned()
            .unwrap_or_else(|| vec![ty, Symbol::new("object")]);
        for t in sups {
            let f = Term::list([Term::sym(TYPE_PRED), Term::Sym(t), Term::Sym(object)]);
            if !out.contains(&f) {
                out.push(f);
            }
        }
    }

    /// Reads an HDDL problem for this domain.
    pub fn read_problem(&self, text: &str, file: &str) -> Result<Problem> {
        let forms = read_all(text, file, Case::Fold)?;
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
                message: "no (define (problem …)) in the file".into(),
            })?;
        let items = define.list().unwrap_or_default();
        let name = items
            .get(1)
            .and_then(|d| d.list())
            .and_then(|d| d.get(1))
            .and_then(Sx::sym)
            .unwrap_or("problem")
            .to_string();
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
                    let (t, o, ordered) =
                        if let Some(t) = kw.get(":ordered-subtasks").or(kw.get(":ordered-tasks")) {
                            (Some(t), None, true)
                        } else {
                            (
                                kw.get(":subtasks").or(kw.get(":tasks")),
                                kw.get(":ordering"),
                                false,
                            )
                        };
                    tasks = subtasks(&mut vars, s, t, o, ordered)?;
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
        let mut typed = Vec::new();
        for (o, t) in objects {
            self.type_facts(o, t, &mut typed);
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
