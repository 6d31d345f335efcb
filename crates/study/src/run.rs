//! A study run: every person through every week under every arm, in
//! parallel over people, deterministic for a seed whatever the thread count.

use std::path::{Path, PathBuf};

use candor_kb::{read_knowledge, Statement, Term};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::agent::Mind;
use crate::arms::{stated, Arm, Counter};
use crate::case::case_text;
use crate::error::{io, StudyError};
use crate::formulary::Formulary;
use crate::organizer::Organizer;
use crate::person::{person_rng, Person, StepEffects};
use crate::population::Population;
use crate::simulate::{play_week, WeekRecord, WeekSetup};
use crate::utterances::Grammar;

/// What a study is asked to do.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StudyConfig {
    /// How many people.
    pub people: usize,
    /// How many weeks each.
    pub weeks: usize,
    /// The seed every person's draws come from.
    pub seed: u64,
    /// The arms, by name.
    pub arms: Vec<String>,
    /// Sightings the frequency baseline needs before it adopts a preference.
    pub k: usize,
    /// The knowledge folder holding `pill-sorting/` and `study/`.
    pub knowledge: PathBuf,
    /// Worker threads (0: one per core).
    #[serde(skip)]
    pub threads: usize,
    /// Show a progress bar (on a terminal).
    #[serde(skip)]
    pub progress: bool,
}

/// The knowledge a study reads once: formulary, population, grammar, the
/// agent's assistance levels, and the agent.
pub struct StudyKnowledge {
    /// The medications.
    pub formulary: Formulary,
    /// The distributions.
    pub population: Population,
    /// What people say.
    pub grammar: Grammar,
    /// Assistance level names with ranks, from the agent's knowledge.
    pub levels: Vec<(String, usize)>,
    /// What each plan step a hint names does to the organizer, from the
    /// agent's vocabulary, so that the person reads every kind of hint.
    pub step_effects: StepEffects,
    /// The agent.
    pub mind: Mind,
}

impl StudyKnowledge {
    /// Reads `knowledge/study/` and opens the agent on `knowledge/pill-sorting/`.
    pub fn load(knowledge: &Path) -> Result<StudyKnowledge, StudyError> {
        let study = knowledge.join("study");
        let domain = knowledge.join("pill-sorting");
        let formulary = Formulary::load(&study.join("formulary.krf"))?;
        let population = Population::load(&study.join("population.krf"))?;
        population.check_complete()?;
        for name in population.cohort_medications.iter() {
            if formulary.get(name).is_none() {
                return Err(StudyError::Usage(format!(
                    "population: cohort medication {name} is not in the formulary"
                )));
            }
        }
        let grammar = Grammar::load(&study.join("utterances.krf"))?;
        let mut levels = Vec::new();
        for (name, rank) in domain_facts(&domain.join("assistance.krf"), "assistanceLevel")? {
            if let (Term::Sym(name), Term::Int(rank)) = (name, rank) {
                levels.push((name.as_str().to_owned(), rank.max(0) as usize));
            }
        }
        let mut step_effects = StepEffects::default();
        for (step, effect) in domain_facts(&domain.join("vocabulary.krf"), "gridAction")? {
            if let (Term::Sym(step), Term::Sym(effect)) = (step, effect) {
                step_effects.insert(step.as_str(), effect.as_str() == "add");
            }
        }
        let mind = Mind::new(&domain).map_err(|source| StudyError::Agent {
            person: 0,
            week: 0,
            source: Box::new(source),
        })?;
        Ok(StudyKnowledge {
            formulary,
            population,
            grammar,
            levels,
            step_effects,
            mind,
        })
    }
}

/// The arguments of the two-place `predicate` facts of an agent knowledge file.
fn domain_facts(path: &Path, predicate: &str) -> Result<Vec<(Term, Term)>, StudyError> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    let mut facts = Vec::new();
    for item in read_knowledge(&text, &path.display().to_string())? {
        if let Statement::Fact(term) = item.statement {
            if term.functor().map(|f| f.as_str()) == Some(predicate) {
                if let [a, b] = term.args() {
                    facts.push((a.clone(), b.clone()));
                }
            }
        }
    }
    Ok(facts)
}

