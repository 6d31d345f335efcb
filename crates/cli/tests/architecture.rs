//! Architecture tests, in the manner of rust-analyzer's tidy tests: they
//! read the repository's own sources and manifests and fail when a rule of
//! ARCHITECTURE.md is broken.
//!
//! - tests never write under `$HOME` (the CLI helpers give each run an empty
//!   home and fail if it is written; nothing else starts the binary or asks
//!   for the default database);
//! - every `[dependencies]` entry of a crate is used in its `src/`;
//! - every predicate the Rust code names as a symbol exists in `knowledge/`;
//! - no crate below the agent names a pill-domain predicate beyond its
//!   recorded debt, which may only shrink;
//! - every `.krf` file under `scenarios/` is a case, and README plays every
//!   shipped scenario as its own person.
//!
//! "Non-test code" is a `src/` file up to its first `#[cfg(test)]`, where
//! this workspace keeps its unit tests.

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use common::{candor, candor_in_home, files_under, repo};

/// Every file under `dir` whose name ends with `suffix`, sorted.
fn files_ending(dir: &Path, suffix: &str) -> Vec<PathBuf> {
    files_under(dir)
        .into_iter()
        .filter(|p| p.is_file() && p.to_string_lossy().ends_with(suffix))
        .collect()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The workspace's crates: (folder name, folder).
fn crates() -> Vec<(String, PathBuf)> {
    let mut out: Vec<(String, PathBuf)> = std::fs::read_dir(repo().join("crates"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("Cargo.toml").is_file())
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), p))
        .collect();
    out.sort();
    out
}

/// A source file's non-test code: up to its first `#[cfg(test)]`.
fn non_test_code(text: &str) -> &str {
    text.find("#[cfg(test)]").map_or(text, |at| &text[..at])
}

/// The contents of the string literals of Rust code (plain `"..."` and raw
/// `r"..."`/`r#"..."#` literals), with comments skipped.
fn string_literals(code: &str) -> Vec<String> {
    let bytes = code.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                i += 2;
                while i + 1 < bytes.len() && !(bytes[i] == b'*' && bytes[i + 1] == b'/') {
                    i += 1;
                }
                i += 2;
            }
            // A character literal such as '"' is not the start of a string;
            // a lifetime ('a) has no closing quote and is stepped over.
            b'\'' => {
                if bytes.get(i + 1) == Some(&b'\\') {
                    i += 2;
                    while i < bytes.len() && bytes[i] != b'\'' {
                        i += 1;
                    }
                } else if bytes.get(i + 2) == Some(&b'\'') {
                    i += 2;
                }
                i += 1;
            }
            b'r' if matches!(bytes.get(i + 1), Some(b'"' | b'#'))
                && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_')) =>
            {
                let mut hashes = 0;
                let mut j = i + 1;
                while bytes.get(j) == Some(&b'#') {
                    hashes += 1;
                    j += 1;
                }
                if bytes.get(j) != Some(&b'"') {
                    i += 1;
                    continue;
                }
                let close = format!("\"{}", "#".repeat(hashes));
                let start = j + 1;
                let end = code[start..]
                    .find(&close)
                    .map_or(code.len(), |at| start + at);
                out.push(code[start..end].to_owned());
                i = end + close.len();
            }
            b'"' => {
                let mut text = String::new();
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    if bytes[i] == b'\\' {
                        i += 1;
                    }
                    if let Some(c) = code[i..].chars().next() {
                        text.push(c);
                        i += c.len_utf8();
                    }
                }
                out.push(text);
                i += 1;
            }
            _ => i += 1,
        }
    }
    out
}

/// The words of a text that could be symbols: letters, digits, `-`, `_`,
/// starting with a letter.
fn words(text: &str) -> impl Iterator<Item = &str> {
    text.split(|c: char| !(c.is_alphanumeric() || c == '-' || c == '_'))
        .filter(|w| w.chars().next().is_some_and(char::is_alphabetic))
}

/// An s-expression of a knowledge file: a symbol, a string or a list.
#[derive(Debug)]
enum Sexp {
    Symbol(String),
    Text,
    List(Vec<Sexp>),
}

