//! The JSON column of a ConceptNet assertion: the fields the importer keeps.
//!
//! Dumps write this object in one plain shape (strings without escapes,
//! decimal weights), so a small scanner reads it without building a serde
//! value. The scanner accepts only JSON it can check completely; anything
//! else (escapes, exponents, long numbers, `null`, repeated fields, nesting
//! past a depth) goes to serde_json, so what is accepted and how errors are
//! worded stay exactly serde_json's.

use std::borrow::Cow;

use serde::Deserialize;
use serde_json::value::RawValue;

/// The JSON column; fields the importer does not use are ignored.
#[derive(Debug, Default, Deserialize)]
pub(crate) struct EdgeInfo<'a> {
    #[serde(borrow)]
    pub(crate) dataset: Option<Cow<'a, str>>,
    #[serde(borrow)]
    pub(crate) license: Option<Cow<'a, str>>,
    #[serde(borrow, default, deserialize_with = "raw_json")]
    pub(crate) sources: Option<&'a str>,
    pub(crate) weight: Option<f64>,
    #[serde(borrow, rename = "surfaceText")]
    pub(crate) surface_text: Option<Cow<'a, str>>,
    #[serde(borrow, rename = "surfaceStart")]
    pub(crate) surface_start: Option<Cow<'a, str>>,
    #[serde(borrow, rename = "surfaceEnd")]
    pub(crate) surface_end: Option<Cow<'a, str>>,
}

/// A value's JSON text as it was written.
fn raw_json<'de, D: serde::Deserializer<'de>>(value: D) -> Result<Option<&'de str>, D::Error> {
    let raw: Option<&'de RawValue> = Deserialize::deserialize(value)?;
    Ok(raw.map(RawValue::get))
}

/// The kept fields of the JSON column, or serde_json's error message.
pub(crate) fn read_edge_info(json: &str) -> Result<EdgeInfo<'_>, String> {
    match scan(json) {
        Some(info) => Ok(info),
        None => serde_json::from_str(json).map_err(|e| format!("bad JSON: {e}")),
    }
}

/// How deep the scanner follows nested values before leaving them to serde_json.
const MAX_DEPTH: usize = 32;
/// Significant digits a weight may have for the scanner to read it: with at
/// most 15, digits / 10^k is exact before one rounding in every parser.
const MAX_WEIGHT_DIGITS: usize = 15;

/// A position in the JSON text.
struct Cursor<'a> {
    text: &'a str,
    at: usize,
}

impl<'a> Cursor<'a> {
    fn peek(&self) -> Option<u8> {
        self.text.as_bytes().get(self.at).copied()
    }

