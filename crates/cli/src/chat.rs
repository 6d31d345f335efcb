//! `candor chat CASE.krf`: an interactive session in the terminal. The
//! person types placements (`place levodopa wed noon`), removals, `wait 8`,
//! `look robot`, or free speech; the organizer is redrawn and the robot
//! replies, aloud too with `--speak` when espeak-ng is installed.

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Instant;

use candor_agent::protocol::MAX_SECONDS;
use candor_agent::{Action, Event, EventKind};
use clap::Args;
use rustyline::error::ReadlineError;

use crate::run::{open_session, readable};
use crate::CmdResult;

/// Options of `candor chat`.
#[derive(Args, Debug)]
pub struct ChatArgs {
    /// The case file: the person, their medications, calendar and organizer.
    pub case: PathBuf,
    /// The user database (default: $XDG_DATA_HOME/candor/users.db or ~/.local/share/candor/users.db).
    #[arg(long)]
    pub db: Option<PathBuf>,
    /// The person's name in the user database.
    #[arg(long, default_value = "user")]
    pub person: String,
    /// Speak the robot's lines through espeak-ng.
    #[arg(long)]
    pub speak: bool,
    /// The knowledge folder (default: the repository's knowledge/).
    #[arg(long)]
    pub knowledge: Option<PathBuf>,
}

/// What a typed line asks for.
#[derive(Debug, PartialEq)]
enum Typed {
    /// An event for the session.
    Event(EventKind),
    /// Show the organizer.
    Grid,
    /// Show the commands.
    Help,
    /// End the session.
    Quit,
    /// A command with the wrong arguments, and how to write it.
    Usage(&'static str),
}

/// Reads a typed line: `place MED DAY SLOT`, `remove MED DAY SLOT` (the
/// medication may be several words), `wait SECONDS`, `look TARGET`, `tick`,
/// `grid`, `help`, `quit`; anything else is said to the robot.
fn read_typed(line: &str) -> Typed {
    let words: Vec<&str> = line.split_whitespace().collect();
    match words.as_slice() {
        ["place" | "remove", rest @ ..] => match rest {
            [med @ .., day, slot] if !med.is_empty() => {
                let (med, day, slot) = (med.join(" "), day.to_string(), slot.to_string());
                Typed::Event(if words[0] == "place" {
                    EventKind::Placed { med, day, slot }
                } else {
                    EventKind::Removed { med, day, slot }
                })
            }
            _ => Typed::Usage("place|remove MEDICATION DAY SLOT, such as: place levodopa wed noon"),
        },
        // A wait is added to the session's clock, so it is bounded as an
        // event line's time is: an absurd one would stamp every later action.
        ["wait", seconds] => match seconds.parse::<f64>() {
            Ok(seconds) if (0.0..=MAX_SECONDS).contains(&seconds) => {
                Typed::Event(EventKind::Hesitated { seconds })
            }
            _ => Typed::Usage("wait SECONDS (up to a week), such as: wait 8"),
        },
        ["wait"] => Typed::Usage("wait SECONDS, such as: wait 8"),
        ["look", target] => Typed::Event(EventKind::Gaze {
            target: target.to_string(),
        }),
        ["look"] => Typed::Usage("look robot|organizer|away"),
        ["tick"] => Typed::Event(EventKind::Tick),
        ["grid"] => Typed::Grid,
        ["help"] => Typed::Help,
        ["quit" | "exit"] => Typed::Quit,
        _ => Typed::Event(EventKind::Said {
            text: line.trim().to_owned(),
        }),
    }
}

const HELP: &str = "Commands: place MED DAY SLOT | remove MED DAY SLOT | wait SECONDS | look robot|organizer|away | tick | grid | quit\nAnything else is said to the robot.";

/// Speaks lines through espeak-ng when it is installed.
struct Voice {
    available: bool,
}

impl Voice {
    fn new(wanted: bool) -> Voice {
        if !wanted {
            return Voice { available: false };
        }
        let available = Command::new("espeak-ng")
            .arg("--version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if !available {
            println!("(--speak: espeak-ng is not installed, so the robot's lines are only printed; install it with: apt-get install espeak-ng)");
        }
        Voice { available }
    }

    fn speak(&self, text: &str) {
        if self.available {
            // A voice that fails mid-session leaves the printed line, which is enough.
            let _ = Command::new("espeak-ng")
                .arg(text)
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status();
        }
    }
}

/// Runs `candor chat`.
pub fn run(args: ChatArgs) -> CmdResult {
    let mut session = open_session(
        &args.case,
        args.db.as_deref(),
        &args.person,
        args.knowledge.as_deref(),
    )?;
    let voice = Voice::new(args.speak);
    let mut editor = rustyline::DefaultEditor::new()?;
    let started = Instant::now();
    let mut waited = 0.0;
    println!("{HELP}\n");
    println!("{}", session.draw_grid());
    loop {
        let line = match editor.readline("you> ") {
            Ok(line) => line,
            Err(ReadlineError::Interrupted | ReadlineError::Eof) => break,
            Err(e) => return Err(e.into()),
        };
        if line.trim().is_empty() {
            continue;
        }
        let _ = editor.add_history_entry(line.as_str());
        let kind = match read_typed(&line) {
            Typed::Event(kind) => kind,
            Typed::Grid => {
                println!("{}", session.draw_grid());
                continue;
            }
            Typed::Help => {
                println!("{HELP}");
                continue;
            }
            Typed::Quit => break,
            Typed::Usage(usage) => {
                println!("usage: {usage}");
                continue;
            }
        };
        if let EventKind::Hesitated { seconds } = kind {
            waited += seconds;
        }
        let before = session.draw_grid();
        let event = Event {
            t: started.elapsed().as_secs_f64() + waited,
            kind,
        };
        let actions = session.handle(&event);
        let after = session.draw_grid();
        if after != before {
            println!("{after}");
        }
        for action in &actions {
            println!("{}", readable(action));
            if let Action::Say { text, .. }
            | Action::Confirm { text, .. }
            | Action::Ask { text, .. }
            | Action::Explain { text, .. } = action
            {
                voice.speak(text);
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_commands_become_events() {
        assert_eq!(
            read_typed("place vitamin d mon morning"),
            Typed::Event(EventKind::Placed {
                med: "vitamin d".into(),
                day: "mon".into(),
                slot: "morning".into()
            })
        );
        assert_eq!(
            read_typed("remove vitamind mon morning"),
            Typed::Event(EventKind::Removed {
                med: "vitamind".into(),
                day: "mon".into(),
                slot: "morning".into()
            })
        );
        assert_eq!(
            read_typed("wait 8"),
            Typed::Event(EventKind::Hesitated { seconds: 8.0 })
        );
        assert_eq!(
            read_typed("look robot"),
            Typed::Event(EventKind::Gaze {
                target: "robot".into()
            })
        );
        assert_eq!(
            read_typed("Why?"),
            Typed::Event(EventKind::Said {
                text: "Why?".into()
            })
        );
        assert!(matches!(read_typed("place levodopa"), Typed::Usage(_)));
        assert!(matches!(read_typed("wait soon"), Typed::Usage(_)));
        assert!(matches!(read_typed("wait 1e308"), Typed::Usage(_)));
        assert!(matches!(read_typed("wait -3"), Typed::Usage(_)));
        assert_eq!(read_typed("quit"), Typed::Quit);
    }
}
