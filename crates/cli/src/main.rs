//! The `candor` command: the one entry point to Candor's knowledge base,
//! planner, explanations and robot mind, for people and for scripts.

mod commonsense;
mod demo;
mod kb;
mod knowledge;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("candor: {error}");
            ExitCode::FAILURE
        }
    }
}
