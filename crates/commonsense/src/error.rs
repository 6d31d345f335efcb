//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong importing, building or reading a commonsense index.
#[derive(Debug, thiserror::Error)]
pub enum CommonsenseError {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The file does not start with the index's magic bytes.
    #[error("{}: not a Candor commonsense index (wrong magic bytes)", path.display())]
    NotAnIndex {
        /// The file.
        path: PathBuf,
    },
    /// The index was written by another version of the format.
    #[error(
        "{}: index format version {found}, this build reads version {expected}; rebuild it with `candor commonsense import`",
        path.display()
    )]
    WrongVersion {
        /// The file.
        path: PathBuf,
        /// The version in the file's header.
        found: u32,
        /// The version this build reads.
        expected: u32,
    },
    /// The file is shorter than its header says.
    #[error("{}: index is truncated: {found} bytes, expected {expected}", path.display())]
    Truncated {
        /// The file.
        path: PathBuf,
        /// The length the header records.
        expected: u64,
        /// The length on disk.
        found: u64,
    },
    /// The file's content does not hold together.
    #[error("{}: index is corrupt: {what}", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What was found wrong.
        what: String,
    },
    /// A source file could not be used at all (the line-level problems are counted instead).
    #[error("{}:{line}: {message}", path.display())]
    Source {
        /// The file.
        path: PathBuf,
        /// The 1-based line, 0 when not tied to a line.
        line: u64,
        /// What was wrong.
        message: String,
    },
    /// The input exceeds what the index format can hold.
    #[error("index limit exceeded: {0}")]
    TooLarge(String),
}

impl CommonsenseError {
    /// An I/O error on `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> CommonsenseError {
        CommonsenseError::Io {
            path: path.into(),
            source,
        }
    }
}
