//! Terms: the values that facts, rules and queries are made of, and their
//! canonical printed form.

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

use crate::symbol::Symbol;

/// A decimal number. Never NaN or infinite, so it can be hashed and ordered.
#[derive(Clone, Copy, Debug)]
pub struct Decimal(f64);

impl Decimal {
    /// A decimal from a finite float; `None` for NaN and infinities.
    pub fn new(value: f64) -> Option<Decimal> {
        value.is_finite().then_some(Decimal(value))
    }

    /// The value as a float.
    pub fn get(self) -> f64 {
        self.0
    }
}

impl PartialEq for Decimal {
    fn eq(&self, other: &Self) -> bool {
        self.0.to_bits() == other.0.to_bits()
    }
}
impl Eq for Decimal {}
impl Hash for Decimal {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.0.to_bits().hash(state);
    }
}
impl PartialOrd for Decimal {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Decimal {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

impl fmt::Display for Decimal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `{}` prints the shortest text that reads back as the same float, but
        // drops ".0" on whole numbers, which would then read back as integers.
        let text = self.0.to_string();
        if text.contains('.') {
            f.write_str(&text)
        } else {
            write!(f, "{text}.0")
        }
    }
}

/// A term: a constant, a variable, a number, a string or a compound list.
///
/// Compound terms share their arguments behind an `Arc`, so cloning a term
/// never copies its structure.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Term {
    /// A constant or predicate name, such as `Levodopa`.
    Sym(Symbol),
    /// A variable, `?x`, stored without its question mark.
    Var(Symbol),
    /// A whole number.
    Int(i64),
    /// A decimal number.
    Dec(Decimal),
    /// A string, such as `"1pm"`.
    Str(Arc<str>),
    /// A compound term or list, such as `(isa Levodopa Medication)`.
    List(Arc<[Term]>),
}

impl Term {
    /// A constant.
    pub fn sym(name: &str) -> Term {
        Term::Sym(Symbol::new(name))
    }

    /// A variable named `name` (without the `?`).
    pub fn var(name: &str) -> Term {
        Term::Var(Symbol::new(name))
    }

    /// A string.
    pub fn string(text: &str) -> Term {
        Term::Str(Arc::from(text))
    }

    /// A compound term from its items.
    pub fn list(items: impl IntoIterator<Item = Term>) -> Term {
        Term::List(items.into_iter().collect())
    }

    /// A compound term `(functor args...)`.
    pub fn app(functor: &str, args: impl IntoIterator<Item = Term>) -> Term {
        Term::List(
            std::iter::once(Term::sym(functor))
                .chain(args)
                .collect::<Vec<_>>()
                .into(),
        )
    }

    /// The items of a compound term, or `None` for an atom.
    pub fn items(&self) -> Option<&[Term]> {
        match self {
            Term::List(items) => Some(items),
            _ => None,
        }
    }

    /// The functor of a compound term whose head is a constant.
    pub fn functor(&self) -> Option<Symbol> {
        match self.items()?.first()? {
            Term::Sym(s) => Some(*s),
            _ => None,
        }
    }

    /// The arguments of a compound term, after its functor.
    pub fn args(&self) -> &[Term] {
        match self {
            Term::List(items) if !items.is_empty() => &items[1..],
            _ => &[],
        }
    }

    /// The constant's symbol, if this is a constant.
    pub fn as_sym(&self) -> Option<Symbol> {
        match self {
            Term::Sym(s) => Some(*s),
            _ => None,
        }
    }

    /// The number as a float, for integers and decimals.
    pub fn as_number(&self) -> Option<f64> {
        match self {
            Term::Int(i) => Some(*i as f64),
            Term::Dec(d) => Some(d.get()),
            _ => None,
        }
    }

    /// True when the term holds no variable.
    pub fn is_ground(&self) -> bool {
        match self {
            Term::Var(_) => false,
            Term::List(items) => items.iter().all(Term::is_ground),
            _ => true,
        }
    }

