//! Running the `candor` binary as a user runs it, for the CLI tests.
//!
//! Every run gets an empty home folder of its own (`HOME` and
//! `XDG_DATA_HOME`), and fails its test if it wrote anything there: tests
//! must not touch the user database of the person running them, so a test
//! of `run` or `chat` passes `--db` into a temporary folder.

// Each test file uses some of these helpers.
#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The repository root, where the commands run.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs candor with `args`, `stdin` as its input; (success, stdout, stderr).
pub fn candor(args: &[&str], stdin: &str) -> (bool, String, String) {
    candor_bytes(args, stdin.as_bytes())
}

/// Runs candor with `args` and input bytes that need not be UTF-8.
pub fn candor_bytes(args: &[&str], stdin: &[u8]) -> (bool, String, String) {
    let home = tempfile::tempdir().unwrap();
    let out = candor_in_home(args, stdin, home.path());
    let written = files_under(home.path());
    assert!(
        written.is_empty(),
        "candor {args:?} wrote under $HOME: {written:?}; pass --db into a temporary folder"
    );
    out
}

/// The candor command, run from the repository with `home` as its `HOME`
/// and `XDG_DATA_HOME`'s parent, for tests that keep it running.
pub fn candor_command(home: &Path) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_candor"));
    command
        .current_dir(repo())
        .env("HOME", home)
        .env("XDG_DATA_HOME", home.join(".local/share"));
    command
}

/// Runs candor with `home` as its `HOME` and `XDG_DATA_HOME`'s parent.
pub fn candor_in_home(args: &[&str], stdin: &[u8], home: &Path) -> (bool, String, String) {
    let mut child = candor_command(home)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(stdin).unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Every file and folder under `dir`.
pub fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut folders = vec![dir.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).into_iter().flatten().flatten() {
            let path = entry.path();
            if path.is_dir() {
                folders.push(path.clone());
            }
            found.push(path);
        }
    }
    found.sort();
    found
}
