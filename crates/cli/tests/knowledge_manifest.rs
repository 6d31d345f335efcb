//! A knowledge folder is the files its manifest lists: `candor run` and
//! `candor plan` read those files and no others, and a file the manifest
//! names but the folder lacks is an error at that manifest line.

mod common;
use common::{candor, repo};

use std::path::{Path, PathBuf};

const CASE: &str = "scenarios/paper/state8.krf";

/// A copy of knowledge/pill-sorting under `root/knowledge/pill-sorting`.
fn copy_of_the_knowledge(root: &Path) -> PathBuf {
    let folder = root.join("knowledge/pill-sorting");
    std::fs::create_dir_all(&folder).unwrap();
    for entry in std::fs::read_dir(repo().join("knowledge/pill-sorting")).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(&path, folder.join(path.file_name().unwrap())).unwrap();
    }
    folder
}

/// The manifest line (from 1) that lists `file`.
fn manifest_line(folder: &Path, file: &str) -> usize {
    let manifest = std::fs::read_to_string(folder.join("manifest.krf")).unwrap();
    1 + manifest
        .lines()
        .position(|l| l.starts_with(&format!("(knowledgeFile \"{file}\"")))
        .unwrap_or_else(|| panic!("the manifest lists {file}"))
}

fn run_over(knowledge: &Path, db: &Path) -> (bool, String, String) {
    candor(
        &[
            "run",
            CASE,
            "--knowledge",
            knowledge.to_str().unwrap(),
            "--db",
            db.to_str().unwrap(),
            "--person",
            "manifest-test",
        ],
        "",
    )
}

#[test]
fn a_renamed_model_file_is_named_at_its_manifest_line_by_run() {
    let root = tempfile::tempdir().unwrap();
    let folder = copy_of_the_knowledge(root.path());
    std::fs::rename(folder.join("need.krf"), folder.join("needs.krf")).unwrap();
    let (ok, _, err) = run_over(&root.path().join("knowledge"), &root.path().join("u.db"));
    assert!(
        !ok,
        "a folder without its need model must not open a session"
    );
    let line = manifest_line(&folder, "need.krf");
    assert!(
        err.contains(&format!("manifest.krf:{line}:1")) && err.contains("need.krf"),
        "{err}"
    );
}

#[test]
fn a_renamed_htn_file_is_named_at_its_manifest_line_by_plan() {
    let root = tempfile::tempdir().unwrap();
    let folder = copy_of_the_knowledge(root.path());
    std::fs::rename(folder.join("sorting.shop"), folder.join("sort.shop")).unwrap();
    let (ok, _, err) = candor(&["plan", folder.to_str().unwrap(), CASE], "");
    assert!(!ok);
    let line = manifest_line(&folder, "sorting.shop");
    assert!(
        err.contains(&format!("manifest.krf:{line}:1")) && err.contains("sorting.shop"),
        "{err}"
    );
}

#[test]
fn a_file_the_manifest_does_not_list_is_not_read() {
    let root = tempfile::tempdir().unwrap();
    let folder = copy_of_the_knowledge(root.path());
    // Not knowledge at all: read as task knowledge, it would stop the session.
    std::fs::write(folder.join("notes.krf"), "(unfinished thoughts\n").unwrap();
    let (ok, _, err) = run_over(&root.path().join("knowledge"), &root.path().join("u.db"));
    assert!(ok, "{err}");
    assert!(!err.contains("notes.krf"), "{err}");
    let (ok, out_plan, err) = candor(&["plan", folder.to_str().unwrap(), CASE], "");
    assert!(ok, "{err}");
    assert!(out_plan.contains("(planFor state8"), "{out_plan}");
}
