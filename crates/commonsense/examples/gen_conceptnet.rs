//! Writes a synthetic ConceptNet 5 assertion file for benchmarks:
//! `cargo run --release --example gen_conceptnet -- [EDGES] [OUT]`
//! (default 5,000,000 edges to stdout). Concept names are pronounceable words
//! and two-word phrases with a skewed popularity, relations and datasets in
//! proportions like the English part of ConceptNet 5.7, JSON as the dump writes it.

use std::io::{BufWriter, Write};

/// A small, fast, seeded generator, so every run writes the same file.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// An index below `n`, small ones much likelier (popular concepts).
    fn skewed(&mut self, n: usize) -> usize {
        let u = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        ((u * u * u) * n as f64) as usize % n
    }
}

const ONSETS: [&str; 20] = [
    "b", "c", "d", "f", "g", "h", "l", "m", "n", "p", "r", "s", "t", "v", "w", "br", "st", "tr",
    "ch", "sh",
];
const VOWELS: [&str; 8] = ["a", "e", "i", "o", "u", "ea", "oo", "ai"];
const CODAS: [&str; 10] = ["", "n", "r", "t", "s", "l", "ng", "ck", "m", "d"];

/// (relation, share in per mille, surface template or "" for none, dataset)
const RELATIONS: [(&str, u32, &str, &str); 12] = [
    (
        "RelatedTo",
        380,
        "[[{s}]] is related to [[{e}]]",
        "/d/conceptnet/4/en",
    ),
    ("Synonym", 110, "", "/d/wiktionary/en"),
    ("IsA", 90, "[[{s}]] is a type of [[{e}]]", "/d/wordnet/3.1"),
    ("FormOf", 80, "", "/d/wiktionary/en"),
    ("DerivedFrom", 70, "", "/d/wiktionary/en"),
    ("HasContext", 60, "", "/d/wiktionary/en"),
    (
        "AtLocation",
        50,
        "You are likely to find [[{s}]] in [[{e}]]",
        "/d/conceptnet/4/en",
    ),
    (
        "UsedFor",
        50,
        "[[{s}]] is used for [[{e}]]",
        "/d/conceptnet/4/en",
    ),
    ("PartOf", 40, "[[{s}]] is part of [[{e}]]", "/d/wordnet/3.1"),
    (
        "HasProperty",
        30,
        "[[{s}]] is [[{e}]]",
        "/d/conceptnet/4/en",
    ),
    ("CapableOf", 25, "[[{s}]] can [[{e}]]", "/d/conceptnet/4/en"),
    ("Antonym", 15, "", "/d/wiktionary/en"),
];

fn word(rng: &mut XorShift) -> String {
    let syllables = 1 + rng.below(3);
    let mut w = String::new();
    for _ in 0..syllables {
        w.push_str(ONSETS[rng.below(ONSETS.len())]);
        w.push_str(VOWELS[rng.below(VOWELS.len())]);
        w.push_str(CODAS[rng.below(CODAS.len())]);
    }
    w
}

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let edges: usize = args
        .next()
        .map(|a| a.replace('_', "").parse().unwrap_or(5_000_000))
        .unwrap_or(5_000_000);
    let out: Box<dyn Write> = match args.next() {
        Some(path) => Box::new(std::fs::File::create(path)?),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut out = BufWriter::with_capacity(1 << 20, out);
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    // About one concept per three edges, as in ConceptNet's English part.
    let vocabulary: Vec<String> = (0..(edges / 3).max(10))
        .map(|i| {
            let mut text = word(&mut rng);
            if i % 4 == 3 {
                text.push('_');
                text.push_str(&word(&mut rng));
            }
            // Keep names distinct without looking synthetic.
            if i >= 2000 {
                text.push_str(&format!("{}", i % 997));
            }
            text
        })
        .collect();
    let total: u32 = RELATIONS.iter().map(|r| r.1).sum();
    let pos = ["", "/n", "/n", "/v", "/a"];
    for i in 0..edges {
        let mut pick = (rng.next() % u64::from(total)) as u32;
        let &(relation, _, template, dataset) = RELATIONS
            .iter()
            .find(|r| {
                if pick < r.1 {
                    true
                } else {
                    pick -= r.1;
                    false
                }
            })
            .unwrap_or(&RELATIONS[0]);
        let s = &vocabulary[rng.skewed(vocabulary.len())];
        let e = &vocabulary[rng.skewed(vocabulary.len())];
        let (sp, ep) = (pos[rng.below(pos.len())], pos[rng.below(pos.len())]);
        let weight = [1.0, 1.0, 1.0, 2.0, 2.0, 0.5, 2.828, 3.464][rng.below(8)];
        let contributor = format!("/s/contributor/omcs/user{}", rng.below(5000));
        write!(
            out,
            "/a/[/r/{relation}/,/c/en/{s}{sp}/,/c/en/{e}{ep}/]\t/r/{relation}\t/c/en/{s}{sp}\t/c/en/{e}{ep}\t"
        )?;
        write!(
            out,
            "{{\"dataset\": \"{dataset}\", \"license\": \"cc:by-sa/4.0\", "
        )?;
        write!(
            out,
            "\"sources\": [{{\"activity\": \"/s/activity/omcs/omcs1_possibly_free_text\", \"contributor\": \"{contributor}\"}}]"
        )?;
        if !template.is_empty() && i % 3 != 0 {
            let (st, et) = (s.replace('_', " "), e.replace('_', " "));
            let text = template.replace("{s}", &st).replace("{e}", &et);
            write!(
                out,
                ", \"surfaceEnd\": \"{et}\", \"surfaceStart\": \"{st}\", \"surfaceText\": \"{text}\""
            )?;
        }
        writeln!(out, ", \"weight\": {weight:?}}}")?;
    }
    out.flush()
}
