//! `candor prefs`: a person's preferences and where they came from, and
//! forgetting one through truth maintenance.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{SystemTime, UNIX_EPOCH};

use candor_kb::{read_term, Context};
use candor_prefs::{FileStore, PrefsKnowledge, Provenance, Reasoner, DOMAIN_FILES};

use crate::knowledge::bundled_dir;

/// The `candor prefs` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum PrefsCommand {
    /// List a person's preferences, each with its source and why it is held.
    Show {
        /// The person.
        #[arg(long)]
        user: String,
        /// The preference store (default: $XDG_DATA_HOME/candor/prefs.krf).
        #[arg(long)]
        db: Option<PathBuf>,
        /// The knowledge folder (default: the bundled one).
        #[arg(long)]
        knowledge: Option<PathBuf>,
        /// Also list retired preferences.
        #[arg(long)]
        history: bool,
    },
    /// Forget one preference; print what was withdrawn with it and must be re-planned.
    Forget {
        /// The person.
        #[arg(long)]
        user: String,
        /// The preference, such as '(prefers user (sortOrder byDay))'.
        pref: String,
        /// The preference store (default: $XDG_DATA_HOME/candor/prefs.krf).
        #[arg(long)]
        db: Option<PathBuf>,
        /// The knowledge folder (default: the bundled one).
        #[arg(long)]
        knowledge: Option<PathBuf>,
        /// A .krf file of the week's facts (medications, calendar), to see what rested on the preference.
        #[arg(long)]
        week: Option<PathBuf>,
    },
}

fn store_path(db: Option<PathBuf>) -> Result<PathBuf, Box<dyn std::error::Error>> {
    if let Some(db) = db {
        return Ok(db);
    }
    let data = std::env::var_os("XDG_DATA_HOME")
        .filter(|d| !d.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")))
        .ok_or("no --db given and neither XDG_DATA_HOME nor HOME is set")?;
    Ok(data.join("candor").join("prefs.krf"))
}

fn domain(dir: Option<&Path>) -> Result<Arc<Context>, Box<dyn std::error::Error>> {
    let dir = bundled_dir(dir).join("pill-sorting");
    let mut kb = Context::new();
    for file in DOMAIN_FILES {
        kb.load_file(dir.join(file))?;
    }
    Ok(Arc::new(kb))
}

fn now() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// Runs a `candor prefs` subcommand.
pub fn run(cmd: PrefsCommand) -> Result<(), Box<dyn std::error::Error>> {
    match cmd {
        PrefsCommand::Show {
            user,
            db,
            knowledge,
            history,
        } => {
            let kb = domain(knowledge.as_deref())?;
            let store = FileStore::open(store_path(db)?)?;
            let reasoner = Reasoner::new(PrefsKnowledge::from_context(kb)?, store);
            let records = if history {
                candor_prefs::PreferenceStore::history(reasoner.store(), &user)?
            } else {
                reasoner.preferences(&user)?
            };
            if records.is_empty() {
                println!("{user} has no preferences");
            }
            let now = now();
            for record in records {
                let detail = match &record.provenance {
                    Provenance::Analogy { case, score } => {
                        format!("analogy, case {case}, score {score:.2}")
                    }
                    p => p.kind().to_owned(),
                };
                let state = if record.is_current() {
                    ""
                } else {
                    " (retired)"
                };
                println!(
                    "{} [{}] {detail}{state}",
                    record.term,
                    record.source_label()
                );
                if record.is_current() {
                    println!("  {}", reasoner.explain(&user, &record.term, now)?.text);
                }
            }
            Ok(())
        }
        PrefsCommand::Forget {
            user,
            pref,
            db,
            knowledge,
            week,
        } => {
            let preference = read_term(&pref, "<preference>")?;
            let kb = domain(knowledge.as_deref())?;
            let mut facts = Context::child(&kb);
            if let Some(week) = &week {
                facts.load_file(week)?;
            }
            let store = FileStore::open(store_path(db)?)?;
            let mut reasoner = Reasoner::new(PrefsKnowledge::from_context(kb)?, store);
            let forgetting = reasoner.forget(&user, &preference, &Arc::new(facts), now())?;
            println!("forgot {preference}");
            for fact in &forgetting.withdrawn {
                println!("withdrawn {fact}");
            }
            for fact in &forgetting.replan {
                println!("re-plan {fact}");
            }
            Ok(())
        }
    }
}
