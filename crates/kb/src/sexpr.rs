//! A plain Lisp S-expression reader, for the files of other systems that
//! Candor reads (SHOP3 and HDDL domains, SME description groups): atoms,
//! strings, lists and dotted lists, with the line and column of every
//! datum. `;` line comments and nested `#| … |#` block comments are
//! skipped; a quote (`'x`, `` `x ``, `#'f`) reads as the quoted datum.
//!
//! It gives atoms as written; what an atom means (a number, a symbol folded
//! to lower case, a variable) is for the caller, which knows the format.
//! Knowledge files have their own reader ([`crate::read_knowledge`]).

use crate::error::{Location, ParseError};

/// Lists nest at most this deep, so that hostile input cannot exhaust the stack.
const MAX_DEPTH: usize = 256;

/// One datum with where it starts.
#[derive(Clone, Debug, PartialEq)]
pub struct SExpr {
    /// What it is.
    pub kind: SExprKind,
    /// Where its first character is.
    pub location: Location,
}

/// What a datum is.
#[derive(Clone, Debug, PartialEq)]
pub enum SExprKind {
    /// A symbol or number as written. `verbatim` when part of it was
    /// written between bars (`|Two Words|`), which Lisp keeps as is.
    Atom {
        /// The atom's characters, without the bars.
        text: String,
        /// Whether any part was between bars.
        verbatim: bool,
    },
    /// A string's text, escapes resolved.
    Str(String),
    /// A list. A dotted list `(a b . c)` keeps the dot as the atom `.`
    /// before its last item.
    List(Vec<SExpr>),
}

/// Reads every top-level datum of `text`; `origin` names it in errors.
pub fn read_sexprs(text: &str, origin: &str) -> Result<Vec<SExpr>, ParseError> {
    let mut reader = Reader {
        text,
        chars: text.chars().collect(),
        at: 0,
        line: 1,
        column: 1,
        origin,
    };
    let mut out = Vec::new();
    loop {
        reader.skip_blank()?;
        if reader.peek().is_none() {
            return Ok(out);
        }
        out.push(reader.datum(0)?);
    }
}

struct Reader<'a> {
    text: &'a str,
    chars: Vec<char>,
    at: usize,
    line: usize,
    column: usize,
    origin: &'a str,
}

