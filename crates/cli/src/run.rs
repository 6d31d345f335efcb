//! `candor run CASE.krf`: plays a JSON-lines event script through the robot
//! mind and prints the robot's actions, as JSON lines or as readable text.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use candor_agent::protocol::raw_lines;
use candor_agent::{check_case_with, store, Action, Mind, Session, SessionConfig};
use clap::Args;

use crate::check::stop_on_errors;
use crate::knowledge::bundled_dir;
use crate::CmdResult;

/// Options of `candor run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// The case file: the person, their medications, calendar and organizer.
    pub case: PathBuf,
    /// The events, one JSON object a line: a file, or - for standard input.
    #[arg(long, default_value = "-")]
    pub events: String,
    /// Print each action as one JSON line.
    #[arg(long)]
    pub json: bool,
    /// The user database (default: $XDG_DATA_HOME/candor/users.db or ~/.local/share/candor/users.db).
    #[arg(long)]
    pub db: Option<PathBuf>,
    /// The person's name in the user database.
    #[arg(long, default_value = "user")]
    pub person: String,
    /// The knowledge folder (default: the repository's knowledge/).
    #[arg(long)]
    pub knowledge: Option<PathBuf>,
}

/// Opens a session on `case` with the user database `db` (or the default one).
pub fn open_session(
    case: &Path,
    db: Option<&Path>,
    person: &str,
    knowledge: Option<&Path>,
) -> Result<Session, Box<dyn std::error::Error>> {
    let knowledge_dir = bundled_dir(knowledge).join("pill-sorting");
    let db = match db {
        Some(path) => path.to_path_buf(),
        None => store::default_path()
            .ok_or("no data directory for the user database (HOME is not set); pass --db PATH")?,
    };
    let config = SessionConfig {
        case: case.to_path_buf(),
        db: Some(db.clone()),
        person: person.to_owned(),
    };
    let mind = Mind::load(&knowledge_dir)?;
    let limits = mind.engine().knowledge_limits();
    stop_on_errors(case, &check_case_with(&mind, case, &limits)?)?;
    let session = Session::open(&mind, &config)?;
    eprint!("{}", remembered_note(&session, person, &db));
    Ok(session)
}

/// What the user database put in force over the case file, said on stderr
/// so that a run's hints never depend on an earlier run unseen.
fn remembered_note(session: &Session, person: &str, db: &Path) -> String {
    let remembered = session.remembered();
    if remembered.is_empty() {
        return String::new();
    }
    let mut note = format!(
        "candor: {} stored preference{} of {person} in {} {} in force (stored preferences override the case file's):\n",
        remembered.len(),
        if remembered.len() == 1 { "" } else { "s" },
        db.display(),
        if remembered.len() == 1 { "is" } else { "are" },
    );
    for r in remembered {
        note.push_str(&format!("  {} [{}]", r.preference, r.label));
        if !r.replaces.is_empty() {
            let replaced: Vec<String> = r.replaces.iter().map(ToString::to_string).collect();
            note.push_str(&format!(", instead of the case's {}", replaced.join(", ")));
        }
        note.push('\n');
    }
    note
}

/// An action as a line a person reads.
pub fn readable(action: &Action) -> String {
    match action {
        Action::Say {
            t,
            text,
            level,
            point,
            ..
        } => {
            let level = level
                .as_ref()
                .map(|l| format!(" ({l})"))
                .unwrap_or_default();
            let point = point
                .as_ref()
                .map(|p| format!("  [points at {} {}]", p.day, p.slot))
                .unwrap_or_default();
            format!("[{t:>6.1}] robot{level}: {text}{point}")
        }
        Action::Point { t, point } => {
            format!("[{t:>6.1}] robot points at {} {}", point.day, point.slot)
        }
        Action::Explain { t, text, trace, .. } => {
            let mut out = format!("[{t:>6.1}] robot explains: {text}");
            for (fact, label) in trace {
                out.push_str(&format!("\n          {fact}  [{label}]"));
            }
            out
        }
        Action::Confirm { t, text, term } => format!("[{t:>6.1}] robot checks: {text}  {term}"),
        Action::Ask { t, text } => format!("[{t:>6.1}] robot asks: {text}"),
        Action::Error {
            line: Some(n),
            message,
        } => format!("error at event line {n}: {message}"),
        Action::Error {
            line: None,
            message,
        } => format!("error: {message}"),
    }
}

/// Runs `candor run`.
pub fn run(args: RunArgs) -> CmdResult {
    let input: Box<dyn BufRead> = if args.events == "-" {
        Box::new(BufReader::new(std::io::stdin()))
    } else {
        let file =
            std::fs::File::open(&args.events).map_err(|e| format!("{}: {e}", args.events))?;
        Box::new(BufReader::new(file))
    };
    let mut session = open_session(
        &args.case,
        args.db.as_deref(),
        &args.person,
        args.knowledge.as_deref(),
    )?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    // Lines are read as bytes: a line that is not UTF-8 is that line's
    // error, not the end of the session.
    for item in raw_lines(input) {
        let (line, bytes) = item.map_err(|e| format!("{}: {e}", args.events))?;
        for action in session.handle_line_bytes(&bytes, line) {
            let text = if args.json {
                action.to_json_line()
            } else {
                readable(&action)
            };
            writeln!(out, "{text}")?;
        }
        // Each reply is out before the next event is read, for a robot or a
        // script waiting on it.
        out.flush()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use candor_agent::protocol::Point;

    #[test]
    fn a_hint_reads_with_its_level_and_point() {
        let say = Action::Say {
            t: 45.0,
            text: "Try removing a Levodopa from here.".into(),
            level: Some("gesture".into()),
            focus: None,
            plan: None,
            point: Some(Point {
                day: "Wednesday".into(),
                slot: "noon".into(),
            }),
        };
        assert_eq!(
            readable(&say),
            "[  45.0] robot (gesture): Try removing a Levodopa from here.  [points at Wednesday noon]"
        );
        let error = Action::Error {
            line: Some(3),
            message: "not an event: missing field `med`".into(),
        };
        assert_eq!(
            readable(&error),
            "error at event line 3: not an event: missing field `med`"
        );
    }
}
