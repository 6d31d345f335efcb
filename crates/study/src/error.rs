//! The study's errors: each names what was wrong and where.

use std::path::PathBuf;

/// Everything that can stop a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A knowledge file could not be read or parsed (names file:line:col).
    #[error("{0}")]
    Knowledge(#[from] candor_kb::KbError),
    /// A knowledge file reads, but a fact in it is not what the study needs.
    #[error("{location}: {message}")]
    BadFact {
        /// Where the fact is, as file:line:col.
        location: String,
        /// What is wrong with it.
        message: String,
    },
    /// Something the study needs is missing from a knowledge file.
    #[error("{file}: {message}")]
    Missing {
        /// The file.
        file: String,
        /// What is missing.
        message: String,
    },
    /// A file or folder could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The agent could not open a session or answer.
    #[error("person {person}, week {week}: the agent failed: {source}")]
    Agent {
        /// The person's index.
        person: usize,
        /// The week, from 1.
        week: usize,
        /// The agent's error.
        source: Box<candor_agent::AgentError>,
    },
    /// A plot could not be drawn.
    #[error("plot {name}: {message}")]
    Plot {
        /// The plot's file name.
        name: String,
        /// Why.
        message: String,
    },
    /// The study was asked for something it cannot do.
    #[error("{0}")]
    Usage(String),
    /// A saved study could not be read back.
    #[error("{path}: {message}")]
    BadRun {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// An I/O error on `path`.
pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> StudyError {
    let path = path.into();
    move |source| StudyError::Io { path, source }
}
