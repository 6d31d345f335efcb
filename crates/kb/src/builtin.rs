//! The built-in predicates: equality, comparison, arithmetic in the paper's
//! argument order, list membership, clock times and `isa` through `genls`.
//!
//! Built-ins work on whatever their arguments are bound to when they are
//! reached; they are evaluated by the prover, not stored as facts.

use crate::error::KbError;
use crate::symbol::Symbol;
use crate::term::{Decimal, Term};

/// A built-in predicate.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Builtin {
    /// `(= a b)`: a and b unify.
    Equal,
    /// `(different a b …)`: no two of the (bound) arguments are the same.
    Different,
    /// `(< a b)` and the other numeric comparisons.
    Compare(Comparison),
    /// `(difference a b c)`, `(sum a b c)`, `(product a b c)`, `(quotient a b c)`:
    /// c = a op b, with any two arguments bound.
    Arithmetic(Operation),
    /// `(member x list)`: x is an item of the bound list.
    Member,
    /// `(isa x class)`: an `isa` fact or rule, closed upward through `genls`.
    Isa,
    /// `(clockHour "1pm" h)`: h is the hour of the day a clock time names, 0 to 24.
    ClockHour,
    /// `(count n goal)`: n is how many distinct solutions the goal has.
    Count,
}

/// A numeric comparison.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Comparison {
    /// `<`
    Less,
    /// `<=`
    LessOrEqual,
    /// `>`
    Greater,
    /// `>=`
    GreaterOrEqual,
}

/// An arithmetic relation between three numbers.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Operation {
    /// c = a − b
    Difference,
    /// c = a + b
    Sum,
    /// c = a × b
    Product,
    /// c = a ÷ b
    Quotient,
}

const BUILTINS: &[(&str, Option<usize>, Builtin)] = &[
    ("=", Some(2), Builtin::Equal),
    ("different", None, Builtin::Different),
    ("<", Some(2), Builtin::Compare(Comparison::Less)),
    ("<=", Some(2), Builtin::Compare(Comparison::LessOrEqual)),
    (">", Some(2), Builtin::Compare(Comparison::Greater)),
    (">=", Some(2), Builtin::Compare(Comparison::GreaterOrEqual)),
    (
        "difference",
        Some(3),
        Builtin::Arithmetic(Operation::Difference),
    ),
    ("sum", Some(3), Builtin::Arithmetic(Operation::Sum)),
    ("product", Some(3), Builtin::Arithmetic(Operation::Product)),
    (
        "quotient",
        Some(3),
        Builtin::Arithmetic(Operation::Quotient),
    ),
    ("member", Some(2), Builtin::Member),
    ("isa", Some(2), Builtin::Isa),
    ("clockHour", Some(2), Builtin::ClockHour),
    ("count", Some(2), Builtin::Count),
];

impl Builtin {
    /// The built-in called `name`, if there is one, checking its arity.
    ///
    /// Names made only of punctuation (`!=`, `=<`) are reserved for built-ins,
    /// so a misspelt operator is an error rather than a predicate with no facts.
    pub fn lookup(name: Symbol, arity: usize, call: &Term) -> Result<Option<Builtin>, KbError> {
        let text = name.as_str();
        if let Some((_, expected, builtin)) = BUILTINS.iter().find(|(n, _, _)| *n == text) {
            return match expected {
                Some(n) if *n != arity => Err(KbError::BuiltinArity {
                    call: call.to_string(),
                    builtin: text.to_string(),
                    expected: *n,
                    got: arity,
                }),
                None if arity < 2 => Err(KbError::BuiltinArity {
                    call: call.to_string(),
                    builtin: text.to_string(),
                    expected: 2,
                    got: arity,
                }),
                _ => Ok(Some(*builtin)),
            };
        }
        if text.chars().all(|c| c.is_ascii_punctuation()) {
            return Err(KbError::UnknownBuiltin {
                call: call.to_string(),
                name: text.to_string(),
                known: BUILTINS
                    .iter()
                    .map(|(n, _, _)| *n)
                    .collect::<Vec<_>>()
                    .join(" "),
            });
        }
        Ok(None)
    }
}

/// A number, kept whole while it can be.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Number {
    Int(i64),
    Dec(f64),
}

impl Number {
    pub(crate) fn of(term: &Term) -> Option<Number> {
        match term {
            Term::Int(i) => Some(Number::Int(*i)),
            Term::Dec(d) => Some(Number::Dec(d.get())),
            _ => None,
        }
    }

    fn float(self) -> f64 {
        match self {
            Number::Int(i) => i as f64,
            Number::Dec(d) => d,
        }
    }

