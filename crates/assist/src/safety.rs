//! The safety guard: a hint may never lead to a placement that breaks a
//! prescription constraint.

use std::fmt;
use std::path::Path;
use std::sync::Arc;

use candor_kb::{
    read_knowledge, Context, Item, KbError, KnowledgeDir, Pred, Source, Statement, Symbol, Term,
};

use crate::error::AssistError;

/// A broken prescription constraint: `(violation KIND MED DAY SLOT)`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Violation {
    /// The fact that states it.
    pub fact: Term,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.fact)
    }
}

/// Checks hints against the prescription constraints of `safety.krf`.
#[derive(Debug)]
pub struct SafetyGuard {
    /// The constraint rules, added to the grid being checked.
    rules: Vec<Item>,
    /// The vocabulary and medication rules, for grids that lack them.
    domain: Vec<Item>,
    /// A predicate the domain's rules define: a grid with rules for it has
    /// the domain's rules already.
    domain_rule: Option<Pred>,
    /// `(P KIND MED A B)`: something wrong with the whole organizer.
    problem: Symbol,
    /// `(P KIND MED DAY SLOT)`: a broken prescription constraint.
    violation: Symbol,
}

/// The role, in a knowledge folder's `manifest.krf`, of the constraint rules.
pub const SAFETY_ROLE: &str = "safety";

/// The role of the facts and rules a grid is checked with when it lacks
/// them (the vocabulary and the medication rules, in the pill-sorting folder).
pub const PRESCRIPTION_ROLE: &str = "prescription";

impl SafetyGuard {
    /// Loads the guard from a knowledge folder, through its manifest.
    pub fn load(dir: impl AsRef<Path>) -> Result<SafetyGuard, AssistError> {
        SafetyGuard::from_knowledge(&KnowledgeDir::open(dir)?)
    }

    /// Loads the files of [`SAFETY_ROLE`] as the constraints, and those of
    /// [`PRESCRIPTION_ROLE`] for grids that lack them.
    pub fn from_knowledge(dir: &KnowledgeDir) -> Result<SafetyGuard, AssistError> {
        let read = |role: &str| -> Result<Vec<Item>, AssistError> {
            let mut items = Vec::new();
            for path in dir.files(role)? {
                let text = std::fs::read_to_string(&path).map_err(|source| KbError::Io {
                    path: path.display().to_string(),
                    source,
                })?;
                items.extend(read_knowledge(&text, &path.display().to_string())?);
            }
            Ok(items)
        };
        let domain = read(PRESCRIPTION_ROLE)?;
        let mut known = Context::new();
        for item in &domain {
            if let Statement::Fact(fact) = &item.statement {
                if fact.functor().map(|f| f.as_str()) == Some(GRID_PREDICATE) {
                    known.assert(fact.clone(), Source::labelled(item.source.as_str()))?;
                }
            }
        }
        let names = known.symbol_pairs(GRID_PREDICATE);
        Ok(SafetyGuard {
            rules: read(SAFETY_ROLE)?,
            domain_rule: domain.iter().find_map(|item| match &item.statement {
                Statement::Rule(rule) => Some(rule.pred()),
                Statement::Fact(_) => None,
            }),
            domain,
            problem: grid_predicate(&names, "organizerCheck")?,
            violation: grid_predicate(&names, "brokenConstraint")?,
        })
    }

    /// The prescription constraints the organizer `grid` breaks now.
    pub fn violations(&self, grid: &Arc<Context>) -> Result<Vec<Violation>, AssistError> {
        let view = self.view(grid)?;
        self.violations_in(&view)
    }

    /// Fails with the violations that following `hint` would add to `grid`.
    pub fn check(&self, grid: &Arc<Context>, hint: &Term) -> Result<(), AssistError> {
        let before = Arc::new(self.view(grid)?);
        let known = self.violations_in(&before)?;
        let mut after = Context::child(&before);
        apply(&mut after, hint)?;
        let added: Vec<Violation> = self
            .violations_in(&after)?
            .into_iter()
            .filter(|v| !known.contains(v))
            .collect();
        if added.is_empty() {
            Ok(())
        } else {
            Err(AssistError::Unsafe {
                hint: hint.clone(),
                violations: added,
            })
        }
    }

