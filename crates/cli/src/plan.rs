//! `candor plan DOMAIN PROBLEM`: plans a SHOP3 or HDDL problem, or the
//! pill-sorting domain (a knowledge folder) for a `.krf` scenario.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use candor_htn::check::check_plan;
use candor_htn::hddl::{looks_like_hddl, read_hddl_domain};
use candor_htn::pill::{load_pill_domain, plan_with_alternatives};
use candor_htn::sexpr::Case;
use candor_htn::shop::read_shop;
use candor_htn::{plan, Domain, Mode, Options, Plan, Problem, State};
use candor_kb::{Context, Symbol};

/// Arguments of `candor plan`.
#[derive(clap::Args, Debug)]
pub struct PlanArgs {
    /// A SHOP3 domain file, an HDDL domain file, or a pill-sorting knowledge folder.
    pub domain: PathBuf,
    /// A SHOP3 or HDDL problem file, or a `.krf` scenario for the knowledge folder.
    pub problem: PathBuf,
    /// Find up to N plans.
    #[arg(long, value_name = "N")]
    pub all: Option<usize>,
    /// Find the cheapest plan.
    #[arg(long, conflicts_with = "all")]
    pub cheapest: bool,
    /// Print each plan's decomposition tree with the facts behind each step.
    #[arg(long)]
    pub tree: bool,
    /// Print plans in the IPC 2020 plan format.
    #[arg(long)]
    pub ipc: bool,
    /// Print plans as JSON.
    #[arg(long)]
    pub json: bool,
    /// Stop after this many seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 60.0)]
    pub time_limit: f64,
    /// Stop after this many search nodes.
    #[arg(long, value_name = "N", default_value_t = candor_htn::limits::defaults::NODES)]
    pub node_limit: u64,
    /// Stop after this many proof steps (goals tried inside preconditions).
    #[arg(long, value_name = "N", default_value_t = candor_htn::limits::defaults::PROOF_STEPS)]
    pub proof_step_limit: u64,
    /// Stop when the process holds this many MiB of memory.
    #[arg(long, value_name = "MIB", default_value_t = candor_htn::limits::defaults::MEMORY >> 20)]
    pub memory_limit: u64,
    /// Check every plan with the built-in checker before printing it.
    #[arg(long)]
    pub check: bool,
    /// Print the search's effort (nodes expanded, seconds) on standard error.
    #[arg(long)]
    pub stats: bool,
}

fn read(path: &Path) -> Result<String, Box<dyn std::error::Error>> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()).into())
}

/// Runs `candor plan`.
pub fn run(args: PlanArgs) -> Result<(), Box<dyn std::error::Error>> {
    let options = Options {
        mode: match (args.all, args.cheapest) {
            (Some(n), _) => Mode::All(n.max(1)),
            (None, true) => Mode::Cheapest,
            _ => Mode::First,
        },
        max_nodes: args.node_limit,
        max_time: Some(Duration::from_secs_f64(args.time_limit.max(0.0))),
        max_proof_steps: args.proof_step_limit,
        max_memory: Some(args.memory_limit.saturating_mul(1 << 20)),
    };
    if args.domain.is_dir() {
        return run_pills(&args, &options);
    }
    let domain_text = read(&args.domain)?;
    let problem_text = read(&args.problem)?;
    let domain_name = args.domain.display().to_string();
    let problem_name = args.problem.display().to_string();
    let (domain, problems): (Domain, Vec<Problem>) = if looks_like_hddl(&domain_text) {
        let hddl = read_hddl_domain(&domain_text, &domain_name)?;
        let problem = hddl.read_problem(&problem_text, &problem_name)?;
        (hddl.domain, vec![problem])
    } else {
        let mut d = read_shop(&domain_text, &domain_name, Case::Fold)?;
        if d.domains.is_empty() {
            return Err(format!("{domain_name}: no defdomain").into());
        }
        let p = read_shop(&problem_text, &problem_name, Case::Fold)?;
        if p.problems.is_empty() {
            return Err(format!("{problem_name}: no defproblem").into());
        }
        (d.domains.remove(0), p.problems)
    };
    for problem in &problems {
        let state = State::new(
            problem
                .facts
                .iter()
                .map(|f| (f.clone(), Symbol::new("Given"))),
        );
        let started = Instant::now();
        let outcome = plan(&domain, problem, state, &options);
        if args.stats {
            eprintln!(
                "{}: {} search nodes, {} proof steps, {} plan(s), {:.3} s",
                problem.name,
                outcome.nodes,
                outcome.proof_steps,
                outcome.plans.len(),
                started.elapsed().as_secs_f64()
            );
        }
        if let Some(msg) = outcome.failure_message() {
            return Err(format!("{}: {msg}", problem.name).into());
        }
        for p in &outcome.plans {
            if args.check || args.ipc {
                check_plan(&domain, problem, p)?;
            }
            print_plan(&args, &problem.name, p);
        }
    }
    Ok(())
}