    /// Calls `visit` with every variable in the term, in order of appearance.
    pub fn visit_vars(&self, visit: &mut impl FnMut(Symbol)) {
        match self {
            Term::Var(v) => visit(*v),
            Term::List(items) => items.iter().for_each(|t| t.visit_vars(visit)),
            _ => {}
        }
    }

    /// The distinct variables of the term, in order of first appearance.
    pub fn vars(&self) -> Vec<Symbol> {
        let mut out = Vec::new();
        self.visit_vars(&mut |v| {
            if !out.contains(&v) {
                out.push(v);
            }
        });
        out
    }
}

/// True when `name` prints and reads back as a bare constant.
fn is_bare_symbol(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('?')
        && !looks_numeric(name)
        && name.chars().all(is_symbol_char)
}

/// Characters a bare symbol may contain.
pub(crate) fn is_symbol_char(c: char) -> bool {
    !c.is_whitespace() && !matches!(c, '(' | ')' | '"' | ';' | '|')
}

/// True when the reader would take `text` for a number rather than a symbol.
pub(crate) fn looks_numeric(text: &str) -> bool {
    let digits = text.strip_prefix('-').unwrap_or(text);
    digits.starts_with(|c: char| c.is_ascii_digit())
        || (digits.starts_with('.') && digits[1..].starts_with(|c: char| c.is_ascii_digit()))
}

fn write_quoted(f: &mut fmt::Formatter<'_>, text: &str, quote: char) -> fmt::Result {
    use fmt::Write;
    f.write_char(quote)?;
    for c in text.chars() {
        match c {
            '\\' => f.write_str("\\\\")?,
            '\n' => f.write_str("\\n")?,
            '\t' => f.write_str("\\t")?,
            '\r' => f.write_str("\\r")?,
            c if c == quote => {
                f.write_char('\\')?;
                f.write_char(c)?;
            }
            c => f.write_char(c)?,
        }
    }
    f.write_char(quote)
}

fn write_symbol(f: &mut fmt::Formatter<'_>, name: &str) -> fmt::Result {
    if is_bare_symbol(name) {
        f.write_str(name)
    } else {
        write_quoted(f, name, '|')
    }
}

impl fmt::Display for Term {
    /// The canonical form: reading it back gives the same term.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Term::Sym(s) => write_symbol(f, s.as_str()),
            Term::Var(v) => {
                f.write_str("?")?;
                let name = v.as_str();
                if !name.is_empty() && name.chars().all(is_symbol_char) {
                    f.write_str(name)
                } else {
                    write_quoted(f, name, '|')
                }
            }
            Term::Int(i) => write!(f, "{i}"),
            Term::Dec(d) => write!(f, "{d}"),
            Term::Str(s) => write_quoted(f, s, '"'),
            Term::List(items) => {
                f.write_str("(")?;
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        f.write_str(" ")?;
                    }
                    write!(f, "{item}")?;
                }
                f.write_str(")")
            }
        }
    }
}

impl fmt::Debug for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prints_canonically() {
        let t = Term::app(
            "prefers",
            [
                Term::sym("user"),
                Term::app(
                    "medicationBeforeActivityBy",
                    [Term::sym("Levodopa"), Term::Int(1)],
                ),
            ],
        );
        assert_eq!(
            t.to_string(),
            "(prefers user (medicationBeforeActivityBy Levodopa 1))"
        );
        assert_eq!(Term::string("1pm").to_string(), "\"1pm\"");
        assert_eq!(Term::Dec(Decimal::new(2.0).unwrap()).to_string(), "2.0");
        assert_eq!(Term::sym("business day").to_string(), "|business day|");
        assert_eq!(Term::sym("12").to_string(), "|12|");
        assert_eq!(Term::var("x").to_string(), "?x");
    }

    #[test]
    fn decimals_are_never_nan() {
        assert!(Decimal::new(f64::NAN).is_none());
        assert!(Decimal::new(f64::INFINITY).is_none());
    }
}