    pub(crate) fn to_term(self) -> Option<Term> {
        match self {
            Number::Int(i) => Some(Term::Int(i)),
            Number::Dec(d) => Decimal::new(d).map(Term::Dec),
        }
    }

    pub(crate) fn equals(self, other: Number) -> bool {
        match (self, other) {
            (Number::Int(a), Number::Int(b)) => a == b,
            (a, b) => a.float() == b.float(),
        }
    }

    pub(crate) fn compare(self, other: Number, how: Comparison) -> bool {
        let ordering = match (self, other) {
            (Number::Int(a), Number::Int(b)) => a.cmp(&b),
            (a, b) => match a.float().partial_cmp(&b.float()) {
                Some(o) => o,
                None => return false,
            },
        };
        match how {
            Comparison::Less => ordering.is_lt(),
            Comparison::LessOrEqual => ordering.is_le(),
            Comparison::Greater => ordering.is_gt(),
            Comparison::GreaterOrEqual => ordering.is_ge(),
        }
    }

    fn add(self, o: Number) -> Option<Number> {
        match (self, o) {
            (Number::Int(a), Number::Int(b)) => a.checked_add(b).map(Number::Int),
            (a, b) => Some(Number::Dec(a.float() + b.float())),
        }
    }

    fn sub(self, o: Number) -> Option<Number> {
        match (self, o) {
            (Number::Int(a), Number::Int(b)) => a.checked_sub(b).map(Number::Int),
            (a, b) => Some(Number::Dec(a.float() - b.float())),
        }
    }

    fn mul(self, o: Number) -> Option<Number> {
        match (self, o) {
            (Number::Int(a), Number::Int(b)) => a.checked_mul(b).map(Number::Int),
            (a, b) => Some(Number::Dec(a.float() * b.float())),
        }
    }

    /// Division; whole when exact. `None` on division by zero.
    fn div(self, o: Number) -> Option<Number> {
        if o.float() == 0.0 {
            return None;
        }
        match (self, o) {
            (Number::Int(a), Number::Int(b)) if a.checked_rem(b) == Some(0) => {
                a.checked_div(b).map(Number::Int)
            }
            (a, b) => Some(Number::Dec(a.float() / b.float())),
        }
    }
}

/// What an arithmetic call works out from its bound arguments.
pub(crate) enum Solved {
    /// Argument `index` must equal the value.
    Bind(usize, Number),
    /// All three were bound; whether the relation holds.
    Check(bool),
    /// The relation has no solution (division by zero, overflow).
    Fails,
}

/// Solves `c = a op b` for whichever argument is unbound.
pub(crate) fn solve_arithmetic(op: Operation, args: [Option<Number>; 3]) -> Option<Solved> {
    let result = |n: Option<Number>, index| match n {
        Some(n) => Solved::Bind(index, n),
        None => Solved::Fails,
    };
    Some(match args {
        [Some(a), Some(b), Some(c)] => match apply(op, a, b) {
            Some(v) => Solved::Check(v.equals(c)),
            None => Solved::Fails,
        },
        [Some(a), Some(b), None] => result(apply(op, a, b), 2),
        [Some(a), None, Some(c)] => result(
            match op {
                Operation::Difference => a.sub(c),
                Operation::Sum => c.sub(a),
                Operation::Product => c.div(a),
                Operation::Quotient => a.div(c),
            },
            1,
        ),
        [None, Some(b), Some(c)] => result(
            match op {
                Operation::Difference => c.add(b),
                Operation::Sum => c.sub(b),
                Operation::Product => c.div(b),
                Operation::Quotient => c.mul(b),
            },
            0,
        ),
        _ => return None,
    })
}

fn apply(op: Operation, a: Number, b: Number) -> Option<Number> {
    match op {
        Operation::Difference => a.sub(b),
        Operation::Sum => a.add(b),
        Operation::Product => a.mul(b),
        Operation::Quotient => a.div(b),
    }
}

/// The hour of the day a clock time names, as the `clockHour` built-in
/// gives it: a whole number when it is on the hour, else a decimal.
/// `"1pm"` → 13, `"8:30 pm"` → 20.5, `"13:00"` → 13, `"noon"` → 12,
/// `"midnight"` → 0; `None` for text that is no clock time.
///
/// This is the one reader of clock times: the planner's prover and the
/// dialogue call it rather than keep their own.
///
/// ```
/// use candor_kb::{builtin::clock_hour, Term};
/// assert_eq!(clock_hour("1pm"), Some(Term::Int(13)));
/// assert_eq!(clock_hour("8:30 pm").map(|t| t.to_string()), Some("20.5".into()));
/// assert_eq!(clock_hour("soon"), None);
/// ```
pub fn clock_hour(text: &str) -> Option<Term> {
    clock_number(text).and_then(Number::to_term)
}

