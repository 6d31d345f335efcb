//! Proof trees and the trace printer in the paper's format.

use std::fmt;
use std::sync::Arc;

use rustc_hash::FxHashSet;

use crate::provenance::{FactRef, Support, RULE_FIRED};
use crate::rule::Rule;
use crate::symbol::Symbol;
use crate::term::Term;

/// Why a goal holds.
#[derive(Clone, Debug)]
pub struct Proof {
    /// The goal, as proved.
    pub goal: Term,
    /// How it was proved.
    pub step: Step,
}

/// One step of a proof.
#[derive(Clone, Debug)]
pub enum Step {
    /// A stored fact, with its supports.
    Fact {
        /// Where the fact is.
        fact: FactRef,
        /// Its sources and derivations.
        supports: Vec<Support>,
    },
    /// A rule, whose premises are proved below.
    Rule {
        /// The rule.
        rule: Arc<Rule>,
        /// Proofs of its premises, in body order.
        premises: Vec<Proof>,
    },
    /// `isa` through `genls`: the direct `isa` and the chain of `genls` facts.
    Inherited {
        /// The direct `isa` proof, then each `genls` fact.
        premises: Vec<Proof>,
    },
    /// A built-in that held.
    Builtin,
    /// Negation as failure: the goal had no proof.
    Absent,
}

impl Proof {
    /// The label the trace gives this step: the fact's first given source,
    /// or `Rule fired` for anything concluded by a rule.
    pub fn label(&self) -> Option<Symbol> {
        match &self.step {
            Step::Fact { supports, .. } => Some(
                supports
                    .iter()
                    .find(|s| matches!(s, Support::Given(_)))
                    .or(supports.first())
                    .map_or(Symbol::new(RULE_FIRED), Support::label),
            ),
            Step::Rule { .. } | Step::Inherited { .. } => Some(Symbol::new(RULE_FIRED)),
            Step::Builtin | Step::Absent => None,
        }
    }

    /// The premises directly below this step.
    pub fn premises(&self) -> &[Proof] {
        match &self.step {
            Step::Rule { premises, .. } | Step::Inherited { premises } => premises,
            _ => &[],
        }
    }

    /// Every fact of the proof with its label, premises before conclusions,
    /// each once: the trace of the paper.
    pub fn trace(&self) -> Trace {
        let mut trace = Trace::default();
        let mut seen = FxHashSet::default();
        self.collect(&mut trace, &mut seen);
        trace
    }

    fn collect(&self, trace: &mut Trace, seen: &mut FxHashSet<Term>) {
        for premise in self.premises() {
            premise.collect(trace, seen);
        }
        if let Some(label) = self.label() {
            if seen.insert(self.goal.clone()) {
                trace.lines.push((self.goal.clone(), label));
            }
        }
    }

    /// Writes the tree indented, one step a line.
    pub fn write_tree(&self, out: &mut impl fmt::Write, indent: usize) -> fmt::Result {
        let pad = "  ".repeat(indent);
        match &self.step {
            Step::Fact { .. } => writeln!(
                out,
                "{pad}{}  [{}]",
                self.goal,
                self.label().map_or("", |l| l.as_str())
            )?,
            Step::Rule { rule, .. } => {
                let at = rule
                    .origin
                    .as_deref()
                    .map(|o| format!(" at {o}"))
                    .unwrap_or_default();
                writeln!(out, "{pad}{}  [rule{at}]", self.goal)?
            }
            Step::Inherited { .. } => writeln!(out, "{pad}{}  [isa through genls]", self.goal)?,
            Step::Builtin => writeln!(out, "{pad}{}  [built-in]", self.goal)?,
            Step::Absent => writeln!(out, "{pad}(not {})  [no proof]", self.goal)?,
        }
        for premise in self.premises() {
            premise.write_tree(out, indent + 1)?;
        }
        Ok(())
    }
}

/// The facts behind a conclusion with their source labels, printed one a
/// line as `[(IsA Levodopa pill), 'Given']`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Each fact with its label, premises first.
    pub lines: Vec<(Term, Symbol)>,
}

impl Trace {
    /// Appends another trace, leaving out facts already in this one.
    pub fn extend(&mut self, other: Trace) {
        for line in other.lines {
            if !self.lines.iter().any(|(t, _)| *t == line.0) {
                self.lines.push(line);
            }
        }
    }

    /// True when the trace holds `fact` with `label`.
    pub fn contains(&self, fact: &str, label: &str) -> bool {
        self.lines
            .iter()
            .any(|(t, l)| t.to_string() == fact && l.as_str() == label)
    }
}

impl fmt::Display for Trace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (term, label) in &self.lines {
            writeln!(f, "[{term}, '{label}']")?;
        }
        Ok(())
    }
}
