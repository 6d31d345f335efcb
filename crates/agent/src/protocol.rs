//! The event protocol of ARCHITECTURE.md: events in, actions out, as JSON
//! lines. Unknown fields are ignored; a line that is not an event becomes an
//! error action naming the line.

use std::io::BufRead;

use serde::{Deserialize, Serialize};

/// One observation of the person, `t` seconds after the session started.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
pub struct Event {
    /// Seconds since the session started; a line without it happens at the
    /// latest time read (see [`EventLines`]).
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
    /// What was wrong with it; the line number is in `line`, not repeated here.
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

/// The names an event's `"event"` field may have, as [`EventKind`] spells them.
pub const EVENT_NAMES: [&str; 6] = ["placed", "removed", "hesitated", "gaze", "said", "tick"];

/// The latest time an event may carry, and the longest hesitation: a week of
/// seconds. A session is one sitting at the organizer; anything later is a
/// clock or script error, and accepting it would stamp every later action.
pub const MAX_SECONDS: f64 = 7.0 * 24.0 * 3600.0;

/// How far, in seconds, an event's time may go back before the last one's:
/// clocks of different sensors disagree a little; more is a script error.
pub const BACKWARDS_TOLERANCE: f64 = 1.0;

/// A serde_json message without its "at line L column C" suffix: the line
/// is always 1 within one event line, so only the column is kept.
fn json_message(error: &serde_json::Error) -> String {
    let text = error.to_string();
    let suffix = format!(" at line {} column {}", error.line(), error.column());
    match text.strip_suffix(&suffix) {
        Some(message) if error.line() > 0 => format!("{message} (at column {})", error.column()),
        _ => text,
    }
}

/// Reads one event line. `line` (from 1) is carried in the error, not in
/// its message. An event without `"t"` is at time 0.
pub fn parse_event(text: &str, line: usize) -> Result<Event, BadLine> {
    parse_timed(text, line).map(|(event, _)| event)
}

/// Reads one event line, and whether it gave its time.
fn parse_timed(text: &str, line: usize) -> Result<(Event, bool), BadLine> {
    let bad = |message: String| BadLine { line, message };
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| bad(format!("not JSON: {}", json_message(&e))))?;
    let names = EVENT_NAMES.join(", ");
    // serde would take a number as the index of a variant (`0` is `placed`):
    // only a name says what was observed.
    match value.get("event") {
        Some(serde_json::Value::String(_)) => {}
        Some(other) => {
            return Err(bad(format!(
                "\"event\" is {other}, not a name: expected one of {names}"
            )))
        }
        None if value.is_object() => {
            return Err(bad(format!("no \"event\" field: expected one of {names}")))
        }
        None => return Err(bad(format!("not an event object: {value}"))),
    }
    let timed = value.get("t").is_some();
    let event: Event =
        serde_json::from_value(value).map_err(|e| bad(format!("not an event: {e}")))?;
    check_seconds("\"t\"", event.t).map_err(bad)?;
    if let EventKind::Hesitated { seconds } = event.kind {
        check_seconds("\"seconds\"", seconds).map_err(bad)?;
    }
    Ok((event, timed))
}

/// A time or duration is a finite number of seconds from 0 to [`MAX_SECONDS`].
fn check_seconds(field: &str, seconds: f64) -> Result<(), String> {
    if !seconds.is_finite() || !(0.0..=MAX_SECONDS).contains(&seconds) {
        // 1e308 printed in full is 309 digits: large numbers read better as exponents.
        let shown = if seconds.abs() < 1e12 {
            format!("{seconds}")
        } else {
            format!("{seconds:e}")
        };
        return Err(format!(
            "{field} is {shown} s: expected 0 to {MAX_SECONDS} s (a week)"
        ));
    }
    Ok(())
}

/// Reads a stream's event lines in order: each line is checked on its own,
/// and its time against the latest time read so far.
#[derive(Clone, Debug, Default)]
pub struct EventLines {
    latest: f64,
}