/// Reads the s-expressions of a knowledge file (`;` comments, `"strings"`,
/// `|quoted symbols|`). Unbalanced text reads as far as it goes: the kb's
/// reader, not this test, reports malformed files.
fn read_sexps(text: &str) -> Vec<Sexp> {
    let chars: Vec<char> = text.chars().collect();
    let mut stack: Vec<Vec<Sexp>> = vec![Vec::new()];
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        match c {
            ';' => {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
            }
            '(' => stack.push(Vec::new()),
            ')' if stack.len() > 1 => {
                let list = stack.pop().unwrap_or_default();
                stack.last_mut().unwrap().push(Sexp::List(list));
            }
            '"' => {
                i += 1;
                while i < chars.len() && chars[i] != '"' {
                    if chars[i] == '\\' {
                        i += 1;
                    }
                    i += 1;
                }
                stack.last_mut().unwrap().push(Sexp::Text);
            }
            '|' => {
                let start = i + 1;
                i = start;
                while i < chars.len() && chars[i] != '|' {
                    i += 1;
                }
                let name: String = chars[start..i.min(chars.len())].iter().collect();
                stack.last_mut().unwrap().push(Sexp::Symbol(name));
            }
            c if c.is_whitespace() || c == ')' => {}
            _ => {
                let start = i;
                while i < chars.len() && !chars[i].is_whitespace() && !"()\";".contains(chars[i]) {
                    i += 1;
                }
                let name: String = chars[start..i].iter().collect();
                stack.last_mut().unwrap().push(Sexp::Symbol(name));
                continue;
            }
        }
        i += 1;
    }
    while stack.len() > 1 {
        let list = stack.pop().unwrap_or_default();
        stack.last_mut().unwrap().push(Sexp::List(list));
    }
    stack.pop().unwrap_or_default()
}

/// Every symbol of an s-expression.
fn symbols_of(sexp: &Sexp, out: &mut BTreeSet<String>) {
    match sexp {
        Sexp::Symbol(name) => {
            out.insert(name.clone());
        }
        Sexp::List(items) => items.iter().for_each(|i| symbols_of(i, out)),
        Sexp::Text => {}
    }
}

fn head(sexp: &Sexp) -> Option<&str> {
    match sexp {
        Sexp::List(items) => match items.first() {
            Some(Sexp::Symbol(name)) => Some(name),
            _ => None,
        },
        _ => None,
    }
}

/// The predicates of a goal in a rule: its head, or those of the goals
/// inside a connective (`and`, `or`, `not`, `count`).
fn goal_predicates(goal: &Sexp, out: &mut BTreeSet<String>) {
    let Some(name) = head(goal) else { return };
    out.insert(name.to_owned());
    if let ("and" | "or" | "not" | "count", Sexp::List(items)) = (name, goal) {
        items[1..].iter().for_each(|g| goal_predicates(g, out));
    }
}

/// The tokens of a knowledge file, and its predicates: the heads of its
/// facts and of the goals of its rules (`(<- HEAD BODY...)`).
fn knowledge_tokens(text: &str) -> (BTreeSet<String>, BTreeSet<String>) {
    let (mut tokens, mut predicates) = (BTreeSet::new(), BTreeSet::new());
    for form in read_sexps(text) {
        symbols_of(&form, &mut tokens);
        match (head(&form), &form) {
            (Some("<-"), Sexp::List(items)) => {
                items[1..]
                    .iter()
                    .for_each(|g| goal_predicates(g, &mut predicates));
            }
            (Some(name), _) => {
                predicates.insert(name.to_owned());
            }
            _ => {}
        }
    }
    (tokens, predicates)
}

/// Every file of `knowledge/` (any extension: `.krf`, `.shop`, ...) but the
/// bundled commonsense data.
fn knowledge_files(under: &str) -> Vec<PathBuf> {
    files_under(&repo().join("knowledge").join(under))
        .into_iter()
        .filter(|p| p.is_file())
        .filter(|p| !p.to_string_lossy().contains("knowledge/commonsense"))
        .filter(|p| {
            p.extension()
                .is_some_and(|e| e == "krf" || e == "shop" || e == "hddl")
        })
        .collect()
}

// ---------------------------------------------------------------------------
// (a) Tests never write under $HOME.

