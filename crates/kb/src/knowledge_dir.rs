//! A knowledge folder and its manifest: which files make up the folder and
//! the role each plays, read from the folder's `manifest.krf`, so that every
//! command and component loads the same files for the same job.
//!
//! ```text
//! (knowledgeFile "vocabulary.krf" task)
//! (knowledgeFile "lexicon.krf" lexicon)
//! ```
//!
//! A file may play several roles; the files of a role come in the order the
//! manifest lists them. The roles are the callers' names (candor-kb gives
//! them no meaning); `knowledge/pill-sorting/manifest.krf` documents the ones
//! Candor uses.

use std::path::{Path, PathBuf};

use crate::context::Context;
use crate::error::{KbError, Location};
use crate::reader::{read_terms, Spanned};
use crate::symbol::Symbol;
use crate::term::Term;

/// The manifest's file name inside a knowledge folder.
pub const MANIFEST_FILE: &str = "manifest.krf";

/// The manifest's one predicate: `(knowledgeFile "FILE" ROLE)`.
pub const MANIFEST_PREDICATE: &str = "knowledgeFile";

/// One line of a manifest: a file and a role it plays.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ManifestEntry {
    /// The file, relative to the folder.
    pub file: String,
    /// The role it plays.
    pub role: Symbol,
    /// Where the entry stands in the manifest.
    pub location: Location,
}

/// A knowledge folder whose manifest has been read and checked: every file
/// it names exists.
#[derive(Clone, Debug)]
pub struct KnowledgeDir {
    dir: PathBuf,
    entries: Vec<ManifestEntry>,
}