impl EventLines {
    /// A reader at the session's start, time 0.
    pub fn new() -> EventLines {
        EventLines::default()
    }

    /// Reads line number `line` (from 1). A line whose time goes back more
    /// than [`BACKWARDS_TOLERANCE`] before an earlier line's is an error; a
    /// line without `"t"` happens at the latest time read.
    pub fn read(&mut self, text: &str, line: usize) -> Result<Event, BadLine> {
        let (mut event, timed) = parse_timed(text, line)?;
        if !timed {
            event.t = self.latest;
        }
        if event.t < self.latest - BACKWARDS_TOLERANCE {
            return Err(BadLine {
                line,
                message: format!(
                    "\"t\" is {} s, before an earlier event's {} s: times may go back at most {BACKWARDS_TOLERANCE} s",
                    event.t, self.latest
                ),
            });
        }
        self.latest = self.latest.max(event.t);
        Ok(event)
    }

    /// Reads line `line` as raw bytes: a line that is not UTF-8 is an error
    /// of that line only.
    pub fn read_bytes(&mut self, bytes: &[u8], line: usize) -> Result<Event, BadLine> {
        match std::str::from_utf8(bytes) {
            Ok(text) => self.read(text, line),
            Err(e) => Err(BadLine {
                line,
                message: format!("not UTF-8 text: {e}"),
            }),
        }
    }
}

/// One line of an event stream: its number (from 1) and its bytes, without
/// the line ending.
pub type RawLine = (usize, Vec<u8>);

/// Splits a stream into lines of bytes, so that a line that is not UTF-8
/// does not end the stream. Blank lines are skipped; a read error ends the
/// stream with that error.
pub fn raw_lines<R: BufRead>(reader: R) -> impl Iterator<Item = std::io::Result<RawLine>> {
    reader
        .split(b'\n')
        .enumerate()
        .scan(false, |failed, (i, line)| {
            if *failed {
                return None;
            }
            Some(match line {
                Ok(mut bytes) => {
                    if bytes.last() == Some(&b'\r') {
                        bytes.pop();
                    }
                    (!bytes.iter().all(u8::is_ascii_whitespace)).then_some(Ok((i + 1, bytes)))
                }
                Err(e) => {
                    *failed = true;
                    Some(Err(e))
                }
            })
        })
        .flatten()
}

