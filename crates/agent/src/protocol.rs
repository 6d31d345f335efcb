//! The event protocol of ARCHITECTURE.md: events in, actions out, as JSON
//! lines. Unknown fields are ignored; a line that is not an event becomes an
//! error action naming the line.

use std::io::BufRead;

use serde::{Deserialize, Serialize};

/// One observation of the person, `t` seconds after the session started.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
pub struct Event {
    /// Seconds since the session started.
    #[serde(default)]
    pub t: f64,
    /// What was observed.
    #[serde(flatten)]
    pub kind: EventKind,
}

/// What an event observed.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(tag = "event", rename_all = "lowercase")]
pub enum EventKind {
    /// A pill was put in a compartment.
    Placed {
        /// The medication, as its symbol (`Levodopa`) or a word for it.
        med: String,
        /// The day, `Sunday` to `Saturday`.
        day: String,
        /// The time of day: `morning`, `noon`, `evening` or `bedtime`.
        slot: String,
    },
    /// A pill was taken out of a compartment.
    Removed {
        /// The medication.
        med: String,
        /// The day.
        day: String,
        /// The time of day.
        slot: String,
    },
    /// The person paused without acting.
    Hesitated {
        /// How long, in seconds.
        seconds: f64,
    },
    /// The person looked at something: `robot`, or anything else (away).
    Gaze {
        /// What they looked at.
        target: String,
    },
    /// The person said something.
    Said {
        /// The words, as heard.
        text: String,
    },
    /// Time passed.
    Tick,
}

/// A grid position to point at.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize, Serialize)]
pub struct Point {
    /// The day.
    pub day: String,
    /// The time of day.
    pub slot: String,
}

/// One thing the robot does.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(tag = "action", rename_all = "lowercase")]
pub enum Action {
    /// The robot speaks: a hint (with level, focus, plan and maybe a point) or a reply.
    Say {
        /// When, in session seconds.
        t: f64,
        /// The sentence.
        text: String,
        /// The assistance level of a hint.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        level: Option<String>,
        /// The plan action the hint is about, printed.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        focus: Option<String>,
        /// The plan the hint comes from, printed.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        plan: Option<String>,
        /// Where the robot points while it speaks.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        point: Option<Point>,
    },
    /// The robot points at a compartment without speaking.
    Point {
        /// When.
        t: f64,
        /// Where.
        point: Point,
    },
    /// The robot explains why.
    Explain {
        /// When.
        t: f64,
        /// The explanation in English.
        text: String,
        /// The facts of the explanation, printed.
        triples: Vec<String>,
        /// Every fact the explanation stands on with its source label.
        trace: Vec<(String, String)>,
    },
    /// The robot checks a belief with the person before applying it.
    Confirm {
        /// When.
        t: f64,
        /// The question.
        text: String,
        /// The term that holds if the person says yes, printed.
        term: String,
    },
    /// The robot asks a clarifying question.
    Ask {
        /// When.
        t: f64,
        /// The question.
        text: String,
    },
    /// Something went wrong; the session goes on.
    Error {
        /// The event line at fault, counted from 1, when the error is about one.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        line: Option<usize>,
        /// What was wrong.
        message: String,
    },
}

impl Action {
    /// The action's kind as the protocol names it: `say`, `explain`, ...
    pub fn kind(&self) -> &'static str {
        match self {
            Action::Say { .. } => "say",
            Action::Point { .. } => "point",
            Action::Explain { .. } => "explain",
            Action::Confirm { .. } => "confirm",
            Action::Ask { .. } => "ask",
            Action::Error { .. } => "error",
        }
    }

    /// The action as one JSON line (no newline).
    pub fn to_json_line(&self) -> String {
        // Serializing these plain structs cannot fail: every field is a string, number or list.
        serde_json::to_string(self).unwrap_or_else(|e| {
            format!(r#"{{"action":"error","message":"unprintable action: {e}"}}"#)
        })
    }
}

/// An event line that could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadLine {
    /// The line, counted from 1.
    pub line: usize,
    /// What was wrong with it, naming the line.
    pub message: String,
}