    /// The grid with the constraint rules, and the domain rules if it lacks them.
    fn view(&self, grid: &Arc<Context>) -> Result<Context, AssistError> {
        let mut view = Context::child(grid);
        let lacks_domain = self.domain_rule.is_some_and(|p| !grid.has_rules_for(p));
        let items = self
            .rules
            .iter()
            .chain(lacks_domain.then_some(&self.domain).into_iter().flatten());
        for item in items {
            match &item.statement {
                Statement::Fact(fact) => {
                    view.assert(fact.clone(), Source::labelled(item.source.as_str()))?;
                }
                Statement::Rule(rule) => view.add_rule(rule.clone()),
            }
        }
        Ok(view)
    }

    /// What is still wrong with the organizer `grid`: every
    /// `(organizerProblem KIND MED A B)` of the knowledge (a dose missing, a
    /// pill misplaced or extra, a broken prescription, a medication whose
    /// place the knowledge cannot decide). The week is sorted exactly when
    /// there is none.
    pub fn problems(&self, grid: &Arc<Context>) -> Result<Vec<Term>, AssistError> {
        let view = self.view(grid)?;
        let vars = ["kind", "med", "a", "b"];
        let goal = Term::app(self.problem.as_str(), vars.map(Term::var));
        let mut found: Vec<Term> = view
            .query(&goal)?
            .into_iter()
            .filter_map(|a| {
                let parts = vars.map(|v| a.binding(v).cloned());
                let [Some(k), Some(m), Some(x), Some(y)] = parts else {
                    return None;
                };
                Some(Term::app(self.problem.as_str(), [k, m, x, y]))
            })
            .collect();
        found.sort_by_key(|t| t.to_string());
        found.dedup();
        Ok(found)
    }

    fn violations_in(&self, view: &Context) -> Result<Vec<Violation>, AssistError> {
        let vars = ["kind", "med", "day", "slot"];
        let goal = Term::app(self.violation.as_str(), vars.map(Term::var));
        let mut found: Vec<Violation> = view
            .query(&goal)?
            .into_iter()
            .filter_map(|a| {
                let parts = vars.map(|v| a.binding(v).cloned());
                let [Some(k), Some(m), Some(d), Some(s)] = parts else {
                    return None;
                };
                Some(Violation {
                    fact: Term::app(self.violation.as_str(), [k, m, d, s]),
                })
            })
            .collect();
        found.sort_by_key(|v| v.fact.to_string());
        Ok(found)
    }
}

/// The knowledge's names for the organizer's predicates: `(gridPredicate
/// ROLE PREDICATE)` facts (in the pill-sorting folder, `vocabulary.krf`), so
/// that the code knows the roles and the knowledge the names.
pub const GRID_PREDICATE: &str = "gridPredicate";

/// The organizer's predicates, by the role the Hint Engine knows them by.
struct GridNames {
    /// `(P MED DAY SLOT)`: the compartment holds at least one pill of MED.
    present: Symbol,
    /// `(P MED DAY SLOT N)`: how many, written whenever there are two or more.
    counted: Symbol,
    /// `(P MED DAY SLOT N)`: how many it holds, derived from the two above.
    held: Symbol,
    /// `(P DAY INDEX)`: a day's index in plan steps.
    day_index: Symbol,
    /// `(P SLOT INDEX)`: a slot's index in plan steps.
    slot_index: Symbol,
    /// `(P STEP EFFECT)`: whether a plan step adds or removes a pill.
    step_effect: Symbol,
}

impl GridNames {
    /// Reads the names from the `gridPredicate` facts visible in `kb`.
    fn of(kb: &Context) -> Result<GridNames, AssistError> {
        let names = kb.symbol_pairs(GRID_PREDICATE);
        let name = |role| grid_predicate(&names, role);
        Ok(GridNames {
            present: name("present")?,
            counted: name("counted")?,
            held: name("held")?,
            day_index: name("dayNumber")?,
            slot_index: name("slotNumber")?,
            step_effect: name("stepEffect")?,
        })
    }
}

/// The predicate the knowledge gives `role`.
fn grid_predicate(names: &[(Symbol, Symbol)], role: &str) -> Result<Symbol, AssistError> {
    names
        .iter()
        .find(|(r, _)| r.as_str() == role)
        .map(|(_, p)| *p)
        .ok_or_else(|| AssistError::Model {
            file: "the organizer's knowledge".into(),
            what: format!("no ({GRID_PREDICATE} {role} PREDICATE) fact"),
        })
}

