//! The `.krf` reader: S-expressions into terms, and a knowledge file into
//! facts and rules with their sources.

use std::sync::Arc;

use crate::error::{KbError, Location, ParseError};
use crate::rule::Rule;
use crate::symbol::Symbol;
use crate::term::{is_symbol_char, looks_numeric, Decimal, Term};

/// Terms nest at most this deep, so that hostile input cannot exhaust the stack.
const MAX_DEPTH: usize = 512;

/// The source label of facts before any `(source "…")`.
pub const DEFAULT_SOURCE: &str = crate::source::GIVEN;

/// A term read from text, with where it starts.
#[derive(Clone, Debug)]
pub struct Spanned {
    /// The term.
    pub term: Term,
    /// Where its first character is.
    pub location: Location,
}

/// One statement of a knowledge file.
#[derive(Clone, Debug)]
pub enum Statement {
    /// A ground fact.
    Fact(Term),
    /// A rule.
    Rule(Rule),
}

/// A statement with the source label and microtheory in force where it stands.
#[derive(Clone, Debug)]
pub struct Item {
    /// The fact or rule.
    pub statement: Statement,
    /// The source label, `Given` unless a `(source "…")` set another.
    pub source: Symbol,
    /// The microtheory named by the last `(in-microtheory …)`, if any.
    pub microtheory: Option<Symbol>,
    /// Where the statement starts.
    pub location: Location,
}

/// Reads every term in `text`. `origin` names the text in errors.
pub fn read_terms(text: &str, origin: &str) -> Result<Vec<Spanned>, ParseError> {
    let mut lexer = Lexer::new(text, origin);
    let mut out = Vec::new();
    while let Some(term) = lexer.next_term(0)? {
        out.push(term);
    }
    Ok(out)
}

/// Reads exactly one term, such as a query given on the command line.
pub fn read_term(text: &str, origin: &str) -> Result<Term, ParseError> {
    let mut lexer = Lexer::new(text, origin);
    let Some(first) = lexer.next_term(0)? else {
        return Err(lexer.error_here("expected a term, found nothing"));
    };
    lexer.skip_blank();
    if lexer.peek().is_some() {
        return Err(lexer.error_here("expected one term, found more text after it"));
    }
    Ok(first.term)
}

/// Reads a knowledge file's text into its statements.
pub fn read_knowledge(text: &str, origin: &str) -> Result<Vec<Item>, KbError> {
    let mut source = Symbol::new(DEFAULT_SOURCE);
    let mut microtheory = None;
    let mut items = Vec::new();
    for Spanned { term, location } in read_terms(text, origin)? {
        let fail = |why: String| {
            KbError::BadFact {
                fact: term.to_string(),
                why,
            }
            .at(location.clone())
        };
        let Some(items_of) = term.items() else {
            return Err(fail(
                "a statement is a list, such as (isa Levodopa Medication)".into(),
            ));
        };
        let Some(head) = term.functor() else {
            return Err(fail("a statement starts with a predicate name".into()));
        };
        match head.as_str() {
            "in-microtheory" => match &items_of[1..] {
                [Term::Sym(name)] => microtheory = Some(*name),
                _ => return Err(fail("in-microtheory takes one name".into())),
            },
            "source" => match &items_of[1..] {
                [Term::Str(label)] => source = Symbol::new(label),
                _ => return Err(fail("source takes one string, such as \"calendar\"".into())),
            },
            "<-" => {
                let Some((rule_head, body)) = items_of[1..].split_first() else {
                    return Err(fail("a rule is (<- HEAD BODY…)".into()));
                };
                let mut rule =
                    Rule::new(rule_head.clone(), body).map_err(|e| e.at(location.clone()))?;
                rule.origin = Some(format!("{}:{}", location.origin, location.line));
                rule.microtheory = microtheory;
                items.push(Item {
                    statement: Statement::Rule(rule),
                    source,
                    microtheory,
                    location,
                });
            }
            _ => {
                if let Some(var) = term.vars().first() {
                    return Err(fail(format!(
                        "facts must be ground, but ?{var} is a variable; a statement with variables is a rule (<- HEAD BODY…)"
                    )));
                }
                items.push(Item {
                    statement: Statement::Fact(term),
                    source,
                    microtheory,
                    location,
                });
            }
        }
    }
    Ok(items)
}

struct Lexer<'a> {
    text: &'a str,
    origin: &'a str,
    /// Byte offset of the next character.
    pos: usize,
    line: usize,
    /// Byte offset where the current line starts.
    line_start: usize,
}

