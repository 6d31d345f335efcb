//! The WordNet 3.0 importer, reading the database files of Debian's
//! `wordnet-base` (`data.noun`, `data.verb`, `data.adj`, `data.adv` in a folder
//! such as `/usr/share/wordnet`).
//!
//! A data line is `OFFSET LEXFILE SS_TYPE W_CNT (WORD LEX_ID)* P_CNT
//! (SYMBOL OFFSET POS SOURCE/TARGET)* [FRAMES] | GLOSS`, counts of words in
//! hex and of pointers in decimal. Each synset's lemmas become concepts
//! (lowercase, `_` read as a space, adjective markers such as `(p)` dropped).
//! Semantic pointers link every lemma of one synset to every lemma of the
//! other; lexical pointers (SOURCE/TARGET not `0000`) link the two words named.
//! Mapped pointers: hypernym `@` → `IsA`, instance hypernym `@i` →
//! `InstanceOf`, part meronym `%p` → `PartOf` and member meronym `%m` →
//! `MemberOf` (both from the part to the whole), antonym `!` → `Antonym`.
//! The start synset's gloss is kept as the edge's surface text.

use std::path::Path;

use rustc_hash::FxHashMap;

use crate::builder::{IndexBuilder, NewEdge};
use crate::concept::{ConceptUri, PartOfSpeech};
use crate::conceptnet::{ImportSummary, LineProblem};
use crate::error::CommonsenseError;

/// The source label of WordNet facts.
pub const WORDNET_LABEL: &str = candor_kb::source::WORDNET;

/// The weight of WordNet edges (ConceptNet gives its WordNet edges 2.0 too).
const WORDNET_WEIGHT: f32 = 2.0;

/// The data files and the part of speech their synsets have.
const DATA_FILES: [(&str, char); 4] = [
    ("data.noun", 'n'),
    ("data.verb", 'v'),
    ("data.adj", 'a'),
    ("data.adv", 'r'),
];

/// How many malformed lines a summary reports by line number.
const REPORTED_PROBLEMS: usize = 10;

/// One synset as read.
struct Synset {
    pos: PartOfSpeech,
    lemmas: Vec<String>,
    pointers: Vec<Pointer>,
    gloss: String,
}

/// A pointer from a synset (or one of its words) to another.
struct Pointer {
    relation: &'static str,
    /// True when the pointer's direction is reversed (meronyms point whole → part).
    reversed: bool,
    target: (char, u64),
    /// Source and target word numbers (1-based), 0 for the whole synset.
    words: (usize, usize),
}

fn relation_of(symbol: &str) -> Option<(&'static str, bool)> {
    Some(match symbol {
        "@" => ("IsA", false),
        "@i" => ("InstanceOf", false),
        "%p" => ("PartOf", true),
        "%m" => ("MemberOf", true),
        "!" => ("Antonym", false),
        _ => return None,
    })
}

/// Reads the synsets of one data file into `synsets`, keyed by (file pos, offset).
fn read_data_file(
    path: &Path,
    file_pos: char,
    synsets: &mut FxHashMap<(char, u64), Synset>,
    summary: &mut ImportSummary,
) -> Result<(), CommonsenseError> {
    let bytes = std::fs::read(path).map_err(|e| CommonsenseError::io(path, e))?;
    let text = String::from_utf8_lossy(&bytes);
    for (i, line) in text.lines().enumerate() {
        summary.lines += 1;
        // The licence header lines start with two spaces.
        if line.starts_with("  ") || line.trim().is_empty() {
            continue;
        }
        match parse_synset(line) {
            Ok((offset, synset)) => {
                synsets.insert((file_pos, offset), synset);
            }
            Err(message) => {
                summary.malformed += 1;
                if summary.problems.len() < REPORTED_PROBLEMS {
                    summary.problems.push(LineProblem {
                        line: i as u64 + 1,
                        message: format!("{}: {message}", path.display()),
                    });
                }
            }
        }
    }
    Ok(())
}

fn parse_synset(line: &str) -> Result<(u64, Synset), String> {
    let (fields, gloss) = line.split_once(" | ").unwrap_or((line, ""));
    let mut fields = fields.split_ascii_whitespace();
    let mut next = |what: &str| fields.next().ok_or_else(|| format!("missing {what}"));
    let offset: u64 = next("synset offset")?
        .parse()
        .map_err(|_| "synset offset is not a number".to_string())?;
    next("lexicographer file")?;
    let ss_type = next("synset type")?;
    let pos = PartOfSpeech::from_code(ss_type)
        .ok_or_else(|| format!("unknown synset type {ss_type:?}"))?;
    let word_count = usize::from_str_radix(next("word count")?, 16)
        .map_err(|_| "word count is not hex".to_string())?;
    let mut lemmas = Vec::with_capacity(word_count);
    for _ in 0..word_count {
        lemmas.push(lemma_text(next("word")?));
        next("lex id")?;
    }
    let pointer_count: usize = next("pointer count")?
        .parse()
        .map_err(|_| "pointer count is not a number".to_string())?;
    let mut pointers = Vec::new();
    for _ in 0..pointer_count {
        let symbol = next("pointer symbol")?;
        let target: u64 = next("pointer offset")?
            .parse()
            .map_err(|_| "pointer offset is not a number".to_string())?;
        let target_pos = match next("pointer part of speech")? {
            "s" => 'a',
            code => code.chars().next().unwrap_or('?'),
        };
        let words = next("pointer source/target")?;
        let not_hex = || format!("pointer source/target {words:?} is not 4 hex digits");
        if words.len() != 4 || !words.is_ascii() {
            return Err(not_hex());
        }
        let hex = |s: &str| usize::from_str_radix(s, 16).map_err(|_| not_hex());
        let words = (hex(&words[..2])?, hex(&words[2..])?);
        if let Some((relation, reversed)) = relation_of(symbol) {
            pointers.push(Pointer {
                relation,
                reversed,
                target: (target_pos, target),
                words,
            });
        }
    }
    Ok((
        offset,
        Synset {
            pos,
            lemmas,
            pointers,
            gloss: gloss.trim().to_string(),
        },
    ))
}

