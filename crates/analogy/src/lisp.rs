//! SME's own files (`.dgr` description groups and `.vcb` vocabularies) as
//! data: candor-kb's S-expression reader, with atoms in lower case.

use candor_kb::sexpr::{read_sexprs, SExpr, SExprKind};
use candor_kb::Location;

use crate::error::AnalogyError;

/// One datum read from a Lisp file, with where it starts.
#[derive(Clone, Debug)]
pub(crate) struct Datum {
    /// What it is.
    pub(crate) value: Value,
    /// Where its first character is.
    pub(crate) location: Location,
}

/// The shape of a datum.
#[derive(Clone, Debug)]
pub(crate) enum Value {
    /// A symbol or number, as written.
    Atom(String),
    /// A string's text.
    Str(String),
    /// A list.
    List(Vec<Datum>),
}

impl Datum {
    /// The atom's text, if this is an atom.
    pub(crate) fn atom(&self) -> Option<&str> {
        match &self.value {
            Value::Atom(text) => Some(text),
            _ => None,
        }
    }

    /// The list's items, if this is a list.
    pub(crate) fn list(&self) -> Option<&[Datum]> {
        match &self.value {
            Value::List(items) => Some(items),
            _ => None,
        }
    }

    /// The atom's name without a package prefix (`sme:defentity` is `defentity`).
    pub(crate) fn head_name(&self) -> Option<&str> {
        let text = self.atom()?;
        Some(match text.rfind(':') {
            Some(at) if at > 0 => &text[at + 1..],
            _ => text,
        })
    }
}

impl std::fmt::Display for Datum {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.value {
            Value::Atom(text) => f.write_str(text),
            Value::Str(text) => write!(f, "{text:?}"),
            Value::List(items) => {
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

/// Reads every top-level datum of `text`; `origin` names the text in errors.
pub(crate) fn read_all(text: &str, origin: &str) -> Result<Vec<Datum>, AnalogyError> {
    let data = read_sexprs(text, origin).map_err(|e| AnalogyError::Syntax {
        location: e.location,
        message: e.message,
    })?;
    Ok(data.into_iter().map(datum).collect())
}

/// A datum as SME writes it: Lisp symbols are case-insensitive, and SME
/// prints them in lower case.
fn datum(sexpr: SExpr) -> Datum {
    let value = match sexpr.kind {
        SExprKind::Atom { text, .. } => Value::Atom(text.to_lowercase()),
        SExprKind::Str(text) => Value::Str(text),
        SExprKind::List(items) => Value::List(items.into_iter().map(datum).collect()),
    };
    Datum {
        value,
        location: sexpr.location,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_lists_atoms_and_skips_comments() {
        let text =
            "; a comment\n#|| block\n (ignored) ||#\n(sme:defentity water :type inanimate)\n\"s\"";
        let data = read_all(text, "t").unwrap();
        assert_eq!(data.len(), 2);
        assert_eq!(data[0].to_string(), "(sme:defentity water :type inanimate)");
        assert_eq!(
            read_all("(sme:defEntity Chain)", "t").unwrap()[0].to_string(),
            "(sme:defentity chain)"
        );
        assert_eq!(data[0].location.line, 4);
        assert_eq!(data[0].list().unwrap()[0].head_name(), Some("defentity"));
    }

    #[test]
    fn unclosed_list_names_its_line() {
        let err = read_all("\n\n  (a (b c)", "f.dgr").unwrap_err();
        assert_eq!(err.to_string(), "f.dgr:3:3: unclosed parenthesis");
    }
}
