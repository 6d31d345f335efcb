//! `candor demo`: the paper's worked example, end to end.

use std::path::PathBuf;

use candor_kb::read_term;
use clap::Args;

use crate::kb::print_answers;
use crate::knowledge::{bundled_dir, load};
use crate::CmdResult;

/// Options of `candor demo`.
#[derive(Args)]
pub struct DemoArgs {
    /// The knowledge folder (default: the repository's knowledge/).
    #[arg(long)]
    knowledge: Option<PathBuf>,
}

/// Loads the pill-sorting knowledge and the paper's state8 case, and answers
/// the paper's beforeActivity query with proofs.
pub fn run(args: DemoArgs) -> CmdResult {
    let knowledge = bundled_dir(args.knowledge.as_deref());
    let case = knowledge.join("../scenarios/paper/state8.krf");
    let kb = load(&[knowledge.join("pill-sorting"), case])?;
    println!("Candor: the paper's proof of concept (state8)");
    println!("Vitamin D is sorted; physical therapy Wednesday 1pm, dance class Friday 8pm;");
    println!("the person prefers Levodopa one slot before an activity.\n");
    let goal = read_term("(beforeActivity ?pill ?day ?slot ?activity)", "<demo>")?;
    println!("Query: {goal}\n");
    print_answers(&goal, &kb.query(&goal)?);
    Ok(())
}
