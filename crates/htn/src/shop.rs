//! The SHOP3 reader: `defdomain`, `defproblem` and `make-problem` forms,
//! found wherever they sit inside the Lisp around them.

use candor_kb::{Pred, Symbol, Term};
use rustc_hash::FxHashSet;

use crate::compile::{check_effect_vars, Compiler};
use crate::domain::{Axiom, Branch, Cond, Domain, Expr, Method, Operator, Problem, TaskTree};
use crate::error::{HtnError, Result};
use crate::pattern::Pat;
use crate::sexpr::{read_all, Case, Sx, SxKind};
use crate::validate::validate_tasks;

/// Everything a SHOP file defines.
#[derive(Debug, Default)]
pub struct ShopFile {
    /// Its domains, in order.
    pub domains: Vec<Domain>,
    /// Its problems, in order.
    pub problems: Vec<Problem>,
}

/// Reads the domains and problems in SHOP3 text. `file` names it in errors.
pub fn read_shop(text: &str, file: &str, case: Case) -> Result<ShopFile> {
    let forms = read_all(text, file, case)?;
    let mut out = ShopFile::default();
    for form in &forms {
        collect(form, &mut out)?;
    }
    Ok(out)
}

fn collect(form: &Sx, out: &mut ShopFile) -> Result<()> {
    let Some(items) = form.list() else {
        return Ok(());
    };
    match items.first() {
        Some(h) if h.is("defdomain") => out.domains.push(domain(form, &items[1..])?),
        Some(h) if h.is("defproblem") || h.is("make-problem") => {
            out.problems.push(problem(form, &items[1..])?)
        }
        _ => {
            for item in items {
                collect(item, out)?;
            }
        }
    }
    Ok(())
}

fn name_of(sx: &Sx) -> Option<String> {
    match &sx.kind {
        SxKind::Sym(s) => Some(s.clone()),
        SxKind::List(items) => items.first().and_then(Sx::sym).map(str::to_string),
        _ => None,
    }
}

fn domain(form: &Sx, args: &[Sx]) -> Result<Domain> {
    let (Some(name), Some(body)) = (args.first().and_then(name_of), args.get(1)) else {
        return Err(form.invalid("defdomain takes a name and a list of items"));
    };
    let Some(items) = body.list() else {
        return Err(body.invalid("the body of defdomain is a list of items"));
    };
    let mut defined = FxHashSet::default();
    for item in items {
        let parts = item.list().unwrap_or_default();
        if parts.first().is_some_and(|h| h.is(":-")) {
            if let Some(head) = parts.get(1) {
                if let Some(pred) = Pred::of(&head.to_term()) {
                    defined.insert(pred);
                }
            }
        }
    }
    let mut dom = Domain {
        name,
        ..Domain::default()
    };
    for item in items {
        let Some(parts) = item.list() else {
            return Err(item.invalid("a domain item is a list"));
        };
        let Some(kind) = parts.first().and_then(Sx::sym) else {
            return Err(item.invalid("a domain item starts with :operator, :method or :-"));
        };
        match kind.to_ascii_lowercase().as_str() {
            ":operator" => {
                let op = operator(item, &parts[1..], &defined)?;
                if dom.operators.contains_key(&op.name) {
                    return Err(item.invalid(format!("operator `{}` is defined twice", op.name)));
                }
                dom.operators.insert(op.name, op);
            }
            ":method" => {
                let m = method(item, &parts[1..], &defined, dom.methods.len())?;
                let arity = m.params.len();
                match dom.task_arity.get(&m.task) {
                    Some(&a) if a != arity => {
                        return Err(HtnError::Arity {
                            at: item.span.clone(),
                            name: m.task.to_string(),
                            expected: a,
                            got: arity,
                        })
                    }
                    _ => {
                        dom.task_arity.insert(m.task, arity);
                    }
                }
                dom.methods.entry(m.task).or_default().push(m);
            }
            ":-" => {
                let (pred, ax) = axiom(item, &parts[1..], &defined)?;
                dom.axioms.entry(pred).or_default().push(ax);
            }
            other => return Err(item.unsupported(format!("SHOP domain item `{other}`"))),
        }
    }
    for methods in dom.methods.values() {
        for m in methods {
            for b in &m.branches {
                validate_tasks(&dom, &b.tasks)?;
            }
        }
    }
    Ok(dom)
}

fn head_of(c: &mut Compiler, sx: &Sx) -> Result<(Symbol, Vec<Pat>)> {
    let Some(items) = sx.list().filter(|i| !i.is_empty()) else {
        return Err(sx.invalid("a head is a list that starts with a name"));
    };
    let Some(name) = items[0].sym() else {
        return Err(items[0].invalid("a head starts with a name"));
    };
    Ok((
        Symbol::new(name),
        items[1..].iter().map(|a| c.pat(a)).collect(),
    ))
}

