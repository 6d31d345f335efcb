//! `candor check CASE`: checks a case file against the knowledge before any
//! session starts, and the same check run by `candor run`, `chat` and `plan`.

use std::path::{Path, PathBuf};

use candor_agent::{check_case_in, check_case_within, CaseReport};
use clap::Args;

use crate::knowledge::bundled_dir;
use crate::CmdResult;

/// Options of `candor check`.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// The case file: the person, their medications, calendar and organizer.
    pub case: PathBuf,
    /// The knowledge folder (default: the repository's knowledge/).
    #[arg(long)]
    pub knowledge: Option<PathBuf>,
}

/// Prints every problem of `report` on standard error, errors first, and
/// fails when there is an error, so that no session starts on a wrong case.
pub fn stop_on_errors(case: &Path, report: &CaseReport) -> CmdResult {
    for line in report.lines() {
        eprintln!("{line}");
    }
    if report.is_ok() {
        Ok(())
    } else {
        // The problems are printed above; the command ends with their count.
        Err(format!(
            "{}: {} error(s) in the case file; nothing was run",
            case.display(),
            report.errors.len()
        )
        .into())
    }
}

/// Checks `case` against the pill-sorting folder `knowledge_dir`.
pub fn check_pill_case(knowledge_dir: &Path, case: &Path) -> CmdResult {
    let report = check_case_in(knowledge_dir, case)?;
    stop_on_errors(case, &report)
}

/// [`check_pill_case`] with the checks' queries under `limits`.
pub fn check_pill_case_within(
    knowledge_dir: &Path,
    case: &Path,
    limits: &candor_kb::Limits,
) -> CmdResult {
    let report = check_case_within(knowledge_dir, case, limits)?;
    stop_on_errors(case, &report)
}

/// Runs `candor check`.
pub fn run(args: CheckArgs) -> CmdResult {
    let knowledge_dir = bundled_dir(args.knowledge.as_deref()).join("pill-sorting");
    check_pill_case(&knowledge_dir, &args.case)?;
    println!("{}: no errors", args.case.display());
    Ok(())
}