/// The pills already in place when a week starts partly filled: the first
/// medication of the prescription, sorted the person's way.
pub fn prefilled(person: &Person, week: usize, seed: u64) -> Organizer {
    let mut rng = person_rng(seed, person.index, 64 + week as u64);
    let mut o = Organizer::new();
    if !person.starts_partly_filled(&mut rng) {
        return o;
    }
    if let Some(first) = person.prescription.first() {
        for (m, d, s) in person.steps(week) {
            if m == first.name {
                o.add(&m, d, s);
            }
        }
    }
    o
}

/// Where a run keeps its working files.
pub struct RunDirs {
    /// Case files.
    pub cases: PathBuf,
    /// User databases.
    pub users: PathBuf,
}

/// Plays one person through weeks 1..=`last` under `arm`; the transcript is
/// kept for week `transcript_week`.
pub fn play_person(
    knowledge: &StudyKnowledge,
    config: &StudyConfig,
    dirs: &RunDirs,
    arm: Arm,
    index: usize,
    last: usize,
    transcript_week: Option<usize>,
) -> Result<Vec<WeekRecord>, StudyError> {
    let person = Person::draw(
        config.seed,
        index,
        config.weeks,
        &knowledge.formulary,
        &knowledge.population,
    )?;
    let mut counter = Counter::new(config.k);
    let mut records = Vec::new();
    let db = dirs.users.join(format!("{}.sqlite", person.name));
    for week in 1..=last {
        let organizer = prefilled(&person, week, config.seed);
        let given = stated(arm, &person, &counter);
        let case_path = dirs.cases.join(format!("{}-w{week}.krf", person.name));
        let setup = WeekSetup {
            mind: &knowledge.mind,
            grammar: &knowledge.grammar,
            levels: &knowledge.levels,
            step_effects: &knowledge.step_effects,
            seed: config.seed,
            arm: arm.name(),
            case_path: &case_path,
            case_text: case_text(&person, week, &given, &organizer, &knowledge.population),
            db: arm.remembers().then_some(db.as_path()),
            keep_transcript: transcript_week == Some(week),
        };
        let record = play_week(&setup, &person, week, organizer.total() > 0)?;
        for term in &record.confirmed_terms {
            counter.saw(term);
        }
        records.push(record);
    }
    Ok(records)
}

/// Runs the study; records come back ordered by arm, person and week.
pub fn run_study(
    knowledge: &StudyKnowledge,
    config: &StudyConfig,
    work: &Path,
) -> Result<Vec<WeekRecord>, StudyError> {
    let arms: Vec<Arm> = config
        .arms
        .iter()
        .map(|a| Arm::parse(a))
        .collect::<Result<_, _>>()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(config.threads)
        .build()
        .map_err(|e| StudyError::Usage(format!("cannot start worker threads: {e}")))?;
    let bar = if config.progress {
        let bar = ProgressBar::with_draw_target(
            Some((config.people * arms.len()) as u64),
            ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = ProgressStyle::with_template(
            "{msg:>10} [{bar:40}] {pos}/{len} people-arms, {per_sec}, eta {eta}",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar
    } else {
        ProgressBar::hidden()
    };
    let mut all = Vec::new();
    for arm in arms {
        bar.set_message(arm.name());
        let dirs = RunDirs {
            cases: work.join("cases").join(arm.name()),
            users: work.join("users").join(arm.name()),
        };
        for dir in [&dirs.cases, &dirs.users] {
            if dir.exists() {
                std::fs::remove_dir_all(dir).map_err(io(dir))?;
            }
            std::fs::create_dir_all(dir).map_err(io(dir))?;
        }
        let per_person: Vec<Result<Vec<WeekRecord>, StudyError>> = pool.install(|| {
            (0..config.people)
                .into_par_iter()
                .map(|index| {
                    let out = play_person(knowledge, config, &dirs, arm, index, config.weeks, None);
                    bar.inc(1);
                    out
                })
                .collect()
        });
        for records in per_person {
            all.extend(records?);
        }
    }
    bar.finish_and_clear();
    Ok(all)
}
