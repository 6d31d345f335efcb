//! `candor say` and `candor understand`: the dialogue layer from the command line.

use std::path::{Path, PathBuf};

use candor_dialogue::{confirm, say, understand, DialogueContext, Lexicon};
use candor_kb::read_term;

/// Where the lexicon and vocabulary are looked for when `--knowledge` is not given.
const DEFAULT_KNOWLEDGE: &str = "knowledge/pill-sorting";

/// Options for `candor say`.
#[derive(clap::Args, Debug)]
pub struct SayArgs {
    /// The action term, such as '(addPill Levodopa 3 0)', or a (prefers user …)
    /// or (correction …) term to ask back as a confirmation question.
    pub term: String,
    /// The hint level, one the lexicon has templates for: supportive,
    /// non-directive, directive, gesture or demonstration in the bundled one.
    #[arg(long, default_value = "directive")]
    pub level: String,
    /// The knowledge folder holding vocabulary.krf and lexicon.krf.
    #[arg(long)]
    pub knowledge: Option<PathBuf>,
    /// Print a JSON object with the text, level, focus and point.
    #[arg(long)]
    pub json: bool,
}

/// Options for `candor understand`.
#[derive(clap::Args, Debug)]
pub struct UnderstandArgs {
    /// What the person said.
    pub text: String,
    /// A .krf file with (robotSaid "…"), (robotTerm …) and (pillAt MED DAY SLOT) facts.
    #[arg(long)]
    pub context: Option<PathBuf>,
    /// The knowledge folder holding vocabulary.krf and lexicon.krf.
    #[arg(long)]
    pub knowledge: Option<PathBuf>,
    /// Print a JSON object instead of the act and term.
    #[arg(long)]
    pub json: bool,
}

/// The lexicon from the given knowledge folder, or the default one.
fn load_lexicon(path: Option<&Path>) -> Result<Lexicon, Box<dyn std::error::Error>> {
    let path = match path {
        Some(p) => p.to_path_buf(),
        None => {
            let here = PathBuf::from(DEFAULT_KNOWLEDGE);
            if here.exists() {
                here
            } else {
                Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("../..")
                    .join(DEFAULT_KNOWLEDGE)
            }
        }
    };
    Ok(Lexicon::load_knowledge_dir(path)?)
}

/// Runs `candor say`.
pub fn run_say(args: SayArgs) -> Result<(), Box<dyn std::error::Error>> {
    let lexicon = load_lexicon(args.knowledge.as_deref())?;
    let level = lexicon.hint_level(&args.level).ok_or_else(|| {
        let known: Vec<&str> = lexicon.hint_levels().iter().map(|l| l.as_str()).collect();
        format!(
            "unknown level {:?}: the lexicon has {}",
            args.level,
            known.join(", ")
        )
    })?;
    let term = read_term(&args.term, "<term>")?;
    if matches!(
        term.functor().map(|f| f.as_str()),
        Some("prefers" | "correction")
    ) {
        let text = confirm(&lexicon, &term)?;
        if args.json {
            let out =
                serde_json::json!({"action": "confirm", "text": text, "term": term.to_string()});
            println!("{out}");
        } else {
            println!("{text}");
        }
        return Ok(());
    }
    let said = say(&lexicon, &term, level)?;
    if args.json {
        let mut out = serde_json::json!({
            "action": "say",
            "text": said.text,
            "level": said.level.as_str(),
            "focus": said.focus.to_string(),
        });
        if let Some((day, slot)) = said.point {
            out["point"] = serde_json::json!({"day": day.as_str(), "slot": slot.as_str()});
        }
        println!("{out}");
    } else {
        println!("{}", said.text);
    }
    Ok(())
}

/// Runs `candor understand`.
pub fn run_understand(args: UnderstandArgs) -> Result<(), Box<dyn std::error::Error>> {
    let lexicon = load_lexicon(args.knowledge.as_deref())?;
    let context = match &args.context {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            DialogueContext::from_krf(&text, &path.display().to_string())?
        }
        None => DialogueContext::new(),
    };
    let got = understand(&lexicon, &args.text, &context);
    if args.json {
        let out = serde_json::json!({
            "act": got.act.name(),
            "term": got.term.to_string(),
            "facts": got.facts().iter().map(ToString::to_string).collect::<Vec<_>>(),
            "unknown": got.unknown,
            "corrections": got.corrections.iter().map(|(from, to)| serde_json::json!({"written": from, "read": to})).collect::<Vec<_>>(),
            "truncated": got.truncated,
        });
        println!("{out}");
    } else {
        println!("{}\t{}", got.act, got.term);
    }
    Ok(())
}
