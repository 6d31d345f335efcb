//! `candor prefs`: a person's preferences and where they came from, and
//! forgetting one through truth maintenance.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{SystemTime, UNIX_EPOCH};

use candor_agent::store::{default_path, UserStore};
use candor_kb::{read_term, Context, KnowledgeDir};
use candor_prefs::{FileStore, PreferenceStore, PrefsKnowledge, Provenance, Reasoner};

use crate::knowledge::bundled_dir;

/// The `candor prefs` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum PrefsCommand {
    /// List a person's preferences, each with its source and why it is held.
    Show {
        /// The person's name in the user database.
        #[arg(long = "person", alias = "user", value_name = "PERSON")]
        user: String,
        /// The user database, as `candor run` and `chat` use it (default:
        /// $XDG_DATA_HOME/candor/users.db); a `.krf` file is read as a
        /// candor-prefs file store.
        #[arg(long)]
        db: Option<PathBuf>,
        /// The knowledge folder (default: the bundled one).
        #[arg(long)]
        knowledge: Option<PathBuf>,
        /// Also list retired preferences.
        #[arg(long)]
        history: bool,
    },
    /// Forget one preference, the cases that showed it and what was inferred
    /// from them; print all that, what was withdrawn with it and what must be re-planned.
    Forget {
        /// The person's name in the user database.
        #[arg(long = "person", alias = "user", value_name = "PERSON")]
        user: String,
        /// The preference, such as '(prefers user (sortOrder byDay))'.
        pref: String,
        /// The user database (default: $XDG_DATA_HOME/candor/users.db); a
        /// `.krf` file is read as a candor-prefs file store.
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
    match db {
        Some(db) => Ok(db),
        None => {
            Ok(default_path().ok_or("no --db given and neither XDG_DATA_HOME nor HOME is set")?)
        }
    }
}

/// What a subcommand's body gives: a value, or one error to print.
type CmdOutcome<T> = Result<T, Box<dyn std::error::Error>>;

/// Runs `body` on a reasoner over the store at `path`: the user database
/// (a file or a `postgres://` URL), or a candor-prefs `.krf` file store. A
/// user database that does not exist is an error: these commands never
/// create one.
fn with_store<T>(
    path: &Path,
    knowledge: PrefsKnowledge,
    body: &mut dyn FnMut(&mut dyn ReasonerOps) -> CmdOutcome<T>,
) -> CmdOutcome<T> {
    if path.extension().is_some_and(|e| e == "krf") {
        body(&mut Reasoner::new(knowledge, FileStore::open(path)?))
    } else {
        body(&mut Reasoner::new(
            knowledge,
            UserStore::open_existing(path)?,
        ))
    }
}

/// What the subcommands ask of a reasoner, whatever its store.
trait ReasonerOps {
    fn records(
        &self,
        user: &str,
        history: bool,
    ) -> Result<Vec<candor_prefs::PreferenceRecord>, candor_prefs::PrefsError>;
    fn explain_text(
        &self,
        user: &str,
        term: &candor_kb::Term,
        now: f64,
    ) -> Result<String, candor_prefs::PrefsError>;
    fn forget_pref(
        &mut self,
        user: &str,
        term: &candor_kb::Term,
        facts: &Arc<Context>,
        now: f64,
    ) -> Result<candor_prefs::Forgetting, candor_prefs::PrefsError>;
}

impl<S: PreferenceStore> ReasonerOps for Reasoner<S> {
    fn records(
        &self,
        user: &str,
        history: bool,
    ) -> Result<Vec<candor_prefs::PreferenceRecord>, candor_prefs::PrefsError> {
        if history {
            self.store().history(user)
        } else {
            self.preferences(user)
        }
    }

    fn explain_text(
        &self,
        user: &str,
        term: &candor_kb::Term,
        now: f64,
    ) -> Result<String, candor_prefs::PrefsError> {
        Ok(self.explain(user, term, now)?.text)
    }

    fn forget_pref(
        &mut self,
        user: &str,
        term: &candor_kb::Term,
        facts: &Arc<Context>,
        now: f64,
    ) -> Result<candor_prefs::Forgetting, candor_prefs::PrefsError> {
        self.forget(user, term, facts, now)
    }
}

fn domain(dir: Option<&Path>) -> Result<Arc<Context>, Box<dyn std::error::Error>> {
    let dir = bundled_dir(dir).join("pill-sorting");
    Ok(Arc::new(
        KnowledgeDir::open(dir)?.context(&[candor_prefs::KNOWLEDGE_ROLE])?,
    ))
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
            let path = store_path(db)?;
            with_store(&path, PrefsKnowledge::from_context(kb)?, &mut |reasoner| {
                let records = reasoner.records(&user, history)?;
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
                        println!("  {}", reasoner.explain_text(&user, &record.term, now)?);
                    }
                }
                Ok(())
            })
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
            let path = store_path(db)?;
            let facts = Arc::new(facts);
            let forgetting =
                with_store(&path, PrefsKnowledge::from_context(kb)?, &mut |reasoner| {
                    Ok(reasoner.forget_pref(&user, &preference, &facts, now())?)
                })?;
            println!("forgot {preference}");
            for case in &forgetting.cases {
                println!("forgot case {case}");
            }
            for inferred in &forgetting.inferred {
                println!("forgot inferred {inferred}");
            }
            for (other, inferred) in &forgetting.inferred_for_others {
                println!("forgot inferred for {other} {inferred}");
            }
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
