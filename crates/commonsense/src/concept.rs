//! ConceptNet concept URIs and the keys concepts are indexed under.
//!
//! `/c/en/business_day/n/wikt/en_1` is the concept `business day` in English,
//! a noun; the sense path after the part of speech (`wikt/en_1`) is dropped, so
//! all senses of a word share one node and the part of speech stays on each edge.
//! The index key is `LANG/TEXT` (`en/business day`); nodes that are not
//! concepts (the URLs of `ExternalURL` edges) are keyed by their text as it is.

/// A part of speech, as ConceptNet and WordNet write it (`n`, `v`, `a`, `s`, `r`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PartOfSpeech {
    /// `n`
    Noun,
    /// `v`
    Verb,
    /// `a`
    Adjective,
    /// `s`, an adjective satellite in WordNet.
    AdjectiveSatellite,
    /// `r`
    Adverb,
}

impl PartOfSpeech {
    /// The part of speech a one-letter code names.
    pub fn from_code(code: &str) -> Option<PartOfSpeech> {
        Some(match code {
            "n" => PartOfSpeech::Noun,
            "v" => PartOfSpeech::Verb,
            "a" => PartOfSpeech::Adjective,
            "s" => PartOfSpeech::AdjectiveSatellite,
            "r" => PartOfSpeech::Adverb,
            _ => return None,
        })
    }

    /// The one-letter code.
    pub fn code(self) -> &'static str {
        match self {
            PartOfSpeech::Noun => "n",
            PartOfSpeech::Verb => "v",
            PartOfSpeech::Adjective => "a",
            PartOfSpeech::AdjectiveSatellite => "s",
            PartOfSpeech::Adverb => "r",
        }
    }

    /// The 4-bit code the index stores (0 for none).
    pub(crate) fn to_bits(pos: Option<PartOfSpeech>) -> u8 {
        match pos {
            None => 0,
            Some(PartOfSpeech::Noun) => 1,
            Some(PartOfSpeech::Verb) => 2,
            Some(PartOfSpeech::Adjective) => 3,
            Some(PartOfSpeech::AdjectiveSatellite) => 4,
            Some(PartOfSpeech::Adverb) => 5,
        }
    }

    /// The part of speech a stored 4-bit code names (unknown codes read as none).
    pub(crate) fn from_bits(bits: u8) -> Option<PartOfSpeech> {
        match bits {
            1 => Some(PartOfSpeech::Noun),
            2 => Some(PartOfSpeech::Verb),
            3 => Some(PartOfSpeech::Adjective),
            4 => Some(PartOfSpeech::AdjectiveSatellite),
            5 => Some(PartOfSpeech::Adverb),
            _ => None,
        }
    }
}

/// One end of an assertion: a concept in a language, or an external node.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ConceptUri<'a> {
    /// The language code, `None` for nodes that are not `/c/` concepts.
    pub language: Option<&'a str>,
    /// The text as the URI writes it (`business_day`), or the whole node.
    pub text: &'a str,
    /// The part of speech, when the URI gives one.
    pub pos: Option<PartOfSpeech>,
}