#[test]
fn the_cli_helpers_catch_a_run_that_writes_under_home() {
    // Without --db, `candor run` writes the default database under HOME:
    // the helper every CLI test uses would see it there and fail the test.
    let home = tempfile::tempdir().unwrap();
    let (ok, _, err) = candor_in_home(
        &["run", "scenarios/paper/state8.krf"],
        b"{\"t\": 1, \"event\": \"tick\"}\n",
        home.path(),
    );
    assert!(ok, "{err}");
    let written = files_under(home.path());
    assert!(
        written.iter().any(|p| p.ends_with("candor/users.db")),
        "{written:?}"
    );
    // With --db in a temporary folder, home stays empty.
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db");
    let (ok, _, err) = candor(
        &[
            "run",
            "scenarios/paper/state8.krf",
            "--db",
            db.to_str().unwrap(),
        ],
        "{\"t\": 1, \"event\": \"tick\"}\n",
    );
    assert!(ok, "{err}");
}

#[test]
fn no_test_starts_candor_or_opens_the_default_database_behind_the_helpers() {
    // The helper starts the binary; this file names what it looks for.
    let exempt: Vec<PathBuf> = [
        "crates/cli/tests/common/mod.rs",
        "crates/cli/tests/architecture.rs",
    ]
    .iter()
    .filter_map(|p| repo().join(p).canonicalize().ok())
    .collect();
    let mut offenders = Vec::new();
    for (_, dir) in crates() {
        let mut sources = files_ending(&dir.join("tests"), ".rs");
        sources.extend(files_ending(&dir.join("benches"), ".rs"));
        for source in sources {
            if source.canonicalize().is_ok_and(|s| exempt.contains(&s)) {
                continue;
            }
            let text = read(&source);
            for needle in ["CARGO_BIN_EXE", "default_path(", "set_var(\"HOME\""] {
                if text.contains(needle) {
                    offenders.push(format!("{}: {needle}", source.display()));
                }
            }
        }
        // Unit tests: the part of each src file from its #[cfg(test)].
        for source in files_ending(&dir.join("src"), ".rs") {
            let text = read(&source);
            let tests = &text[non_test_code(&text).len()..];
            for needle in ["default_path(", "CARGO_BIN_EXE"] {
                if tests.contains(needle) {
                    offenders.push(format!("{}: {needle} in a unit test", source.display()));
                }
            }
        }
    }
    assert!(
        offenders.is_empty(),
        "start candor through crates/cli/tests/common (which keeps HOME empty) and pass --db:\n{}",
        offenders.join("\n")
    );
}

// ---------------------------------------------------------------------------
// (b) No unused dependencies.

/// The names of a manifest's `[dependencies]` (and target-specific
/// dependencies), as Rust code spells them, each with whether it is
/// optional (a feature's, such as a bench's peer).
fn dependencies(manifest: &str) -> Vec<(String, bool)> {
    let mut out = Vec::new();
    let mut in_dependencies = false;
    for line in manifest.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            in_dependencies = line == "[dependencies]"
                || (line.starts_with("[target.") && line.ends_with(".dependencies]"));
            if let Some(name) = line
                .strip_prefix("[dependencies.")
                .and_then(|r| r.strip_suffix(']'))
            {
                out.push((name.replace('-', "_"), false));
            }
            continue;
        }
        if !in_dependencies || line.is_empty() || line.starts_with('#') {
            continue;
        }
        let key = line
            .split(['=', '.'])
            .next()
            .unwrap_or("")
            .trim()
            .trim_matches('"');
        if !key.is_empty() {
            let optional = line.replace(' ', "").contains("optional=true");
            out.push((key.replace('-', "_"), optional));
        }
    }
    out
}

/// Whether Rust code uses the crate `name`.
fn uses_crate(code: &str, name: &str) -> bool {
    [
        format!("{name}::"),
        format!("use {name}"),
        format!("extern crate {name}"),
    ]
    .iter()
    .any(|pattern| {
        code.match_indices(pattern.as_str()).any(|(at, _)| {
            // `candor_kb::` must not count as `kb::`.
            at == 0 || {
                let before = code.as_bytes()[at - 1];
                !(before.is_ascii_alphanumeric() || before == b'_')
            }
        })
    })
}