impl BadLine {
    /// The error action the robot answers the line with.
    pub fn to_action(&self) -> Action {
        Action::Error {
            line: Some(self.line),
            message: self.message.clone(),
        }
    }
}

/// Reads one event line; `line` (from 1) names it in the error.
pub fn parse_event(text: &str, line: usize) -> Result<Event, BadLine> {
    serde_json::from_str(text).map_err(|e| BadLine {
        line,
        message: format!("line {line}: not an event: {e}"),
    })
}

/// Reads JSON-lines events; blank lines are skipped, each malformed or
/// unreadable line yields its error and reading goes on.
pub fn read_events<R: BufRead>(reader: R) -> impl Iterator<Item = Result<Event, BadLine>> {
    reader
        .lines()
        .enumerate()
        .filter_map(|(i, line)| match line {
            Ok(text) if text.trim().is_empty() => None,
            Ok(text) => Some(parse_event(&text, i + 1)),
            Err(e) => Some(Err(BadLine {
                line: i + 1,
                message: format!("line {}: cannot read: {e}", i + 1),
            })),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_event_of_the_protocol_reads() {
        let script = r#"{"t": 31.0, "event": "placed", "med": "Levodopa", "day": "Wednesday", "slot": "noon"}
{"t": 40.0, "event": "removed", "med": "Levodopa", "day": "Wednesday", "slot": "noon"}
{"t": 45.0, "event": "hesitated", "seconds": 8}
{"t": 46.0, "event": "gaze", "target": "robot"}
{"t": 47.0, "event": "said", "text": "Why?"}
{"t": 60.0, "event": "tick"}
"#;
        let events: Vec<Event> = read_events(script.as_bytes()).map(Result::unwrap).collect();
        assert_eq!(events.len(), 6);
        assert_eq!(
            events[0].kind,
            EventKind::Placed {
                med: "Levodopa".into(),
                day: "Wednesday".into(),
                slot: "noon".into()
            }
        );
        assert_eq!(events[2].kind, EventKind::Hesitated { seconds: 8.0 });
        assert_eq!(events[5].t, 60.0);
        assert_eq!(events[5].kind, EventKind::Tick);
    }

    #[test]
    fn unknown_fields_are_ignored() {
        let event = parse_event(
            r#"{"t": 1, "event": "gaze", "target": "robot", "confidence": 0.9, "camera": {"id": 2}}"#,
            1,
        )
        .unwrap();
        assert_eq!(
            event.kind,
            EventKind::Gaze {
                target: "robot".into()
            }
        );
    }

    #[test]
    fn a_malformed_line_names_its_number_and_reading_goes_on() {
        let script = "{\"t\": 1, \"event\": \"tick\"}\nnot json\n{\"t\": 2, \"event\": \"teleported\"}\n\n{\"t\": 3, \"event\": \"tick\"}\n";
        let items: Vec<_> = read_events(script.as_bytes()).collect();
        assert_eq!(items.len(), 4);
        assert!(items[0].is_ok() && items[3].is_ok());
        for (item, line) in [(&items[1], 2), (&items[2], 3)] {
            let Err(bad) = item else {
                panic!("expected an error, got {item:?}")
            };
            assert_eq!(bad.line, line);
            assert!(
                bad.message.contains(&format!("line {line}")),
                "{}",
                bad.message
            );
        }
        let json = items[1].as_ref().unwrap_err().to_action().to_json_line();
        assert!(
            json.starts_with(r#"{"action":"error","line":2,"message":"#),
            "{json}"
        );
    }

    #[test]
    fn actions_print_as_the_protocol_shows() {
        let say = Action::Say {
            t: 45.0,
            text: "Try removing a Levodopa from Wednesday.".into(),
            level: Some("directive".into()),
            focus: Some("(removePill Levodopa 3 1)".into()),
            plan: None,
            point: None,
        };
        assert_eq!(
            say.to_json_line(),
            r#"{"action":"say","t":45.0,"text":"Try removing a Levodopa from Wednesday.","level":"directive","focus":"(removePill Levodopa 3 1)"}"#
        );
        let back: Action = serde_json::from_str(&say.to_json_line()).unwrap();
        assert_eq!(back, say);
    }
}
