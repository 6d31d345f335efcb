//! The understander's grammar, read from the lexicon's `understandRule`
//! facts: which conditions on an utterance's meanings give which act, and
//! the term it makes, with the roles the machinery fills. The rules are
//! knowledge; this module only knows the small, fixed language they are
//! written in (conditions, roles, `fill`, `open`, `optional`).

use candor_kb::{Symbol, Term};

use crate::understand::Act;

/// A part of an utterance's meaning that a rule's term can be filled with
/// or a condition can test. The names are the ones rules use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Role {
    Med,
    NamedMed,
    First,
    Day,
    SaidDay,
    Slot,
    AskedSlot,
    Time,
    Activity,
    Event,
    Distance,
    Order,
    RefusedDay,
    RefusedSlot,
    WishDay,
    WishSlot,
    DayIndex,
    SlotIndex,
    LastTerm,
    Anaphor,
    Placement,
}

/// Every role with its name in rules and the variable it leaves open.
const ROLES: [(Role, &str, &str); 21] = [
    (Role::Med, "med", "med"),
    (Role::NamedMed, "namedMed", "med"),
    (Role::First, "first", "first"),
    (Role::Day, "day", "day"),
    (Role::SaidDay, "saidDay", "day"),
    (Role::Slot, "slot", "slot"),
    (Role::AskedSlot, "askedSlot", "slot"),
    (Role::Time, "time", "time"),
    (Role::Activity, "activity", "activity"),
    (Role::Event, "event", "event"),
    (Role::Distance, "distance", "distance"),
    (Role::Order, "order", "order"),
    (Role::RefusedDay, "refusedDay", "day"),
    (Role::RefusedSlot, "refusedSlot", "slot"),
    (Role::WishDay, "wishDay", "day"),
    (Role::WishSlot, "wishSlot", "slot"),
    (Role::DayIndex, "dayIndex", "day"),
    (Role::SlotIndex, "slotIndex", "slot"),
    (Role::LastTerm, "lastTerm", "term"),
    (Role::Anaphor, "anaphor", "anaphor"),
    (Role::Placement, "placement", "placement"),
];

impl Role {
    pub(crate) fn from_name(name: &str) -> Option<Role> {
        ROLES
            .iter()
            .find(|(_, n, _)| *n == name)
            .map(|(r, _, _)| *r)
    }

    /// The variable a term has where this role has no value.
    pub(crate) fn variable(self) -> &'static str {
        ROLES
            .iter()
            .find(|(r, _, _)| *r == self)
            .map(|(_, _, v)| *v)
            .unwrap_or("x")
    }

    /// The kind of name an unknown word in this role would be, for the
    /// lexicon's `unknownNameTerm` facts: a correction's wished day is a day.
    pub(crate) fn base(self) -> &'static str {
        match self {
            Role::Med | Role::NamedMed | Role::First => "med",
            Role::Day | Role::SaidDay | Role::RefusedDay | Role::WishDay | Role::DayIndex => "day",
            Role::Slot | Role::AskedSlot | Role::RefusedSlot | Role::WishSlot | Role::SlotIndex => {
                "slot"
            }
            Role::Activity | Role::Event => "activity",
            _ => "",
        }
    }
}

/// A test on an utterance's meanings.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Condition {
    Cue(Symbol),
    AnyCue(Vec<Symbol>),
    Mentioned(Role),
    Any(Vec<Condition>),
    FocusSlotDiffers,
    AboutFocusMed,
}

/// One `understandRule` fact.
#[derive(Clone, Debug)]
pub(crate) struct Rule {
    pub name: Symbol,
    pub act: Act,
    pub priority: i64,
    pub conditions: Vec<Condition>,
    /// The term, with `(fill ROLE)`, `(open ROLE)` and `(optional X)` in it.
    pub template: Term,
}

