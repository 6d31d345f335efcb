//! Finding and loading knowledge: files or folders of `.krf` files.

use std::path::{Path, PathBuf};

use candor_kb::{Context, KbError};

/// The folder of bundled knowledge: `--knowledge`, else `CANDOR_KNOWLEDGE`,
/// else the repository's `knowledge/` folder.
pub fn bundled_dir(explicit: Option<&Path>) -> PathBuf {
    if let Some(dir) = explicit {
        return dir.to_path_buf();
    }
    if let Some(dir) = std::env::var_os("CANDOR_KNOWLEDGE") {
        return PathBuf::from(dir);
    }
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge");
    dir.canonicalize().unwrap_or(dir)
}

/// The `.krf` files a path names: the file itself, or a folder's `.krf`
/// files in name order.
pub fn krf_files(path: &Path) -> Result<Vec<PathBuf>, KbError> {
    if !path.is_dir() {
        return Ok(vec![path.to_path_buf()]);
    }
    let io = |source| KbError::Io {
        path: path.display().to_string(),
        source,
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(io)?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "krf"))
        .collect();
    files.sort();
    Ok(files)
}

/// Loads every path (file or folder) into one new context.
pub fn load(paths: &[PathBuf]) -> Result<Context, KbError> {
    let mut kb = Context::new();
    for path in paths {
        for file in krf_files(path)? {
            kb.load_file(&file)?;
        }
    }
    Ok(kb)
}
