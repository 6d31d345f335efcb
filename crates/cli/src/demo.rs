//! `candor demo`: the paper's worked examples replayed through the whole
//! robot mind, as a transcript a person can read.
//!
//! Each part is a scenario of `scenarios/paper/`: a case file and the
//! person's events. The events go through the same session as `candor run`,
//! so what the demo shows is what the robot does.

use std::path::{Path, PathBuf};

use candor_agent::{Action, Mind, Session, SessionConfig};
use clap::Args;
use serde_json::Value;
use std::sync::Arc;

use crate::knowledge::bundled_dir;
use crate::CmdResult;

/// Options of `candor demo`.
#[derive(Args)]
pub struct DemoArgs {
    /// The knowledge folder (default: the repository's knowledge/).
    #[arg(long)]
    knowledge: Option<PathBuf>,
}

/// The paper's scenarios, in the order the paper tells them. What each one
/// shows is the comment that opens its case file.
const PARTS: &[&str] = &["intro-before1", "intro-before0", "state8"];

/// The comment lines that open a knowledge file, without their `;`.
fn opening_comment(path: &Path) -> Result<String, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(text
        .lines()
        .take_while(|l| l.trim_start().starts_with(';'))
        .map(|l| l.trim_start().trim_start_matches(';').trim())
        .collect::<Vec<_>>()
        .join("\n"))
}

/// Replays the paper's scenarios.
pub fn run(args: DemoArgs) -> CmdResult {
    let knowledge = bundled_dir(args.knowledge.as_deref());
    let domain = knowledge.join("pill-sorting");
    let scenarios = knowledge.join("../scenarios/paper");
    println!("Candor replays the paper: Wilson, Gilpin and Rabkina, \"A Knowledge Driven");
    println!("Approach to Adaptive Assistance Using Preference Reasoning and Explanation\".");
    let mind = Mind::load(&domain)?;
    for (i, name) in PARTS.iter().enumerate() {
        let about = opening_comment(&scenarios.join(format!("{name}.krf")))?;
        println!("\n{}", "=".repeat(78));
        println!("{}. {about}", i + 1);
        println!("{}", "=".repeat(78));
        play(&mind, &scenarios, name)?;
    }
    Ok(())
}

fn play(mind: &Arc<Mind>, scenarios: &Path, name: &str) -> CmdResult {
    let config = SessionConfig {
        case: scenarios.join(format!("{name}.krf")),
        db: None,
        person: "user".into(),
    };
    let mut session = Session::open(mind, &config)?;
    println!("\nThe organizer:\n{}", session.draw_grid());
    // The session plans hints without alternatives; the demo shows them too,
    // as the paper does, from the same planner over the same knowledge.
    println!("The robot plans the rest of the task, and what another preference would change:");
    for line in session.plans_with_alternatives()?.lines() {
        println!("  {line}");
    }
    let events_path = scenarios.join(format!("{name}.events.jsonl"));
    let events = std::fs::read_to_string(&events_path)
        .map_err(|e| format!("{}: {e}", events_path.display()))?;
    println!();
    for (i, line) in events.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        if let Some(person) = describe_event(line) {
            println!("{person}");
        }
        let changes_grid = line.contains("\"placed\"") || line.contains("\"removed\"");
        for action in session.handle_line(line, i + 1) {
            print_action(&action);
        }
        if changes_grid {
            println!("{}", indent(&session.draw_grid(), "        "));
        }
    }
    Ok(())
}

/// What the person did, in words, from an event line.
fn describe_event(line: &str) -> Option<String> {
    let event: Value = serde_json::from_str(line).ok()?;
    let t = event["t"].as_f64().unwrap_or(0.0);
    let text = |key: &str| event[key].as_str().unwrap_or("?").to_string();
    let said = match event["event"].as_str()? {
        "said" => format!("Person: {}", text("text")),
        "hesitated" => format!(
            "(the person hesitates for {} s)",
            event["seconds"].as_f64().unwrap_or(0.0)
        ),
        "gaze" => format!("(the person looks at the {})", text("target")),
        "placed" => format!(
            "(the person puts a {} in {} {})",
            text("med"),
            text("day"),
            text("slot")
        ),
        "removed" => format!(
            "(the person takes a {} out of {} {})",
            text("med"),
            text("day"),
            text("slot")
        ),
        _ => return None,
    };
    Some(format!("[{t:>5.1}] {said}"))
}

fn print_action(action: &Action) {
    match action {
        Action::Say {
            t,
            text,
            level,
            focus,
            point,
            ..
        } => {
            println!("[{t:>5.1}] Robot: {text}");
            let mut notes = Vec::new();
            if let Some(level) = level {
                notes.push(format!("level {level}"));
            }
            if let Some(focus) = focus {
                notes.push(format!("focus {focus}"));
            }
            if let Some(point) = point {
                notes.push(format!("points at {} {}", point.day, point.slot));
            }
            if !notes.is_empty() {
                println!("        ({})", notes.join("; "));
            }
        }
        Action::Explain {
            t,
            text,
            triples,
            trace,
        } => {
            println!("[{t:>5.1}] Robot: {text}");
            if !trace.is_empty() {
                println!("        The reasoning, with the source of each fact:");
            }
            for (fact, label) in trace {
                println!("          [{fact}, '{label}']");
            }
            if !triples.is_empty() {
                println!("        The explanation as triples: {}", triples.join(" "));
            }
        }
        Action::Point { t, point } => {
            println!("[{t:>5.1}] Robot points at {} {}.", point.day, point.slot)
        }
        Action::Confirm { t, text, term } => {
            println!("[{t:>5.1}] Robot: {text}");
            println!("        (if yes: {term})");
        }
        Action::Ask { t, text } => println!("[{t:>5.1}] Robot: {text}"),
        Action::Error { line, message } => match line {
            Some(n) => println!("        (error at event {n}: {message})"),
            None => println!("        (error: {message})"),
        },
    }
}

fn indent(text: &str, pad: &str) -> String {
    text.lines()
        .map(|l| format!("{pad}{l}"))
        .collect::<Vec<_>>()
        .join("\n")
}
