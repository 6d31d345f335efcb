//! Reading an utterance: tokens, contractions, misspellings, lexicon phrases
//! (longest first) and clock times, into a list of units grouped in clauses.

use crate::lexicon::{Lexicon, Meaning};

/// Only this many tokens of an utterance are read; the rest is ignored, so
/// that very long input costs bounded time.
pub const MAX_TOKENS: usize = 512;

/// A clock time on the 24-hour clock.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ClockTime {
    /// 0 to 23.
    pub hour: i64,
    /// 0 to 59.
    pub minute: i64,
}

impl ClockTime {
    /// The time as the calendar writes it: "1pm", "6:30pm", "12am".
    pub fn spoken(self) -> String {
        let (h, pm) = match self.hour {
            0 => (12, false),
            h @ 1..=11 => (h, false),
            12 => (12, true),
            h => (h - 12, true),
        };
        let meridiem = if pm { "pm" } else { "am" };
        if self.minute == 0 {
            format!("{h}{meridiem}")
        } else {
            format!("{h}:{:02}{meridiem}", self.minute)
        }
    }
}

/// One understood piece of an utterance.
#[derive(Clone, Debug)]
pub struct Unit {
    /// What the words mean (several when the lexicon gives several).
    pub meanings: Vec<Meaning>,
    /// The clock time, when the words name one.
    pub time: Option<ClockTime>,
    /// Which clause of the utterance it is in, counting from 0.
    pub clause: usize,
}

impl Unit {
    /// The first meaning `pick` accepts.
    pub fn find<T>(&self, pick: impl Fn(&Meaning) -> Option<T>) -> Option<T> {
        self.meanings.iter().find_map(pick)
    }

    fn only_function(&self) -> bool {
        self.time.is_none()
            && self
                .meanings
                .iter()
                .all(|m| matches!(m, Meaning::Function | Meaning::ClockPreposition))
    }
}

/// An utterance as read.
#[derive(Clone, Debug, Default)]
pub struct Reading {
    /// The understood pieces, in order.
    pub units: Vec<Unit>,
    /// Words not found in the lexicon, in order, without repeats.
    pub unknown: Vec<String>,
    /// Misspellings repaired, as (written, read as).
    pub corrections: Vec<(String, String)>,
    /// True when the utterance had more than [`MAX_TOKENS`] tokens.
    pub truncated: bool,
    /// Runs of unknown words, with the words around them, so that the
    /// understander can tell "aspirin" in "take aspirin" names a medication.
    pub unknown_names: Vec<UnknownName>,
}

/// A run of consecutive words the lexicon does not know, in its clause.
#[derive(Clone, Debug, Default)]
pub struct UnknownName {
    /// The words, joined by spaces.
    pub words: String,
    /// Up to `NAME_CONTEXT` words before it in its clause, in order.
    pub before: Vec<String>,
    /// Up to `NAME_CONTEXT` words after it in its clause, in order.
    pub after: Vec<String>,
}

/// How many words around an unknown name are kept for telling what it names.
pub const NAME_CONTEXT: usize = 3;

enum Token {
    Word(String),
    Boundary,
}

/// Reads `text` with `lexicon`.
pub fn read(lexicon: &Lexicon, text: &str) -> Reading {
    let mut reading = Reading::default();
    let tokens = tokenize(lexicon, text, &mut reading);
    let mut clause = 0;
    let mut i = 0;
    let mut unknown_at = Vec::new();
    while i < tokens.len() {
        let Token::Word(word) = &tokens[i] else {
            clause += 1;
            i += 1;
            continue;
        };
        if let Some(phrase) = lexicon
            .phrases
            .get(word)
            .and_then(|list| list.iter().find(|p| matches_at(&tokens[i..], &p.tokens)))
        {
            if phrase.meanings.contains(&Meaning::Boundary) {
                clause += 1;
            } else {
                reading.units.push(Unit {
                    meanings: phrase.meanings.clone(),
                    time: None,
                    clause,
                });
            }
            i += phrase.tokens.len();
            continue;
        }
        match read_numeral(lexicon, word) {
            Some(unit) => reading.units.push(Unit { clause, ..unit }),
            None => {
                unknown_at.push(i);
                if !reading.unknown.contains(word) {
                    reading.unknown.push(word.clone());
                }
            }
        }
        i += 1;
    }
    assemble_times(lexicon, &mut reading.units);
    reading.unknown_names = unknown_names(&tokens, &unknown_at);
    reading
}

/// Groups the unknown tokens at `at` (ascending) into runs, with the words
/// around each run up to a clause boundary.
fn unknown_names(tokens: &[Token], at: &[usize]) -> Vec<UnknownName> {
    let word = |i: usize| match tokens.get(i) {
        Some(Token::Word(w)) => Some(w.clone()),
        _ => None,
    };
    let mut names = Vec::new();
    let mut k = 0;
    while k < at.len() {
        let start = at[k];
        let mut end = start;
        while k + 1 < at.len() && at[k + 1] == end + 1 {
            k += 1;
            end = at[k];
        }
        k += 1;
        let words: Vec<String> = (start..=end).filter_map(word).collect();
        let mut before: Vec<String> = (start.saturating_sub(NAME_CONTEXT)..start)
            .rev()
            .map_while(word)
            .collect();
        before.reverse();
        let after = (end + 1..end + 1 + NAME_CONTEXT).map_while(word).collect();
        names.push(UnknownName {
            words: words.join(" "),
            before,
            after,
        });
    }
    names
}

