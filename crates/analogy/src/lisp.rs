//! A small Lisp reader for SME's own files (`.dgr` description groups and
//! `.vcb` vocabularies): atoms, strings and lists with their positions, `;`
//! line comments and `#| … |#` block comments.

use candor_kb::Location;

use crate::error::AnalogyError;

/// Lists nest at most this deep, so that hostile input cannot exhaust the stack.
const MAX_DEPTH: usize = 256;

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
    let mut reader = Reader {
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

    fn peek2(&self) -> Option<char> {
        self.chars.get(self.at + 1).copied()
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

    fn error(&self, location: Location, message: &str) -> AnalogyError {
        AnalogyError::Syntax {
            location,
            message: message.to_owned(),
        }
    }

    fn skip_blank(&mut self) -> Result<(), AnalogyError> {
        while let Some(c) = self.peek() {
            if c.is_whitespace() {
                self.bump();
            } else if c == ';' {
                while let Some(c) = self.bump() {
                    if c == '\n' {
                        break;
                    }
                }
            } else if c == '#' && self.peek2() == Some('|') {
                self.skip_block_comment()?;
            } else {
                break;
            }
        }
        Ok(())
    }

    fn skip_block_comment(&mut self) -> Result<(), AnalogyError> {
        let start = self.here();
        self.bump();
        self.bump();
        let mut depth = 1;
        while depth > 0 {
            match self.bump() {
                None => return Err(self.error(start, "block comment #| is never closed by |#")),
                Some('|') if self.peek() == Some('#') => {
                    self.bump();
                    depth -= 1;
                }
                Some('#') if self.peek() == Some('|') => {
                    self.bump();
                    depth += 1;
                }
                Some(_) => {}
            }
        }
        Ok(())
    }

    fn datum(&mut self, depth: usize) -> Result<Datum, AnalogyError> {
        let location = self.here();
        if depth > MAX_DEPTH {
            return Err(self.error(location, "lists nest too deeply"));
        }
        match self.peek() {
            Some('(') => {
                self.bump();
                let mut items = Vec::new();
                loop {
                    self.skip_blank()?;
                    match self.peek() {
                        None => return Err(self.error(location, "this list is never closed")),
                        Some(')') => {
                            self.bump();
                            return Ok(Datum {
                                value: Value::List(items),
                                location,
                            });
                        }
                        Some(_) => items.push(self.datum(depth + 1)?),
                    }
                }
            }
            Some(')') => Err(self.error(location, "unexpected )")),
            Some('"') => {
                self.bump();
                let mut text = String::new();
                loop {
                    match self.bump() {
                        None => return Err(self.error(location, "this string is never closed")),
                        Some('"') => break,
                        Some('\\') => match self.bump() {
                            Some(c) => text.push(c),
                            None => return Err(self.error(location, "this string is never closed")),
                        },
                        Some(c) => text.push(c),
                    }
                }
                Ok(Datum {
                    value: Value::Str(text),
                    location,
                })
            }
            Some('\'') => {
                // A quoted datum reads as the datum itself: SME files quote lists of names.
                self.bump();
                self.skip_blank()?;
                self.datum(depth + 1)
            }
            Some(_) => {
                let mut text = String::new();
                while let Some(c) = self.peek() {
                    if c.is_whitespace() || matches!(c, '(' | ')' | '"' | ';') {
                        break;
                    }
                    text.push(c);
                    self.bump();
                }
                // Lisp symbols are case-insensitive; SME prints them in lower case.
                Ok(Datum {
                    value: Value::Atom(text.to_lowercase()),
                    location,
                })
            }
            None => Err(self.error(location, "expected a datum, found the end of the text")),
        }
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
        assert_eq!(err.to_string(), "f.dgr:3:3: this list is never closed");
    }
}