    fn skip_space(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t' | b'\n' | b'\r')) {
            self.at += 1;
        }
    }

    fn eat(&mut self, byte: u8) -> Option<()> {
        (self.peek() == Some(byte)).then(|| self.at += 1)
    }

    /// A string without escapes or control characters, after its opening quote.
    fn plain_string(&mut self) -> Option<&'a str> {
        let bytes = self.text.as_bytes();
        let start = self.at;
        let rest = bytes.get(start..)?;
        let len = memchr::memchr2(b'"', b'\\', rest)?;
        // A fold rather than `any`: without the early exit it vectorizes.
        let control = rest[..len].iter().fold(false, |seen, &b| seen | (b < 0x20));
        if rest[len] != b'"' || control {
            return None;
        }
        self.at = start + len + 1;
        self.text.get(start..start + len)
    }

    /// A number in JSON's grammar; returns its text.
    fn number(&mut self) -> Option<&'a str> {
        let start = self.at;
        self.eat(b'-');
        match self.peek()? {
            b'0' => self.at += 1,
            b'1'..=b'9' => self.digits(),
            _ => return None,
        }
        if self.eat(b'.').is_some() {
            self.nonempty_digits()?;
        }
        if matches!(self.peek(), Some(b'e' | b'E')) {
            self.at += 1;
            if matches!(self.peek(), Some(b'+' | b'-')) {
                self.at += 1;
            }
            self.nonempty_digits()?;
        }
        self.text.get(start..self.at)
    }

    fn digits(&mut self) {
        while matches!(self.peek(), Some(b'0'..=b'9')) {
            self.at += 1;
        }
    }

    fn nonempty_digits(&mut self) -> Option<()> {
        let start = self.at;
        self.digits();
        (self.at > start).then_some(())
    }

    fn literal(&mut self, word: &str) -> Option<()> {
        let rest = self.text.get(self.at..)?;
        rest.starts_with(word).then(|| self.at += word.len())
    }

    /// Any value the scanner can check, skipped.
    fn value(&mut self, depth: usize) -> Option<()> {
        if depth > MAX_DEPTH {
            return None;
        }
        match self.peek()? {
            b'"' => {
                self.at += 1;
                self.plain_string().map(drop)
            }
            b'{' => {
                self.at += 1;
                self.skip_space();
                if self.eat(b'}').is_some() {
                    return Some(());
                }
                loop {
                    self.eat(b'"')?;
                    self.plain_string()?;
                    self.skip_space();
                    self.eat(b':')?;
                    self.skip_space();
                    self.value(depth + 1)?;
                    self.skip_space();
                    match self.peek()? {
                        b',' => self.at += 1,
                        b'}' => {
                            self.at += 1;
                            return Some(());
                        }
                        _ => return None,
                    }
                    self.skip_space();
                }
            }
            b'[' => {
                self.at += 1;
                self.skip_space();
                if self.eat(b']').is_some() {
                    return Some(());
                }
                loop {
                    self.value(depth + 1)?;
                    self.skip_space();
                    match self.peek()? {
                        b',' => self.at += 1,
                        b']' => {
                            self.at += 1;
                            return Some(());
                        }
                        _ => return None,
                    }
                    self.skip_space();
                }
            }
            b't' => self.literal("true"),
            b'f' => self.literal("false"),
            b'n' => self.literal("null"),
            _ => self.number().map(drop),
        }
    }
}

/// A weight the scanner can read exactly as serde_json would.
fn plain_weight(number: &str) -> Option<f64> {
    let digits = number.bytes().filter(u8::is_ascii_digit).count();
    if digits > MAX_WEIGHT_DIGITS || number.contains(['e', 'E']) {
        return None;
    }
    number.parse().ok()
}

