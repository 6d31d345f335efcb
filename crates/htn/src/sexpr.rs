//! SHOP3 and HDDL forms: candor-kb's S-expression reader, with atoms read
//! as SHOP3 and HDDL mean them (numbers, and symbols folded to lower case
//! unless written between bars), and the line and column of every form.

use candor_kb::sexpr::{read_sexprs, SExpr, SExprKind};
use candor_kb::{Decimal, Term};

use crate::error::{HtnError, Result, Span};

/// How symbols are read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Case {
    /// Lisp and PDDL: symbols are case-insensitive, read in lower case.
    Fold,
    /// Knowledge-file style: symbols keep their case.
    Preserve,
}

/// One form with where it starts.
#[derive(Clone, Debug)]
pub struct Sx {
    /// The form.
    pub kind: SxKind,
    /// Where it starts.
    pub span: Span,
}

/// What a form is.
#[derive(Clone, Debug)]
pub enum SxKind {
    /// A symbol, such as `?x`, `:method` or `truck-at`.
    Sym(String),
    /// A string.
    Str(String),
    /// A whole number.
    Int(i64),
    /// A decimal number.
    Dec(f64),
    /// A list.
    List(Vec<Sx>),
}

impl Sx {
    /// The symbol's name, if this is a symbol.
    pub fn sym(&self) -> Option<&str> {
        match &self.kind {
            SxKind::Sym(s) => Some(s),
            _ => None,
        }
    }

    /// The items, if this is a list; `nil` reads as the empty list.
    pub fn list(&self) -> Option<&[Sx]> {
        match &self.kind {
            SxKind::List(items) => Some(items),
            SxKind::Sym(s) if s.eq_ignore_ascii_case("nil") => Some(&[]),
            _ => None,
        }
    }

    /// True for a symbol with this name (compared without case).
    pub fn is(&self, name: &str) -> bool {
        self.sym().is_some_and(|s| s.eq_ignore_ascii_case(name))
    }

    /// The form as a knowledge-base term: `?x` becomes a variable.
    pub fn to_term(&self) -> Term {
        match &self.kind {
            SxKind::Sym(s) => match s.strip_prefix('?') {
                Some(v) if !v.is_empty() => Term::var(v),
                _ if s.eq_ignore_ascii_case("nil") => Term::list([]),
                _ => Term::sym(s),
            },
            SxKind::Str(s) => Term::string(s),
            SxKind::Int(i) => Term::Int(*i),
            SxKind::Dec(d) => Decimal::new(*d).map(Term::Dec).unwrap_or(Term::Int(0)),
            SxKind::List(items) => {
                let mut terms: Vec<Term> = items.iter().map(Sx::to_term).collect();
                // A dotted list whose tail is a list is that list; one whose
                // tail is a variable keeps the dot for the pattern compiler.
                if terms.len() >= 3 && terms[terms.len() - 2] == Term::sym(".") {
                    if let Some(rest) = terms[terms.len() - 1].items().map(<[Term]>::to_vec) {
                        terms.truncate(terms.len() - 2);
                        terms.extend(rest);
                    }
                }
                Term::list(terms)
            }
        }
    }

    /// An error at this form.
    pub fn invalid(&self, message: impl Into<String>) -> HtnError {
        HtnError::Invalid {
            at: self.span.clone(),
            message: message.into(),
        }
    }

    /// An "unsupported feature" error at this form.
    pub fn unsupported(&self, feature: impl Into<String>) -> HtnError {
        HtnError::Unsupported {
            at: self.span.clone(),
            feature: feature.into(),
        }
    }
}

/// Reads every top-level form of `text`; `file` names it in errors.
pub fn read_all(text: &str, file: &str, case: Case) -> Result<Vec<Sx>> {
    let data = read_sexprs(text, file).map_err(|e| HtnError::Syntax {
        at: Span {
            file: e.location.origin,
            line: e.location.line,
            column: e.location.column,
        },
        message: e.message,
    })?;
    Ok(data.into_iter().map(|d| form(d, case)).collect())
}

/// A datum as SHOP3 and HDDL read it: numbers are numbers, and symbols
/// not written between bars fold to lower case when `case` says so.
fn form(datum: SExpr, case: Case) -> Sx {
    let span = Span {
        file: datum.location.origin,
        line: datum.location.line,
        column: datum.location.column,
    };
    let kind = match datum.kind {
        SExprKind::Atom { text, verbatim } => atom(text, verbatim, case),
        SExprKind::Str(text) => SxKind::Str(text),
        SExprKind::List(items) => SxKind::List(items.into_iter().map(|d| form(d, case)).collect()),
    };
    Sx { kind, span }
}

fn atom(token: String, verbatim: bool, case: Case) -> SxKind {
    if !verbatim {
        if let Ok(i) = token.parse::<i64>() {
            return SxKind::Int(i);
        }
        if token.chars().any(|c| c.is_ascii_digit())
            && token
                .chars()
                .all(|c| c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E'))
        {
            if let Ok(d) = token.parse::<f64>() {
                if d.is_finite() {
                    return SxKind::Dec(d);
                }
            }
        }
    }
    match case {
        Case::Fold if !verbatim => SxKind::Sym(token.to_lowercase()),
        _ => SxKind::Sym(token),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_quotes_and_case() {
        let forms = read_all(
            "; a comment\n#| block #| nested |# |#\n(Foo '?x #'< \"Str\" 12 1.5 |Two Words|)",
            "<t>",
            Case::Fold,
        )
        .unwrap();
        assert_eq!(forms.len(), 1);
        assert_eq!(
            forms[0].to_term().to_string(),
            "(foo ?x < \"Str\" 12 1.5 |Two Words|)"
        );
        assert_eq!(forms[0].span.line, 3);
    }

    #[test]
    fn errors_name_line_and_column() {
        let err = read_all("(a\n  (b c", "dom.shop", Case::Fold).unwrap_err();
        assert!(err.to_string().starts_with("dom.shop:2:3:"), "{err}");
        let err = read_all("(a))", "p", Case::Fold).unwrap_err();
        assert_eq!(err.to_string(), "p:1:4: unexpected `)`");
    }
}
