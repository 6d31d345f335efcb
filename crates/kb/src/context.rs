//! Contexts: layers of facts and rules. A child sees its parent's facts,
//! adds and retracts its own without copying the parent, and leaves the
//! parent untouched when it is dropped.

use std::ops::ControlFlow;
use std::path::Path;
use std::sync::{Arc, OnceLock};

use rustc_hash::{FxHashMap, FxHashSet};

use crate::error::KbError;
use crate::graph::RuleGraph;
use crate::provenance::{FactRef, Source, Support};
use crate::reader::{read_knowledge, Statement};
use crate::rule::{Pred, Rule};
use crate::store::{FactIndex, FactStore, Lookup};
use crate::symbol::Symbol;
use crate::term::Term;

/// A knowledge base context: facts with provenance and rules, layered over
/// an optional parent.
#[derive(Clone, Debug, Default)]
pub struct Context {
    parent: Option<Arc<Context>>,
    depth: u32,
    pub(crate) store: FactStore,
    /// Facts of ancestors that this layer retracts.
    hidden: FxHashSet<Term>,
    rules: Vec<Arc<Rule>>,
    rules_by_pred: FxHashMap<Pred, Vec<Arc<Rule>>>,
    /// For each term, the facts of this layer derived from its absence.
    pub(crate) absent_dependents: FxHashMap<Term, Vec<FactIndex>>,
    trail: Option<Vec<Undo>>,
    /// The analysis of the rules in view, made when first needed.
    graph: OnceLock<Arc<RuleGraph>>,
}

/// A point to roll a context back to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Checkpoint(usize);

#[derive(Clone, Debug)]
enum Undo {
    Inserted(FactIndex),
    Supports(FactIndex, Vec<Support>),
    Hid(Term),
    Unhid(Term),
    Rule(Pred),
}

/// What loading a knowledge file added.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoadSummary {
    /// Facts asserted.
    pub facts: usize,
    /// Rules added.
    pub rules: usize,
}

impl Context {
    /// An empty root context.
    pub fn new() -> Context {
        Context::default()
    }

    /// A child of `parent`: it sees the parent's facts and rules.
    pub fn child(parent: &Arc<Context>) -> Context {
        Context {
            parent: Some(Arc::clone(parent)),
            depth: parent.depth + 1,
            ..Context::default()
        }
    }

    /// The parent context, if this is a child.
    pub fn parent(&self) -> Option<&Arc<Context>> {
        self.parent.as_ref()
    }

    /// This layer's depth: 0 for a root.
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// The layer at `depth` in this context's chain.
    fn layer(&self, depth: u32) -> Option<&Context> {
        let mut ctx = self;
        while ctx.depth > depth {
            ctx = ctx.parent.as_deref()?;
        }
        (ctx.depth == depth).then_some(ctx)
    }

