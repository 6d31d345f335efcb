//! Step 3's goal tree: every complete chain of reasons for a fact, read off
//! the AND/OR tree of its supports (OR: each given source or derivation of a
//! fact; AND: every premise of one derivation), and their ranking.

use std::cmp::Ordering;

use candor_kb::{Context, Proof, Step, Support, Symbol, Term, RULE_FIRED};
use rustc_hash::FxHashMap;

use crate::rules::ExplanationRules;

/// At most this many chains are kept for one fact, so a tree with many
/// alternatives stays bounded.
const MAX_CHAINS: usize = 24;
/// Chains deeper than this are cut: no explanation reads that long.
const MAX_DEPTH: usize = 24;

/// How a line of a chain holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineKind {
    /// Given by a source: the case, the calendar, commonsense.
    Given,
    /// A case fact restated in the explanation vocabulary; it keeps its first premise's source.
    Restated,
    /// Concluded by a rule from the lines before it.
    Derived,
}

/// One fact of a chain with its source.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// The fact.
    pub fact: Term,
    /// Its source label, as the trace prints it.
    pub label: Symbol,
    /// The source's weight, for weighted sources.
    pub weight: Option<f64>,
    /// How it holds.
    pub kind: LineKind,
    /// The facts it was concluded or restated from.
    pub premises: Vec<Term>,
}

/// One complete chain: every fact it needs, premises before conclusions, each once.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Chain {
    pub lines: Vec<Line>,
}

impl Chain {
    fn join(&mut self, other: &Chain) {
        for line in &other.lines {
            if !self.lines.iter().any(|l| l.fact == line.fact) {
                self.lines.push(line.clone());
            }
        }
    }

    /// The line of `fact`.
    pub fn line(&self, fact: &Term) -> Option<&Line> {
        self.lines.iter().find(|l| l.fact == *fact)
    }

    /// The last line: the conclusion.
    pub fn root(&self) -> Option<&Line> {
        self.lines.last()
    }

    /// Every fact `fact` rests on, itself included.
    pub fn below(&self, fact: &Term) -> Vec<&Line> {
        let mut out: Vec<&Line> = Vec::new();
        let mut stack = vec![fact.clone()];
        while let Some(next) = stack.pop() {
            let Some(line) = self.line(&next) else {
                continue;
            };
            if out.iter().any(|l| l.fact == line.fact) {
                continue;
            }
            out.push(line);
            if line.kind == LineKind::Derived {
                stack.extend(line.premises.iter().cloned());
            }
        }
        out
    }

    /// The case facts behind the chain: given lines as they are, restated
    /// lines by what they restate, in chain order.
    pub fn grounds(&self) -> Vec<Term> {
        let mut out: Vec<Term> = Vec::new();
        for line in &self.lines {
            let facts = match line.kind {
                LineKind::Given => std::slice::from_ref(&line.fact),
                LineKind::Restated => &line.premises[..],
                LineKind::Derived => &[],
            };
            for fact in facts {
                if !out.contains(fact) {
                    out.push(fact.clone());
                }
            }
        }
        out
    }
}

/// How a chain ranks: through the deciding preference first, then fewer
/// facts, then more trusted sources.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    /// Whether the chain rests on the preference that decided the plan.
    pub through_deciding_preference: bool,
    /// How many facts the chain has.
    pub facts: usize,
    /// The mean reliability of its facts' sources, 0 to 1.
    pub reliability: f64,
}

impl Score {
    /// Best first.
    pub fn rank(&self, other: &Score) -> Ordering {
        other
            .through_deciding_preference
            .cmp(&self.through_deciding_preference)
            .then(self.facts.cmp(&other.facts))
            .then(other.reliability.total_cmp(&self.reliability))
    }
}

/// Scores a chain.
pub(crate) fn score(chain: &Chain, rules: &ExplanationRules, deciding: Option<&Term>) -> Score {
    let total: f64 = chain
        .lines
        .iter()
        .map(|l| rules.reliability_of(l.label, l.weight))
        .sum();
    Score {
        through_deciding_preference: deciding.is_some_and(|d| chain.grounds().contains(d)),
        facts: chain.lines.len(),
        reliability: if chain.lines.is_empty() {
            0.0
        } else {
            total / chain.lines.len() as f64
        },
    }
}

