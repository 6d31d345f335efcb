//! Answering preconditions over the state: atoms against facts and axioms
//! (the domain's and the knowledge base's rules), with the logical forms,
//! `:first`, `:sort-by`, `assign`, Lisp-style `eval` and the knowledge-base
//! built-ins. Each answer records the facts that licensed it.

use std::ops::ControlFlow;

use candor_kb::builtin::{self, Arithmetic};
use candor_kb::{Builtin, Comparison, Operation, Pred, Symbol, Term};

use crate::domain::{Axiom, Cond, Domain, Expr, Fun};
use crate::limits::Budget;
use crate::pattern::{Env, Pat, Slot};
use crate::state::State;
use crate::tables::Tables;

type Flow = ControlFlow<()>;

/// A fact that licensed a step, with its provenance label.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Support {
    /// The ground fact or derived atom.
    pub fact: Term,
    /// Where it came from: the knowledge base's source label, `axiom`, a
    /// rule's label, or `Plan step` for facts the plan itself made true.
    pub label: Symbol,
}

/// One answer: the bindings it made and the facts it used.
#[derive(Clone, Debug)]
pub struct Answer {
    /// Bindings to replay with `Env::restore`.
    pub bindings: Vec<(u32, Slot)>,
    /// The facts used.
    pub support: Vec<Support>,
}

/// Proves conditions against one state.
pub struct Prover<'a> {
    domain: &'a Domain,
    state: &'a State,
    /// The variable bindings.
    pub env: Env,
    /// The facts used by the proof in progress.
    pub support: Vec<Support>,
    depth: u32,
    /// Goals tried, for the planner's limits.
    pub steps: u64,
    tables: Option<&'a Tables>,
    /// Whether answers record the facts they used; off inside negations,
    /// whose facts are never kept.
    recording: bool,
    /// The search's limits, which proofs count against.
    budget: Option<&'a Budget>,
    /// The rules being expanded, outermost first: what was growing when a
    /// limit stops a proof.
    open_rules: Vec<Pred>,
}

const MAX_AXIOM_DEPTH: u32 = 400;

