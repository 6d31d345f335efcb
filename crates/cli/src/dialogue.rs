//! `candor say` and `candor understand`: the dialogue layer from the command line.

use std::path::{Path, PathBuf};

use candor_dialogue::{
    clarify, confirm, needs_clarifying, say, term_kinds, understand, DialogueContext, Lexicon,
    Placement,
};
use candor_kb::read_term;
use candor_kb::Symbol;

/// Where the lexicon and vocabulary are looked for when `--knowledge` is not given.
const DEFAULT_KNOWLEDGE: &str = "knowledge/pill-sorting";

/// Options for `candor say`.
#[derive(clap::Args, Debug)]
pub struct SayArgs {
    /// The action term, such as '(addPill Levodopa 3 0)', a (prefers user …)
    /// or (correction …) term to ask back as a confirmation question, or an
    /// (ambiguous …) or (unknownMedication "…") term to clarify.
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
    #[arg(required_unless_present = "kinds")]
    pub text: Option<String>,
    /// A .krf file with (robotSaid "…"), (robotTerm …), (pillAt MED DAY SLOT)
    /// and (personHandled MED DAY SLOT) facts.
    #[arg(long)]
    pub context: Option<PathBuf>,
    /// The pill the person just placed or removed, as 'MED DAY SLOT'
    /// (such as 'Levodopa Wednesday morning'): the focus of "it".
    #[arg(long, value_name = "MED DAY SLOT")]
    pub handled: Option<String>,
    /// List every kind of term the understander can emit (act, rule,
    /// predicates) instead of understanding a text.
    #[arg(long)]
    pub kinds: bool,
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
    if needs_clarifying(&lexicon, &term) {
        let text = clarify(&lexicon, &term)?;
        if args.json {
            let out = serde_json::json!({"action": "ask", "text": text, "term": term.to_string()});
            println!("{out}");
        } else {
            println!("{text}");
        }
        return Ok(());
    }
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
    if args.kinds {
        print_kinds(&lexicon, args.json);
        return Ok(());
    }
    let mut context = match &args.context {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            DialogueContext::from_krf(&text, &path.display().to_string())?
        }
        None => DialogueContext::new(),
    };
    if let Some(handled) = &args.handled {
        context = context.after_handling(read_placement(&lexicon, handled)?);
    }
    let text = args.text.as_deref().unwrap_or_default();
    let got = understand(&lexicon, text, &context);
    // What the robot would say back to a name it does not know or a question it must ask.
    let clarification = needs_clarifying(&lexicon, &got.term)
        .then(|| clarify(&lexicon, &got.term))
        .transpose()?;
    if args.json {
        let mut out = serde_json::json!({
            "act": got.act.name(),
            "term": got.term.to_string(),
            "rule": got.rule.map(|r| r.as_str()),
            "facts": got.facts().iter().map(ToString::to_string).collect::<Vec<_>>(),
            "unknown": got.unknown,
            "corrections": got.corrections.iter().map(|(from, to)| serde_json::json!({"written": from, "read": to})).collect::<Vec<_>>(),
            "truncated": got.truncated,
        });
        if let Some(text) = &clarification {
            out["clarify"] = serde_json::json!(text);
        }
        println!("{out}");
    } else {
        println!("{}\t{}", got.act, got.term);
        if let Some(text) = clarification {
            println!("clarify\t{text}");
        }
    }
    Ok(())
}

/// `--handled 'Levodopa Wednesday morning'`: a medication, day and slot the lexicon knows.
fn read_placement(lexicon: &Lexicon, text: &str) -> Result<Placement, String> {
    match text.split_whitespace().collect::<Vec<_>>()[..] {
        [med, day, slot] => {
            let (med, day, slot) = (Symbol::new(med), Symbol::new(day), Symbol::new(slot));
            let unknown = |what: &str, name: Symbol| {
                format!("--handled {text:?}: the lexicon has no {what} {}", name.as_str())
            };
            if !lexicon.meds_looking(None, None).contains(&med) {
                return Err(unknown("medication", med));
            }
            if lexicon.day_index(day).is_none() {
                return Err(unknown("day", day));
            }
            if lexicon.slot_index(slot).is_none() {
                return Err(unknown("time of day", slot));
            }
            Ok(Placement { med, day, slot })
        }
        _ => Err(format!(
            "--handled {text:?}: give the medication, day and slot, such as 'Levodopa Wednesday morning'"
        )),
    }
}

/// `candor understand --kinds`: one line (or JSON object) per term kind.
fn print_kinds(lexicon: &Lexicon, json: bool) {
    for kind in term_kinds(lexicon) {
        let rule = kind.rule.map_or("-", |r| r.as_str());
        let predicates: Vec<&str> = kind.predicates.iter().map(|p| p.as_str()).collect();
        if json {
            let out = serde_json::json!({"act": kind.act.name(), "rule": kind.rule.map(|r| r.as_str()), "predicates": predicates});
            println!("{out}");
        } else {
            println!("{}\t{rule}\t{}", kind.act, predicates.join(" "));
        }
    }
}
