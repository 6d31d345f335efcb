//! `candor explain`: the Explanation Synthesizer from the command line.

use std::error::Error;
use std::path::PathBuf;
use std::sync::Arc;

use candor_commonsense::{bundled_index, Index};
use candor_dialogue::Lexicon;
use candor_explain::{
    Explained, Explainer, ExplanationRules, HelpJustification, Outcome, PlanContext,
};
use candor_kb::{read_term, KnowledgeDir, Symbol, Term};

use crate::knowledge::bundled_dir;

/// The manifest role of the facts and rules explanations reason over.
const TASK_ROLE: &str = "task";

/// Options for `candor explain`.
#[derive(clap::Args, Debug)]
pub struct ExplainArgs {
    /// The case file, such as scenarios/paper/state8.krf.
    pub case: PathBuf,
    /// The question, such as '(onDate Levodopa Wednesday)'; variables are answered per binding.
    #[arg(long, required_unless_present_any = ["why_not", "judge", "why_help"])]
    pub query: Option<String>,
    /// How many ranked explanations to give.
    #[arg(long, default_value_t = 3)]
    pub top: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// The preference that decided the plan, such as '(prefers user (medicationBeforeActivityBy Levodopa 0))'.
    #[arg(long)]
    pub deciding: Option<String>,
    /// The plan, '(planFor CASE (PREFERENCES…) (ACTIONS…))'.
    #[arg(long)]
    pub plan: Option<String>,
    /// An alternative plan, '(alternativePlanFor …)'; pair each with --alternative-preference.
    #[arg(long)]
    pub alternative: Vec<String>,
    /// The preference each --alternative was made under, in the same order.
    #[arg(long)]
    pub alternative_preference: Vec<String>,
    /// Answer "why not …?" for this term, such as '(inSlot Levodopa Wednesday noon)'.
    #[arg(long)]
    pub why_not: Option<String>,
    /// Judge a placement the person made, such as '(pillAt Levodopa Wednesday bedtime)'.
    #[arg(long)]
    pub judge: Option<String>,
    /// Answer "why did you help me?" from this need, such as '(needLevel user 4)'.
    #[arg(long)]
    pub why_help: Option<String>,
    /// A cue behind --why-help, such as '(needCue user hesitated 2)'; repeat for several.
    #[arg(long)]
    pub cue: Vec<String>,
    /// The domain knowledge folder or file (default: the bundled knowledge/pill-sorting).
    #[arg(long)]
    pub domain: Option<PathBuf>,
    /// A commonsense index built by `candor commonsense import` (default: the bundled subset).
    #[arg(long)]
    pub index: Option<PathBuf>,
    /// The explanation rules (default: the bundled explanation-rules.krf).
    #[arg(long)]
    pub rules: Option<PathBuf>,
}

fn term(text: &str, what: &str) -> Result<Term, Box<dyn Error>> {
    Ok(read_term(text, what)?)
}

