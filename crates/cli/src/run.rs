//! `candor run CASE.krf`: plays a JSON-lines event script through the robot
//! mind and prints the robot's actions, as JSON lines or as readable text.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use candor_agent::{store, Action, Mind, Session, SessionConfig};
use clap::Args;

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
        db: Some(db),
        person: person.to_owned(),
    };
    Ok(Session::open(&Mind::load(&knowledge_dir)?, &config)?)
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
    for (i, line) in input.lines().enumerate() {
        let line = line.map_err(|e| format!("{}: line {}: {e}", args.events, i + 1))?;
        if line.trim().is_empty() {
            continue;
        }
        for action in session.handle_line(&line, i + 1) {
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
            message: "line 3: not an event".into(),
        };
        assert_eq!(
            readable(&error),
            "error at event line 3: line 3: not an event"
        );
    }
}