fn print_plan(args: &PlanArgs, name: &str, p: &Plan) {
    if args.json {
        println!(
            "{}",
            serde_json::json!({"problem": name, "plan": p.to_json()})
        );
    } else if args.ipc {
        print!("{}", p.to_ipc());
    } else {
        println!("{}", p.to_shop());
    }
    if args.tree && !args.json {
        print!("{}", p.to_tree());
    }
}

fn run_pills(args: &PlanArgs, options: &Options) -> Result<(), Box<dyn std::error::Error>> {
    // A knowledge folder with a manifest has the case checks: a wrong case
    // would plan a wrong week, so it stops here with every problem printed.
    // The checks and the planning share the limits the person gave.
    let started = Instant::now();
    if args.domain.join(candor_kb::MANIFEST_FILE).is_file() {
        crate::check::check_pill_case_within(
            &args.domain,
            &args.problem,
            &options.knowledge_limits(),
        )?;
    }
    // A knowledge folder plans the case and one alternative per stated
    // preference; the options that ask for other plans or for the SHOP/HDDL
    // checker do not apply, and are refused rather than ignored.
    for (given, flag) in [
        (args.all.is_some(), "--all"),
        (args.check, "--check"),
        (args.cheapest, "--cheapest"),
    ] {
        if given {
            return Err(format!(
                "{flag} does not apply to a knowledge folder ({}): it plans the case and its alternatives",
                args.domain.display()
            )
            .into());
        }
    }
    let pill = load_pill_domain(&args.domain)?;
    let mut ctx = Context::child(&Arc::new(pill.knowledge));
    ctx.load_file(&args.problem)?;
    let options = options.after(started.elapsed());
    let plans = plan_with_alternatives(&pill.domain, &Arc::new(ctx), &options)?;
    if args.stats {
        eprintln!(
            "{}: {} plan(s) (the case's and {} alternative(s)), {:.3} s",
            args.problem.display(),
            1 + plans.alternatives.len(),
            plans.alternatives.len(),
            started.elapsed().as_secs_f64()
        );
    }
    if args.json {
        let all: Vec<_> = std::iter::once(("planFor", &plans.main))
            .chain(plans.alternatives.iter().map(|a| ("alternativePlanFor", a)))
            .map(|(head, p)| {
                serde_json::json!({
                    "kind": head,
                    "case": p.case,
                    "preference": p.preference.as_ref().map(|(l, v)| serde_json::json!({"name": l.as_str(), "value": v.to_string()})),
                    "steps": p.steps().iter().map(|s| s.to_string()).collect::<Vec<_>>(),
                    "plan": p.plan.to_json(),
                })
            })
            .collect();
        println!("{}", serde_json::Value::Array(all));
        return Ok(());
    }
    for (line, p) in plans
        .lines()
        .iter()
        .zip(std::iter::once(&plans.main).chain(&plans.alternatives))
    {
        if args.ipc {
            print!("{}", p.plan.to_ipc());
        } else {
            println!("{line}");
        }
        if args.tree {
            print!("{}", p.plan.to_tree());
        }
    }
    Ok(())
}