impl<'a> Lexer<'a> {
    fn new(text: &'a str, origin: &'a str) -> Self {
        Lexer {
            text,
            origin,
            pos: 0,
            line: 1,
            line_start: 0,
        }
    }

    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.pos += c.len_utf8();
        if c == '\n' {
            self.line += 1;
            self.line_start = self.pos;
        }
        Some(c)
    }

    fn location(&self) -> Location {
        Location {
            origin: self.origin.to_string(),
            line: self.line,
            column: self.text[self.line_start..self.pos].chars().count() + 1,
        }
    }

    fn line_text(&self, line_start: usize) -> String {
        let rest = &self.text[line_start..];
        rest.split('\n')
            .next()
            .unwrap_or("")
            .trim_end_matches('\r')
            .to_string()
    }

    fn error_at(&self, location: Location, line_start: usize, message: &str) -> ParseError {
        ParseError {
            location,
            message: message.to_string(),
            line_text: self.line_text(line_start),
        }
    }

    fn error_here(&self, message: &str) -> ParseError {
        self.error_at(self.location(), self.line_start, message)
    }

    fn skip_blank(&mut self) {
        while let Some(c) = self.peek() {
            if c.is_whitespace() {
                self.bump();
            } else if c == ';' {
                while let Some(c) = self.peek() {
                    if c == '\n' {
                        break;
                    }
                    self.bump();
                }
            } else {
                break;
            }
        }
    }

    /// The next term, or `None` at the end of the text.
    fn next_term(&mut self, depth: usize) -> Result<Option<Spanned>, ParseError> {
        self.skip_blank();
        let start = self.location();
        let start_line = self.line_start;
        let Some(c) = self.peek() else {
            return Ok(None);
        };
        let term = match c {
            '(' => {
                if depth >= MAX_DEPTH {
                    return Err(self.error_here(&format!("terms nest deeper than {MAX_DEPTH}")));
                }
                self.bump();
                let mut items = Vec::new();
                loop {
                    self.skip_blank();
                    match self.peek() {
                        None => {
                            return Err(self.error_at(
                                start,
                                start_line,
                                "this list is never closed: a `)` is missing",
                            ))
                        }
                        Some(')') => {
                            self.bump();
                            break;
                        }
                        Some(_) => {
                            if let Some(item) = self.next_term(depth + 1)? {
                                items.push(item.term);
                            }
                        }
                    }
                }
                Term::List(Arc::from(items))
            }
            ')' => return Err(self.error_here("unexpected `)` with no list open")),
            '"' => Term::Str(Arc::from(self.quoted('"', start.clone(), start_line)?)),
            '|' => Term::Sym(Symbol::new(&self.quoted('|', start.clone(), start_line)?)),
            '?' => {
                self.bump();
                let name = if self.peek() == Some('|') {
                    self.quoted('|', start.clone(), start_line)?
                } else {
                    self.word().to_string()
                };
                if name.is_empty() {
                    return Err(self.error_at(
                        start,
                        start_line,
                        "a variable needs a name after `?`",
                    ));
                }
                Term::Var(Symbol::new(&name))
            }
            _ => {
                let word = self.word();
                if looks_numeric(word) {
                    self.number(word)
                        .map_err(|m| self.error_at(start.clone(), start_line, &m))?
                } else {
                    Term::Sym(Symbol::new(word))
                }
            }
        };
        Ok(Some(Spanned {
            term,
            location: start,
        }))
    }

    fn word(&mut self) -> &'a str {
        let begin = self.pos;
        while let Some(c) = self.peek() {
            if !is_symbol_char(c) {
                break;
            }
            self.bump();
        }
        &self.text[begin..self.pos]
    }

    fn number(&self, word: &str) -> Result<Term, String> {
        let digits = word.strip_prefix('-').unwrap_or(word);
        let well_formed = match digits.split_once('.') {
            Some((whole, frac)) => {
                whole.chars().all(|c| c.is_ascii_digit())
                    && !frac.is_empty()
                    && frac.chars().all(|c| c.is_ascii_digit())
            }
            None => digits.chars().all(|c| c.is_ascii_digit()),
        };
        if !well_formed {
            return Err(format!(
                "`{word}` is not a number; write text such as \"{word}\" as a string, or |{word}| as a symbol"
            ));
        }
        if digits.contains('.') {
            word.parse::<f64>()
                .ok()
                .and_then(Decimal::new)
                .map(Term::Dec)
                .ok_or_else(|| format!("`{word}` is not a finite decimal"))
        } else {
            word.parse::<i64>()
                .map(Term::Int)
                .map_err(|_| format!("`{word}` does not fit in a 64-bit integer"))
        }
    }

    /// Text between `quote`s, with `\\`, `\n`, `\t`, `\r` and escaped quotes.
    fn quoted(
        &mut self,
        quote: char,
        start: Location,
        start_line: usize,
    ) -> Result<String, ParseError> {
        self.bump();
        let mut out = String::new();
        loop {
            match self.bump() {
                None => {
                    let what = if quote == '"' {
                        "string"
                    } else {
                        "quoted symbol"
                    };
                    return Err(self.error_at(
                        start,
                        start_line,
                        &format!("this {what} is never closed: a `{quote}` is missing"),
                    ));
                }
                Some('\\') => {
                    let escape_at = self.location();
                    match self.bump() {
                        Some('n') => out.push('\n'),
                        Some('t') => out.push('\t'),
                        Some('r') => out.push('\r'),
                        Some('\\') => out.push('\\'),
                        Some(c) if c == quote => out.push(c),
                        other => {
                            let shown = other.map(|c| c.to_string()).unwrap_or_default();
                            return Err(self.error_at(
                                escape_at,
                                self.line_start,
                                &format!("unknown escape `\\{shown}`"),
                            ));
                        }
                    }
                }
                Some(c) if c == quote => return Ok(out),
                Some(c) => out.push(c),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(text: &str) -> Term {
        read_term(text, "<test>").unwrap()
    }

    #[test]
    fn reads_terms() {
        assert_eq!(
            one("(prefers user (medicationBeforeActivityBy Levodopa 1))").to_string(),
            "(prefers user (medicationBeforeActivityBy Levodopa 1))"
        );
        assert_eq!(one("\"1pm\""), Term::string("1pm"));
        assert_eq!(one("-3"), Term::Int(-3));
        assert_eq!(one("2.50").to_string(), "2.5");
        assert_eq!(one("?pill"), Term::var("pill"));
        assert_eq!(one("|business day|"), Term::sym("business day"));
        assert_eq!(one("(a ; comment\n b)").to_string(), "(a b)");
        assert_eq!(one("-"), Term::sym("-"));
    }

    #[test]
    fn errors_name_line_and_column() {
        let err = read_terms("(isa a b)\n  (isa a", "f.krf").unwrap_err();
        assert_eq!(err.location.line, 2);
        assert_eq!(err.location.column, 3);
        assert_eq!(err.line_text, "  (isa a");
        assert!(err
            .to_string()
            .starts_with("f.krf:2:3: this list is never closed"));

        let err = read_terms("(a))", "f.krf").unwrap_err();
        assert_eq!((err.location.line, err.location.column), (1, 4));

        let err = read_terms("(atTime appt 1pm)", "f.krf").unwrap_err();
        assert!(
            err.message.contains("`1pm` is not a number"),
            "{}",
            err.message
        );

        let err = read_terms("(a \"open", "f.krf").unwrap_err();
        assert!(err.message.contains("string is never closed"));

        let err = read_terms("(a 99999999999999999999)", "f.krf").unwrap_err();
        assert!(err.message.contains("64-bit"));

        let err = read_terms("(a \"\\q\")", "f.krf").unwrap_err();
        assert!(err.message.contains("unknown escape"));
    }

    #[test]
    fn knowledge_sets_sources_and_microtheories() {
        let items = read_knowledge(
            "(isa user Patient)\n(in-microtheory Calendar)\n(source \"calendar\")\n(onDay appt Wednesday)\n(<- (p ?x) (q ?x))",
            "k.krf",
        )
        .unwrap();
        assert_eq!(items.len(), 3);
        assert_eq!(items[0].source.as_str(), "Given");
        assert_eq!(items[1].source.as_str(), "calendar");
        assert_eq!(items[1].microtheory.map(|m| m.as_str()), Some("Calendar"));
        assert!(matches!(items[2].statement, Statement::Rule(_)));
    }

    #[test]
    fn knowledge_errors() {
        let err = read_knowledge("(isa ?x Patient)", "k.krf").unwrap_err();
        assert!(err.to_string().contains("k.krf:1:1"), "{err}");
        assert!(err.to_string().contains("facts must be ground"), "{err}");
        let err = read_knowledge("foo", "k.krf").unwrap_err();
        assert!(err.to_string().contains("a statement is a list"));
        let err = read_knowledge("\n(<- (p ?x) (sum ?x 1))", "k.krf").unwrap_err();
        assert!(err.to_string().contains("k.krf:2:1"), "{err}");
        assert!(
            err.to_string().contains("`sum` takes 3 arguments, not 2"),
            "{err}"
        );
        let err = read_knowledge("(<- (p ?x) (!= ?x 1))", "k.krf").unwrap_err();
        assert!(err.to_string().contains("`!=` is not a built-in"), "{err}");
        let err = read_knowledge("(source calendar)", "k.krf").unwrap_err();
        assert!(err.to_string().contains("source takes one string"), "{err}");
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let text = "(".repeat(100_000);
        assert!(read_terms(&text, "deep").is_err());
    }
}
