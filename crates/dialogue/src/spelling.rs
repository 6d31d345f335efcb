//! Misspelling repair: a word one edit away (insertion, deletion,
//! substitution or swap of neighbours) from a lexicon word of five letters
//! or more is read as that word.

use rustc_hash::{FxHashMap, FxHashSet};

/// Lexicon words of five letters or more that a misspelling may stand for.
const MIN_LETTERS: usize = 5;

/// A symmetric-deletion index: each eligible word and each of its one-letter
/// deletions lead back to the word.
#[derive(Clone, Debug, Default)]
pub struct SpellingIndex {
    by_variant: FxHashMap<String, Vec<String>>,
    known: FxHashSet<String>,
}

impl SpellingIndex {
    /// Indexes the eligible words among `words`.
    pub fn new<'a>(words: impl IntoIterator<Item = &'a str>) -> SpellingIndex {
        let mut by_variant: FxHashMap<String, Vec<String>> = FxHashMap::default();
        let mut known = FxHashSet::default();
        for word in words {
            known.insert(word.to_owned());
            if word.chars().count() < MIN_LETTERS || !word.chars().all(char::is_alphabetic) {
                continue;
            }
            for variant in std::iter::once(word.to_owned()).chain(deletions(word)) {
                let list = by_variant.entry(variant).or_default();
                if !list.iter().any(|w| w == word) {
                    list.push(word.to_owned());
                }
            }
        }
        for list in by_variant.values_mut() {
            list.sort();
        }
        SpellingIndex { by_variant, known }
    }

    /// True when `word` is itself a lexicon word, so needs no repair.
    pub fn is_known(&self, word: &str) -> bool {
        self.known.contains(word)
    }

    /// The lexicon word `token` is a misspelling of, if exactly one edit
    /// separates them; among several, the one sharing the first letter,
    /// then the first in alphabetical order.
    pub fn correct(&self, token: &str) -> Option<&str> {
        let letters = token.chars().count();
        if letters + 1 < MIN_LETTERS || letters > 40 {
            return None;
        }
        let mut best: Option<&str> = None;
        let mut consider = |variant: &str| {
            for word in self.by_variant.get(variant).into_iter().flatten() {
                if word != token && one_edit_apart(token, word) {
                    let better = match best {
                        None => true,
                        Some(b) => rank(token, word) < rank(token, b),
                    };
                    if better {
                        best = Some(word);
                    }
                }
            }
        };
        consider(token);
        for variant in deletions(token) {
            consider(&variant);
        }
        best
    }
}

fn rank<'w>(token: &str, word: &'w str) -> (bool, &'w str) {
    (token.chars().next() != word.chars().next(), word)
}

fn deletions(word: &str) -> impl Iterator<Item = String> + '_ {
    word.char_indices().map(move |(i, c)| {
        let mut s = String::with_capacity(word.len());
        s.push_str(&word[..i]);
        s.push_str(&word[i + c.len_utf8()..]);
        s
    })
}

/// True when one insertion, deletion, substitution or neighbour swap turns
/// `a` into `b`.
fn one_edit_apart(a: &str, b: &str) -> bool {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let prefix = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let suffix = a[prefix..]
        .iter()
        .rev()
        .zip(b[prefix..].iter().rev())
        .take_while(|(x, y)| x == y)
        .count();
    let rest_a = &a[prefix..a.len() - suffix];
    let rest_b = &b[prefix..b.len() - suffix];
    match (rest_a.len(), rest_b.len()) {
        (1, 1) | (1, 0) | (0, 1) => true,
        (2, 2) => rest_a[0] == rest_b[1] && rest_a[1] == rest_b[0],
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn index() -> SpellingIndex {
        SpellingIndex::new(["wednesday", "morning", "levodopa", "noon", "evening"])
    }

    #[test]
    fn one_edit_is_repaired() {
        let i = index();
        assert_eq!(i.correct("wednsday"), Some("wednesday"));
        assert_eq!(i.correct("mornign"), Some("morning"));
        assert_eq!(i.correct("levadopa"), Some("levodopa"));
        assert_eq!(i.correct("eveningg"), Some("evening"));
    }

    #[test]
    fn two_edits_and_short_words_are_not() {
        let i = index();
        assert_eq!(i.correct("wdnsday"), None);
        assert_eq!(i.correct("noom"), None);
        assert_eq!(i.correct("x"), None);
    }
}