/// Reads JSON-lines events; blank lines are skipped, each malformed or
/// unreadable line yields its error and reading goes on.
pub fn read_events<R: BufRead>(reader: R) -> impl Iterator<Item = Result<Event, BadLine>> {
    let mut lines = EventLines::new();
    let mut last = 0;
    raw_lines(reader).map(move |item| match item {
        Ok((line, bytes)) => {
            last = line;
            lines.read_bytes(&bytes, line)
        }
        Err(e) => Err(BadLine {
            line: last + 1,
            message: format!("cannot read: {e}"),
        }),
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
    fn a_malformed_line_names_its_number_once_and_reading_goes_on() {
        let script = "{\"t\": 1, \"event\": \"tick\"}\nnot json\n{\"t\": 2, \"event\": \"teleported\"}\n\n{\"t\": 3, \"event\": \"tick\"}\n";
        let items: Vec<_> = read_events(script.as_bytes()).collect();
        assert_eq!(items.len(), 4);
        assert!(items[0].is_ok() && items[3].is_ok());
        for (item, line) in [(&items[1], 2), (&items[2], 3)] {
            let Err(bad) = item else {
                panic!("expected an error, got {item:?}")
            };
            assert_eq!(bad.line, line);
            // The line is the action's "line"; the message says only what is wrong.
            assert!(!bad.message.contains("line"), "{}", bad.message);
        }
        assert_eq!(
            items[1].as_ref().unwrap_err().message,
            "not JSON: expected ident (at column 2)"
        );
        assert!(
            items[2]
                .as_ref()
                .unwrap_err()
                .message
                .starts_with("not an event: unknown variant `teleported`, expected one of"),
            "{:?}",
            items[2]
        );
        let json = items[1].as_ref().unwrap_err().to_action().to_json_line();
        assert_eq!(
            json,
            r#"{"action":"error","line":2,"message":"not JSON: expected ident (at column 2)"}"#
        );
    }

    #[test]
    fn a_line_that_is_not_utf8_is_its_own_error() {
        let mut script =
            b"{\"t\": 1, \"event\": \"tick\"}\n{\"t\": 2, \"event\": \"said\", \"text\": \""
                .to_vec();
        script.extend_from_slice(&[0xff, 0xfe]);
        script.extend_from_slice(b"\"}\r\n{\"t\": 3, \"event\": \"tick\"}\n");
        let items: Vec<_> = read_events(&script[..]).collect();
        assert_eq!(items.len(), 3, "{items:?}");
        let bad = items[1].as_ref().unwrap_err();
        assert_eq!(bad.line, 2);
        assert!(bad.message.starts_with("not UTF-8 text"), "{}", bad.message);
        assert_eq!(items[2].as_ref().unwrap().t, 3.0);
    }

    #[test]
    fn an_event_is_named_not_numbered() {
        let bad = parse_event(
            r#"{"t": 1, "event": 0, "med": "Levodopa", "day": "Wednesday", "slot": "noon"}"#,
            4,
        )
        .unwrap_err();
        assert_eq!(bad.line, 4);
        assert_eq!(
            bad.message,
            "\"event\" is 0, not a name: expected one of placed, removed, hesitated, gaze, said, tick"
        );
        let bad = parse_event(r#"{"t": 1}"#, 1).unwrap_err();
        assert!(
            bad.message.starts_with("no \"event\" field"),
            "{}",
            bad.message
        );
        // Every name the error offers is an event.
        for name in EVENT_NAMES {
            let line = format!(
                r#"{{"event": "{name}", "med": "m", "day": "d", "slot": "s", "seconds": 1, "target": "robot", "text": "hi"}}"#
            );
            parse_event(&line, 1).unwrap_or_else(|e| panic!("{name}: {}", e.message));
        }
    }

    #[test]
    fn absurd_and_backward_times_are_refused_line_by_line() {
        let script = [
            r#"{"t": 10, "event": "tick"}"#,
            r#"{"t": 1e308, "event": "tick"}"#,
            r#"{"t": -5, "event": "tick"}"#,
            r#"{"t": 9.5, "event": "tick"}"#,
            r#"{"t": 3, "event": "tick"}"#,
            r#"{"t": 12, "event": "hesitated", "seconds": 1e300}"#,
            r#"{"event": "tick"}"#,
            r#"{"t": 20, "event": "tick"}"#,
        ]
        .join("\n");
        let items: Vec<_> = read_events(script.as_bytes()).collect();
        let times: Vec<Result<f64, usize>> = items
            .iter()
            .map(|i| i.as_ref().map(|e| e.t).map_err(|b| b.line))
            .collect();
        // A small step back (clocks disagree) is kept; the untimed tick is at the latest time.
        assert_eq!(
            times,
            [
                Ok(10.0),
                Err(2),
                Err(3),
                Ok(9.5),
                Err(5),
                Err(6),
                Ok(10.0),
                Ok(20.0)
            ]
        );
        let message = |i: usize| items[i].as_ref().unwrap_err().message.clone();
        assert_eq!(
            message(1),
            "\"t\" is 1e308 s: expected 0 to 604800 s (a week)"
        );
        assert!(
            message(4).contains("before an earlier event's 10 s"),
            "{}",
            message(4)
        );
        assert!(message(5).starts_with("\"seconds\" is"), "{}", message(5));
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