fn rust_code_under(dirs: &[PathBuf]) -> String {
    dirs.iter()
        .flat_map(|d| files_ending(d, ".rs"))
        .map(|f| read(&f))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Each crate's `[dependencies]` that its `src/` (and `build.rs`) never
/// names; an optional one may be named by the examples or benches its
/// feature is for.
fn unused_dependencies() -> BTreeMap<String, Vec<String>> {
    let mut unused = BTreeMap::new();
    for (name, dir) in crates() {
        let mut code = rust_code_under(&[dir.join("src")]);
        code.push_str(&std::fs::read_to_string(dir.join("build.rs")).unwrap_or_default());
        let with_extras =
            code.clone() + &rust_code_under(&[dir.join("examples"), dir.join("benches")]);
        let missing: Vec<String> = dependencies(&read(&dir.join("Cargo.toml")))
            .into_iter()
            .filter(|(dep, optional)| {
                !uses_crate(if *optional { &with_extras } else { &code }, dep)
            })
            .map(|(dep, _)| dep)
            .collect();
        if !missing.is_empty() {
            unused.insert(name, missing);
        }
    }
    unused
}

#[test]
fn the_dependency_reader_sees_every_form_of_entry() {
    let manifest = "[package]\nname = \"x\"\n[dependencies]\ncandor-kb.workspace = true\nserde = { version = \"1\" }\n\"quoted\" = \"1\"\nrusqlite = { version = \"0.32\", optional = true }\n# note = \"1\"\n[dev-dependencies]\nproptest = \"1\"\n[target.'cfg(unix)'.dependencies]\nnix = \"1\"\n[dependencies.libc]\nversion = \"0.2\"\n";
    let deps = dependencies(manifest);
    let names: Vec<(&str, bool)> = deps.iter().map(|(n, o)| (n.as_str(), *o)).collect();
    assert_eq!(
        names,
        [
            ("candor_kb", false),
            ("serde", false),
            ("quoted", false),
            ("rusqlite", true),
            ("nix", false),
            ("libc", false)
        ]
    );
    assert!(uses_crate("use serde::Serialize;", "serde"));
    assert!(uses_crate(
        "#[global_allocator] static A: mimalloc::MiMalloc",
        "mimalloc"
    ));
    assert!(!uses_crate("use candor_kb::Term;", "kb"));
    assert!(!uses_crate("#[serde(default)]", "serde"));
}

#[test]
fn every_dependency_is_used() {
    let unused = unused_dependencies();
    assert!(
        unused.is_empty(),
        "dependencies their crate's src/ never names (remove them, or move them to [dev-dependencies]):\n{}",
        unused
            .iter()
            .map(|(krate, deps)| format!("crates/{krate}: {}", deps.join(", ")))
            .collect::<Vec<_>>()
            .join("\n")
    );
}

// ---------------------------------------------------------------------------
// (c) Every predicate the Rust code names exists in the knowledge.

/// The names non-test Rust code makes symbols of: `Symbol::new("..")`,
/// `Term::sym("..")` and the agent's `pred("..", n)`; each with where.
fn symbols_named_in_rust() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (_, dir) in crates() {
        for source in files_ending(&dir.join("src"), ".rs") {
            let text = read(&source);
            let code = non_test_code(&text);
            for opener in [
                "Symbol::new(\"",
                "Term::sym(\"",
                "Term::app(\"",
                " pred(\"",
                "(pred(\"",
            ] {
                for (at, _) in code.match_indices(opener) {
                    let rest = &code[at + opener.len()..];
                    let name = &rest[..rest.find('"').unwrap_or(0)];
                    let line = code[..at].lines().count().max(1);
                    let place = format!(
                        "{}:{line}",
                        source.strip_prefix(repo()).unwrap_or(&source).display()
                    );
                    out.push((name.to_owned(), place));
                }
            }
        }
    }
    out
}

