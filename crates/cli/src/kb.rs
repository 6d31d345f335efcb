//! `candor kb`: query, why and derive over knowledge files.

use std::path::PathBuf;

use std::time::{Duration, Instant};

use candor_kb::{read_term, Answer, Justified, Limits, Proof, QueryOptions, Step, Term};
use clap::{Args, Subcommand};
use serde_json::{json, Value};

use crate::knowledge::load;
use crate::CmdResult;

/// The `kb` subcommands.
#[derive(Subcommand)]
pub enum KbCommand {
    /// Answer a query by backward chaining, printing each answer with its proof.
    Query {
        /// Knowledge files or folders of .krf files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The goal, such as '(beforeActivity ?pill ?day ?slot ?activity)'.
        #[arg(long)]
        query: String,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Say why a fact holds (after forward chaining), or which premise is missing.
    Why {
        /// Knowledge files or folders of .krf files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The fact, such as '(path a d)'.
        #[arg(long)]
        fact: String,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Forward-chain to a fixpoint and print every derived fact with its justification.
    Derive {
        /// Knowledge files or folders of .krf files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        /// Print only how many facts were derived.
        #[arg(long)]
        summary: bool,
        #[command(flatten)]
        limits: LimitArgs,
    },
}

/// How far reasoning may go before it stops with an error naming the limit
/// and the rule that was growing (defaults: candor_kb::Limits).
#[derive(Args, Debug, Clone)]
pub struct LimitArgs {
    /// Stop after this many seconds (default 60).
    #[arg(long, value_name = "SECONDS")]
    time_limit: Option<f64>,
    /// Stop after trying this many goals (default 200000000).
    #[arg(long, value_name = "N")]
    step_limit: Option<u64>,
    /// Stop after deriving (or tabling) this many facts (default 10000000).
    #[arg(long, value_name = "N")]
    fact_limit: Option<usize>,
    /// Stop when the process uses this many megabytes (default 8192).
    #[arg(long, value_name = "MB")]
    memory_limit: Option<u64>,
    /// Stop when rules nest this deeply (default 2000).
    #[arg(long, value_name = "N")]
    depth_limit: Option<usize>,
}

impl LimitArgs {
    /// The limits given, the others at their defaults.
    fn limits(&self) -> Result<Limits, String> {
        let mut limits = Limits::default();
        if let Some(seconds) = self.time_limit {
            limits.time = Duration::try_from_secs_f64(seconds).map_err(|_| {
                format!("--time-limit {seconds}: give a number of seconds, 0 or more")
            })?;
        }
        if let Some(steps) = self.step_limit {
            limits.steps = steps;
        }
        if let Some(facts) = self.fact_limit {
            limits.facts = facts;
        }
        if let Some(mb) = self.memory_limit {
            limits.memory = mb.saturating_mul(1 << 20);
        }
        if let Some(depth) = self.depth_limit {
            limits.depth = depth;
        }
        Ok(limits)
    }
}

/// `limits` with the time already spent since `start` taken off, so that two
/// stages of one command share one time limit.
fn remaining(limits: &Limits, start: Instant) -> Limits {
    Limits {
        time: limits.time.saturating_sub(start.elapsed()),
        ..limits.clone()
    }
}

/// Runs a `kb` subcommand.
pub fn run(cmd: KbCommand) -> CmdResult {
    match cmd {
        KbCommand::Query {
            files,
            query,
            json,
            limits,
        } => {
            let limits = limits.limits()?;
            let kb = load(&files)?;
            let goal = read_term(&query, "--query")?;
            let options = QueryOptions {
                limits,
                ..QueryOptions::default()
            };
            let answers = kb.query_with(&goal, &options)?;
            if json {
                let list: Vec<Value> = answers.iter().map(answer_json).collect();
                println!(
                    "{}",
                    serde_json::to_string_pretty(
                        &json!({ "query": goal.to_string(), "answers": list })
                    )?
                );
            } else {
                print_answers(&goal, &answers);
            }
        }
        KbCommand::Why {
            files,
            fact,
            json,
            limits,
        } => {
            let limits = limits.limits()?;
            let start = Instant::now();
            let mut kb = load(&files)?;
            let fact = read_term(&fact, "--fact")?;
            kb.derive_with(&limits)?;
            match kb.why_with(&fact, &remaining(&limits, start))? {
                Some(justified) if json => {
                    println!(
                        "{}",
                        serde_json::to_string_pretty(
                            &json!({ "fact": fact.to_string(), "holds": true, "why": justified_json(&justified) })
                        )?
                    )
                }
                Some(justified) => {
                    let mut text = String::new();
                    justified.write_tree(&mut text, 0)?;
                    print!("{text}");
                }
                None => {
                    let why_not = kb.why_not_with(&fact, &remaining(&limits, start))?;
                    if json {
                        let detail = why_not.as_ref().map(|w| {
                            json!({ "failed": w.failed.to_string(), "reason": w.reason,
                                    "chain": w.chain.iter().map(Term::to_string).collect::<Vec<_>>() })
                        });
                        println!(
                            "{}",
                            serde_json::to_string_pretty(
                                &json!({ "fact": fact.to_string(), "holds": false, "why_not": detail })
                            )?
                        );
                    } else if let Some(w) = why_not {
                        println!("{fact} does not hold: {}", w.reason);
                        for (depth, goal) in w.chain.iter().enumerate() {
                            println!("{}{goal}", "  ".repeat(depth + 1));
                        }
                    }
                }
            }
        }
        KbCommand::Derive {
            files,
            json,
            summary,
            limits,
        } => {
            let limits = limits.limits()?;
            let mut kb = load(&files)?;
            let report = kb.derive_with(&limits)?;
            if !json {
                for rule in &report.backward_only {
                    eprintln!("left to backward chaining: {rule}");
                }
            }
            if summary {
                println!(
                    "{} facts derived in {} rounds",
                    report.derived, report.rounds
                );
                // The process ends here: freeing every fact one by one would
                // only delay the exit, and the system reclaims the memory anyway.
                std::mem::forget(kb);
                return Ok(());
            }
            let derived = kb.derived_facts();
            if json {
                let list: Vec<Value> = derived
                    .iter()
                    .map(|(fact, justifications)| {
                        json!({
                            "fact": fact.to_string(),
                            "justifications": justifications.iter().map(|j| json!({
                                "rule": j.rule.origin.clone().unwrap_or_else(|| j.rule.to_string()),
                                "premises": j.premises.iter().filter_map(|p| kb.fact(*p).map(|(t, _)| t.to_string())).collect::<Vec<_>>(),
                                "absent": j.absent.iter().map(Term::to_string).collect::<Vec<_>>(),
                            })).collect::<Vec<_>>(),
                        })
                    })
                    .collect();
                println!(
                    "{}",
                    serde_json::to_string_pretty(
                        &json!({ "derived": report.derived, "rounds": report.rounds,
                                 "backward_only": report.backward_only, "facts": list })
                    )?
                );
            } else {
                for (fact, justifications) in &derived {
                    println!("{fact}");
                    for j in justifications {
                        let premises: Vec<String> = j
                            .premises
                            .iter()
                            .filter_map(|p| kb.fact(*p).map(|(t, _)| t.to_string()))
                            .chain(j.absent.iter().map(|t| format!("(not {t})")))
                            .collect();
                        let rule = j
                            .rule
                            .origin
                            .clone()
                            .unwrap_or_else(|| j.rule.head.to_string());
                        println!("  <- {} [rule at {rule}]", premises.join(" "));
                    }
                }
                println!(
                    "{} facts derived in {} rounds",
                    report.derived, report.rounds
                );
            }
        }
    }
    Ok(())
}

/// Prints answers with bindings, proof trees and traces.
pub fn print_answers(goal: &Term, answers: &[Answer]) {
    if answers.is_empty() {
        println!("{goal}: no answers");
        return;
    }
    for (i, answer) in answers.iter().enumerate() {
        let bindings: Vec<String> = answer
            .bindings
            .iter()
            .map(|(v, t)| format!("?{v} = {t}"))
            .collect();
        println!(
            "answer {}: {}",
            i + 1,
            if bindings.is_empty() {
                "yes".to_string()
            } else {
                bindings.join(", ")
            }
        );
        for proof in &answer.proofs {
            let mut tree = String::new();
            let _ = proof.write_tree(&mut tree, 1);
            println!("  proof:");
            print!("{tree}");
            println!("  trace:");
            for line in proof.trace().to_string().lines() {
                println!("    {line}");
            }
        }
    }
}

fn answer_json(answer: &Answer) -> Value {
    let bindings: serde_json::Map<String, Value> = answer
        .bindings
        .iter()
        .map(|(v, t)| (v.to_string(), Value::String(t.to_string())))
        .collect();
    json!({
        "bindings": bindings,
        "proofs": answer.proofs.iter().map(proof_json).collect::<Vec<_>>(),
        "trace": answer.proofs.iter().flat_map(|p| p.trace().lines).map(|(t, l)| json!([t.to_string(), l.as_str()])).collect::<Vec<_>>(),
    })
}

fn proof_json(proof: &Proof) -> Value {
    let kind = match &proof.step {
        Step::Fact { .. } => "fact",
        Step::Rule { .. } => "rule",
        Step::Inherited { .. } => "isa-through-genls",
        Step::Builtin => "built-in",
        Step::Absent => "absent",
    };
    let rule = match &proof.step {
        Step::Rule { rule, .. } => rule.origin.clone(),
        _ => None,
    };
    json!({
        "goal": proof.goal.to_string(),
        "step": kind,
        "source": proof.label().map(|l| l.to_string()),
        "rule": rule,
        "premises": proof.premises().iter().map(proof_json).collect::<Vec<_>>(),
    })
}

fn justified_json(j: &Justified) -> Value {
    json!({
        "fact": j.fact.to_string(),
        "source": j.label.to_string(),
        "rule": j.rule.as_ref().and_then(|r| r.origin.clone()),
        "premises": j.premises.iter().map(justified_json).collect::<Vec<_>>(),
        "absent": j.absent.iter().map(Term::to_string).collect::<Vec<_>>(),
    })
}