impl KnowledgeDir {
    /// Reads `dir/manifest.krf`. Fails when the manifest is missing or
    /// malformed, or names a file that is not in the folder.
    pub fn open(dir: impl AsRef<Path>) -> Result<KnowledgeDir, KbError> {
        let dir = dir.as_ref().to_path_buf();
        let manifest = dir.join(MANIFEST_FILE);
        let origin = manifest.display().to_string();
        let text = std::fs::read_to_string(&manifest).map_err(|source| KbError::NoManifest {
            dir: dir.display().to_string(),
            source,
        })?;
        let mut entries = Vec::new();
        for Spanned { term, location } in read_terms(&text, &origin)? {
            let entry = entry(&term, location)?;
            if !dir.join(&entry.file).is_file() {
                return Err(KbError::MissingKnowledgeFile {
                    path: dir.join(&entry.file).display().to_string(),
                    location: entry.location,
                });
            }
            entries.push(entry);
        }
        Ok(KnowledgeDir { dir, entries })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The manifest's path.
    pub fn manifest(&self) -> PathBuf {
        self.dir.join(MANIFEST_FILE)
    }

    /// Every entry, in the manifest's order.
    pub fn entries(&self) -> &[ManifestEntry] {
        &self.entries
    }

    /// The roles the manifest names, each once, in order of first mention.
    pub fn roles(&self) -> Vec<Symbol> {
        let mut roles: Vec<Symbol> = Vec::new();
        for entry in &self.entries {
            if !roles.contains(&entry.role) {
                roles.push(entry.role);
            }
        }
        roles
    }

    /// The paths of the files with `role`, in the manifest's order. A role no
    /// entry has is an error naming the roles there are.
    pub fn files(&self, role: &str) -> Result<Vec<PathBuf>, KbError> {
        let files: Vec<PathBuf> = self
            .entries
            .iter()
            .filter(|e| e.role.as_str() == role)
            .map(|e| self.dir.join(&e.file))
            .collect();
        if files.is_empty() {
            return Err(KbError::NoFileWithRole {
                manifest: self.manifest().display().to_string(),
                role: role.to_string(),
                roles: self
                    .roles()
                    .iter()
                    .map(|r| r.as_str().to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        Ok(files)
    }

    /// The one file with `role`; more than one is an error.
    pub fn file(&self, role: &str) -> Result<PathBuf, KbError> {
        let mut files = self.files(role)?;
        if files.len() > 1 {
            return Err(KbError::NotOneFileWithRole {
                manifest: self.manifest().display().to_string(),
                role: role.to_string(),
                count: files.len(),
            });
        }
        Ok(files.remove(0))
    }

    /// Loads the files of each role in `roles` into `kb`, each file once,
    /// in the manifest's order within a role.
    pub fn load_into(&self, kb: &mut Context, roles: &[&str]) -> Result<(), KbError> {
        let mut loaded: Vec<PathBuf> = Vec::new();
        for role in roles {
            for file in self.files(role)? {
                if !loaded.contains(&file) {
                    kb.load_file(&file)?;
                    loaded.push(file);
                }
            }
        }
        Ok(())
    }

    /// A new context holding the files of `roles` (see [`load_into`](Self::load_into)).
    pub fn context(&self, roles: &[&str]) -> Result<Context, KbError> {
        let mut kb = Context::new();
        self.load_into(&mut kb, roles)?;
        Ok(kb)
    }
}

/// Reads one manifest term.
fn entry(term: &Term, location: Location) -> Result<ManifestEntry, KbError> {
    let bad = |why: String| KbError::BadManifestEntry {
        entry: term.to_string(),
        why,
        location: location.clone(),
    };
    let items = term
        .items()
        .ok_or_else(|| bad(format!("expected ({MANIFEST_PREDICATE} \"FILE\" ROLE)")))?;
    match items {
        [Term::Sym(head), Term::Str(file), Term::Sym(role)]
            if head.as_str() == MANIFEST_PREDICATE =>
        {
            let relative = Path::new(file.as_ref());
            if relative.is_absolute()
                || relative
                    .components()
                    .any(|c| matches!(c, std::path::Component::ParentDir))
            {
                return Err(bad(format!(
                    "\"{file}\" must name a file inside the folder"
                )));
            }
            Ok(ManifestEntry {
                file: file.to_string(),
                role: *role,
                location,
            })
        }
        _ => Err(bad(format!(
            "expected ({MANIFEST_PREDICATE} \"FILE\" ROLE), with the file as a string and the role as a symbol"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(manifest: &str, files: &[&str]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "candor-kb-manifest-{}-{}",
            std::process::id(),
            manifest.len() * 31 + files.len()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(MANIFEST_FILE), manifest).unwrap();
        for file in files {
            std::fs::write(dir.join(file), "(isa a B)\n").unwrap();
        }
        dir
    }

    #[test]
    fn files_of_a_role_come_in_manifest_order() {
        let dir = folder(
            "(knowledgeFile \"b.krf\" task)\n(knowledgeFile \"a.krf\" task)\n(knowledgeFile \"a.krf\" words)\n",
            &["a.krf", "b.krf"],
        );
        let kd = KnowledgeDir::open(&dir).unwrap();
        assert_eq!(
            kd.files("task").unwrap(),
            [dir.join("b.krf"), dir.join("a.krf")]
        );
        assert_eq!(kd.file("words").unwrap(), dir.join("a.krf"));
        let err = kd.file("task").unwrap_err();
        assert!(
            matches!(err, KbError::NotOneFileWithRole { count: 2, .. }),
            "{err}"
        );
        let err = kd.files("speech").unwrap_err();
        assert!(
            err.to_string()
                .contains("no file with role speech; its roles are task, words"),
            "{err}"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_missing_file_is_named_with_its_manifest_line() {
        let dir = folder("\n(knowledgeFile \"gone.krf\" task)\n", &[]);
        let err = KnowledgeDir::open(&dir).unwrap_err();
        assert!(matches!(err, KbError::MissingKnowledgeFile { .. }), "{err}");
        assert!(err.to_string().contains("manifest.krf:2:1"), "{err}");
        assert!(err.to_string().contains("gone.krf"), "{err}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_malformed_entry_is_an_error_at_its_place() {
        let dir = folder("(knowledgeFile gone.krf task)\n", &[]);
        let err = KnowledgeDir::open(&dir).unwrap_err();
        assert!(matches!(err, KbError::BadManifestEntry { .. }), "{err}");
        assert!(err.to_string().contains("manifest.krf:1:1"), "{err}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_folder_without_a_manifest_says_so() {
        let dir =
            std::env::temp_dir().join(format!("candor-kb-no-manifest-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let err = KnowledgeDir::open(&dir).unwrap_err();
        assert!(matches!(err, KbError::NoManifest { .. }), "{err}");
        std::fs::remove_dir_all(dir).unwrap();
    }
}
