//! The paraphrase grammar people speak from, read from
//! `knowledge/study/utterances.krf`: several wordings of each act, with
//! slots filled from phrase lists.

use std::collections::BTreeMap;
use std::path::Path;

use rand::Rng;

use crate::error::StudyError;
use crate::facts::read_facts;

/// The wordings and phrases, by act and by slot kind.
#[derive(Clone, Debug, Default)]
pub struct Grammar {
    utterances: BTreeMap<String, Vec<String>>,
    /// (kind, value) -> the words for it.
    phrases: BTreeMap<(String, String), Vec<String>>,
    file: String,
}

/// What fills a template's slot: its kind (`slot`, `distance`, ...) and the value.
pub type Fill<'a> = (&'a str, String);

impl Grammar {
    /// Reads `utterances.krf`.
    pub fn load(path: &Path) -> Result<Grammar, StudyError> {
        let mut grammar = Grammar {
            file: path.display().to_string(),
            ..Grammar::default()
        };
        for fact in read_facts(path)? {
            match fact.name() {
                "utterance" => {
                    fact.arity(2)?;
                    grammar
                        .utterances
                        .entry(fact.sym(0)?)
                        .or_default()
                        .push(fact.text(1)?);
                }
                "phrase" => {
                    fact.arity(3)?;
                    let value = match &fact.term.args()[1] {
                        candor_kb::Term::Int(n) => n.to_string(),
                        _ => fact.sym(1)?,
                    };
                    grammar
                        .phrases
                        .entry((fact.sym(0)?, value))
                        .or_default()
                        .push(fact.text(2)?);
                }
                other => return Err(fact.bad(format!("the grammar has no predicate {other}"))),
            }
        }
        Ok(grammar)
    }

    /// Says `act`: one of its wordings whose every `{slot}` can be filled
    /// from `fills` (a slot with no phrase for its value takes the value
    /// itself, as for a medication's name).
    pub fn say(&self, act: &str, fills: &[Fill], rng: &mut impl Rng) -> Result<String, StudyError> {
        let wordings = self
            .utterances
            .get(act)
            .ok_or_else(|| StudyError::Missing {
                file: self.file.clone(),
                message: format!("no (utterance {act} \"...\")"),
            })?;
        let usable: Vec<&String> = wordings
            .iter()
            .filter(|w| {
                slots_of(w)
                    .iter()
                    .all(|s| fills.iter().any(|(k, _)| k == s))
            })
            .collect();
        let Some(wording) = usable.get(rng.random_range(0..usable.len().max(1))) else {
            return Err(StudyError::Missing {
                file: self.file.clone(),
                message: format!(
                    "no wording of {act} with only the slots {:?}",
                    fills.iter().map(|(k, _)| *k).collect::<Vec<_>>()
                ),
            });
        };
        let mut text = (*wording).clone();
        for (kind, value) in fills {
            let hole = format!("{{{kind}}}");
            if !text.contains(&hole) {
                continue;
            }
            let words = match self.phrases.get(&(kind.to_string(), value.clone())) {
                Some(list) if !list.is_empty() => list[rng.random_range(0..list.len())].clone(),
                _ => value.clone(),
            };
            text = text.replace(&hole, &words);
        }
        Ok(text)
    }

    /// The acts the grammar has wordings for.
    pub fn acts(&self) -> impl Iterator<Item = &str> {
        self.utterances.keys().map(String::as_str)
    }
}

/// The `{slot}` names of a wording.
fn slots_of(wording: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = wording;
    while let Some(start) = rest.find('{') {
        let Some(len) = rest[start..].find('}') else {
            break;
        };
        out.push(&rest[start + 1..start + len]);
        rest = &rest[start + len + 1..];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn a_wording_is_filled_from_its_phrases() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("u.krf");
        std::fs::write(
            &path,
            r#"(utterance correctSlot "No, I take that one {slot}.")
               (utterance statedSlot "I take my {med} {slot}.")
               (phrase slot bedtime "at bedtime")"#,
        )
        .unwrap();
        let grammar = Grammar::load(&path).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        assert_eq!(
            grammar
                .say("correctSlot", &[("slot", "bedtime".into())], &mut rng)
                .unwrap(),
            "No, I take that one at bedtime."
        );
        assert_eq!(
            grammar
                .say(
                    "statedSlot",
                    &[("med", "warfarin".into()), ("slot", "bedtime".into())],
                    &mut rng
                )
                .unwrap(),
            "I take my warfarin at bedtime."
        );
        let err = grammar.say("why", &[], &mut rng).unwrap_err().to_string();
        assert!(err.contains("u.krf") && err.contains("why"), "{err}");
    }
}