/// Reads the plain shape; `None` leaves the text to serde_json.
fn scan(json: &str) -> Option<EdgeInfo<'_>> {
    let mut info = EdgeInfo::default();
    let mut cursor = Cursor { text: json, at: 0 };
    cursor.skip_space();
    cursor.eat(b'{')?;
    cursor.skip_space();
    if cursor.eat(b'}').is_none() {
        loop {
            cursor.eat(b'"')?;
            let key = cursor.plain_string()?;
            cursor.skip_space();
            cursor.eat(b':')?;
            cursor.skip_space();
            let slot = match key {
                "dataset" => Some(&mut info.dataset),
                "license" => Some(&mut info.license),
                "surfaceText" => Some(&mut info.surface_text),
                "surfaceStart" => Some(&mut info.surface_start),
                "surfaceEnd" => Some(&mut info.surface_end),
                _ => None,
            };
            if let Some(slot) = slot {
                cursor.eat(b'"')?;
                let text = cursor.plain_string()?;
                if slot.replace(Cow::Borrowed(text)).is_some() {
                    return None;
                }
            } else if key == "weight" {
                let weight = plain_weight(cursor.number()?)?;
                if info.weight.replace(weight).is_some() {
                    return None;
                }
            } else if key == "sources" {
                if cursor.peek()? == b'n' {
                    return None;
                }
                let start = cursor.at;
                cursor.value(1)?;
                let raw = json.get(start..cursor.at)?;
                if info.sources.replace(raw).is_some() {
                    return None;
                }
            } else {
                cursor.value(1)?;
            }
            cursor.skip_space();
            match cursor.peek()? {
                b',' => cursor.at += 1,
                b'}' => {
                    cursor.at += 1;
                    break;
                }
                _ => return None,
            }
            cursor.skip_space();
        }
    }
    cursor.skip_space();
    (cursor.at == json.len()).then_some(info)
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLAIN: &str = r#"{"dataset": "/d/wordnet/3.1", "license": "cc:by/4.0", "sources": [{"contributor": "/s/resource/wordnet/rdf/3.1", "n": [1, -2.5e3, true, null, {}]}], "surfaceEnd": "test", "surfaceStart": "assay", "surfaceText": "[[assay]] is a type of [[test]]", "weight": 2.83, "other": {"x": false}}"#;

    fn same(a: &EdgeInfo<'_>, b: &EdgeInfo<'_>) -> bool {
        a.dataset == b.dataset
            && a.license == b.license
            && a.sources == b.sources
            && a.weight.map(f64::to_bits) == b.weight.map(f64::to_bits)
            && a.surface_text == b.surface_text
            && a.surface_start == b.surface_start
            && a.surface_end == b.surface_end
    }

    #[test]
    fn the_plain_shape_reads_as_serde_json_reads_it() {
        let scanned = scan(PLAIN).expect("the scanner reads the plain shape");
        let parsed: EdgeInfo = serde_json::from_str(PLAIN).unwrap();
        assert!(same(&scanned, &parsed));
        assert_eq!(scanned.weight, Some(2.83));
        assert_eq!(
            scanned.sources,
            Some(
                r#"[{"contributor": "/s/resource/wordnet/rdf/3.1", "n": [1, -2.5e3, true, null, {}]}]"#
            )
        );
    }

    #[test]
    fn anything_unusual_is_left_to_serde_json() {
        for json in [
            r#"{"weight": 1.0, "surfaceText": "say \"hi\""}"#,
            r#"{"weight": 1e0}"#,
            r#"{"weight": 0.1234567890123456789}"#,
            r#"{"weight": null}"#,
            r#"{"weight": 1.0, "weight": 2.0}"#,
            r#"{"dataset": null, "weight": 1}"#,
            r#"{"sources": null, "weight": 1}"#,
        ] {
            assert!(scan(json).is_none(), "{json}");
        }
        let escaped = read_edge_info(r#"{"weight": 1.0, "surfaceText": "say \"hi\""}"#).unwrap();
        assert_eq!(escaped.surface_text.as_deref(), Some("say \"hi\""));
    }

    #[test]
    fn invalid_json_is_refused_with_serde_jsons_message() {
        for json in [
            r#"{"weight": }"#,
            r#"{"weight": 1.0,}"#,
            r#"{"weight": 01}"#,
            r#"{"weight": 1.}"#,
            r#"{"weight": 1.0} x"#,
            r#"{"sources": [1,], "weight": 1}"#,
            r#"{"other": tru, "weight": 1}"#,
            r#"{"weight": 1.0"#,
            "",
        ] {
            let message = read_edge_info(json).unwrap_err();
            assert!(message.starts_with("bad JSON: "), "{json}: {message}");
            let serde = serde_json::from_str::<EdgeInfo>(json).unwrap_err();
            assert_eq!(message, format!("bad JSON: {serde}"));
        }
    }

    #[test]
    fn weights_read_bit_for_bit_as_serde_json_reads_them() {
        for weight in [
            "1",
            "-0",
            "0.5",
            "2.828",
            "3.464",
            "123456789012345",
            "0.000001",
            "-7.25",
            "-0.0",
        ] {
            let json = format!(r#"{{"weight": {weight}}}"#);
            let scanned = scan(&json).unwrap().weight.unwrap();
            let parsed: EdgeInfo = serde_json::from_str(&json).unwrap();
            assert_eq!(
                scanned.to_bits(),
                parsed.weight.unwrap().to_bits(),
                "{weight}"
            );
        }
    }
}
