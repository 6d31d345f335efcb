//! Goals and Horn rules: what a rule body or a query may say.

use std::fmt;

use crate::builtin::Builtin;
use crate::compiled::CompiledRule;
use crate::error::KbError;
use crate::symbol::Symbol;
use crate::term::Term;

/// A predicate: its name and arity.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Pred {
    /// The predicate's name.
    pub name: Symbol,
    /// How many arguments it takes.
    pub arity: usize,
}

impl Pred {
    /// The predicate of a compound term with a constant functor.
    pub fn of(term: &Term) -> Option<Pred> {
        Some(Pred {
            name: term.functor()?,
            arity: term.args().len(),
        })
    }
}

impl fmt::Display for Pred {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.name, self.arity)
    }
}

/// A goal: an atom to prove, or a combination of goals.
#[derive(Clone, PartialEq, Debug)]
pub enum Goal {
    /// A fact pattern or rule head to prove, such as `(isa ?x Medication)`.
    Atom(Term),
    /// A call to a built-in such as `(difference ?a ?b ?c)`.
    Builtin(Builtin, Term),
    /// All of the goals, in order.
    And(Vec<Goal>),
    /// Any of the goals, tried in order.
    Or(Vec<Goal>),
    /// Negation as failure: the goal has no proof.
    Not(Box<Goal>),
}

impl Goal {
    /// Reads a goal from its term form: `(and …)`, `(or …)`, `(not …)`, a
    /// built-in call or an atom.
    pub fn from_term(term: &Term) -> Result<Goal, KbError> {
        let Some(name) = term.functor() else {
            return Err(KbError::BadGoal {
                goal: term.to_string(),
                why: "a goal is a list that starts with a predicate name".into(),
            });
        };
        let args = term.args();
        match name.as_str() {
            "and" => Ok(Goal::And(
                args.iter().map(Goal::from_term).collect::<Result<_, _>>()?,
            )),
            "or" => Ok(Goal::Or(
                args.iter().map(Goal::from_term).collect::<Result<_, _>>()?,
            )),
            "not" => match args {
                [inner] => Ok(Goal::Not(Box::new(Goal::from_term(inner)?))),
                _ => Err(KbError::BadGoal {
                    goal: term.to_string(),
                    why: format!("not takes one goal, got {}", args.len()),
                }),
            },
            _ => match Builtin::lookup(name, args.len(), term)? {
                Some(Builtin::Count) => {
                    // Check the counted goal now, so a bad one is a load-time error.
                    Goal::from_term(&args[1])?;
                    Ok(Goal::Builtin(Builtin::Count, term.clone()))
                }
                Some(builtin) => Ok(Goal::Builtin(builtin, term.clone())),
                None => Ok(Goal::Atom(term.clone())),
            },
        }
    }

    /// Calls `visit` with every atom (and built-in call) in the goal, with
    /// whether it stands under a negation.
    pub fn visit_atoms(&self, negated: bool, visit: &mut impl FnMut(&Term, bool)) {
        match self {
            // Counting a goal, like negating it, needs it complete first.
            Goal::Builtin(Builtin::Count, t) => {
                visit(t, negated);
                if let Ok(inner) = Goal::from_term(&t.args()[1]) {
                    inner.visit_atoms(true, visit);
                }
            }
            Goal::Atom(t) | Goal::Builtin(_, t) => visit(t, negated),
            Goal::And(goals) | Goal::Or(goals) => {
                goals.iter().for_each(|g| g.visit_atoms(negated, visit))
            }
            Goal::Not(inner) => inner.visit_atoms(true, visit),
        }
    }
}

impl fmt::Display for Goal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let join = |f: &mut fmt::Formatter<'_>, op: &str, goals: &[Goal]| {
            write!(f, "({op}")?;
            for g in goals {
                write!(f, " {g}")?;
            }
            write!(f, ")")
        };
        match self {
            Goal::Atom(t) | Goal::Builtin(_, t) => write!(f, "{t}"),
            Goal::And(goals) => join(f, "and", goals),
            Goal::Or(goals) => join(f, "or", goals),
            Goal::Not(inner) => write!(f, "(not {inner})"),
        }
    }
}

/// A Horn rule `(<- HEAD BODY…)`: the head holds when every body goal does.
#[derive(Clone, Debug)]
pub struct Rule {
    /// The conclusion, a compound term with a constant functor.
    pub head: Term,
    /// The premises, proved left to right.
    pub body: Vec<Goal>,
    /// Where the rule was written, `file:line`, when it came from a file.
    pub origin: Option<String>,
    /// The microtheory it was stated in, when it came from a file.
    pub microtheory: Option<Symbol>,
    pred: Pred,
    pub(crate) compiled: CompiledRule,
}

impl Rule {
    /// A rule from its head and body terms.
    pub fn new(head: Term, body: &[Term]) -> Result<Rule, KbError> {
        let Some(pred) = Pred::of(&head) else {
            return Err(KbError::BadRule {
                rule: head.to_string(),
                why: "the head must be a list that starts with a predicate name".into(),
            });
        };
        // `isa` is the one built-in that rules may extend: it climbs `genls`
        // from whatever isa facts and rules give.
        let builtin = Builtin::lookup(pred.name, pred.arity, &head)?;
        if matches!(pred.name.as_str(), "and" | "or" | "not")
            || builtin.is_some_and(|b| b != Builtin::Isa)
        {
            return Err(KbError::BadRule {
                rule: head.to_string(),
                why: format!("`{}` is built in and cannot be redefined", pred.name),
            });
        }
        let body = body
            .iter()
            .map(Goal::from_term)
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Rule {
            compiled: CompiledRule::new(&head, &body),
            head,
            body,
            origin: None,
            microtheory: None,
            pred,
        })
    }

    /// The predicate the rule concludes.
    pub fn pred(&self) -> Pred {
        self.pred
    }
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "(<- {}", self.head)?;
        for g in &self.body {
            write!(f, " {g}")?;
        }
        write!(f, ")")
    }
}