/// Symbols the Rust code names that are not knowledge, each with why. The
/// test fails when one is no longer named, so the list stays true.
const NOT_KNOWLEDGE: &[(&str, &str)] = &[
    // Source labels: provenance the reasoner attaches to facts, not
    // predicates (issue 18 moves them to constants in candor-kb).
    ("Given", "source label"),
    ("Plan step", "source label of a planned step"),
    // The planner's own languages (SHOP3, HDDL) and its printed forms.
    (".", "dotted-pair syntax of SHOP3 lists"),
    ("?", "the name of an unnamed task"),
    (":unordered", "SHOP3 task-network keyword"),
    (":end", "SHOP3 task-network keyword"),
    (":protection", "SHOP3 protection keyword"),
    ("axiom", "SHOP3 axiom keyword"),
    ("forall", "SHOP3 quantifier"),
    ("(eval ...)", "SHOP3 call form, printed"),
    ("object", "HDDL's root type"),
    ("t", "Lisp truth, as SHOP3 call terms return it"),
    (
        "preference",
        "the plan term's preference slot, as the paper prints it",
    ),
    // candor-prefs' own record vocabulary: its file store and episodes.
    ("forgottenCase", "candor-prefs file store record"),
    ("storedPool", "candor-prefs file store record"),
    // Known debt: domain names only case files use; knowledge/ should
    // declare them (a collection and a case-naming predicate).
    (
        "Patient",
        "debt: the person's collection, only in case files",
    ),
];

#[test]
fn every_symbol_the_rust_code_names_exists_in_the_knowledge() {
    let mut known = BTreeSet::new();
    for file in knowledge_files("") {
        known.extend(knowledge_tokens(&read(&file)).0);
    }
    let named = symbols_named_in_rust();
    assert!(named.len() > 20, "the scan found only {named:?}");
    let missing: Vec<String> = named
        .iter()
        .filter(|(name, _)| !known.contains(name))
        .filter(|(name, _)| !NOT_KNOWLEDGE.iter().any(|(n, _)| n == name))
        .map(|(name, place)| format!("{place}: {name}"))
        .collect();
    let stale: Vec<&str> = NOT_KNOWLEDGE
        .iter()
        .map(|(n, _)| *n)
        .filter(|n| known.contains(*n) || !named.iter().any(|(name, _)| name == n))
        .collect();
    assert!(
        missing.is_empty(),
        "symbols the Rust code names that no knowledge file has (a typo, or knowledge that moved):\n{}",
        missing.join("\n")
    );
    assert!(
        stale.is_empty(),
        "NOT_KNOWLEDGE lists names the code no longer names or knowledge now has: {stale:?}"
    );
}

// ---------------------------------------------------------------------------
// (d) No crate below the agent names a pill-domain predicate.

/// Predicates of pill-sorting knowledge that are candor-kb's own (rule
/// syntax, contexts, built-ins, taxonomy): any knowledge uses them.
const GENERAL_PREDICATES: &[&str] = &[
    "<-",
    "and",
    "or",
    "not",
    "=",
    "different",
    "<",
    "<=",
    ">",
    ">=",
    "difference",
    "sum",
    "product",
    "quotient",
    "member",
    "count",
    "clockHour",
    "isa",
    "genls",
    "source",
    "in-microtheory",
];

/// The crates below the agent, which must not know the pill domain.
const BELOW_THE_AGENT: &[&str] = &[
    "kb",
    "htn",
    "commonsense",
    "analogy",
    "dialogue",
    "prefs",
    "assist",
    "explain",
];

