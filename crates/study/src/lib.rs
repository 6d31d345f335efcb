//! candor-study: the simulated-user study. It draws a population of people
//! from `knowledge/study/` (a formulary of real medications with sourced
//! timing, population distributions, a paraphrase grammar), plays each
//! person through weeks of pill sorting with the real agent under four arms
//! (`candor`, `no-memory`, `frequency`, `oracle`), checks every hint and
//! every final organizer against the prescriptions itself, and writes
//! results.csv, summary.json, report.html and plots.
//!
//! The agent is reached only through [`agent`], so that a change of the
//! agent's API is a change of one module.
//!
//! Each person has their own user database (decided for determinism):
//! people run in parallel, and with one shared database what analogy infers
//! for one person would depend on which other people's cases were already
//! written, so a seed would no longer fix the results. The population pool
//! therefore holds one person, and the `candor` arm measures learning from
//! a person's own past weeks, not analogy across people. Doing that
//! deterministically would take weeks in lockstep: every person's week w in
//! parallel over a frozen copy of the pool after week w - 1, its new cases
//! then added in person order.

pub mod agent;
pub mod arms;
pub mod case;
pub mod check;
mod error;
pub mod facts;
pub mod formulary;
pub mod measures;
pub mod organizer;
pub mod person;
pub mod plots;
pub mod population;
pub mod report;
pub mod run;
pub mod simulate;
pub mod utterances;

use std::path::Path;
use std::time::Instant;

pub use error::StudyError;
pub use report::Summary;
pub use run::{StudyConfig, StudyKnowledge};
pub use simulate::WeekRecord;

use arms::Arm;
use run::{play_person, run_study, RunDirs};

/// Runs a study and writes its outputs into `out`.
pub fn study(config: &StudyConfig, out: &Path) -> Result<(Summary, Vec<WeekRecord>), StudyError> {
    if config.people == 0 || config.weeks == 0 {
        return Err(StudyError::Usage(
            "a study needs at least one person and one week".into(),
        ));
    }
    let started = Instant::now();
    let knowledge = StudyKnowledge::load(&config.knowledge)?;
    std::fs::create_dir_all(out).map_err(error::io(out))?;
    let records = run_study(&knowledge, config, out)?;
    let wall = started.elapsed().as_secs_f64();
    let summary = report::write_outputs(out, config, &records, wall)?;
    Ok((summary, records))
}

/// Plays `person`'s weeks again from a study's saved configuration, in a
/// scratch folder, and returns week `week`'s record with its transcript.
pub fn replay(dir: &Path, arm: &str, person: usize, week: usize) -> Result<WeekRecord, StudyError> {
    let path = dir.join("study.json");
    let text = std::fs::read_to_string(&path).map_err(error::io(&path))?;
    let config: StudyConfig = serde_json::from_str(&text).map_err(|e| StudyError::BadRun {
        path: path.clone(),
        message: format!("not a study configuration: {e}"),
    })?;
    if person >= config.people {
        return Err(StudyError::Usage(format!(
            "person {person} is not in the study: it has people 0 to {}",
            config.people.saturating_sub(1)
        )));
    }
    if week == 0 || week > config.weeks {
        return Err(StudyError::Usage(format!(
            "week {week} is not in the study: it has weeks 1 to {}",
            config.weeks
        )));
    }
    let arm = Arm::parse(arm)?;
    let knowledge = StudyKnowledge::load(&config.knowledge)?;
    let scratch = tempdir(dir)?;
    let dirs = RunDirs {
        cases: scratch.join("cases"),
        users: scratch.join("users"),
    };
    for d in [&dirs.cases, &dirs.users] {
        std::fs::create_dir_all(d).map_err(error::io(d))?;
    }
    let result = play_person(&knowledge, &config, &dirs, arm, person, week, Some(week));
    let _ = std::fs::remove_dir_all(&scratch);
    let mut records = result?;
    records
        .pop()
        .ok_or_else(|| StudyError::Usage("no week was played".into()))
}

/// A fresh scratch folder inside `dir`.
fn tempdir(dir: &Path) -> Result<std::path::PathBuf, StudyError> {
    for i in 0..1000u32 {
        let path = dir.join(format!("replay-{}-{i}", std::process::id()));
        if std::fs::create_dir(&path).is_ok() {
            return Ok(path);
        }
    }
    Err(StudyError::Usage(format!(
        "cannot make a scratch folder in {}",
        dir.display()
    )))
}

/// The record of `person`'s `week` under `arm` in a study's records.jsonl.
pub fn saved_record(
    dir: &Path,
    arm: &str,
    person: usize,
    week: usize,
) -> Result<Option<WeekRecord>, StudyError> {
    let path = dir.join("records.jsonl");
    let text = std::fs::read_to_string(&path).map_err(error::io(&path))?;
    for (i, line) in text.lines().enumerate() {
        let record: WeekRecord = serde_json::from_str(line).map_err(|e| StudyError::BadRun {
            path: path.clone(),
            message: format!("line {}: {e}", i + 1),
        })?;
        if record.arm == arm && record.person == person && record.week == week {
            return Ok(Some(record));
        }
    }
    Ok(None)
}