impl Reader<'_> {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.at).copied()
    }

    fn peek_at(&self, ahead: usize) -> Option<char> {
        self.chars.get(self.at + ahead).copied()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.at += 1;
        if c == '\n' {
            self.line += 1;
            self.column = 1;
        } else {
            self.column += 1;
        }
        Some(c)
    }

    fn here(&self) -> Location {
        Location {
            origin: self.origin.to_owned(),
            line: self.line,
            column: self.column,
        }
    }

    fn error(&self, location: Location, message: &str) -> ParseError {
        let line_text = self
            .text
            .lines()
            .nth(location.line.saturating_sub(1))
            .unwrap_or("")
            .to_owned();
        ParseError {
            location,
            message: message.to_owned(),
            line_text,
        }
    }

    fn skip_blank(&mut self) -> Result<(), ParseError> {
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
                Some('#') if self.peek_at(1) == Some('|') => self.skip_block_comment()?,
                _ => return Ok(()),
            }
        }
    }

    fn skip_block_comment(&mut self) -> Result<(), ParseError> {
        let start = self.here();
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
        Ok(())
    }

    fn datum(&mut self, depth: usize) -> Result<SExpr, ParseError> {
        self.skip_blank()?;
        let location = self.here();
        if depth > MAX_DEPTH {
            return Err(self.error(location, &format!("lists nest deeper than {MAX_DEPTH}")));
        }
        match self.peek() {
            None => Err(self.error(location, "unexpected end of text")),
            Some('(') => {
                self.bump();
                self.list(location, depth)
            }
            Some(')') => Err(self.error(location, "unexpected `)`")),
            Some('\'' | '`') => {
                self.bump();
                self.datum(depth + 1)
            }
            Some('#') if self.peek_at(1) == Some('\'') => {
                self.bump();
                self.bump();
                self.datum(depth + 1)
            }
            Some('"') => {
                self.bump();
                let mut text = String::new();
                loop {
                    match self.bump() {
                        None => return Err(self.error(location, "unterminated string")),
                        Some('"') => break,
                        Some('\\') => match self.bump() {
                            Some(c) => text.push(c),
                            None => return Err(self.error(location, "unterminated string")),
                        },
                        Some(c) => text.push(c),
                    }
                }
                Ok(SExpr {
                    kind: SExprKind::Str(text),
                    location,
                })
            }
            Some(_) => self.atom(location),
        }
    }

    /// The rest of a list whose `(` was just read.
    fn list(&mut self, location: Location, depth: usize) -> Result<SExpr, ParseError> {
        let mut items = Vec::new();
        loop {
            self.skip_blank()?;
            match self.peek() {
                None => return Err(self.error(location, "unclosed parenthesis")),
                Some(')') => {
                    self.bump();
                    return Ok(SExpr {
                        kind: SExprKind::List(items),
                        location,
                    });
                }
                Some('.') if self.peek_at(1).is_some_and(char::is_whitespace) => {
                    let dot = self.here();
                    self.bump();
                    if items.is_empty() {
                        return Err(self.error(dot, "a dotted list needs items before the dot"));
                    }
                    let tail = self.datum(depth + 1)?;
                    self.skip_blank()?;
                    if self.peek() != Some(')') {
                        return Err(
                            self.error(self.here(), "expected `)` after the tail of a dotted list")
                        );
                    }
                    self.bump();
                    items.push(SExpr {
                        kind: SExprKind::Atom {
                            text: ".".into(),
                            verbatim: false,
                        },
                        location: dot,
                    });
                    items.push(tail);
                    return Ok(SExpr {
                        kind: SExprKind::List(items),
                        location,
                    });
                }
                Some(_) => items.push(self.datum(depth + 1)?),
            }
        }
    }

    fn atom(&mut self, location: Location) -> Result<SExpr, ParseError> {
        let mut text = String::new();
        let mut verbatim = false;
        while let Some(c) = self.peek() {
            if c == '|' {
                verbatim = true;
                self.bump();
                loop {
                    match self.bump() {
                        None => return Err(self.error(location, "unterminated |symbol|")),
                        Some('|') => break,
                        Some(c) => text.push(c),
                    }
                }
                continue;
            }
            if c.is_whitespace() || matches!(c, '(' | ')' | '"' | ';') {
                break;
            }
            text.push(c);
            self.bump();
        }
        Ok(SExpr {
            kind: SExprKind::Atom { text, verbatim },
            location,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn atom(e: &SExpr) -> Option<(&str, bool)> {
        match &e.kind {
            SExprKind::Atom { text, verbatim } => Some((text, *verbatim)),
            _ => None,
        }
    }

    #[test]
    fn comments_quotes_bars_and_dots() {
        let data = read_sexprs(
            "; a comment\n#| block #| nested |# |#\n(Foo '?x #'< \"S\\\"t\" |Two Words| (a . b))",
            "<t>",
        )
        .unwrap();
        assert_eq!(data.len(), 1);
        let SExprKind::List(items) = &data[0].kind else {
            panic!("{data:?}")
        };
        assert_eq!(atom(&items[0]), Some(("Foo", false)));
        assert_eq!(atom(&items[1]), Some(("?x", false)));
        assert_eq!(atom(&items[2]), Some(("<", false)));
        assert_eq!(items[3].kind, SExprKind::Str("S\"t".into()));
        assert_eq!(atom(&items[4]), Some(("Two Words", true)));
        let SExprKind::List(dotted) = &items[5].kind else {
            panic!("{items:?}")
        };
        assert_eq!(atom(&dotted[1]), Some((".", false)));
        assert_eq!(data[0].location.line, 3);
        assert_eq!(items[1].location.column, 7);
    }

    #[test]
    fn errors_name_line_and_column() {
        let err = read_sexprs("(a\n  (b c", "dom.shop").unwrap_err();
        assert_eq!(err.location.to_string(), "dom.shop:2:3");
        assert_eq!(err.message, "unclosed parenthesis");
        assert_eq!(err.line_text, "  (b c");
        let err = read_sexprs("(a))", "p").unwrap_err();
        assert_eq!(
            (err.location.column, err.message.as_str()),
            (4, "unexpected `)`")
        );
        for bad in [
            "\"open",
            "|open",
            "#| open",
            "(a . )",
            "( . a)",
            "(a . b c)",
        ] {
            assert!(read_sexprs(bad, "p").is_err(), "{bad}");
        }
        let deep = "(".repeat(MAX_DEPTH + 2);
        let err = read_sexprs(&deep, "deep").unwrap_err();
        assert!(err.message.contains("nest deeper"), "{err}");
    }
}