/// Enumerates chains over one forward-chained context.
pub(crate) struct ChainBuilder<'a> {
    context: &'a Context,
    rules: &'a ExplanationRules,
    memo: FxHashMap<Term, Vec<Chain>>,
}

impl<'a> ChainBuilder<'a> {
    /// A builder over `context`, whose facts carry their justifications.
    pub fn new(context: &'a Context, rules: &'a ExplanationRules) -> ChainBuilder<'a> {
        ChainBuilder {
            context,
            rules,
            memo: FxHashMap::default(),
        }
    }

    /// Every chain of a stored fact, at most `MAX_CHAINS`.
    pub fn of_fact(&mut self, fact: &Term) -> Vec<Chain> {
        self.fact_chains(fact, &mut Vec::new())
    }

    /// Every chain of a backward proof: stored facts by their supports,
    /// rule steps by their premises.
    pub fn of_proof(&mut self, proof: &Proof) -> Vec<Chain> {
        self.proof_chains(proof, &mut Vec::new())
    }

    fn fact_chains(&mut self, fact: &Term, path: &mut Vec<Term>) -> Vec<Chain> {
        if let Some(known) = self.memo.get(fact) {
            return known.clone();
        }
        if path.contains(fact) || path.len() >= MAX_DEPTH {
            return Vec::new();
        }
        path.push(fact.clone());
        let mut out = Vec::new();
        for support in self.context.supports(fact) {
            if out.len() >= MAX_CHAINS {
                break;
            }
            match support {
                Support::Given(source) => out.push(Chain {
                    lines: vec![Line {
                        fact: fact.clone(),
                        label: source.label,
                        weight: source.weight,
                        kind: LineKind::Given,
                        premises: Vec::new(),
                    }],
                }),
                Support::Derived(justification) => {
                    let premises: Vec<Term> = justification
                        .premises
                        .iter()
                        .filter_map(|p| self.context.fact(*p).map(|(t, _)| t.clone()))
                        .collect();
                    if self.rules.is_restatement(&justification.rule) {
                        let (label, weight) = premises
                            .first()
                            .map_or((Symbol::new(RULE_FIRED), None), |p| self.label_of(p, 0));
                        out.push(Chain {
                            lines: vec![Line {
                                fact: fact.clone(),
                                label,
                                weight,
                                kind: LineKind::Restated,
                                premises,
                            }],
                        });
                        continue;
                    }
                    let mut partial = vec![Chain::default()];
                    for premise in &premises {
                        let below = self.fact_chains(premise, path);
                        partial = product(&partial, &below);
                        if partial.is_empty() {
                            break;
                        }
                    }
                    for mut chain in partial {
                        chain.lines.push(Line {
                            fact: fact.clone(),
                            label: Symbol::new(RULE_FIRED),
                            weight: None,
                            kind: LineKind::Derived,
                            premises: premises.clone(),
                        });
                        out.push(chain);
                    }
                }
            }
        }
        out.truncate(MAX_CHAINS);
        path.pop();
        self.memo.insert(fact.clone(), out.clone());
        out
    }

    /// The label a restated fact keeps: its first premise's, followed through restatements.
    fn label_of(&self, fact: &Term, depth: usize) -> (Symbol, Option<f64>) {
        let supports = self.context.supports(fact);
        let given = supports.iter().find_map(|s| match s {
            Support::Given(source) => Some((source.label, source.weight)),
            Support::Derived(_) => None,
        });
        if let Some(given) = given {
            return given;
        }
        for support in &supports {
            if let Support::Derived(j) = support {
                if self.rules.is_restatement(&j.rule) && depth < MAX_DEPTH {
                    if let Some((first, _)) = j.premises.first().and_then(|p| self.context.fact(*p))
                    {
                        return self.label_of(first, depth + 1);
                    }
                }
            }
        }
        (Symbol::new(RULE_FIRED), None)
    }

    fn proof_chains(&mut self, proof: &Proof, path: &mut Vec<Term>) -> Vec<Chain> {
        match &proof.step {
            Step::Fact { .. } => self.fact_chains(&proof.goal, path),
            Step::Rule { premises, .. } | Step::Inherited { premises } => {
                let mut partial = vec![Chain::default()];
                let mut premise_facts = Vec::new();
                for premise in premises {
                    if matches!(premise.step, Step::Builtin | Step::Absent) {
                        continue;
                    }
                    premise_facts.push(premise.goal.clone());
                    let below = self.proof_chains(premise, path);
                    partial = product(&partial, &below);
                }
                for chain in &mut partial {
                    chain.lines.push(Line {
                        fact: proof.goal.clone(),
                        label: Symbol::new(RULE_FIRED),
                        weight: None,
                        kind: LineKind::Derived,
                        premises: premise_facts.clone(),
                    });
                }
                partial
            }
            Step::Builtin | Step::Absent => vec![Chain::default()],
        }
    }
}