impl<'a> Prover<'a> {
    /// A prover over `state` with the axioms of `domain`.
    pub fn new(domain: &'a Domain, state: &'a State) -> Prover<'a> {
        Prover {
            domain,
            state,
            env: Env::default(),
            support: Vec::new(),
            depth: 0,
            steps: 0,
            tables: None,
            recording: true,
            budget: None,
            open_rules: Vec::new(),
        }
    }

    /// The same prover, counting its steps against `budget` and stopping
    /// (with no further answers) when a limit is reached.
    pub fn with_budget(mut self, budget: &'a Budget) -> Prover<'a> {
        self.budget = Some(budget);
        self
    }

    /// True when the budget this prover counts against has run out; its
    /// answers since then are incomplete and must not be used.
    pub fn stopped(&self) -> bool {
        self.budget.is_some_and(Budget::stopped)
    }

    fn out_of_budget(&self) -> bool {
        let Some(b) = self.budget else { return false };
        if !b.step() {
            return false;
        }
        if self.open_rules.is_empty() {
            // No rule is open: what grew is the search around this proof.
            return true;
        }
        b.note_growing(|| {
            let mut counts: Vec<(Pred, usize)> = Vec::new();
            for p in &self.open_rules {
                match counts.iter_mut().find(|(q, _)| q == p) {
                    Some((_, n)) => *n += 1,
                    None => counts.push((*p, 1)),
                }
            }
            let (p, n) = counts
                .iter()
                .max_by_key(|(_, n)| *n)
                .copied()
                .unwrap_or((self.open_rules[0], 0));
            format!(
                "the rule for `{}/{}` ({n} of {} open rule applications)",
                p.name.as_str(),
                p.arity,
                self.open_rules.len()
            )
        });
        true
    }

    /// A prover that reuses the answers of static derived predicates from `tables`.
    pub fn with_tables(domain: &'a Domain, state: &'a State, tables: &'a Tables) -> Prover<'a> {
        Prover {
            tables: Some(tables),
            ..Prover::new(domain, state)
        }
    }

    /// Every answer of `cond` in the frame at `base`, in order; stops after `limit`.
    pub fn answers(&mut self, cond: &Cond, base: u32, limit: usize) -> Vec<Answer> {
        self.answers_after(cond, base, 0, limit)
    }

    /// Answers of `cond` after the first `skip`, at most `limit` of them.
    pub fn answers_after(
        &mut self,
        cond: &Cond,
        base: u32,
        skip: usize,
        limit: usize,
    ) -> Vec<Answer> {
        self.collect(skip, limit, |p, k| p.prove(cond, base, k))
    }

    /// Every answer of `cond`; when it has none and is a conjunction, also
    /// the index of the first conjunct that no answer got past.
    pub fn answers_or_blocker(
        &mut self,
        cond: &Cond,
        base: u32,
        limit: usize,
    ) -> (Vec<Answer>, Option<usize>) {
        let Cond::And(cs) = cond else {
            let a = self.answers(cond, base, limit);
            let blocked = a.is_empty().then_some(0);
            return (a, blocked);
        };
        let mut reached = 0;
        let out = self.collect(0, limit, |p, k| p.chain(cs, 0, base, &mut reached, k));
        let blocked = out.is_empty().then_some(reached);
        (out, blocked)
    }

    /// The answers `search` reaches (each with the bindings and facts it
    /// added), after the first `skip`, at most `limit`; the prover is left
    /// as it was.
    fn collect(
        &mut self,
        skip: usize,
        limit: usize,
        search: impl FnOnce(&mut Prover<'a>, &mut dyn FnMut(&mut Prover<'a>) -> Flow) -> Flow,
    ) -> Vec<Answer> {
        let mark = self.env.mark();
        let sup = self.support.len();
        let mut out = Vec::new();
        let mut seen = 0usize;
        let _ = search(self, &mut |p| {
            if p.stopped() {
                return Flow::Break(());
            }
            seen += 1;
            if seen <= skip {
                return Flow::Continue(());
            }
            out.push(Answer {
                bindings: p.env.since(mark),
                support: p.support[sup..].to_vec(),
            });
            if out.len() >= limit {
                Flow::Break(())
            } else {
                Flow::Continue(())
            }
        });
        self.env.undo(mark);
        self.support.truncate(sup);
        out
    }

    fn chain(
        &mut self,
        cs: &[Cond],
        i: usize,
        base: u32,
        reached: &mut usize,
        k: &mut dyn FnMut(&mut Prover<'a>) -> Flow,
    ) -> Flow {
        *reached = (*reached).max(i);
        match cs.get(i) {
            None => k(self),
            Some(c) => self.prove(c, base, &mut |p| p.chain(cs, i + 1, base, reached, k)),
        }
    }

    /// True when `cond` has an answer; leaves no bindings.
    pub fn holds(&mut self, cond: &Cond, base: u32) -> bool {
        let mark = self.env.mark();
        let sup = self.support.len();
        let recording = std::mem::replace(&mut self.recording, false);
        let mut found = false;
        let _ = self.prove(cond, base, &mut |_| {
            found = true;
            Flow::Break(())
        });
        self.recording = recording;
        self.env.undo(mark);
        self.support.truncate(sup);
        found
    }

    /// Calls `k` with each answer of `cond`, its bindings in place.
    pub fn prove(
        &mut self,
        cond: &Cond,
        base: u32,
        k: &mut dyn FnMut(&mut Prover<'a>) -> Flow,
    ) -> Flow {
        self.steps += 1;
        if self.out_of_budget() {
            return Flow::Break(());
        }
        match cond {
            Cond::True => k(self),
            Cond::Atom { pred, args } => self.atom(*pred, args, base, k),
            Cond::And(cs) => self.all(cs, base, k),
            Cond::Or(cs) => {
                for c in cs {
                    self.prove(c, base, k)?;
                }
                Flow::Continue(())
            }
            Cond::Not(inner) => {
                if self.holds(inner, base) {
                    Flow::Continue(())
                } else {
                    k(self)
                }
            }
            Cond::Forall(guard, then) => {
                let mark = self.env.mark();
                let sup = self.support.len();
                let mut ok = true;
                let _ = self.prove(guard, base, &mut |p| {
                    if p.holds(then, base) {
                        Flow::Continue(())
                    } else {
                        ok = false;
                        Flow::Break(())
                    }
                });
                self.env.undo(mark);
                self.support.truncate(sup);
                if ok {
                    k(self)
                } else {
                    Flow::Continue(())
                }
            }
            Cond::First(inner) => {
                let mut result = None;
                let _ = self.prove(inner, base, &mut |p| {
                    result = Some(k(p));
                    Flow::Break(())
                });
                result.unwrap_or(Flow::Continue(()))
            }
            Cond::SortBy {
                key,
                descending,
                inner,
            } => {
                let mark = self.env.mark();
                let sup = self.support.len();
                let mut found: Vec<(Option<Term>, Answer)> = Vec::new();
                let _ = self.prove(inner, base, &mut |p| {
                    found.push((
                        p.env.ground(key, base),
                        Answer {
                            bindings: p.env.since(mark),
                            support: p.support[sup..].to_vec(),
                        },
                    ));
                    Flow::Continue(())
                });
                found.sort_by(|a, b| {
                    let o = compare_terms(a.0.as_ref(), b.0.as_ref());
                    if *descending {
                        o.reverse()
                    } else {
                        o
                    }
                });
                for (_, answer) in found {
                    let m = self.env.mark();
                    self.env.restore(&answer.bindings);
                    self.support.extend(answer.support);
                    let r = k(self);
                    self.support.truncate(sup);
                    self.env.undo(m);
                    r?;
                }
                Flow::Continue(())
            }
            Cond::Assign(var, expr) => match self.eval(expr, base) {
                Some(value) => self.bind_then(&Pat::Var(*var), base, &value, k),
                None => Flow::Continue(()),
            },
            Cond::Test(expr) => match self.eval(expr, base) {
                Some(v) if !is_nil(&v) => k(self),
                _ => Flow::Continue(()),
            },
            Cond::Builtin(b, args) => self.builtin(*b, args, base, k),
            Cond::Count(n, goal, inner) => {
                let mut seen: Vec<Term> = Vec::new();
                for a in self.answers(inner, base, usize::MAX) {
                    let m = self.env.mark();
                    self.env.restore(&a.bindings);
                    if let Some(t) = self.env.ground(goal, base) {
                        if !seen.contains(&t) {
                            seen.push(t);
                        }
                    }
                    self.env.undo(m);
                }
                self.bind_then(n, base, &Term::Int(seen.len() as i64), k)
            }
        }
    }

    fn all(&mut self, cs: &[Cond], base: u32, k: &mut dyn FnMut(&mut Prover<'a>) -> Flow) -> Flow {
        match cs {
            [] => k(self),
            [only] => self.prove(only, base, k),
            [first, rest @ ..] => self.prove(first, base, &mut |p| p.all(rest, base, k)),
        }
    }

    fn bind_then(
        &mut self,
        pat: &Pat,
        base: u32,
        value: &Term,
        k: &mut dyn FnMut(&mut Prover<'a>) -> Flow,
    ) -> Flow {
        let mark = self.env.mark();
        let r = if self.env.unify_term(pat, base, value) {
            k(self)
        } else {
            Flow::Continue(())
        };
        self.env.undo(mark);
        r
    }

    fn atom(
        &mut self,
        pred: Pred,
        args: &[Pat],
        base: u32,
        k: &mut dyn FnMut(&mut Prover<'a>) -> Flow,
    ) -> Flow {
        if let Some(tables) = self.tables.filter(|t| t.is_static(pred)) {
            let pattern: Vec<Option<Term>> =
                args.iter().map(|a| self.env.ground(a, base)).collect();
            let key = Tables::key(pred, &pattern);
            let answers = match tables
                .get(key, pred, &pattern)
                .or_else(|| tables.more_general(pred, &pattern))
            {
                Some(a) => a,
                None => {
                    let mut found: Vec<(Vec<Term>, Vec<Support>)> = Vec::new();
                    let mut complete = true;
                    let sup = self.support.len();
                    // The table keeps the facts behind each answer, whoever asks.
                    let recording = std::mem::replace(&mut self.recording, true);
                    // Answer the pattern itself, with a fresh variable for each
                    // argument not ground, so that nothing else about the
                    // caller's arguments (shared or partly bound variables)
                    // narrows what the table holds.
                    let frame = self.env.alloc(pattern.len() as u32);
                    let call: Vec<Pat> = pattern
                        .iter()
                        .enumerate()
                        .map(|(i, t)| match t {
                            Some(t) => Pat::Const(t.clone()),
                            None => Pat::Var(i as u32),
                        })
                        .collect();
                    let _ = self.atom_untabled(pred, &call, frame, &mut |p| {
                        match call
                            .iter()
                            .map(|a| p.env.ground(a, frame))
                            .collect::<Option<Vec<_>>>()
                        {
                            Some(ground) => {
                                if !found.iter().any(|(g, _)| *g == ground) {
                                    found.push((ground, p.support[sup..].to_vec()));
                                }
                            }
                            None => complete = false,
                        }
                        Flow::Continue(())
                    });
                    self.recording = recording;
                    self.env.free(frame);
                    if !complete {
                        return self.atom_untabled(pred, args, base, k);
                    }
                    let found = std::rc::Rc::new(found);
                    tables.put(key, pred, pattern, std::rc::Rc::clone(&found));
                    found
                }
            };
            for (ground, support) in answers.iter() {
                let mark = self.env.mark();
                if self.env.unify_args(args, base, ground) {
                    let sup = self.support.len();
                    if self.recording {
                        self.support.extend(support.iter().cloned());
                    }
                    let r = k(self);
                    self.support.truncate(sup);
                    self.env.undo(mark);
                    r?;
                } else {
                    self.env.undo(mark);
                }
            }
            return Flow::Continue(());
        }
        self.atom_untabled(pred, args, base, k)
    }

    fn atom_untabled(
        &mut self,
        pred: Pred,
        args: &[Pat],
        base: u32,
        k: &mut dyn FnMut(&mut Prover<'a>) -> Flow,
    ) -> Flow {
        let state = self.state;
        let first = args.first().and_then(|a| self.env.ground(a, base));
        for fact in state.candidates(pred, first.as_ref()) {
            let mark = self.env.mark();
            if self.env.unify_args(args, base, fact.args()) {
                let recording = self.recording;
                if recording {
                    self.support.push(Support {
                        fact: fact.clone(),
                        label: state
                            .label(fact)
                            .unwrap_or_else(|| Symbol::new("Plan step")),
                    });
                }
                let r = k(self);
                if recording {
                    self.support.pop();
                }
                self.env.undo(mark);
                r?;
            } else {
                self.env.undo(mark);
            }
        }
        let domain = self.domain;
        if let Some(axioms) = domain.axioms.get(&pred) {
            if self.depth >= MAX_AXIOM_DEPTH {
                return Flow::Continue(());
            }
            for axiom in axioms {
                self.depth += 1;
                self.open_rules.push(pred);
                // Rules nest up to MAX_AXIOM_DEPTH deep; each level continues
                // on a fresh stack segment rather than overflow a small thread stack.
                let r = stacker::maybe_grow(1 << 20, 32 << 20, || {
                    self.axiom(pred, axiom, args, base, k)
                });
                self.open_rules.pop();
                self.depth -= 1;
                r?;
            }
        }
        Flow::Continue(())
    }

    fn axiom(
        &mut self,
        pred: Pred,
        axiom: &Axiom,
        args: &[Pat],
        base: u32,
        k: &mut dyn FnMut(&mut Prover<'a>) -> Flow,
    ) -> Flow {
        let frame = self.env.alloc(axiom.vars.len());
        let mark = self.env.mark();
        let mut result = Flow::Continue(());
        let unified = axiom.params.len() == args.len()
            && axiom
                .params
                .iter()
                .zip(args)
                .all(|(h, a)| self.env.unify(h, frame, a, base));
        if unified {
            for branch in &axiom.branches {
                let mut any = false;
                let r = self.prove(branch, frame, &mut |p| {
                    any = true;
                    let head = if p.recording {
                        args.iter()
                            .map(|a| p.env.ground(a, base))
                            .collect::<Option<Vec<_>>>()
                    } else {
                        None
                    };
                    let pushed = head.is_some();
                    if let Some(items) = head {
                        p.support.push(Support {
                            fact: Term::list(std::iter::once(Term::Sym(pred.name)).chain(items)),
                            label: axiom.label,
                        });
                    }
                    let r = k(p);
                    if pushed {
                        p.support.pop();
                    }
                    r
                });
                if r.is_break() {
                    result = r;
                    break;
                }
                if any {
                    break;
                }
            }
        }
        self.env.undo(mark);
        self.env.free(frame);
        result
    }

    fn builtin(
        &mut self,
        b: Builtin,
        args: &[Pat],
        base: u32,
        k: &mut dyn FnMut(&mut Prover<'a>) -> Flow,
    ) -> Flow {
        let g = |p: &Prover, i: usize| args.get(i).and_then(|a| p.env.ground(a, base));
        match b {
            Builtin::Equal => {
                let mark = self.env.mark();
                let r = if self.env.unify(&args[0], base, &args[1], base) {
                    k(self)
                } else {
                    Flow::Continue(())
                };
                self.env.undo(mark);
                r
            }
            Builtin::Different => {
                let bound: Vec<Term> = (0..args.len()).filter_map(|i| g(self, i)).collect();
                let distinct = bound
                    .iter()
                    .enumerate()
                    .all(|(i, a)| bound[i + 1..].iter().all(|b| !same_value(a, b)));
                if distinct {
                    k(self)
                } else {
                    Flow::Continue(())
                }
            }
            Builtin::Compare(how) => match (g(self, 0), g(self, 1)) {
                (Some(a), Some(b)) if builtin::compare(&a, &b, how) == Some(true) => k(self),
                _ => Flow::Continue(()),
            },
            Builtin::Arithmetic(op) => {
                let vals = [0, 1, 2].map(|i| g(self, i));
                match builtin::arithmetic(op, [0, 1, 2].map(|i| vals[i].as_ref())) {
                    Arithmetic::Bind(i, v) => self.bind_then(&args[i], base, &v, k),
                    Arithmetic::Check(true) => k(self),
                    _ => Flow::Continue(()),
                }
            }
            Builtin::Member => match g(self, 1) {
                Some(list) => {
                    for item in list.items().unwrap_or_default().to_vec() {
                        self.bind_then(&args[0], base, &item, k)?;
                    }
                    Flow::Continue(())
                }
                None => Flow::Continue(()),
            },
            Builtin::Isa => self.isa(args, base, k),
            Builtin::Count => Flow::Continue(()),
            // As in the kb: a string or a symbol (`noon`) read as a clock
            // time; anything else is no clock time, and the call fails.
            Builtin::ClockHour => {
                let hour = match g(self, 0) {
                    Some(Term::Str(text)) => builtin::clock_hour(&text),
                    Some(Term::Sym(name)) => builtin::clock_hour(name.as_str()),
                    _ => None,
                };
                match hour {
                    Some(h) => self.bind_then(&args[1], base, &h, k),
                    None => Flow::Continue(()),
                }
            }
        }
    }

    /// `(isa x class)`: an `isa` fact or rule, closed upward through `genls`.
    fn isa(&mut self, args: &[Pat], base: u32, k: &mut dyn FnMut(&mut Prover<'a>) -> Flow) -> Flow {
        let isa = Pred {
            name: Symbol::new("isa"),
            arity: 2,
        };
        let genls = Pred {
            name: Symbol::new("genls"),
            arity: 2,
        };
        // A class asked about with its members unknown: walk down from the
        // class, which visits far fewer facts than walking up from each member.
        if let (None, Some(class)) = (
            self.env.ground(&args[0], base),
            self.env.ground(&args[1], base),
        ) {
            if !self.domain.axioms.contains_key(&isa) && !self.domain.axioms.contains_key(&genls) {
                let state = self.state;
                let classes: Vec<Term> = builtin::genls_closure(class, |c, add| {
                    for f in state.candidates(genls, None) {
                        if &f.args()[1] == c {
                            add(f.args()[0].clone(), ());
                        }
                    }
                })
                .into_iter()
                .map(|(c, _)| c)
                .collect();
                let mut members: Vec<(&Term, &Term)> = Vec::new();
                for f in state.candidates(isa, None) {
                    if classes.contains(&f.args()[1])
                        && !members.iter().any(|(m, _)| *m == &f.args()[0])
                    {
                        members.push((&f.args()[0], f));
                    }
                }
                for (member, fact) in members {
                    self.support.push(Support {
                        fact: fact.clone(),
                        label: state
                            .label(fact)
                            .unwrap_or_else(|| Symbol::new("Plan step")),
                    });
                    let r = self.bind_then(&args[0], base, member, k);
                    self.support.pop();
                    r?;
                }
                return Flow::Continue(());
            }
        }
        let frame = self.env.alloc(1);
        let direct = [args[0].clone(), Pat::Var(frame - base)];
        // The fresh variable lives in its own frame: address it from `base`.
        let found = self.answers(
            &Cond::Atom {
                pred: isa,
                args: direct.into(),
            },
            base,
            usize::MAX,
        );
        let mut result = Flow::Continue(());
        let mut seen: Vec<(Term, Term)> = Vec::new();
        'outer: for answer in found {
            let m = self.env.mark();
            self.env.restore(&answer.bindings);
            let (Some(x), Some(class)) = (
                self.env.ground(&args[0], base),
                self.env.value(0, frame).cloned(),
            ) else {
                self.env.undo(m);
                continue;
            };
            let state = self.state;
            let classes = builtin::genls_closure(class, |c, add| {
                for f in state.candidates(genls, Some(c)) {
                    add(f.args()[1].clone(), ());
                }
            });
            for (c, _) in classes {
                if seen.contains(&(x.clone(), c.clone())) {
                    continue;
                }
                seen.push((x.clone(), c.clone()));
                let sup = self.support.len();
                self.support.extend(answer.support.iter().cloned());
                let r = self.bind_then(&args[1], base, &c, k);
                self.support.truncate(sup);
                if r.is_break() {
                    result = r;
                    self.env.undo(m);
                    break 'outer;
                }
            }
            self.env.undo(m);
        }
        self.env.free(frame);
        result
    }

    /// The value of a Lisp-style expression, if it has one.
    pub fn eval(&self, expr: &Expr, base: u32) -> Option<Term> {
        match expr {
            Expr::Pat(p) => self.env.ground(p, base),
            Expr::Call(f, args) => {
                let vals: Vec<Term> = args
                    .iter()
                    .map(|a| self.eval(a, base))
                    .collect::<Option<_>>()?;
                let truth = |b: bool| if b { Term::sym("t") } else { Term::list([]) };
                let zero = Term::Int(0);
                Some(match f {
                    Fun::Add => vals
                        .iter()
                        .try_fold(zero, |a, b| calculate(Operation::Sum, &a, b))?,
                    Fun::Mul => vals
                        .iter()
                        .try_fold(Term::Int(1), |a, b| calculate(Operation::Product, &a, b))?,
                    Fun::Sub => match vals.split_first()? {
                        (first, []) => calculate(Operation::Difference, &zero, first)?,
                        (first, rest) => rest.iter().try_fold(first.clone(), |a, b| {
                            calculate(Operation::Difference, &a, b)
                        })?,
                    },
                    Fun::Div => {
                        let (first, rest) = vals.split_first()?;
                        first.as_number()?;
                        rest.iter()
                            .try_fold(first.clone(), |a, b| calculate(Operation::Quotient, &a, b))?
                    }
                    Fun::Max | Fun::Min => {
                        let (first, rest) = vals.split_first()?;
                        first.as_number()?;
                        let mut best = first;
                        for n in rest {
                            let bigger = builtin::compare(n, best, Comparison::Greater)?;
                            if bigger == (*f == Fun::Max) {
                                best = n;
                            }
                        }
                        best.clone()
                    }
                    Fun::Abs => {
                        let n = vals.first()?;
                        if builtin::compare(n, &zero, Comparison::Less)? {
                            calculate(Operation::Difference, &zero, n)?
                        } else {
                            n.clone()
                        }
                    }
                    Fun::Lt | Fun::Le | Fun::Gt | Fun::Ge => {
                        let how = match f {
                            Fun::Lt => Comparison::Less,
                            Fun::Le => Comparison::LessOrEqual,
                            Fun::Gt => Comparison::Greater,
                            _ => Comparison::GreaterOrEqual,
                        };
                        vals.iter().try_for_each(|v| v.as_number().map(drop))?;
                        let mut holds = true;
                        for w in vals.windows(2) {
                            holds &= builtin::compare(&w[0], &w[1], how)?;
                        }
                        truth(holds)
                    }
                    Fun::Equal => truth(vals.windows(2).all(|w| same_value(&w[0], &w[1]))),
                    Fun::Not => truth(is_nil(vals.first()?)),
                    Fun::And => truth(vals.iter().all(|v| !is_nil(v))),
                    Fun::Or => truth(vals.iter().any(|v| !is_nil(v))),
                })
            }
        }
    }
}

fn is_nil(t: &Term) -> bool {
    match t {
        Term::List(items) => items.is_empty(),
        Term::Sym(s) => s.as_str().eq_ignore_ascii_case("nil"),
        _ => false,
    }
}

/// Equal as terms, or as numbers (2 and 2.0).
fn same_value(a: &Term, b: &Term) -> bool {
    match builtin::compare(a, b, Comparison::LessOrEqual) {
        Some(le) => le && builtin::compare(b, a, Comparison::LessOrEqual) == Some(true),
        None => a == b,
    }
}

fn compare_terms(a: Option<&Term>, b: Option<&Term>) -> std::cmp::Ordering {
    match (a.and_then(Term::as_number), b.and_then(Term::as_number)) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        _ => a.cmp(&b),
    }
}

/// `a op b` by the kb's arithmetic; `None` when either is not a number or
/// there is no result (division by zero, overflow).
fn calculate(op: Operation, a: &Term, b: &Term) -> Option<Term> {
    match builtin::arithmetic(op, [Some(a), Some(b), None]) {
        Arithmetic::Bind(_, value) => Some(value),
        _ => None,
    }
}