impl<'a> ConceptUri<'a> {
    /// Reads a node of an assertion: `/c/LANG/TEXT[/POS[/SENSE...]]`, or any
    /// other non-empty node (such as a URL) taken as it is.
    pub fn parse(node: &'a str) -> Result<ConceptUri<'a>, String> {
        if node.is_empty() {
            return Err("empty concept".to_string());
        }
        let Some(rest) = node.strip_prefix("/c/") else {
            if node.starts_with('/') {
                return Err(format!(
                    "{node:?} is neither a /c/ concept nor an external node"
                ));
            }
            return Ok(ConceptUri {
                language: None,
                text: node,
                pos: None,
            });
        };
        let mut rest = Some(rest);
        let mut next_part = || {
            let part = rest?;
            match memchr::memchr(b'/', part.as_bytes()) {
                Some(slash) => {
                    rest = part.get(slash + 1..);
                    part.get(..slash)
                }
                None => rest.take(),
            }
        };
        let language = next_part().filter(|l| is_language_code(l));
        let text = next_part().filter(|t| !t.is_empty());
        let (Some(language), Some(text)) = (language, text) else {
            return Err(format!("{node:?} is not a concept URI /c/LANG/TEXT"));
        };
        let pos = match next_part() {
            None | Some("") => None,
            Some(code) => Some(
                PartOfSpeech::from_code(code)
                    .ok_or_else(|| format!("{node:?} has an unknown part of speech {code:?}"))?,
            ),
        };
        Ok(ConceptUri {
            language: Some(language),
            text,
            pos,
        })
    }

    /// Writes the index key (`en/business day`) into `key`, replacing its content.
    pub fn write_key(&self, key: &mut String) {
        key.clear();
        match self.language {
            Some(language) => {
                key.push_str(language);
                key.push('/');
                let mut from = 0;
                for underscore in memchr::memchr_iter(b'_', self.text.as_bytes()) {
                    key.push_str(self.text.get(from..underscore).unwrap_or(""));
                    key.push(' ');
                    from = underscore + 1;
                }
                key.push_str(self.text.get(from..).unwrap_or(""));
            }
            None => key.push_str(self.text),
        }
    }
}

/// True for what ConceptNet uses as a language code (`en`, `zh`, `roa-opt`).
fn is_language_code(code: &str) -> bool {
    !code.is_empty() && code.bytes().all(|b| b.is_ascii_lowercase() || b == b'-')
}

/// The index key for what a user types: a concept URI (`/c/en/pill/n`), an
/// external node (`http://...`), or plain English text (`Business_Day` →
/// `en/business day`).
pub fn concept_key(query: &str) -> String {
    let query = query.trim();
    let mut key = String::new();
    if let Ok(uri) = ConceptUri::parse(query) {
        if uri.language.is_some() || query.contains("://") {
            uri.write_key(&mut key);
            return key;
        }
    }
    key.push_str("en/");
    key.extend(
        query
            .chars()
            .flat_map(char::to_lowercase)
            .map(|c| if c == '_' { ' ' } else { c }),
    );
    key
}

/// Splits an index key into its language (when it has one) and its text.
pub fn split_key(key: &str) -> (Option<&str>, &str) {
    match key.split_once('/') {
        Some((language, text)) if is_language_code(language) => (Some(language), text),
        _ => (None, key),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn concept_uri_keeps_language_text_and_part_of_speech() {
        let uri = ConceptUri::parse("/c/en/business_day/n/wikt/en_1").unwrap();
        assert_eq!(uri.language, Some("en"));
        assert_eq!(uri.text, "business_day");
        assert_eq!(uri.pos, Some(PartOfSpeech::Noun));
        let mut key = String::new();
        uri.write_key(&mut key);
        assert_eq!(key, "en/business day");
        assert_eq!(split_key(&key), (Some("en"), "business day"));
    }

    #[test]
    fn external_nodes_are_kept_as_they_are() {
        let uri = ConceptUri::parse("http://dbpedia.org/resource/Test_(assessment)").unwrap();
        assert_eq!(uri.language, None);
        assert_eq!(
            concept_key("http://dbpedia.org/resource/Test_(assessment)"),
            "http://dbpedia.org/resource/Test_(assessment)"
        );
        assert_eq!(
            split_key("http://dbpedia.org/x"),
            (None, "http://dbpedia.org/x")
        );
    }

    #[test]
    fn bad_uris_are_refused() {
        assert!(ConceptUri::parse("").is_err());
        assert!(ConceptUri::parse("/c/en").is_err());
        assert!(ConceptUri::parse("/c/EN/x").is_err());
        assert!(ConceptUri::parse("/c/en/x/q").is_err());
        assert!(ConceptUri::parse("/r/IsA").is_err());
    }

    #[test]
    fn typed_text_maps_to_english_keys() {
        assert_eq!(concept_key("Wednesday"), "en/wednesday");
        assert_eq!(concept_key("physical_therapy"), "en/physical therapy");
        assert_eq!(concept_key("/c/cs/test/n"), "cs/test");
    }
}