/// [`clock_hour`] as hours and minutes: `"8:30pm"` → `(20, 30)`.
pub fn clock_time(text: &str) -> Option<(u32, u32)> {
    let hour = clock_number(text)?.float();
    let whole = hour.floor();
    Some((whole as u32, ((hour - whole) * 60.0).round() as u32))
}

/// What an arithmetic built-in (`sum`, `difference`, `product`, `quotient`,
/// each `(op A B C)` meaning `C = A op B`) works out from its arguments.
#[derive(Clone, Debug, PartialEq)]
pub enum Arithmetic {
    /// Argument `index` (0, 1 or 2) must be this value.
    Bind(usize, Term),
    /// All three were given; whether the relation holds.
    Check(bool),
    /// The relation has no solution: division by zero, overflow.
    Fails,
    /// Fewer than two arguments were given.
    Unbound,
    /// Argument `index` is not a number.
    NotANumber(usize),
}

/// Solves `C = A op B` for whichever one of `args` is `None`, with the kb's
/// number rules (whole numbers stay whole while they can; decimals
/// otherwise). The single implementation of the kb's and the planner's
/// arithmetic.
///
/// ```
/// use candor_kb::{builtin::{arithmetic, Arithmetic}, Operation, Term};
/// let two = Term::Int(2);
/// let one = Term::Int(1);
/// // (difference 2 ?x 1): ?x = 1
/// assert_eq!(
///     arithmetic(Operation::Difference, [Some(&two), None, Some(&one)]),
///     Arithmetic::Bind(1, Term::Int(1))
/// );
/// ```
pub fn arithmetic(op: Operation, args: [Option<&Term>; 3]) -> Arithmetic {
    let mut numbers = [None, None, None];
    for (i, arg) in args.iter().enumerate() {
        if let Some(term) = arg {
            match Number::of(term) {
                Some(n) => numbers[i] = Some(n),
                None => return Arithmetic::NotANumber(i),
            }
        }
    }
    match solve_arithmetic(op, numbers) {
        None => Arithmetic::Unbound,
        Some(Solved::Check(holds)) => Arithmetic::Check(holds),
        Some(Solved::Fails) => Arithmetic::Fails,
        Some(Solved::Bind(i, value)) => match value.to_term() {
            Some(term) => Arithmetic::Bind(i, term),
            None => Arithmetic::Fails,
        },
    }
}

/// Compares two numbers as `<`, `<=`, `>`, `>=` do; `None` when either is
/// not a number.
pub fn compare(a: &Term, b: &Term, how: Comparison) -> Option<bool> {
    Some(Number::of(a)?.compare(Number::of(b)?, how))
}

/// The classes `direct` reaches through `genls`, breadth-first, each once,
/// starting with `direct` itself: how `(isa x c)` holds when `x` is directly
/// an instance of `direct`. `parents(class, add)` calls `add(superclass,
/// edge)` for each `(genls class superclass)`; each class found comes with the
/// index of the class it was reached from and that edge, so a caller can
/// rebuild the chain (the kb keeps fact references for its proofs).
///
/// ```
/// use candor_kb::{builtin::genls_closure, Term};
/// let up = |c: &Term, add: &mut dyn FnMut(Term, ())| match c.to_string().as_str() {
///     "Levodopa" => add(Term::sym("Medication"), ()),
///     "Medication" => add(Term::sym("Pill"), ()),
///     _ => {}
/// };
/// let classes: Vec<String> = genls_closure(Term::sym("Levodopa"), up)
///     .into_iter()
///     .map(|(c, _)| c.to_string())
///     .collect();
/// assert_eq!(classes, ["Levodopa", "Medication", "Pill"]);
/// ```
pub fn genls_closure<E>(
    direct: Term,
    mut parents: impl FnMut(&Term, &mut dyn FnMut(Term, E)),
) -> Vec<(Term, Option<(usize, E)>)> {
    let mut reached: Vec<(Term, Option<(usize, E)>)> = vec![(direct.clone(), None)];
    let mut known: rustc_hash::FxHashSet<Term> = rustc_hash::FxHashSet::default();
    known.insert(direct);
    let mut i = 0;
    while i < reached.len() {
        let from = reached[i].0.clone();
        let mut found = Vec::new();
        parents(&from, &mut |up, edge| {
            if known.insert(up.clone()) {
                found.push((up, Some((i, edge))));
            }
        });
        reached.extend(found);
        i += 1;
    }
    reached
}