impl Rule {
    /// Reads a rule from its fact's arguments; the error says what is wrong.
    pub(crate) fn read(args: &[Term]) -> Result<Rule, String> {
        let [name, act, priority, when, template] = args else {
            return Err("a rule is (understandRule NAME ACT PRIORITY (when …) TERM)".into());
        };
        let name = name.as_sym().ok_or("the rule's name should be a name")?;
        let act_name = act.as_sym().ok_or("the act should be a name such as why")?;
        let act = Act::from_name(act_name.as_str())
            .filter(|a| *a != Act::Unknown)
            .ok_or_else(|| format!("{act_name} is not an act a rule can give"))?;
        let Term::Int(priority) = priority else {
            return Err("the priority should be a whole number".into());
        };
        if when.functor().map(Symbol::as_str) != Some("when") {
            return Err("the conditions are a list (when CONDITION …)".into());
        }
        let conditions = when
            .args()
            .iter()
            .map(read_condition)
            .collect::<Result<Vec<_>, _>>()?;
        check_template(template)?;
        Ok(Rule {
            name,
            act,
            priority: *priority,
            conditions,
            template: template.clone(),
        })
    }

    /// The cues the rule's conditions name, in order.
    pub(crate) fn cues(&self) -> Vec<Symbol> {
        let mut out = Vec::new();
        for c in &self.conditions {
            collect_cues(c, &mut out);
        }
        out
    }

    /// The predicates its term can have: every functor in the template but
    /// the template language's own.
    pub(crate) fn predicates(&self) -> Vec<Symbol> {
        let mut out = Vec::new();
        collect_predicates(&self.template, &mut out);
        out
    }
}

fn collect_cues(condition: &Condition, out: &mut Vec<Symbol>) {
    match condition {
        Condition::Cue(c) => out.push(*c),
        Condition::AnyCue(cs) => out.extend(cs.iter().copied()),
        Condition::Any(inner) => inner.iter().for_each(|c| collect_cues(c, out)),
        Condition::Mentioned(_) | Condition::FocusSlotDiffers | Condition::AboutFocusMed => {}
    }
}

fn collect_predicates(term: &Term, out: &mut Vec<Symbol>) {
    let Some(functor) = term.functor() else {
        return;
    };
    match functor.as_str() {
        "fill" | "open" => {}
        "optional" => term.args().iter().for_each(|a| collect_predicates(a, out)),
        _ => {
            if !out.contains(&functor) {
                out.push(functor);
            }
            term.args().iter().for_each(|a| collect_predicates(a, out));
        }
    }
}

fn one_role(term: &Term) -> Result<Role, String> {
    match term.args() {
        [Term::Sym(s)] => {
            Role::from_name(s.as_str()).ok_or_else(|| format!("{s} is not a role a rule knows"))
        }
        _ => Err(format!("{term} takes one role, such as med")),
    }
}

fn read_condition(term: &Term) -> Result<Condition, String> {
    let syms = || -> Result<Vec<Symbol>, String> {
        term.args()
            .iter()
            .map(|a| {
                a.as_sym()
                    .ok_or_else(|| format!("{term}: {a} should be a name"))
            })
            .collect()
    };
    match term.functor().map(Symbol::as_str) {
        Some("cue") => match syms()?.as_slice() {
            [one] => Ok(Condition::Cue(*one)),
            _ => Err(format!("{term} takes one cue")),
        },
        Some("anyCue") => Ok(Condition::AnyCue(syms()?)),
        Some("mentioned") => Ok(Condition::Mentioned(one_role(term)?)),
        Some("any") => Ok(Condition::Any(
            term.args()
                .iter()
                .map(read_condition)
                .collect::<Result<_, _>>()?,
        )),
        Some("focusSlotDiffers") => Ok(Condition::FocusSlotDiffers),
        Some("aboutFocusMed") => Ok(Condition::AboutFocusMed),
        _ => Err(format!(
            "{term} is not a condition (cue, anyCue, mentioned, any, focusSlotDiffers, aboutFocusMed)"
        )),
    }
}

fn check_template(term: &Term) -> Result<(), String> {
    match term.functor().map(Symbol::as_str) {
        Some("fill" | "open") => match one_role(term)? {
            Role::Anaphor | Role::Placement => Err(format!(
                "{term}: anaphor and placement are tested with (mentioned …), not filled"
            )),
            _ => Ok(()),
        },
        _ => match term {
            Term::Var(v) => Err(format!(
                "?{v}: a rule's term says (open ROLE) for a variable"
            )),
            Term::List(items) => items.iter().try_for_each(check_template),
            _ => Ok(()),
        },
    }
}