/// Known debt: the pill-domain predicates each crate below the agent still
/// names in its non-test code (in string literals). Each is a name to move
/// into knowledge/ (a fact the code reads) or up into the agent; the test
/// fails when a crate names a new one, and when a listed one is gone, so
/// this list only shrinks. Recorded when the test was written.
const DOMAIN_NAMES_STILL_NAMED: &[(&str, &[&str])] = &[
    // 1 in crates/analogy
    ("analogy", &["sageAssimilationThreshold"]),
    // 16 in crates/assist
    (
        "assist",
        &[
            "assistanceLevel",
            "errors",
            "errorsAfterHint",
            "escalateAfterSeconds",
            "fadeAfterStepsRightAlone",
            "focusActionType",
            "gazeAt",
            "gridPredicate",
            "helpRequests",
            "hesitationSeconds",
            "needCue",
            "needLevel",
            "progressRate",
            "provides",
            "secondsSinceProgress",
            "taskProgress",
        ],
    ),
    // 2 in crates/commonsense
    ("commonsense", &["IsA", "word"]),
    // 39 in crates/dialogue
    (
        "dialogue",
        &[
            "activityNoun",
            "argumentRoles",
            "atTime",
            "bareHourPmUpTo",
            "clarifyOr",
            "clarifyTemplate",
            "colourOf",
            "conclusionTemplate",
            "confirmDistancePhrase",
            "confirmTemplate",
            "contraction",
            "dayIndex",
            "dialogueTerm",
            "distancePhrase",
            "explanationSlotPhrase",
            "explanationTemplate",
            "hintPoints",
            "hintTemplate",
            "inSlot",
            "onDay",
            "orderPhrase",
            "pillAt",
            "preferenceTemplate",
            "prefers",
            "refusalCue",
            "shapeOf",
            "slotIndex",
            "slotMeridiem",
            "slotPhrase",
            "slotStartsAt",
            "slotUsualTime",
            "spoken",
            "understandRule",
            "unknownNameAfter",
            "unknownNameBefore",
            "unknownNameTemplate",
            "unknownNameTerm",
            "wishCue",
            "word",
        ],
    ),
    // 23 in crates/explain
    (
        "explain",
        &[
            "IsA",
            "conceptHops",
            "conceptLimit",
            "conceptLink",
            "conclusionFor",
            "cueNameAt",
            "cuePhrase",
            "inSlot",
            "insteadOf",
            "isRight",
            "lookupMinWeight",
            "lookupPerConcept",
            "lookupRelation",
            "onDate",
            "onDay",
            "pillAt",
            "prefers",
            "rightPlacement",
            "sentence",
            "sourceReliability",
            "traceContextLines",
            "unsaidPredicate",
            "weightedSource",
        ],
    ),
    // 2 in crates/htn
    ("htn", &["defdomain", "planningPredicate"]),
    // 2 in crates/kb
    ("kb", &["knowledgeFile", "word"]),
    // 21 in crates/prefs
    (
        "prefs",
        &[
            "activityAt",
            "activityWord",
            "analogyConfidenceThreshold",
            "argumentPhrase",
            "dayIndex",
            "episodePhrase",
            "exclusivePreference",
            "medicationBeforeActivityBy",
            "pillAt",
            "populationPoolWeight",
            "preferencePhrase",
            "prefers",
            "questionTemplate",
            "replanWhenWithdrawn",
            "sageAssimilationThreshold",
            "slotIndex",
            "sortOrderEvidence",
            "sortOrderShownBy",
            "sourceTemplate",
            "spoken",
            // Added by the study's fix that analogy gives a distance only to
            // a medication taken before activity (e7c4fc9): to move into
            // preferences.krf as a fact the reasoner reads.
            "takenBeforeActivity",
            "weeksAgoPhrase",
        ],
    ),
];

fn domain_predicates() -> BTreeSet<String> {
    let mut heads = BTreeSet::new();
    for file in knowledge_files("pill-sorting") {
        heads.extend(knowledge_tokens(&read(&file)).1);
    }
    heads
        .into_iter()
        .filter(|h| !GENERAL_PREDICATES.contains(&h.as_str()))
        .filter(|h| h.chars().next().is_some_and(char::is_alphabetic))
        .collect()
}

fn domain_names_by_crate() -> BTreeMap<String, BTreeSet<String>> {
    let predicates = domain_predicates();
    let mut out = BTreeMap::new();
    for krate in BELOW_THE_AGENT {
        let dir = repo().join("crates").join(krate);
        let mut named = BTreeSet::new();
        for source in files_ending(&dir.join("src"), ".rs") {
            let text = read(&source);
            for literal in string_literals(non_test_code(&text)) {
                named.extend(
                    words(&literal)
                        .filter(|w| predicates.contains(*w))
                        .map(str::to_owned),
                );
            }
        }
        out.insert(krate.to_string(), named);
    }
    out
}

#[test]
fn the_literal_reader_finds_strings_and_skips_comments() {
    let code = "// \"commented\"\nlet a = \"pillAt\"; let c = '\"'; let r = r#\"(onDay ?x \"y\")\"#; /* \"no\" */ fn f<'a>(x: &'a str) -> &'a str { \"a\\\"b\" }";
    assert_eq!(
        string_literals(code),
        ["pillAt", "(onDay ?x \"y\")", "a\"b"]
    );
    let (tokens, heads) = knowledge_tokens(
        "(<- (inSlot ?m ?d ?s) (pillAt ?m ?d ?s)) ; (hidden x)\n(isa |Odd One| Thing)",
    );
    assert!(heads.contains("inSlot") && heads.contains("pillAt") && heads.contains("isa"));
    assert!(!heads.contains("hidden") && !heads.contains("?m"));
    assert!(tokens.contains("Odd One") && tokens.contains("Thing"));
}

