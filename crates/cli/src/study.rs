//! `candor study`: runs the simulated-user study, or replays one person's
//! week of a study as a transcript.

use std::io::IsTerminal;
use std::path::PathBuf;

use candor_study::{replay, saved_record, study, StudyConfig};
use clap::Args;

use crate::knowledge::bundled_dir;
use crate::CmdResult;

/// Options of `candor study`.
#[derive(Args, Debug)]
pub struct StudyArgs {
    /// How many simulated people.
    #[arg(long, default_value_t = 1000)]
    pub people: usize,
    /// How many weeks each.
    #[arg(long, default_value_t = 4)]
    pub weeks: usize,
    /// The seed every person is drawn from.
    #[arg(long, default_value_t = 7)]
    pub seed: u64,
    /// The arms, comma-separated: candor, no-memory, frequency, oracle.
    #[arg(long, default_value = "candor,no-memory,frequency,oracle")]
    pub arms: String,
    /// Sightings the frequency baseline needs before it adopts a preference.
    #[arg(long, default_value_t = 3)]
    pub k: usize,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Where the results, summary, report and plots go.
    #[arg(long, default_value = "study-out")]
    pub out: PathBuf,
    /// The knowledge folder (default: the repository's knowledge/).
    #[arg(long)]
    pub knowledge: Option<PathBuf>,
    /// Print a person's week of a finished study as a transcript.
    #[arg(long, num_args = 3, value_names = ["DIR", "PERSON", "WEEK"])]
    pub replay: Option<Vec<String>>,
    /// The arm to replay.
    #[arg(long, default_value = "candor")]
    pub arm: String,
}

/// Runs `candor study`.
pub fn run(args: StudyArgs) -> CmdResult {
    if let Some(replay_args) = &args.replay {
        let [dir, person, week] = replay_args.as_slice() else {
            return Err("--replay takes DIR PERSON WEEK".into());
        };
        let person: usize = person
            .parse()
            .map_err(|_| format!("--replay: PERSON must be a number, not {person:?}"))?;
        let week: usize = week
            .parse()
            .map_err(|_| format!("--replay: WEEK must be a number, not {week:?}"))?;
        let dir = PathBuf::from(dir);
        let record = replay(&dir, &args.arm, person, week)?;
        for line in &record.transcript {
            println!("{line}");
        }
        println!("row: {}", candor_study::report::csv_row(&record));
        match saved_record(&dir, &args.arm, person, week)? {
            Some(saved) if saved.comparable() == record.comparable() => {
                println!("the replay reproduces the study's row")
            }
            Some(_) => println!("the replay DIFFERS from the study's row"),
            None => println!("the study has no row for this person and week"),
        }
        return Ok(());
    }
    let config = StudyConfig {
        people: args.people,
        weeks: args.weeks,
        seed: args.seed,
        arms: candor_study::arms::Arm::parse_list(&args.arms)?
            .iter()
            .map(|a| a.name().to_owned())
            .collect(),
        k: args.k,
        knowledge: bundled_dir(args.knowledge.as_deref()),
        threads: args.threads,
        progress: std::io::stderr().is_terminal(),
    };
    let (summary, _) = study(&config, &args.out)?;
    println!(
        "{} people x {} weeks x {} arms in {:.1} s: {:.1} people-weeks per second",
        config.people,
        config.weeks,
        config.arms.len(),
        summary.wall_seconds,
        summary.people_weeks_per_second
    );
    println!("arm         unsafe  incorrect  faithful  one-shot  understood  corrections/week");
    for arm in &config.arms {
        if let Some(s) = summary.arms.get(arm) {
            let weeks: Vec<String> = s
                .corrections_per_week
                .iter()
                .map(|c| format!("{c:.2}"))
                .collect();
            println!(
                "{arm:<11} {:>6}  {:>9}  {:>7.1}%  {:>7.1}%  {:>9.1}%  {}",
                s.unsafe_hints,
                s.incorrect_organizers,
                100.0 * s.faithfulness,
                100.0 * s.one_shot_learned,
                100.0 * s.understanding_accuracy,
                weeks.join(" ")
            );
        }
    }
    println!("wrote {}", args.out.join("report.html").display());
    Ok(())
}