/// Every way of taking one chain from each side, joined; at most `MAX_CHAINS`.
fn product(left: &[Chain], right: &[Chain]) -> Vec<Chain> {
    let mut out = Vec::new();
    'all: for a in left {
        for b in right {
            if out.len() >= MAX_CHAINS {
                break 'all;
            }
            let mut joined = a.clone();
            joined.join(b);
            out.push(joined);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use candor_kb::{read_term, Source};

    fn term(text: &str) -> Term {
        read_term(text, "<test>").unwrap()
    }

    fn rules() -> ExplanationRules {
        ExplanationRules::bundled().unwrap()
    }

    #[test]
    fn each_alternative_support_is_its_own_chain() {
        let mut kb = Context::new();
        kb.load_str(
            "(in-microtheory M) (<- (q ?x) (p ?x)) (<- (q ?x) (r ?x)) (p a) (r a)",
            "<test>",
        )
        .unwrap();
        kb.derive().unwrap();
        let rules = rules();
        let mut builder = ChainBuilder::new(&kb, &rules);
        let chains = builder.of_fact(&term("(q a)"));
        assert_eq!(chains.len(), 2);
        for chain in &chains {
            assert_eq!(chain.lines.len(), 2);
            assert_eq!(chain.root().unwrap().label.as_str(), RULE_FIRED);
        }
    }

    #[test]
    fn fewer_facts_rank_first_and_the_deciding_preference_above_all() {
        let rules = rules();
        let line = |fact: &str, label: &str| Line {
            fact: term(fact),
            label: Symbol::new(label),
            weight: None,
            kind: LineKind::Given,
            premises: Vec::new(),
        };
        let short = Chain {
            lines: vec![line("(a)", "Given")],
        };
        let long = Chain {
            lines: vec![
                line("(b)", "Given"),
                line("(prefers user (x))", "Given preference"),
            ],
        };
        let deciding = term("(prefers user (x))");
        let (s, l) = (score(&short, &rules, None), score(&long, &rules, None));
        assert_eq!(s.rank(&l), Ordering::Less);
        let (s, l) = (
            score(&short, &rules, Some(&deciding)),
            score(&long, &rules, Some(&deciding)),
        );
        assert_eq!(l.rank(&s), Ordering::Less);
    }

    #[test]
    fn trusted_sources_rank_above_commonsense_at_equal_length() {
        let rules = rules();
        let chain = |label: &str, weight| Chain {
            lines: vec![Line {
                fact: term("(a)"),
                label: Symbol::new(label),
                weight,
                kind: LineKind::Given,
                premises: Vec::new(),
            }],
        };
        let calendar = score(&chain("calendar", None), &rules, None);
        let heavy = score(&chain("ConceptNet", Some(3.0)), &rules, None);
        let light = score(&chain("ConceptNet", Some(1.0)), &rules, None);
        assert_eq!(calendar.rank(&heavy), Ordering::Less);
        assert_eq!(heavy.rank(&light), Ordering::Less);
    }

    #[test]
    fn a_given_fact_is_one_line_with_its_source() {
        let mut kb = Context::new();
        kb.assert(term("(onDay appt Wednesday)"), Source::labelled("calendar"))
            .unwrap();
        let rules = rules();
        let chains = ChainBuilder::new(&kb, &rules).of_fact(&term("(onDay appt Wednesday)"));
        assert_eq!(chains.len(), 1);
        assert_eq!(chains[0].lines[0].label.as_str(), "calendar");
        assert_eq!(chains[0].grounds(), [term("(onDay appt Wednesday)")]);
    }
}
