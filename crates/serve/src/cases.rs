//! The weeks sessions are opened on: case files the service was started
//! with (`--case NAME=FILE`) and cases caregivers upload, kept as files in
//! the service's upload folder. A request only ever names a case; no path
//! from a request is read.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::RwLock;

use candor_kb::Context;

/// Why a case could not be used or stored.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// No case has that name.
    #[error("no case named {0:?}")]
    Unknown(String),
    /// The name is not a plain name.
    #[error("a case name is 1 to 64 letters, digits, '-' or '_', not {0:?}")]
    BadName(String),
    /// The case's knowledge does not read.
    #[error("{0}")]
    BadKnowledge(String),
    /// A name given at start or uploaded already.
    #[error("a case named {0:?} exists already")]
    Exists(String),
    /// The upload folder could not be written.
    #[error("could not store the case: {0}")]
    Io(#[from] std::io::Error),
}

/// The named cases.
pub struct Cases {
    named: RwLock<HashMap<String, PathBuf>>,
    upload_dir: PathBuf,
}

fn check_name(name: &str) -> Result<(), CaseError> {
    let plain = !name.is_empty()
        && name.len() <= 64
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if plain {
        Ok(())
    } else {
        Err(CaseError::BadName(name.to_owned()))
    }
}

impl Cases {
    /// The cases given at start, with uploads kept in `upload_dir`.
    pub fn new(given: Vec<(String, PathBuf)>, upload_dir: PathBuf) -> Result<Cases, CaseError> {
        let mut named = HashMap::new();
        for (name, path) in given {
            check_name(&name)?;
            named.insert(name, path);
        }
        Ok(Cases {
            named: RwLock::new(named),
            upload_dir,
        })
    }

    /// The file of the case `name`.
    pub fn file(&self, name: &str) -> Result<PathBuf, CaseError> {
        self.named
            .read()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .get(name)
            .cloned()
            .ok_or_else(|| CaseError::Unknown(name.to_owned()))
    }

    /// Every case's name, sorted.
    pub fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = self
            .named
            .read()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .keys()
            .cloned()
            .collect();
        names.sort();
        names
    }

    /// Checks `krf` with the knowledge reader (errors name the line and
    /// column) and stores it as case `name`.
    pub fn upload(&self, name: &str, krf: &str) -> Result<(), CaseError> {
        check_name(name)?;
        Context::new()
            .load_str(krf, &format!("{name}.krf"))
            .map_err(|e| CaseError::BadKnowledge(e.to_string()))?;
        let mut named = self
            .named
            .write()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if named.contains_key(name) {
            return Err(CaseError::Exists(name.to_owned()));
        }
        std::fs::create_dir_all(&self.upload_dir)?;
        let path = self.upload_dir.join(format!("{name}.krf"));
        std::fs::write(&path, krf)?;
        named.insert(name.to_owned(), path);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_could_be_paths_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let cases = Cases::new(Vec::new(), dir.path().to_path_buf()).unwrap();
        for name in ["../etc/passwd", "/tmp/x", "a.krf", "", "week 1"] {
            assert!(
                matches!(cases.upload(name, "(isa a b)"), Err(CaseError::BadName(_))),
                "{name}"
            );
        }
        assert!(matches!(cases.file("../x"), Err(CaseError::Unknown(_))));
    }

    #[test]
    fn an_upload_is_checked_by_the_reader_with_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let cases = Cases::new(Vec::new(), dir.path().to_path_buf()).unwrap();
        let error = cases
            .upload("week2", "(isa user Patient)\n(isa Levodopa")
            .unwrap_err();
        assert!(error.to_string().contains("week2.krf:2:"), "{error}");
        assert!(cases.file("week2").is_err());
        cases.upload("week2", "(isa user Patient)").unwrap();
        assert!(cases.file("week2").unwrap().starts_with(dir.path()));
    }
}
