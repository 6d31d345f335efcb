//! The Lisp S-expression reader for SHOP3 and HDDL files: `;` line comments,
//! `#| |#` block comments, quotes, strings and `|symbols with spaces|`,
//! with the line and column of every form.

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
    let mut reader = Reader {
        chars: text.chars().collect(),
        pos: 0,
        line: 1,
        column: 1,
        file,
        case,
    };
    let mut out = Vec::new();
    loop {
        reader.skip_blank()?;
        if reader.peek().is_none() {
            return Ok(out);
        }
        out.push(reader.form()?);
    }
}

struct Reader<'a> {
    chars: Vec<char>,
    pos: usize,
    line: usize,
    column: usize,
    file: &'a str,
    case: Case,
}

impl Reader<'_> {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    fn peek_at(&self, ahead: usize) -> Option<char> {
        self.chars.get(self.pos + ahead).copied()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.pos += 1;
        if c == '\n' {
            self.line += 1;
            self.column = 1;
        } else {
            self.column += 1;
        }
        Some(c)
    }

    fn span(&self) -> Span {
        Span {
            file: self.file.to_string(),
            line: self.line,
            column: self.column,
        }
    }

    fn error(&self, at: Span, message: impl Into<String>) -> HtnError {
        HtnError::Syntax {
            at,
            message: message.into(),
        }
    }

    fn skip_blank(&mut self) -> Result<()> {
        loop {
            match self.peek() {
                Some(c) if c.is_whitespace() => {
                    self.bump();
                }
                Some(';') => {
                    while self.peek().is_some_and(|c| c != '\n') {
                        self.bump();
                    }
                }
                Some('#') if self.peek_at(1) == Some('|') => {
                    let start = self.span();
                    self.bump();
                    self.bump();
                    let mut depth = 1;
                    while depth > 0 {
                        match (self.peek(), self.peek_at(1)) {
                            (Some('|'), Some('#')) => {
                                self.bump();
                                self.bump();
                                depth -= 1;
                            }
                            (Some('#'), Some('|')) => {
                                self.bump();
                                self.bump();
                                depth += 1;
                            }
                            (Some(_), _) => {
                                self.bump();
                            }
                            (None, _) => return Err(self.error(start, "unterminated #| comment")),
                        }
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    fn form(&mut self) -> Result<Sx> {
        self.skip_blank()?;
        let span = self.span();
        match self.peek() {
            None => Err(self.error(span, "unexpected end of text")),
            Some('(') => {
                self.bump();
                let mut items = Vec::new();
                loop {
                    self.skip_blank()?;
                    match self.peek() {
                        None => return Err(self.error(span, "unclosed parenthesis")),
                        Some(')') => {
                            self.bump();
                            return Ok(Sx {
                                kind: SxKind::List(items),
                                span,
                            });
                        }
                        Some('.') if self.peek_at(1).is_some_and(char::is_whitespace) => {
                            let dot = self.span();
                            self.bump();
                            if items.is_empty() {
                                return Err(
                                    self.error(dot, "a dotted list needs items before the dot")
                                );
                            }
                            let tail = self.form()?;
                            self.skip_blank()?;
                            if self.peek() != Some(')') {
                                return Err(self.error(
                                    self.span(),
                                    "expected `)` after the tail of a dotted list",
                                ));
                            }
                            self.bump();
                            items.push(Sx {
                                kind: SxKind::Sym(".".into()),
                                span: dot,
                            });
                            items.push(tail);
                            return Ok(Sx {
                                kind: SxKind::List(items),
                                span,
                            });
                        }
                        _ => items.push(self.form()?),
                    }
                }
            }
            Some(')') => Err(self.error(span, "unexpected `)`")),
            // Quotes and function quotes only matter to Lisp; the planner reads
            // the quoted form itself.
            Some('\'') | Some('`') => {
                self.bump();
                self.form()
            }
            Some('#') if self.peek_at(1) == Some('\'') => {
                self.bump();
                self.bump();
                self.form()
            }
            Some('"') => {
                self.bump();
                let mut text = String::new();
                loop {
                    match self.bump() {
                        None => return Err(self.error(span, "unterminated string")),
                        Some('"') => break,
                        Some('\\') => match self.bump() {
                            Some(c) => text.push(c),
                            None => return Err(self.error(span, "unterminated string")),
                        },
                        Some(c) => text.push(c),
                    }
                }
                Ok(Sx {
                    kind: SxKind::Str(text),
                    span,
                })
            }
            Some(_) => {
                let mut token = String::new();
                let mut verbatim = false;
                while let Some(c) = self.peek() {
                    if c == '|' {
                        verbatim = true;
                        self.bump();
                        loop {
                            match self.bump() {
                                None => return Err(self.error(span, "unterminated |symbol|")),
                                Some('|') => break,
                                Some(c) => token.push(c),
                            }
                        }
                        continue;
                    }
                    if c.is_whitespace() || matches!(c, '(' | ')' | '"' | ';') {
                        break;
                    }
                    token.push(c);
                    self.bump();
                }
                Ok(Sx {
                    kind: atom(token, verbatim, self.case),
                    span,
                })
            }
        }
    }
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
