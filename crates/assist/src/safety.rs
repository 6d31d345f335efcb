//! The safety guard: a hint may never lead to a placement that breaks a
//! prescription constraint.

use std::fmt;
use std::path::Path;
use std::sync::Arc;

use candor_kb::{
    read_knowledge, read_term, Context, Item, KbError, KnowledgeDir, Pred, Source, Statement,
    Symbol, Term,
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
        Ok(SafetyGuard {
            rules: read(SAFETY_ROLE)?,
            domain: read(PRESCRIPTION_ROLE)?,
        })
    }

    /// The prescription constraints the organizer `grid` breaks now.
    pub fn violations(&self, grid: &Arc<Context>) -> Result<Vec<Violation>, AssistError> {
        let view = self.view(grid)?;
        Self::violations_in(&view)
    }

    /// Fails with the violations that following `hint` would add to `grid`.
    pub fn check(&self, grid: &Arc<Context>, hint: &Term) -> Result<(), AssistError> {
        let before = Arc::new(self.view(grid)?);
        let known = Self::violations_in(&before)?;
        let mut after = Context::child(&before);
        apply(&mut after, hint)?;
        let added: Vec<Violation> = Self::violations_in(&after)?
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
        let before_activity = Pred {
            name: Symbol::new("beforeActivity"),
            arity: 4,
        };
        let items = self.rules.iter().chain(
            (!grid.has_rules_for(before_activity))
                .then_some(&self.domain)
                .into_iter()
                .flatten(),
        );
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
        let goal = read_term("(organizerProblem ?kind ?med ?a ?b)", "<safety>")?;
        let mut found: Vec<Term> = view
            .query(&goal)?
            .into_iter()
            .filter_map(|a| {
                let parts = ["kind", "med", "a", "b"].map(|v| a.binding(v).cloned());
                let [Some(k), Some(m), Some(x), Some(y)] = parts else {
                    return None;
                };
                Some(Term::app("organizerProblem", [k, m, x, y]))
            })
            .collect();
        found.sort_by_key(|t| t.to_string());
        found.dedup();
        Ok(found)
    }

    fn violations_in(view: &Context) -> Result<Vec<Violation>, AssistError> {
        let goal = read_term("(violation ?kind ?med ?day ?slot)", "<safety>")?;
        let mut found: Vec<Violation> = view
            .query(&goal)?
            .into_iter()
            .filter_map(|a| {
                let parts = ["kind", "med", "day", "slot"].map(|v| a.binding(v).cloned());
                let [Some(k), Some(m), Some(d), Some(s)] = parts else {
                    return None;
                };
                Some(Violation {
                    fact: Term::app("violation", [k, m, d, s]),
                })
            })
            .collect();
        found.sort_by_key(|v| v.fact.to_string());
        Ok(found)
    }
}

/// Applies a plan step such as `(addPill MED DAY SLOT)` or `(removePill MED
/// DAY SLOT)`, with grid indexes, to the organizer in `kb`. What a step does
/// is the knowledge's `(gridAction STEP add|remove)`.
pub fn apply(kb: &mut Context, hint: &Term) -> Result<(), AssistError> {
    let not_action = || AssistError::NotAnAction { hint: hint.clone() };
    let (Some(kind), [Term::Sym(med), Term::Int(day), Term::Int(slot)]) =
        (hint.functor(), hint.args())
    else {
        return Err(not_action());
    };
    let answer = |goal: Term, var: &str| -> Result<Option<Term>, AssistError> {
        Ok(kb
            .first_answer(&goal)?
            .and_then(|a| a.binding(var).cloned()))
    };
    let effect = answer(
        Term::app("gridAction", [Term::Sym(kind), Term::var("effect")]),
        "effect",
    )?
    .ok_or_else(not_action)?;
    let name_of = |pred: &str, index: i64| {
        answer(
            Term::app(pred, [Term::var("name"), Term::Int(index)]),
            "name",
        )
    };
    let (Some(Term::Sym(day)), Some(Term::Sym(slot))) =
        (name_of("dayIndex", *day)?, name_of("slotIndex", *slot)?)
    else {
        return Err(not_action());
    };
    let held = pill_count(kb, *med, day, slot)?;
    let count = match effect.as_sym().map(|e| e.as_str()) {
        Some("add") => held + 1,
        Some("remove") if held > 0 => held - 1,
        _ => return Err(not_action()),
    };
    set_pill_count(kb, *med, day, slot, count, Source::labelled("Observed"))
}

/// How many pills of `med` the compartment `day` `slot` holds in `kb`.
pub fn pill_count(kb: &Context, med: Symbol, day: Symbol, slot: Symbol) -> Result<u32, KbError> {
    let goal = Term::app(
        "pillsIn",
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
/// `(pillAt MED DAY SLOT)` for one or more, with `(pillCount MED DAY SLOT N)`
/// for two or more.
pub fn set_pill_count(
    kb: &mut Context,
    med: Symbol,
    day: Symbol,
    slot: Symbol,
    count: u32,
    source: Source,
) -> Result<(), AssistError> {
    let cell = [Term::Sym(med), Term::Sym(day), Term::Sym(slot)];
    let present = Term::app("pillAt", cell.clone());
    kb.retract(&present);
    let mut counted = Vec::new();
    let _ = kb.for_each_fact(
        Pred {
            name: Symbol::new("pillCount"),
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
        kb.assert(Term::app("pillCount", args), source)?;
    }
    Ok(())
}
