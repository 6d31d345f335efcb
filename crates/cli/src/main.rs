//! The `candor` command: the one entry point to Candor's knowledge base,
//! planner, commonsense, analogy, language and robot mind, for people and
//! for scripts.

mod analogy;
mod chat;
mod check;
mod commonsense;
mod demo;
mod dialogue;
mod explain;
mod kb;
mod knowledge;
mod plan;
mod prefs;
mod run;
mod serve;
mod study;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

// Forward chaining allocates many small terms and justifications; mimalloc
// handles that load faster than the system allocator.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// What a subcommand returns: an error is printed as one message.
type CmdResult = Result<(), Box<dyn std::error::Error>>;

#[derive(Parser)]
#[command(
    name = "candor",
    version,
    about = "The reasoning mind of a socially assistive robot for pill sorting"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Replay the paper's worked example, with every answer's proof.
    Demo(demo::DemoArgs),
    /// Query, explain and forward-chain knowledge files.
    #[command(subcommand)]
    Kb(kb::KbCommand),
    /// Commonsense knowledge: build an index from ConceptNet and WordNet, look concepts up.
    #[command(subcommand)]
    Commonsense(commonsense::CommonsenseCommand),
    /// Match, retrieve and generalize cases by analogy (SME, MAC/FAC, SAGE).
    #[command(subcommand)]
    Analogy(analogy::AnalogyCommand),
    /// Say a robot action term as a hint at an assistance level.
    Say(dialogue::SayArgs),
    /// Understand what the person said as a dialogue act with a term.
    Understand(dialogue::UnderstandArgs),
    /// Play a JSON-lines event script through the robot mind and print its actions.
    Run(run::RunArgs),
    /// Check a case file against the knowledge: every mistake with its file:line:col.
    Check(check::CheckArgs),
    /// Talk with the robot while sorting, in the terminal.
    Chat(chat::ChatArgs),
    /// Plan with the HTN planner: SHOP3 or HDDL files, or the pill-sorting knowledge folder.
    Plan(plan::PlanArgs),
    /// Explain why a query holds: ranked chains of reasons with their sources, and English.
    Explain(explain::ExplainArgs),
    /// A person's preferences: list them with their sources, forget one.
    #[command(subcommand)]
    Prefs(prefs::PrefsCommand),
    /// Run the service: sessions over WebSocket and rosbridge, the REST API; or manage its tokens.
    Serve(serve::ServeArgs),
    /// Run the simulated-user study, or replay one person's week of it.
    Study(study::StudyArgs),
}

fn main() -> ExitCode {
    // Output piped into `head` should end the program quietly, as other
    // command-line tools do, not panic on a broken pipe.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Demo(args) => demo::run(args),
        Command::Kb(cmd) => kb::run(cmd),
        Command::Commonsense(cmd) => commonsense::run(cmd),
        Command::Analogy(cmd) => analogy::run(cmd),
        Command::Say(args) => dialogue::run_say(args),
        Command::Understand(args) => dialogue::run_understand(args),
        Command::Run(args) => run::run(args),
        Command::Check(args) => check::run(args),
        Command::Chat(args) => chat::run(args),
        Command::Plan(args) => plan::run(args),
        Command::Explain(args) => explain::run(args),
        Command::Prefs(cmd) => prefs::run(cmd),
        Command::Serve(args) => serve::run(args),
        Command::Study(args) => study::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("candor: {error}");
            ExitCode::FAILURE
        }
    }
}
