//! The `candor` command.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod commonsense;

/// The mind of a socially assistive robot for sorting pills.
#[derive(Parser)]
#[command(name = "candor", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Commonsense knowledge: build an index from ConceptNet and WordNet, look concepts up.
    #[command(subcommand)]
    Commonsense(commonsense::CommonsenseCommand),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Commonsense(cmd) => commonsense::run(cmd),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("candor: {e}");
            ExitCode::FAILURE
        }
    }
}