/// The hour of a clock time as a kb number.
pub(crate) fn clock_number(text: &str) -> Option<Number> {
    let lower = text.trim().to_ascii_lowercase();
    match lower.as_str() {
        "noon" | "midday" => return Some(Number::Int(12)),
        "midnight" => return Some(Number::Int(0)),
        _ => {}
    }
    let (clock, meridiem) = if let Some(rest) = lower.strip_suffix("am") {
        (rest.trim_end().trim_end_matches('.'), Some(false))
    } else if let Some(rest) = lower.strip_suffix("pm") {
        (rest.trim_end().trim_end_matches('.'), Some(true))
    } else {
        (lower.as_str(), None)
    };
    let (hours, minutes) = match clock.split_once(':') {
        Some((h, m)) => (h.parse::<u32>().ok()?, m.parse::<u32>().ok()?),
        None => (clock.parse::<u32>().ok()?, 0),
    };
    let (hours, minutes) = clock_parts(hours, minutes, meridiem)?;
    Some(if minutes == 0 {
        Number::Int(i64::from(hours))
    } else {
        Number::Dec(f64::from(hours) + f64::from(minutes) / 60.0)
    })
}

/// The time on the 24-hour clock (hours 0 to 24, minutes) of an hour and
/// minute said with am (`Some(false)`), pm (`Some(true)`) or neither: the
/// rules [`clock_hour`] reads text by, for readers that find the parts
/// themselves (the dialogue reads "6", "30" and "p.m." as words). `None`
/// when they name no time: "13pm", "0am", minute 75.
///
/// ```
/// use candor_kb::builtin::clock_parts;
/// assert_eq!(clock_parts(6, 30, Some(true)), Some((18, 30)));
/// assert_eq!(clock_parts(12, 0, Some(false)), Some((0, 0)));
/// assert_eq!(clock_parts(13, 0, Some(true)), None);
/// assert_eq!(clock_parts(13, 0, None), Some((13, 0)));
/// ```
pub fn clock_parts(hours: u32, minutes: u32, pm: Option<bool>) -> Option<(u32, u32)> {
    if minutes >= 60 {
        return None;
    }
    let hours = match pm {
        Some(pm) if (1..=12).contains(&hours) => (hours % 12) + if pm { 12 } else { 0 },
        Some(_) => return None,
        None if hours <= 24 => hours,
        None => return None,
    };
    Some((hours, minutes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_times() {
        let h = |s| clock_number(s).map(|n| n.float());
        assert_eq!(h("1pm"), Some(13.0));
        assert_eq!(h("8pm"), Some(20.0));
        assert_eq!(h("12am"), Some(0.0));
        assert_eq!(h("12pm"), Some(12.0));
        assert_eq!(h("8:30 pm"), Some(20.5));
        assert_eq!(h("13:00"), Some(13.0));
        assert_eq!(h("13pm"), None);
        assert_eq!(h("soon"), None);
    }

    #[test]
    fn public_clock_readers_agree() {
        assert_eq!(
            clock_hour("8:30pm"),
            Some(Term::Dec(Decimal::new(20.5).unwrap()))
        );
        assert_eq!(clock_time("8:30pm"), Some((20, 30)));
        assert_eq!(clock_time("noon"), Some((12, 0)));
        assert_eq!(clock_time("25:00"), None);
    }

    #[test]
    fn public_arithmetic_reports_what_it_cannot_do() {
        let one = Term::Int(1);
        let word = Term::sym("one");
        assert_eq!(
            arithmetic(Operation::Sum, [Some(&one), None, None]),
            Arithmetic::Unbound
        );
        assert_eq!(
            arithmetic(Operation::Sum, [Some(&one), Some(&word), None]),
            Arithmetic::NotANumber(1)
        );
        assert_eq!(
            arithmetic(Operation::Quotient, [Some(&one), Some(&Term::Int(0)), None]),
            Arithmetic::Fails
        );
        assert_eq!(compare(&one, &Term::Int(2), Comparison::Less), Some(true));
        assert_eq!(compare(&one, &word, Comparison::Less), None);
    }

    #[test]
    fn arithmetic_in_the_papers_order() {
        let n = |i| Some(Number::Int(i));
        // (difference 2 ?row 1): ?row = 1
        match solve_arithmetic(Operation::Difference, [n(2), None, n(1)]) {
            Some(Solved::Bind(1, v)) => assert!(v.equals(Number::Int(1))),
            _ => panic!("difference did not solve for the middle argument"),
        }
        assert!(matches!(
            solve_arithmetic(Operation::Quotient, [n(1), n(0), None]),
            Some(Solved::Fails)
        ));
        assert!(solve_arithmetic(Operation::Sum, [n(1), None, None]).is_none());
    }
}
