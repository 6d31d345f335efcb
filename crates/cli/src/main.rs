//! The `candor` command.

mod dialogue;

use clap::{Parser, Subcommand};

/// Candor: the mind of a socially assistive robot for pill sorting.
#[derive(Parser, Debug)]
#[command(name = "candor", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Say a robot action term as a hint at an assistance level.
    Say(dialogue::SayArgs),
    /// Understand what the person said as a dialogue act with a term.
    Understand(dialogue::UnderstandArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Say(args) => dialogue::run_say(args),
        Command::Understand(args) => dialogue::run_understand(args),
    };
    if let Err(error) = result {
        eprintln!("candor: {error}");
        std::process::exit(1);
    }
}