fn matches_at(tokens: &[Token], phrase: &[String]) -> bool {
    phrase.len() <= tokens.len()
        && phrase
            .iter()
            .zip(tokens)
            .all(|(p, t)| matches!(t, Token::Word(w) if w == p))
}

/// Lower-cases, splits on spaces and punctuation, expands contractions and
/// repairs misspellings.
fn tokenize(lexicon: &Lexicon, text: &str, reading: &mut Reading) -> Vec<Token> {
    let mut tokens = Vec::new();
    let mut word = String::new();
    let mut chars = text.chars().peekable();
    let mut previous: Option<char> = None;
    let mut count = 0;
    while let Some(raw) = chars.next() {
        let c = if matches!(raw, '\u{2018}' | '\u{2019}' | '`') {
            '\''
        } else {
            raw
        };
        let next = chars.peek().copied();
        // "p.m.": a dot between single letters joins them.
        let single_letter_before = || {
            let mut letters = word.chars().rev().take_while(|c| c.is_alphabetic());
            letters.next().is_some() && letters.next().is_none()
        };
        let joins = c.is_alphanumeric()
            || (c == '.' && next.is_some_and(char::is_alphabetic) && single_letter_before())
            || (c == '\'' && !word.is_empty() && next.is_some_and(char::is_alphanumeric))
            || (c == ':'
                && previous.is_some_and(|p| p.is_ascii_digit())
                && next.is_some_and(|n| n.is_ascii_digit()));
        if joins {
            if c != '.' {
                word.extend(c.to_lowercase());
            }
        } else {
            if !word.is_empty() {
                count += 1;
                push_word(lexicon, std::mem::take(&mut word), &mut tokens, reading);
            }
            if matches!(c, '.' | ',' | ';' | '!' | '?' | ':' | '(' | ')') {
                tokens.push(Token::Boundary);
            }
        }
        previous = Some(c);
        if count >= MAX_TOKENS {
            reading.truncated = chars.any(|c| !c.is_whitespace());
            word.clear();
            break;
        }
    }
    if !word.is_empty() {
        push_word(lexicon, word, &mut tokens, reading);
    }
    tokens
}

fn push_word(lexicon: &Lexicon, word: String, tokens: &mut Vec<Token>, reading: &mut Reading) {
    if let Some(expansion) = lexicon.contractions.get(&word) {
        tokens.extend(expansion.iter().cloned().map(Token::Word));
        return;
    }
    // A possessive or unknown contraction reads as the word before its apostrophe.
    let word = match word.split_once('\'') {
        Some((stem, _)) => stem.to_owned(),
        None => word,
    };
    if lexicon.phrases.contains_key(&word) || word.starts_with(|c: char| c.is_ascii_digit()) {
        tokens.push(Token::Word(word));
        return;
    }
    if lexicon.spelling.is_known(&word) {
        tokens.push(Token::Word(word));
        return;
    }
    match lexicon.spelling.correct(&word) {
        Some(fixed) => {
            reading.corrections.push((word, fixed.to_owned()));
            tokens.push(Token::Word(fixed.to_owned()));
        }
        None => tokens.push(Token::Word(word)),
    }
}

/// Reads "6", "6pm", "6:30pm", "18:00".
fn read_numeral(lexicon: &Lexicon, word: &str) -> Option<Unit> {
    let digits_end = word
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(word.len());
    if digits_end == 0 || digits_end > 4 {
        return None;
    }
    let (hour_text, rest) = word.split_at(digits_end);
    let hour: i64 = hour_text.parse().ok()?;
    let (minute, suffix, has_minutes) = match rest.strip_prefix(':') {
        Some(after) => {
            let end = after
                .find(|c: char| !c.is_ascii_digit())
                .unwrap_or(after.len());
            if end != 2 {
                return None;
            }
            let minute: i64 = after[..end].parse().ok()?;
            (minute, &after[end..], true)
        }
        None => (0, rest, false),
    };
    if minute > 59 {
        return None;
    }
    let meridiem = if suffix.is_empty() {
        None
    } else {
        Some(lexicon.phrases.get(suffix)?.iter().find_map(|p| {
            (p.tokens.len() == 1)
                .then(|| {
                    p.meanings.iter().find_map(|m| match m {
                        Meaning::Meridiem(pm) => Some(*pm),
                        _ => None,
                    })
                })
                .flatten()
        })?)
    };
    let time = match meridiem {
        Some(pm) => twelve_hour(hour, minute, pm),
        None if has_minutes => {
            if hour_text.starts_with('0') || hour >= 13 || hour == 0 {
                twenty_four_hour(hour, minute)
            } else {
                bare_hour(lexicon, hour, minute)
            }
        }
        None => {
            return Some(Unit {
                meanings: vec![Meaning::Number(hour)],
                time: None,
                clause: 0,
            })
        }
    };
    time.map(|t| Unit {
        meanings: Vec::new(),
        time: Some(t),
        clause: 0,
    })
}