#[test]
fn no_crate_below_the_agent_names_a_new_pill_domain_predicate() {
    let predicates = domain_predicates();
    assert!(
        predicates.contains("pillAt") && predicates.contains("takenAt"),
        "{predicates:?}"
    );
    let found = domain_names_by_crate();
    let mut problems = Vec::new();
    for (krate, names) in &found {
        let allowed: BTreeSet<String> = DOMAIN_NAMES_STILL_NAMED
            .iter()
            .find(|(k, _)| k == krate)
            .map(|(_, names)| names.iter().map(|n| n.to_string()).collect())
            .unwrap_or_default();
        let new: Vec<&String> = names.difference(&allowed).collect();
        let gone: Vec<&String> = allowed.difference(names).collect();
        if !new.is_empty() {
            problems.push(format!(
                "crates/{krate} names pill-domain predicates it did not: {new:?}; read them from knowledge/ instead"
            ));
        }
        if !gone.is_empty() {
            problems.push(format!(
                "crates/{krate} no longer names {gone:?}: remove them from DOMAIN_NAMES_STILL_NAMED"
            ));
        }
    }
    let now: Vec<String> = found
        .iter()
        .map(|(k, names)| format!("    (\"{k}\", &{names:?}),"))
        .collect();
    assert!(
        problems.is_empty(),
        "{}\n\nthe names found now:\n{}",
        problems.join("\n"),
        now.join("\n")
    );
}

// ---------------------------------------------------------------------------
// Scenarios: cases are .krf, other formats are not; each is its own person.

#[test]
fn every_krf_file_in_scenarios_is_a_case() {
    let mut not_cases = Vec::new();
    for file in files_ending(&repo().join("scenarios"), ".krf") {
        let mut kb = candor_kb::Context::new();
        let loaded = kb.load_file(&file);
        let named = candor_kb::read_term("(caseName ?case)", "query")
            .ok()
            .and_then(|goal| kb.query(&goal).ok())
            .is_some_and(|answers| !answers.is_empty());
        if loaded.is_err() || !named {
            not_cases.push(file.display().to_string());
        }
    }
    assert!(
        not_cases.is_empty(),
        "files under scenarios/ named .krf that are not case files with a (caseName ...) fact: {not_cases:?}"
    );
}

/// The crates a document's table lists, in order: the `crates/NAME` of
/// each row whose first cell names a crate.
fn crate_table(doc: &str) -> Vec<String> {
    doc.lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|rest| {
            let cell = rest.split('|').next()?;
            let first = cell.split('`').next()?;
            if !(first.starts_with("crates/") || first.starts_with("candor")) {
                return None;
            }
            let folder = cell
                .split('`')
                .find_map(|part| part.strip_prefix("crates/"))?;
            Some(folder.to_owned())
        })
        .collect()
}

#[test]
fn the_crate_graph_in_both_documents_matches_the_manifests() {
    let architecture = crate_table(&read(&repo().join("ARCHITECTURE.md")));
    let readme = crate_table(&read(&repo().join("README.md")));
    let folders: Vec<String> = crates().into_iter().map(|(name, _)| name).collect();
    let mut listed = architecture.clone();
    listed.sort();
    assert_eq!(listed, folders, "ARCHITECTURE.md's crate table");
    assert_eq!(
        readme, architecture,
        "README's crate table, in ARCHITECTURE.md's order"
    );
    // "A crate may depend only on crates listed before it."
    let package = |folder: &str| {
        let manifest = read(&repo().join("crates").join(folder).join("Cargo.toml"));
        let name = manifest
            .lines()
            .find_map(|l| l.strip_prefix("name = "))
            .unwrap()
            .trim_matches('"')
            .replace('-', "_");
        (name, manifest)
    };
    let names: Vec<String> = architecture.iter().map(|f| package(f).0).collect();
    let mut problems = Vec::new();
    for (at, folder) in architecture.iter().enumerate() {
        for (dependency, _) in dependencies(&package(folder).1) {
            if let Some(there) = names.iter().position(|n| *n == dependency) {
                if there >= at {
                    problems.push(format!(
                        "{folder} depends on {}, listed after it",
                        names[there]
                    ));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{problems:?}");
}
