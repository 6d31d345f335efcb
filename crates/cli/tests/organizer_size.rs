//! A two-week organizer is knowledge: fourteen dayIndex facts and the day
//! count, in a copy of the bundled knowledge, and `candor run` and
//! `candor plan` work over it with no code change.

mod common;

use std::path::Path;

use common::{candor, repo};

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// Replaces `from` by `to` in a knowledge file, which must hold it.
fn edit(path: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains(from), "{} has no {from:?}", path.display());
    std::fs::write(path, text.replacen(from, to, 1)).unwrap();
}

const CASE: &str = r#"
(in-microtheory TwoWeeks)
(caseName twoWeeks)
(source "Given")
(isa user Patient)
(isa VitaminD Vitamin)
(takenAt VitaminD morning)
(dosesPerDay VitaminD 1)
(source "Given preference")
(prefers user (sortOrder byMedication))
(source "Observed")
(pillAt VitaminD Sunday morning) (pillAt VitaminD Monday morning)
(pillAt VitaminD Tuesday morning) (pillAt VitaminD Wednesday morning)
(pillAt VitaminD Thursday morning) (pillAt VitaminD Friday morning)
(pillAt VitaminD Saturday morning) (pillAt VitaminD Sunday2 morning)
(pillAt VitaminD Monday2 morning) (pillAt VitaminD Tuesday2 morning)
"#;

#[test]
fn a_two_week_organizer_is_fourteen_days_of_facts() {
    let dir = tempfile::tempdir().unwrap();
    let knowledge = dir.path().join("knowledge");
    copy_dir(&repo().join("knowledge"), &knowledge);
    // The second week's days are the first week's names with a 2.
    let vocabulary = knowledge.join("pill-sorting/vocabulary.krf");
    let mut kb = candor_kb::Context::new();
    kb.load_file(&vocabulary).unwrap();
    let goal = candor_kb::read_term("(dayIndex ?day ?index)", "t").unwrap();
    let week2: String = kb
        .query(&goal)
        .unwrap()
        .iter()
        .map(|a| {
            let (day, index) = (a.binding("day").unwrap(), a.binding("index").unwrap());
            let index: i64 = index.to_string().parse().unwrap();
            format!("(isa {day}2 Day) (dayIndex {day}2 {})\n", index + 7)
        })
        .collect();
    edit(
        &vocabulary,
        "(dayIndex Saturday 6)\n",
        &format!("(dayIndex Saturday 6)\n{week2}"),
    );
    edit(
        &knowledge.join("pill-sorting/htn-rules.krf"),
        "(organizerDays 7)",
        "(organizerDays 14)",
    );
    let case = dir.path().join("two-weeks.krf");
    std::fs::write(&case, CASE).unwrap();
    let db = dir.path().join("users.db");
    let (case, knowledge, db) = (
        case.to_str().unwrap(),
        knowledge.to_str().unwrap(),
        db.to_str().unwrap(),
    );

    let (ok, out, err) = candor(
        &["run", case, "--knowledge", knowledge, "--db", db],
        "{\"t\": 30, \"event\": \"hesitated\", \"seconds\": 16}\n",
    );
    assert!(ok, "{err}");
    assert!(
        out.contains("Try placing a Vitamin D pill in the morning on Wednesday2."),
        "{out}"
    );
    let pill_sorting = format!("{knowledge}/pill-sorting");
    let (ok, out, err) = candor(&["plan", &pill_sorting, case], "");
    assert!(ok, "{err}");
    assert!(
        out.contains("((addPill VitaminD 10 0) (addPill VitaminD 11 0) (addPill VitaminD 12 0) (addPill VitaminD 13 0))"),
        "{out}"
    );
}