/// An hour and minute said with am or pm, by the kb's clock rules (the
/// same as `clockHour` reads "6:30pm" with), so that the robot never hears a
/// time the knowledge cannot read: "13pm" and "0am" are no times.
fn twelve_hour(hour: i64, minute: i64, pm: bool) -> Option<ClockTime> {
    clock_time(hour, minute, Some(pm))
}

/// An hour and minute on the 24-hour clock, by the kb's clock rules; "24:00",
/// which `clockHour` reads as the end of the day, is no time a person says
/// an activity starts at.
fn twenty_four_hour(hour: i64, minute: i64) -> Option<ClockTime> {
    clock_time(hour, minute, None).filter(|t| t.hour <= 23)
}

fn clock_time(hour: i64, minute: i64, pm: Option<bool>) -> Option<ClockTime> {
    let (hour, minute) = candor_kb::builtin::clock_parts(
        u32::try_from(hour).ok()?,
        u32::try_from(minute).ok()?,
        pm,
    )?;
    Some(ClockTime {
        hour: i64::from(hour),
        minute: i64::from(minute),
    })
}

/// An hour said without am or pm: small hours are afternoon and evening hours.
fn bare_hour(lexicon: &Lexicon, hour: i64, minute: i64) -> Option<ClockTime> {
    if (1..=lexicon.bare_hour_pm_up_to.min(11)).contains(&hour) {
        twelve_hour(hour, minute, true)
    } else {
        twenty_four_hour(hour, minute)
    }
}

fn number_of(unit: &Unit) -> Option<i64> {
    if unit.time.is_some() {
        return None;
    }
    unit.find(|m| match m {
        Meaning::Number(n) => Some(*n),
        _ => None,
    })
}

fn meridiem_of(unit: &Unit) -> Option<bool> {
    unit.find(|m| match m {
        Meaning::Meridiem(pm) => Some(*pm),
        _ => None,
    })
}

fn slot_of(unit: &Unit) -> Option<candor_kb::Symbol> {
    unit.find(|m| match m {
        Meaning::Slot(s) => Some(*s),
        _ => None,
    })
}

/// Turns numbers with "pm", "o'clock", a slot word ("eight in the evening")
/// or a preceding "at" into clock times, and "forty five" into 45.
fn assemble_times(lexicon: &Lexicon, units: &mut Vec<Unit>) {
    let mut i = 0;
    while i + 1 < units.len() {
        if let (Some(tens @ (20 | 30 | 40 | 50)), Some(ones @ 1..=9)) =
            (number_of(&units[i]), number_of(&units[i + 1]))
        {
            units[i].meanings = vec![Meaning::Number(tens + ones)];
            units.remove(i + 1);
        }
        i += 1;
    }
    let mut i = 0;
    while i < units.len() {
        let start = i;
        let (hour, mut minute, mut time) = match (number_of(&units[i]), units[i].time) {
            (Some(h), None) => (h, 0, None),
            (None, Some(t)) => (t.hour, t.minute, Some(t)),
            _ => {
                i += 1;
                continue;
            }
        };
        let mut end = i + 1;
        let mut explicit = time.is_some();
        if time.is_none() {
            if let Some(m) = units
                .get(end)
                .and_then(number_of)
                .filter(|m| (10..=59).contains(m))
            {
                minute = m;
                end += 1;
            }
            if units
                .get(end)
                .is_some_and(|u| u.meanings.contains(&Meaning::OClock))
            {
                end += 1;
                explicit = true;
            }
            if let Some(pm) = units.get(end).and_then(meridiem_of) {
                time = twelve_hour(hour, minute, pm);
                end += 1;
            }
        }
        // "eight in the evening": a slot word within two function words.
        let mut look = end;
        while look < units.len() && look < end + 2 && units[look].only_function() {
            look += 1;
        }
        let slot_after = units.get(look).and_then(slot_of);
        let pm_of_slot = slot_after.and_then(|s| lexicon.slot_pm.get(&s).copied());
        if let (Some(pm), true) = (pm_of_slot, hour <= 12 && meridiem_free(time, &units[start])) {
            time = twelve_hour(hour, minute, pm);
            units.drain(end..=look);
        } else if time.is_none() {
            let after_at = start > 0
                && units[start - 1]
                    .meanings
                    .contains(&Meaning::ClockPreposition);
            if explicit || after_at || minute != 0 {
                time = bare_hour(lexicon, hour, minute);
            }
        }
        if let Some(t) = time {
            units[start] = Unit {
                meanings: Vec::new(),
                time: Some(t),
                clause: units[start].clause,
            };
            units.drain(start + 1..end.min(units.len()).max(start + 1));
        }
        i = start + 1;
    }
}

/// True when the time was given without am or pm, so that a slot word may set it.
fn meridiem_free(time: Option<ClockTime>, unit: &Unit) -> bool {
    time.is_none() || unit.time.is_some_and(|t| t.hour <= 12)
}