/// Applies a plan step such as `(addPill MED DAY SLOT)` or `(removePill MED
/// DAY SLOT)`, with grid indexes, to the organizer in `kb`. What a step does
/// is the knowledge's step effect (`gridAction`: add or remove).
pub fn apply(kb: &mut Context, hint: &Term) -> Result<(), AssistError> {
    let not_action = || AssistError::NotAnAction { hint: hint.clone() };
    let (Some(kind), [Term::Sym(med), Term::Int(day), Term::Int(slot)]) =
        (hint.functor(), hint.args())
    else {
        return Err(not_action());
    };
    let names = GridNames::of(kb)?;
    let answer = |goal: Term, var: &str| -> Result<Option<Term>, AssistError> {
        Ok(kb
            .first_answer(&goal)?
            .and_then(|a| a.binding(var).cloned()))
    };
    let effect = answer(
        Term::app(
            names.step_effect.as_str(),
            [Term::Sym(kind), Term::var("effect")],
        ),
        "effect",
    )?
    .ok_or_else(not_action)?;
    let name_of = |pred: Symbol, index: i64| {
        answer(
            Term::app(pred.as_str(), [Term::var("name"), Term::Int(index)]),
            "name",
        )
    };
    let (Some(Term::Sym(day)), Some(Term::Sym(slot))) = (
        name_of(names.day_index, *day)?,
        name_of(names.slot_index, *slot)?,
    ) else {
        return Err(not_action());
    };
    let held = count_in(kb, &names, *med, day, slot)?;
    let count = match effect.as_sym().map(|e| e.as_str()) {
        Some("add") => held + 1,
        Some("remove") if held > 0 => held - 1,
        _ => return Err(not_action()),
    };
    write_count(
        kb,
        &names,
        [*med, day, slot],
        count,
        Source::labelled("Observed"),
    )
}

/// How many pills of `med` the compartment `day` `slot` holds in `kb`.
pub fn pill_count(
    kb: &Context,
    med: Symbol,
    day: Symbol,
    slot: Symbol,
) -> Result<u32, AssistError> {
    count_in(kb, &GridNames::of(kb)?, med, day, slot)
}

fn count_in(
    kb: &Context,
    names: &GridNames,
    med: Symbol,
    day: Symbol,
    slot: Symbol,
) -> Result<u32, AssistError> {
    let goal = Term::app(
        names.held.as_str(),
        [
            Term::Sym(med),
            Term::Sym(day),
            Term::Sym(slot),
            Term::var("n"),
        ],
    );
    Ok(
        match kb
            .first_answer(&goal)?
            .and_then(|a| a.binding("n").cloned())
        {
            Some(Term::Int(n)) => u32::try_from(n).unwrap_or(0),
            _ => 0,
        },
    )
}

/// Makes `kb` hold `count` pills of `med` in the compartment `day` `slot`:
/// the knowledge's "present" fact (`pillAt`) for one or more, with its
/// "counted" fact (`pillCount … N`) for two or more.
pub fn set_pill_count(
    kb: &mut Context,
    med: Symbol,
    day: Symbol,
    slot: Symbol,
    count: u32,
    source: Source,
) -> Result<(), AssistError> {
    let names = GridNames::of(kb)?;
    write_count(kb, &names, [med, day, slot], count, source)
}

fn write_count(
    kb: &mut Context,
    names: &GridNames,
    cell: [Symbol; 3],
    count: u32,
    source: Source,
) -> Result<(), AssistError> {
    let cell = cell.map(Term::Sym);
    let present = Term::app(names.present.as_str(), cell.clone());
    kb.retract(&present);
    let mut counted = Vec::new();
    let _ = kb.for_each_fact(
        Pred {
            name: names.counted,
            arity: 4,
        },
        &[(0, &cell[0]), (1, &cell[1]), (2, &cell[2])],
        &mut |_, fact| {
            counted.push(fact.clone());
            std::ops::ControlFlow::Continue(())
        },
    );
    for fact in &counted {
        kb.retract(fact);
    }
    if count >= 1 {
        kb.assert(present, source.clone())?;
    }
    if count >= 2 {
        let mut args = cell.to_vec();
        args.push(Term::Int(i64::from(count)));
        kb.assert(Term::app(names.counted.as_str(), args), source)?;
    }
    Ok(())
}
