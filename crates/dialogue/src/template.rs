//! The template language of the lexicon: `{name}` is replaced by a value,
//! and a `[ ... ]` group is left out when a placeholder inside it has no value.

use crate::error::DialogueError;

/// A parsed template.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Template {
    pieces: Vec<Piece>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
enum Piece {
    Text(String),
    Slot(String),
    Optional(Vec<Piece>),
}

impl Template {
    /// Parses template text; `what` names the template in errors.
    pub fn parse(text: &str, what: &str) -> Result<Template, String> {
        let mut chars = text.chars().peekable();
        let pieces = parse_pieces(&mut chars, false, what)?;
        Ok(Template { pieces })
    }

    /// The placeholders the template names, optional ones included.
    pub fn placeholders(&self) -> Vec<&str> {
        let mut out = Vec::new();
        collect_placeholders(&self.pieces, &mut out);
        out
    }

    /// Fills the template; `value` gives each placeholder's text or `None`.
    /// A required placeholder without a value is an error naming it.
    pub fn fill(&self, value: &dyn Fn(&str) -> Option<String>) -> Result<String, DialogueError> {
        let mut out = String::new();
        fill_pieces(&self.pieces, value, &mut out).map_err(|name| DialogueError::Missing {
            what: format!("value for {{{name}}}"),
        })?;
        Ok(out)
    }
}

fn parse_pieces(
    chars: &mut std::iter::Peekable<std::str::Chars<'_>>,
    nested: bool,
    what: &str,
) -> Result<Vec<Piece>, String> {
    let mut pieces = Vec::new();
    let mut text = String::new();
    while let Some(c) = chars.next() {
        match c {
            '{' => {
                let mut name = String::new();
                loop {
                    match chars.next() {
                        Some('}') => break,
                        Some(c) => name.push(c),
                        None => return Err(format!("{what}: unclosed {{ in template")),
                    }
                }
                if !text.is_empty() {
                    pieces.push(Piece::Text(std::mem::take(&mut text)));
                }
                pieces.push(Piece::Slot(name));
            }
            '[' => {
                if !text.is_empty() {
                    pieces.push(Piece::Text(std::mem::take(&mut text)));
                }
                pieces.push(Piece::Optional(parse_pieces(chars, true, what)?));
            }
            ']' if nested => {
                if !text.is_empty() {
                    pieces.push(Piece::Text(text));
                }
                return Ok(pieces);
            }
            ']' => return Err(format!("{what}: ] without [ in template")),
            c => text.push(c),
        }
    }
    if nested {
        return Err(format!("{what}: unclosed [ in template"));
    }
    if !text.is_empty() {
        pieces.push(Piece::Text(text));
    }
    Ok(pieces)
}

fn collect_placeholders<'a>(pieces: &'a [Piece], out: &mut Vec<&'a str>) {
    for piece in pieces {
        match piece {
            Piece::Text(_) => {}
            Piece::Slot(name) => out.push(name),
            Piece::Optional(inner) => collect_placeholders(inner, out),
        }
    }
}

/// Appends the filled pieces; on a missing value, returns its name.
fn fill_pieces(
    pieces: &[Piece],
    value: &dyn Fn(&str) -> Option<String>,
    out: &mut String,
) -> Result<(), String> {
    for piece in pieces {
        match piece {
            Piece::Text(text) => out.push_str(text),
            Piece::Slot(name) => out.push_str(&value(name).ok_or_else(|| name.clone())?),
            Piece::Optional(inner) => {
                let mut part = String::new();
                if fill_pieces(inner, value, &mut part).is_ok() {
                    out.push_str(&part);
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn optional_groups_drop_out_when_a_value_is_missing() {
        let t = Template::parse("Try placing a {med} pill[ {slot}][ on {day}].", "t").unwrap();
        let with_day = t
            .fill(&|n| match n {
                "med" => Some("Levodopa".into()),
                "day" => Some("Wednesday".into()),
                _ => None,
            })
            .unwrap();
        assert_eq!(with_day, "Try placing a Levodopa pill on Wednesday.");
        assert!(t.fill(&|_| None).is_err());
        assert_eq!(t.placeholders(), ["med", "slot", "day"]);
    }

    #[test]
    fn malformed_templates_are_rejected() {
        assert!(Template::parse("a {b", "t").is_err());
        assert!(Template::parse("a [b", "t").is_err());
        assert!(Template::parse("a ]b", "t").is_err());
    }
}