/// Runs `candor explain`.
pub fn run(args: ExplainArgs) -> Result<(), Box<dyn Error>> {
    let domain = args
        .domain
        .clone()
        .unwrap_or_else(|| bundled_dir(None).join("pill-sorting"));
    // A knowledge folder gives its task files by its manifest, as the
    // agent's "Why?" reads them, so both reason over the same facts.
    let folder = if domain.is_dir() {
        Some(KnowledgeDir::open(&domain)?)
    } else {
        None
    };
    let mut kb = match &folder {
        Some(folder) => folder.context(&[TASK_ROLE])?,
        None => {
            let mut kb = candor_kb::Context::new();
            kb.load_file(&domain)?;
            kb
        }
    };
    kb.load_file(&args.case)?;
    let kb = Arc::new(kb);

    // The lexicon is read from the domain folder (its lexicon and vocabulary).
    let lexicon_dir = if domain.is_dir() {
        domain.clone()
    } else {
        bundled_dir(None).join("pill-sorting")
    };
    let lexicon = Lexicon::load_knowledge_dir(&lexicon_dir)?;
    let rules = match (&args.rules, &folder) {
        (Some(path), _) => ExplanationRules::load_file(path)?,
        (None, Some(folder)) => ExplanationRules::load_dir(folder)?,
        (None, None) => ExplanationRules::bundled()?,
    };
    let index = match args.index.as_deref() {
        Some(path) => Arc::new(Index::open(path)?),
        None => Arc::new(bundled_index()?),
    };
    let explainer = Explainer::with_rules(index, lexicon, rules);
    let plan = plan_context(&args)?;

    if let Some(text) = &args.why_not {
        let answer = explainer.explain_why_not(&kb, &term(text, "--why-not")?, &plan)?;
        if args.json {
            println!("{}", serde_json::to_string_pretty(&answer.to_json())?);
        } else {
            println!("{}", answer.english);
        }
        return Ok(());
    }
    if let Some(text) = &args.judge {
        let verdict = explainer.judge_placement(&kb, &term(text, "--judge")?, &plan)?;
        if args.json {
            println!("{}", serde_json::to_string_pretty(&verdict.to_json())?);
        } else {
            println!("{}", verdict.english);
            let list = |facts: &[Term]| {
                facts
                    .iter()
                    .map(Term::to_string)
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            println!("For:     {}", list(&verdict.facts_for));
            println!("Against: {}", list(&verdict.facts_against));
        }
        return Ok(());
    }
    if args.why_help.is_some() && args.query.is_none() {
        let answer = explainer.explain_help(&plan)?;
        if args.json {
            println!("{}", serde_json::to_string_pretty(&answer.to_json())?);
        } else {
            println!("{}", answer.english);
        }
        return Ok(());
    }
    let query = term(args.query.as_deref().unwrap_or_default(), "--query")?;
    let answers = explainer.explain(&kb, &query, &plan, args.top)?;
    if args.json {
        let out: Vec<_> = answers.iter().map(Explained::to_json).collect();
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        for answer in &answers {
            print_answer(answer);
        }
    }
    Ok(())
}

fn plan_context(args: &ExplainArgs) -> Result<PlanContext, Box<dyn Error>> {
    let mut plan = PlanContext::new();
    if let Some(text) = &args.plan {
        plan = plan.with_plan(term(text, "--plan")?)?;
    }
    if let Some(text) = &args.deciding {
        plan = plan.with_deciding(term(text, "--deciding")?)?;
    }
    if args.alternative.len() != args.alternative_preference.len() {
        return Err(format!(
            "{} --alternative but {} --alternative-preference: give one preference for each alternative plan",
            args.alternative.len(),
            args.alternative_preference.len()
        )
        .into());
    }
    for (alternative, preference) in args.alternative.iter().zip(&args.alternative_preference) {
        plan = plan.with_alternative(
            term(alternative, "--alternative")?,
            term(preference, "--alternative-preference")?,
        )?;
    }
    if let Some(need) = &args.why_help {
        let cues = args
            .cue
            .iter()
            .map(|c| term(c, "--cue"))
            .collect::<Result<Vec<_>, _>>()?;
        plan = plan.with_help(HelpJustification {
            need: term(need, "--why-help")?,
            cues,
            hint_level: None::<Symbol>,
        });
    }
    Ok(plan)
}

fn print_answer(answer: &Explained) {
    println!("{}", answer.query);
    match &answer.outcome {
        Outcome::Justified(explanations) => {
            for (n, explanation) in explanations.iter().enumerate() {
                let score = &explanation.score;
                // The trace shows the chain's facts and, beside them, looked-up
                // commonsense for context: say both, so the count is what is printed.
                let context = explanation.trace.lines.len().saturating_sub(score.facts);
                println!(
                    "\nExplanation {} of {}: {} facts in the chain{}, reliability {:.2}{}",
                    n + 1,
                    explanations.len(),
                    score.facts,
                    if context > 0 {
                        format!(" and {context} commonsense facts beside them")
                    } else {
                        String::new()
                    },
                    score.reliability,
                    if score.through_deciding_preference {
                        ", through the deciding preference"
                    } else {
                        ""
                    }
                );
                print!("{}", explanation.trace);
                let join = |terms: &[Term]| {
                    terms
                        .iter()
                        .map(Term::to_string)
                        .collect::<Vec<_>>()
                        .join(" ")
                };
                println!("Justification: {}", join(&explanation.justification));
                println!("Triples: {}", join(&explanation.triples));
                println!("{}", explanation.english);
            }
        }
        Outcome::Unjustified(missing) => {
            println!("{}", answer.english);
            println!("Missing: {}", missing.missing);
        }
        Outcome::Unknown(_) => println!("{}", answer.english),
    }
}