    /// Reads a knowledge file and adds its facts and rules. On an error
    /// nothing is added.
    pub fn load_file(&mut self, path: impl AsRef<Path>) -> Result<LoadSummary, KbError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| KbError::Io {
            path: path.display().to_string(),
            source,
        })?;
        self.load_str(&text, &path.display().to_string())
    }

    /// Reads knowledge text and adds its facts and rules. `origin` names the
    /// text in errors. On an error nothing is added.
    pub fn load_str(&mut self, text: &str, origin: &str) -> Result<LoadSummary, KbError> {
        let items = read_knowledge(text, origin)?;
        let recording = self.trail.is_some();
        let checkpoint = self.checkpoint();
        let mut summary = LoadSummary::default();
        let mut sources: FxHashMap<(Symbol, Option<Symbol>), Arc<Source>> = FxHashMap::default();
        for item in items {
            let result = match item.statement {
                Statement::Fact(fact) => {
                    let source = sources
                        .entry((item.source, item.microtheory))
                        .or_insert_with(|| {
                            Arc::new(Source {
                                label: item.source,
                                weight: None,
                                microtheory: item.microtheory,
                                origin: Some(Arc::from(origin)),
                            })
                        })
                        .clone();
                    summary.facts += 1;
                    self.assert_support(fact, Support::Given(source))
                        .map(|_| ())
                }
                Statement::Rule(rule) => {
                    summary.rules += 1;
                    self.add_rule(rule);
                    Ok(())
                }
            };
            if let Err(error) = result {
                self.rollback(checkpoint);
                if !recording {
                    self.trail = None;
                }
                return Err(error.at(item.location));
            }
        }
        if !recording {
            self.trail = None;
        }
        Ok(summary)
    }

    /// Asserts a ground fact from `source`.
    pub fn assert(&mut self, fact: Term, source: Source) -> Result<FactRef, KbError> {
        self.assert_support(fact, Support::Given(Arc::new(source)))
    }

    /// Asserts a fact with the given support.
    pub(crate) fn assert_support(
        &mut self,
        fact: Term,
        support: Support,
    ) -> Result<FactRef, KbError> {
        let looked = self.store.lookup(&fact);
        self.assert_known(fact, support, looked)
    }

    /// As `assert_support`, when the caller has already looked the fact up
    /// in this layer's store.
    pub(crate) fn assert_known(
        &mut self,
        fact: Term,
        support: Support,
        looked: Lookup,
    ) -> Result<FactRef, KbError> {
        let existing = looked.index;
        if Pred::of(&fact).is_none() {
            return Err(KbError::BadFact {
                fact: fact.to_string(),
                why: "a fact is a list that starts with a predicate name".into(),
            });
        }
        if !fact.is_ground() {
            return Err(KbError::BadFact {
                fact: fact.to_string(),
                why: "facts must be ground".into(),
            });
        }
        if fact.functor() == Some(crate::symbol::genls()) {
            self.check_genls(&fact)?;
        }
        let index = existing.unwrap_or(self.store.len() as FactIndex);
        if let Support::Derived(just) = &support {
            for term in just.absent.iter() {
                self.absent_dependents
                    .entry(term.clone())
                    .or_default()
                    .push(index);
            }
        }
        if let Some(trail) = &mut self.trail {
            match existing.and_then(|i| self.store.entry(i)) {
                Some(entry) => trail.push(Undo::Supports(index, entry.supports.to_vec())),
                None => trail.push(Undo::Inserted(index)),
            }
        }
        let (index, became_live) = self.store.insert(fact.clone(), support, looked);
        if !self.hidden.is_empty() && self.hidden.remove(&fact) {
            if let Some(trail) = &mut self.trail {
                trail.push(Undo::Unhid(fact.clone()));
            }
        }
        if became_live && self.has_absent_dependents() {
            // Whatever was derived from this fact's absence no longer holds.
            let suspects: Vec<FactRef> = self.absent_dependents_in_view(&fact);
            if !suspects.is_empty() {
                self.reconsider(suspects);
            }
        }
        Ok(FactRef {
            layer: self.depth,
            index,
        })
    }

    /// Retracts `fact`: its given supports go, and every fact derived from it
    /// that has no other support is withdrawn. Returns false when the fact was
    /// not visible.
    pub fn retract(&mut self, fact: &Term) -> bool {
        let Some(found) = self.find(fact) else {
            return false;
        };
        if found.layer == self.depth {
            let index = found.index;
            let Some(entry) = self.store.entry_mut(index) else {
                return false;
            };
            let old = entry.supports.to_vec();
            entry.supports.retain(|s| matches!(s, Support::Derived(_)));
            if let Some(trail) = &mut self.trail {
                trail.push(Undo::Supports(index, old));
            }
        } else {
            self.hide(fact.clone());
        }
        self.reconsider(vec![found]);
        true
    }

    fn hide(&mut self, fact: Term) {
        if self.hidden.insert(fact.clone()) {
            if let Some(trail) = &mut self.trail {
                trail.push(Undo::Hid(fact));
            }
        }
    }

    fn unhide(&mut self, fact: &Term) {
        if self.hidden.remove(fact) {
            if let Some(trail) = &mut self.trail {
                trail.push(Undo::Unhid(fact.clone()));
            }
        }
    }

    /// For every fact in view, the facts derived from it. Built from the
    /// justifications when something is retracted, which is rare, rather
    /// than kept up to date on every derivation.
    fn dependents_map(&self) -> FxHashMap<FactRef, Vec<FactRef>> {
        let mut map: FxHashMap<FactRef, Vec<FactRef>> = FxHashMap::default();
        let mut ctx = Some(self);
        while let Some(layer) = ctx {
            for index in 0..layer.store.len() as FactIndex {
                let Some(entry) = layer.store.entry(index) else {
                    continue;
                };
                for support in &entry.supports {
                    if let Support::Derived(just) = support {
                        for premise in just.premises.iter() {
                            map.entry(*premise).or_default().push(FactRef {
                                layer: layer.depth,
                                index,
                            });
                        }
                    }
                }
            }
            ctx = layer.parent.as_deref();
        }
        map
    }

    fn has_absent_dependents(&self) -> bool {
        !self.absent_dependents.is_empty()
            || self
                .parent
                .as_ref()
                .is_some_and(|p| p.has_absent_dependents())
    }

    fn absent_dependents_in_view(&self, fact: &Term) -> Vec<FactRef> {
        let mut out = Vec::new();
        let mut ctx = Some(self);
        while let Some(layer) = ctx {
            if let Some(list) = layer.absent_dependents.get(fact) {
                out.extend(list.iter().map(|&index| FactRef {
                    layer: layer.depth,
                    index,
                }));
            }
            ctx = layer.parent.as_deref();
        }
        out
    }

    /// Truth maintenance after a support was lost: suspends every suspect and
    /// whatever depends on it, then restores those that still have a support
    /// whose premises hold without them (delete and rederive).
    fn reconsider(&mut self, suspects: Vec<FactRef>) {
        let mut suspended: Vec<FactRef> = Vec::new();
        let mut seen: FxHashSet<FactRef> = FxHashSet::default();
        let dependents = self.dependents_map();
        let mut work = suspects;
        while let Some(fact) = work.pop() {
            if !seen.insert(fact) {
                continue;
            }
            // A retracted fact is already out of view, but what rests on it is not.
            if self.fact(fact).is_some() {
                suspended.push(fact);
            }
            work.extend(dependents.get(&fact).into_iter().flatten().copied());
        }
        // Suspend: take each suspect out of the view, keeping its supports aside.
        let mut kept: FxHashMap<FactRef, Vec<Support>> = FxHashMap::default();
        for &fact in &suspended {
            let Some((term, supports)) = self.fact(fact).map(|(t, s)| (t.clone(), s.to_vec()))
            else {
                continue;
            };
            if fact.layer == self.depth {
                if let Some(entry) = self.store.entry_mut(fact.index) {
                    let old = std::mem::take(&mut entry.supports).into_vec();
                    if let Some(trail) = &mut self.trail {
                        trail.push(Undo::Supports(fact.index, old));
                    }
                }
            } else {
                self.hide(term);
            }
            kept.insert(fact, supports);
        }
        // Rederive: restore what is still supported, until nothing changes.
        let mut changed = true;
        while changed {
            changed = false;
            for &fact in &suspended {
                let Some(supports) = kept.get(&fact) else {
                    continue;
                };
                let valid: Vec<Support> = supports
                    .iter()
                    .filter(|s| self.support_holds(s))
                    .cloned()
                    .collect();
                if valid.is_empty() {
                    continue;
                }
                kept.remove(&fact);
                changed = true;
                if fact.layer == self.depth {
                    if let Some(entry) = self.store.entry_mut(fact.index) {
                        entry.supports = valid.into();
                    }
                } else if let Some(term) = self
                    .layer(fact.layer)
                    .and_then(|l| l.store.entry(fact.index))
                    .map(|e| e.term.clone())
                {
                    self.unhide(&term);
                }
            }
        }
    }

    /// True when a support's premises are all in view and its absent terms are not.
    fn support_holds(&self, support: &Support) -> bool {
        match support {
            Support::Given(_) => true,
            Support::Derived(just) => {
                just.premises.iter().all(|p| self.fact(*p).is_some())
                    && just.absent.iter().all(|t| self.find(t).is_none())
            }
        }
    }

    /// Adds a rule.
    pub fn add_rule(&mut self, rule: Rule) {
        let pred = rule.pred();
        let rule = Arc::new(rule);
        self.rules.push(Arc::clone(&rule));
        self.rules_by_pred.entry(pred).or_default().push(rule);
        self.graph = OnceLock::new();
        if let Some(trail) = &mut self.trail {
            trail.push(Undo::Rule(pred));
        }
    }

    /// Every rule in view, ancestors' first.
    pub fn rules(&self) -> Vec<Arc<Rule>> {
        let mut out = self.parent.as_ref().map(|p| p.rules()).unwrap_or_default();
        out.extend(self.rules.iter().cloned());
        out
    }

    /// The analysis of every rule in view: recursion and strata. Fails when
    /// negation runs through recursion.
    pub(crate) fn rule_graph(&self) -> Result<Arc<RuleGraph>, KbError> {
        if let Some(graph) = self.graph.get() {
            return Ok(Arc::clone(graph));
        }
        let graph = Arc::new(RuleGraph::build(&self.rules())?);
        Ok(Arc::clone(self.graph.get_or_init(|| graph)))
    }

    /// Calls `visit` with each rule in view that concludes `pred`, ancestors' first.
    pub fn for_each_rule(
        &self,
        pred: Pred,
        visit: &mut dyn FnMut(&Arc<Rule>) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        if let Some(parent) = &self.parent {
            parent.for_each_rule(pred, visit)?;
        }
        if let Some(rules) = self.rules_by_pred.get(&pred) {
            for rule in rules {
                visit(rule)?;
            }
        }
        ControlFlow::Continue(())
    }

    /// True when some rule in view concludes `pred`.
    pub fn has_rules_for(&self, pred: Pred) -> bool {
        self.rules_by_pred.contains_key(&pred)
            || self.parent.as_ref().is_some_and(|p| p.has_rules_for(pred))
    }

    /// The visible `(name A B)` facts whose two arguments are symbols, as
    /// (A, B) pairs in store order: how knowledge gives code a table of names,
    /// such as `(gridPredicate present pillAt)`.
    pub fn symbol_pairs(&self, name: &str) -> Vec<(Symbol, Symbol)> {
        let mut pairs = Vec::new();
        let pred = Pred {
            name: Symbol::new(name),
            arity: 2,
        };
        let _ = self.for_each_fact(pred, &[], &mut |_, fact| {
            if let [Term::Sym(a), Term::Sym(b)] = fact.args() {
                pairs.push((*a, *b));
            }
            ControlFlow::Continue(())
        });
        pairs
    }

    /// Calls `visit` with each visible fact of `pred` whose arguments at the
    /// given positions equal the given terms.
    pub fn for_each_fact(
        &self,
        pred: Pred,
        bound: &[(usize, &Term)],
        visit: &mut dyn FnMut(FactRef, &Term) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        self.for_each_fact_below(pred, bound, &mut |_| true, visit)
    }

    /// As `for_each_fact`, for facts that every descendant on the way down
    /// lets through `shown`.
    fn for_each_fact_below(
        &self,
        pred: Pred,
        bound: &[(usize, &Term)],
        shown: &mut dyn FnMut(&Term) -> bool,
        visit: &mut dyn FnMut(FactRef, &Term) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        if let Some(parent) = &self.parent {
            // A layer with no fact of `pred` and none of its facts hidden
            // lets every parent fact through: skip hashing each one here.
            let hides = self.hidden.iter().any(|t| Pred::of(t) == Some(pred));
            if !hides && !self.store.has_pred(pred) {
                parent.for_each_fact_below(pred, bound, shown, visit)?;
            } else {
                let mut here = |term: &Term| {
                    !self.hidden.contains(term)
                        && self
                            .store
                            .find(term)
                            .and_then(|i| self.store.entry(i))
                            .is_none_or(|e| !e.alive())
                        && shown(term)
                };
                parent.for_each_fact_below(pred, bound, &mut here, visit)?;
            }
        }
        let depth = self.depth;
        self.store.for_each(pred, bound, &mut |index, term| {
            if shown(term) {
                visit(
                    FactRef {
                        layer: depth,
                        index,
                    },
                    term,
                )
            } else {
                ControlFlow::Continue(())
            }
        })
    }

    /// Calls `visit` with this layer's own facts of `pred` whose index is in
    /// `range`: the newest facts, for semi-naive evaluation.
    pub(crate) fn for_each_own_fact_in(
        &self,
        pred: Pred,
        bound: &[(usize, &Term)],
        range: std::ops::Range<FactIndex>,
        visit: &mut dyn FnMut(FactRef, &Term) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let depth = self.depth;
        self.store
            .for_each_in(pred, bound, range, &mut |index, term| {
                visit(
                    FactRef {
                        layer: depth,
                        index,
                    },
                    term,
                )
            })
    }

    /// Where `fact` is visible in this context, if it is.
    pub fn find(&self, fact: &Term) -> Option<FactRef> {
        if let Some(index) = self.store.find(fact) {
            if self.store.entry(index).is_some_and(|e| e.alive()) {
                return Some(FactRef {
                    layer: self.depth,
                    index,
                });
            }
        }
        if self.hidden.contains(fact) {
            return None;
        }
        self.parent.as_ref()?.find(fact)
    }

    /// True when `fact` is visible in this context.
    pub fn contains(&self, fact: &Term) -> bool {
        self.find(fact).is_some()
    }

    /// A visible fact's term and supports.
    pub fn fact(&self, fact: FactRef) -> Option<(&Term, &[Support])> {
        let layer = self.layer(fact.layer)?;
        let entry = layer.store.entry(fact.index)?;
        if !entry.alive() {
            return None;
        }
        // Visible only if no layer between here and there hides or shadows it.
        let mut ctx = self;
        while ctx.depth > fact.layer {
            if ctx.hidden.contains(&entry.term) {
                return None;
            }
            ctx = ctx.parent.as_deref()?;
        }
        Some((&entry.term, &entry.supports))
    }

    /// Every support of a visible fact, from every layer that holds it.
    pub fn supports(&self, fact: &Term) -> Vec<Support> {
        let mut out = Vec::new();
        let mut ctx = Some(self);
        while let Some(layer) = ctx {
            if let Some(entry) = layer.store.find(fact).and_then(|i| layer.store.entry(i)) {
                out.extend(entry.supports.iter().cloned());
            }
            if layer.hidden.contains(fact) {
                break;
            }
            ctx = layer.parent.as_deref();
        }
        out
    }

    /// Every visible fact, ancestors' first.
    pub fn facts(&self) -> Vec<Term> {
        let mut out = Vec::new();
        let mut preds: Vec<Pred> = self.preds().into_iter().collect();
        preds.sort();
        for pred in preds {
            let _ = self.for_each_fact(pred, &[], &mut |_, t| {
                out.push(t.clone());
                ControlFlow::Continue(())
            });
        }
        out
    }

    /// Every predicate with facts in view.
    pub fn preds(&self) -> FxHashSet<Pred> {
        let mut out = self.parent.as_ref().map(|p| p.preds()).unwrap_or_default();
        out.extend(self.store.preds());
        out
    }

    /// Starts recording changes so that they can be rolled back.
    pub fn checkpoint(&mut self) -> Checkpoint {
        Checkpoint(self.trail.get_or_insert_with(Vec::new).len())
    }

    /// Undoes every change since `checkpoint`.
    pub fn rollback(&mut self, checkpoint: Checkpoint) {
        let Some(mut trail) = self.trail.take() else {
            return;
        };
        while trail.len() > checkpoint.0 {
            match trail.pop() {
                Some(Undo::Inserted(index)) => self.store.pop(index),
                Some(Undo::Supports(index, old)) => {
                    if let Some(entry) = self.store.entry_mut(index) {
                        entry.supports = old.into();
                    }
                }
                Some(Undo::Hid(term)) => {
                    self.hidden.remove(&term);
                }
                Some(Undo::Unhid(term)) => {
                    self.hidden.insert(term);
                }
                Some(Undo::Rule(pred)) => {
                    self.graph = OnceLock::new();
                    self.rules.pop();
                    if let Some(list) = self.rules_by_pred.get_mut(&pred) {
                        list.pop();
                    }
                }
                None => break,
            }
        }
        self.trail = Some(trail);
    }

    /// Rejects a `genls` fact that would close a cycle.
    fn check_genls(&self, fact: &Term) -> Result<(), KbError> {
        let [sub, sup] = fact.args() else {
            return Ok(());
        };
        let genls = Pred {
            name: crate::symbol::genls(),
            arity: 2,
        };
        // Search upward from `sup`; reaching `sub` means the new fact closes a cycle.
        let mut came_from: FxHashMap<Term, Term> = FxHashMap::default();
        let mut work = vec![sup.clone()];
        while let Some(node) = work.pop() {
            if node == *sub {
                let mut path = vec![sub.to_string()];
                let mut at = &node;
                while let Some(prev) = came_from.get(at) {
                    path.push(prev.to_string());
                    at = prev;
                }
                path.reverse();
                path.insert(0, sub.to_string());
                return Err(KbError::CyclicGenls {
                    cycle: path.join(" -> "),
                });
            }
            let _ = self.for_each_fact(genls, &[(0, &node)], &mut |_, t| {
                let next = t.args()[1].clone();
                if next != *sup && !came_from.contains_key(&next) {
                    came_from.insert(next.clone(), node.clone());
                    work.push(next);
                }
                ControlFlow::Continue(())
            });
        }
        Ok(())
    }
}