/// A lemma as a concept text: lowercase, without adjective markers.
fn lemma_text(word: &str) -> String {
    let word = word
        .strip_suffix("(a)")
        .or_else(|| word.strip_suffix("(p)"))
        .or_else(|| word.strip_suffix("(ip)"))
        .unwrap_or(word);
    word.to_lowercase()
}

/// Imports WordNet's data files from `folder` (all four must be there).
pub fn import_wordnet(
    folder: &Path,
    builder: &mut IndexBuilder,
) -> Result<ImportSummary, CommonsenseError> {
    let mut summary = ImportSummary {
        source: folder.display().to_string(),
        ..ImportSummary::default()
    };
    let mut synsets = FxHashMap::default();
    for (file, pos) in DATA_FILES {
        read_data_file(&folder.join(file), pos, &mut synsets, &mut summary)?;
    }
    let mut missing_targets = 0u64;
    for synset in synsets.values() {
        for pointer in &synset.pointers {
            let Some(target) = synsets.get(&pointer.target) else {
                missing_targets += 1;
                continue;
            };
            let pick = |lemmas: &'_ [String], n: usize| -> Vec<usize> {
                if n == 0 {
                    (0..lemmas.len()).collect()
                } else {
                    vec![n - 1]
                }
            };
            for i in pick(&synset.lemmas, pointer.words.0) {
                for j in pick(&target.lemmas, pointer.words.1) {
                    let (Some(a), Some(b)) = (synset.lemmas.get(i), target.lemmas.get(j)) else {
                        missing_targets += 1;
                        continue;
                    };
                    let (start, end) = if pointer.reversed {
                        ((b, target.pos), (a, synset.pos))
                    } else {
                        ((a, synset.pos), (b, target.pos))
                    };
                    if start.0 == end.0 {
                        continue;
                    }
                    let gloss_owner = if pointer.reversed { target } else { synset };
                    builder.add(&NewEdge {
                        relation: pointer.relation,
                        start: lemma_uri(start.0, start.1),
                        end: lemma_uri(end.0, end.1),
                        weight: WORDNET_WEIGHT,
                        label: WORDNET_LABEL,
                        dataset: Some("/d/wordnet/3.0"),
                        license: Some("WordNet 3.0 license"),
                        sources: Some("[{\"contributor\": \"/s/resource/wordnet/3.0\"}]"),
                        surface_text: Some(gloss_owner.gloss.as_str()).filter(|g| !g.is_empty()),
                        surface_start: None,
                        surface_end: None,
                    })?;
                    summary.edges += 1;
                }
            }
        }
    }
    if missing_targets > 0 {
        summary.malformed += missing_targets;
        if summary.problems.len() < REPORTED_PROBLEMS {
            summary.problems.push(LineProblem {
                line: 0,
                message: format!(
                    "{missing_targets} pointers to synsets or words that do not exist"
                ),
            });
        }
    }
    Ok(summary)
}

fn lemma_uri(text: &str, pos: PartOfSpeech) -> ConceptUri<'_> {
    ConceptUri {
        language: Some("en"),
        text,
        pos: Some(pos),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_data_line_reads_into_a_synset() {
        let line = "15164233 28 n 03 Wednesday 0 Midweek 1 Wed 0 001 @ 15163157 n 0000 | the fourth day of the week; the third working day  ";
        let (offset, synset) = parse_synset(line).unwrap();
        assert_eq!(offset, 15164233);
        assert_eq!(synset.lemmas, ["wednesday", "midweek", "wed"]);
        assert_eq!(synset.pointers.len(), 1);
        assert_eq!(synset.pointers[0].relation, "IsA");
        assert_eq!(synset.pointers[0].target, ('n', 15163157));
        assert_eq!(
            synset.gloss,
            "the fourth day of the week; the third working day"
        );
    }

    proptest::proptest! {
        #[test]
        fn any_line_reads_or_is_refused_without_panicking(line in "\\PC{0,80}") {
            let _ = parse_synset(&line);
        }

        #[test]
        fn damaged_real_lines_never_panic(cut in 0usize..140, junk in "[ -~é@%!|0-9a-f]{0,6}") {
            let line = "15164233 28 n 03 Wednesday 0 Midweek 1 Wed 0 001 @ 15163157 n 0000 | the fourth day";
            let at = line.char_indices().map(|(i, _)| i).nth(cut).unwrap_or(line.len());
            let _ = parse_synset(&format!("{}{junk}{}", &line[..at], &line[at..]));
        }
    }

    #[test]
    fn broken_lines_are_refused() {
        assert!(parse_synset("15164233 28 n 03 Wednesday 0").is_err());
        assert!(parse_synset("x 28 n 01 a 0 000 | g").is_err());
        assert!(parse_synset("1 28 q 01 a 0 000 | g").is_err());
        assert!(parse_synset("1 28 n 01 a 0 001 @ 2 n aé0 | g").is_err());
    }
}
