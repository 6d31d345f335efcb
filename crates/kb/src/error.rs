//! The knowledge base's errors. Each names what was wrong and where.

use std::fmt;

use crate::limits::Limit;

/// A place in a knowledge file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file's path, or a name such as `<query>` for text given inline.
    pub origin: String,
    /// The line, counting from 1.
    pub line: usize,
    /// The column in characters, counting from 1.
    pub column: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.origin, self.line, self.column)
    }
}

/// A syntax error in knowledge text, with the offending line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// Where the error is.
    pub location: Location,
    /// What is wrong.
    pub message: String,
    /// The text of the offending line.
    pub line_text: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}: {}", self.location, self.message)?;
        writeln!(f, "  | {}", self.line_text)?;
        let pad: String = self
            .line_text
            .chars()
            .take(self.location.column.saturating_sub(1))
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        write!(f, "  | {pad}^")
    }
}

impl std::error::Error for ParseError {}

/// Everything that can go wrong in the knowledge base.
#[derive(Debug, thiserror::Error)]
pub enum KbError {
    /// The text is not well-formed.
    #[error("{0}")]
    Parse(#[from] ParseError),
    /// A knowledge file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// A statement in a file is well-formed but wrong, such as a rule with a
    /// bad body.
    #[error("{location}: {error}")]
    At {
        /// Where the statement starts.
        location: Location,
        /// What is wrong with it.
        error: Box<KbError>,
    },
    /// A fact with a variable, or that is not a list with a predicate.
    #[error("not a fact: {fact}: {why}")]
    BadFact {
        /// The offending term.
        fact: String,
        /// Why it is not a fact.
        why: String,
    },
    /// A rule that cannot be used.
    #[error("bad rule {rule}: {why}")]
    BadRule {
        /// The rule's head or text.
        rule: String,
        /// What is wrong.
        why: String,
    },
    /// A goal that is not well-formed.
    #[error("bad goal {goal}: {why}")]
    BadGoal {
        /// The goal's text.
        goal: String,
        /// What is wrong.
        why: String,
    },
    /// A built-in called with the wrong number of arguments.
    #[error("{call}: `{builtin}` takes {expected} arguments, not {got}")]
    BuiltinArity {
        /// The call's text.
        call: String,
        /// The built-in's name.
        builtin: String,
        /// How many it takes.
        expected: usize,
        /// How many it was given.
        got: usize,
    },
    /// An operator-like name that is no built-in.
    #[error("{call}: `{name}` is not a built-in; the built-ins are {known}")]
    UnknownBuiltin {
        /// The call's text.
        call: String,
        /// The unknown name.
        name: String,
        /// The built-ins there are.
        known: String,
    },
    /// A built-in reached with too few arguments bound.
    #[error("{call}: {why}")]
    Unbound {
        /// The call, as bound when it was reached.
        call: String,
        /// Which arguments needed binding.
        why: String,
    },
    /// A built-in given arguments of the wrong kind.
    #[error("{call}: {why}")]
    BadArgument {
        /// The call, as bound when it was reached.
        call: String,
        /// What was wrong with the arguments.
        why: String,
    },
    /// Negation through recursion: the rules cannot be stratified.
    #[error("the rules cannot be stratified: {cycle} depends negatively on itself")]
    NotStratifiable {
        /// The cycle of predicates, such as `p/1 -> not q/1 -> p/1`.
        cycle: String,
    },
    /// A cycle of `genls` facts.
    #[error("cyclic genls: {cycle}")]
    CyclicGenls {
        /// The cycle, such as `A -> B -> A`.
        cycle: String,
    },
    /// A knowledge folder has no readable `manifest.krf`.
    #[error("cannot read the manifest of the knowledge folder {dir} (manifest.krf, listing each file with its role as (knowledgeFile \"FILE\" ROLE)): {source}")]
    NoManifest {
        /// The folder.
        dir: String,
        /// Why it could not be read.
        source: std::io::Error,
    },
    /// A manifest entry that is not `(knowledgeFile "FILE" ROLE)`.
    #[error("{location}: bad manifest entry {entry}: {why}")]
    BadManifestEntry {
        /// The entry's text.
        entry: String,
        /// What is wrong.
        why: String,
        /// Where it stands.
        location: Location,
    },
    /// A manifest entry names a file the folder does not have.
    #[error("{location}: the manifest lists {path}, which is not there")]
    MissingKnowledgeFile {
        /// The missing file.
        path: String,
        /// The entry naming it.
        location: Location,
    },
    /// No manifest entry has the role asked for.
    #[error("{manifest} lists no file with role {role}; its roles are {roles}")]
    NoFileWithRole {
        /// The manifest.
        manifest: String,
        /// The role asked for.
        role: String,
        /// The roles it has, comma-separated.
        roles: String,
    },
    /// One file was asked for a role that several files play.
    #[error("{manifest} lists {count} files with role {role}, where one was expected")]
    NotOneFileWithRole {
        /// The manifest.
        manifest: String,
        /// The role asked for.
        role: String,
        /// How many files play it.
        count: usize,
    },
    /// Reasoning stopped at one of its [`Limits`](crate::Limits) (or the
    /// answer limit of a query) before it was done.
    #[error("{task} stopped: {limit}{}", stop_detail(.growing, .goal))]
    LimitReached {
        /// Which limit, with its value.
        limit: Limit,
        /// What was stopped: `derive`, or `query GOAL`.
        task: String,
        /// The rule that was growing fastest, as `pred at file:line:col`.
        growing: Option<String>,
        /// The goal being proved when it stopped.
        goal: Option<String>,
    },
}

fn stop_detail(growing: &Option<String>, goal: &Option<String>) -> String {
    let mut out = String::new();
    if let Some(rule) = growing {
        out.push_str("; the rule growing fastest is ");
        out.push_str(rule);
    }
    if let Some(goal) = goal {
        out.push_str("; it was proving ");
        out.push_str(goal);
    }
    out
}

impl KbError {
    /// The error, placed at a location in a file.
    pub fn at(self, location: Location) -> KbError {
        KbError::At {
            location,
            error: Box::new(self),
        }
    }
}