fn operator(item: &Sx, parts: &[Sx], defined: &FxHashSet<Pred>) -> Result<Operator> {
    let mut c = Compiler::new(defined);
    let cost_last = |s: &Sx| !matches!(s.kind, SxKind::List(_));
    let (head, pre, del, add, cost) = match parts {
        [h, d, a] => (h, None, d, a, None),
        [h, d, a, cost] if cost_last(cost) => (h, None, d, a, Some(cost)),
        [h, p, d, a] => (h, Some(p), d, a, None),
        [h, p, d, a, cost] => (h, Some(p), d, a, Some(cost)),
        _ => {
            return Err(item.invalid(
                "an operator is (:operator head [precondition] deletions additions [cost])",
            ))
        }
    };
    let (name, params) = head_of(&mut c, head)?;
    if !name.as_str().starts_with('!') {
        return Err(head.invalid(format!("operator names start with `!`: `{name}`")));
    }
    let pre = match pre {
        Some(p) => c.shop_cond(p)?,
        None => Cond::True,
    };
    let mut effects = c.shop_effects(del, false)?;
    effects.extend(c.shop_effects(add, true)?);
    let cost = match cost {
        Some(sx) => c.expr(sx)?,
        None => Expr::Pat(Pat::Const(Term::Int(1))),
    };
    check_effect_vars(name.as_str(), &params, &pre, &effects, &c.vars, &item.span)?;
    Ok(Operator {
        internal: name.as_str().starts_with("!!"),
        name,
        params,
        vars: c.vars,
        pre,
        effects,
        cost,
        span: item.span.clone(),
    })
}

fn method(item: &Sx, parts: &[Sx], defined: &FxHashSet<Pred>, count: usize) -> Result<Method> {
    let mut c = Compiler::new(defined);
    let Some((head, mut rest)) = parts.split_first() else {
        return Err(item.invalid("a method needs a head"));
    };
    let (task, params) = head_of(&mut c, head)?;
    let mut branches = Vec::new();
    while !rest.is_empty() {
        let name = match &rest[0].kind {
            SxKind::Sym(s) if !s.eq_ignore_ascii_case("nil") => {
                rest = &rest[1..];
                Symbol::new(s)
            }
            _ => Symbol::new(&format!("{task}-{}-{}", count, branches.len())),
        };
        let [pre, tasks, more @ ..] = rest else {
            return Err(item.invalid(format!(
                "method branch `{name}` needs a precondition and a task list"
            )));
        };
        branches.push(Branch {
            name,
            pre: c.shop_cond(pre)?,
            tasks: c.shop_tasks(tasks)?,
        });
        rest = more;
    }
    if branches.is_empty() {
        return Err(item.invalid("a method needs at least one branch"));
    }
    Ok(Method {
        task,
        name: branches[0].name,
        params,
        vars: c.vars,
        branches,
        span: item.span.clone(),
    })
}

fn axiom(item: &Sx, parts: &[Sx], defined: &FxHashSet<Pred>) -> Result<(Pred, Axiom)> {
    let mut c = Compiler::new(defined);
    let Some((head, mut rest)) = parts.split_first() else {
        return Err(item.invalid("an axiom needs a head"));
    };
    let term = head.to_term();
    let Some(pred) = Pred::of(&term) else {
        return Err(head.invalid("an axiom's head is a list that starts with a name"));
    };
    let params = head.list().unwrap_or_default()[1..]
        .iter()
        .map(|a| c.pat(a))
        .collect();
    let mut branches = Vec::new();
    if rest.is_empty() {
        branches.push(Cond::True);
    }
    while !rest.is_empty() {
        if matches!(&rest[0].kind, SxKind::Sym(s) if !s.eq_ignore_ascii_case("nil")) {
            rest = &rest[1..];
        }
        let Some((body, more)) = rest.split_first() else {
            return Err(item.invalid("an axiom branch name needs a body after it"));
        };
        branches.push(c.shop_cond(body)?);
        rest = more;
    }
    Ok((
        pred,
        Axiom {
            params,
            vars: c.vars,
            branches,
            label: Symbol::new("axiom"),
        },
    ))
}

fn problem(form: &Sx, args: &[Sx]) -> Result<Problem> {
    let (name, domain, facts, tasks) = match args {
        [n, d, f, t, ..] if !matches!(d.kind, SxKind::List(_)) => (n, name_of(d), f, t),
        [n, f, t] => (n, None, f, t),
        _ => return Err(form.invalid("defproblem takes a name, a domain, facts and tasks")),
    };
    let Some(name) = name_of(name) else {
        return Err(form.invalid("a problem needs a name"));
    };
    let Some(facts) = facts.list() else {
        return Err(facts.invalid("the initial state is a list of atoms"));
    };
    let mut state = Vec::new();
    for f in facts {
        let t = f.to_term();
        if !t.is_ground() || t.functor().is_none() {
            return Err(f.invalid(format!("not a ground atom: {t}")));
        }
        state.push(t);
    }
    let defined = FxHashSet::default();
    let mut c = Compiler::new(&defined);
    let tasks = match c.shop_tasks(tasks)? {
        // A problem's plain task list is ordered, as in SHOP.
        t @ TaskTree::Task { .. } => TaskTree::Ordered(vec![t]),
        t => t,
    };
    if !c.vars.is_empty() {
        return Err(form.invalid("a problem's tasks must be ground"));
    }
    Ok(Problem {
        name,
        domain: domain.unwrap_or_default(),
        facts: state,
        tasks,
        goal: None,
    })
}
