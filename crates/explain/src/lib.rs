//! candor-explain: the Explanation Synthesizer. When the person asks "Why?",
//! it answers from what Candor knows: the person's preferences, the calendar,
//! the prescriptions and commonsense, each reason with its source.
//!
//! It owns the paper's three steps and what the paper leaves to future work:
//!
//! 1. **Parsing and aggregation** (`aggregate`): the query's constants, the
//!    key concepts case facts join them to (`conceptLink` predicates, a hop
//!    count and a concept limit) and their `IsA` parents are looked up in the
//!    commonsense index (a relation list, a least weight and a count per
//!    concept); the facts found carry source `ConceptNet`/`WordNet` and their
//!    weight. Individuals and strings keep the kb's names (`Wednesday`,
//!    `"1pm"`); classes keep the commonsense word (`pill`).
//! 2. **Constraint checking** (`session`): forward chaining (candor-kb's
//!    `derive`) over a copy of the case's facts with those commonsense facts
//!    and the rules of `knowledge/pill-sorting/explanation-rules.krf`.
//!    Rules in `ExplanationVocabulary` restate case facts in the paper's
//!    words and keep their first premise's source (`(IsA Levodopa pill)`
//!    'Given'); those in `ExplanationInferences` conclude new facts, 'Rule fired'.
//! 3. **Synthesis** (`chain`): the AND/OR tree of the query's supports, every
//!    complete chain, ranked: chains through the preference that decided the
//!    plan first, then fewer facts, then more trusted sources (the file's
//!    `sourceReliability`, ConceptNet/WordNet scaled by weight). The top k
//!    come back as an [`Explanation`]: triples, the trace in the paper's
//!    format, the justification, the case facts behind it, and English
//!    through candor-dialogue.
//!
//! Beyond the paper: [`Explainer::explain_why_not`] answers "why not at
//! noon?" from the alternative plans; [`Explainer::explain_help`] answers
//! "why did you help me?" from the Hint Engine's justification;
//! [`Explainer::judge_placement`] gives a verdict on the person's own
//! placement with the facts for and against; a query that cannot be
//! justified names its missing premise; constants nobody knows get "I don't
//! know anything about X."; a query with variables is answered per binding.
//!
//! It does not own the planner (the agent passes the plan as terms in a
//! [`PlanContext`]), the words (candor-dialogue's lexicon and the sentences
//! of the rules file), nor the commonsense index (candor-commonsense).
//!
//! ```
//! # use std::sync::Arc;
//! use candor_explain::{task_knowledge, Explainer, Outcome, PlanContext};
//! # let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
//! let index = Arc::new(candor_commonsense::bundled_index().unwrap());
//! let folder = candor_kb::KnowledgeDir::open(format!("{root}knowledge/pill-sorting")).unwrap();
//! let lexicon = candor_dialogue::Lexicon::load_knowledge_dir(folder.dir()).unwrap();
//! let explainer = Explainer::new(index, lexicon).unwrap();
//! // The task's facts and rules (the manifest's `task` files), then the case.
//! let mut kb = task_knowledge(&folder).unwrap();
//! kb.load_file(format!("{root}scenarios/paper/state8.krf")).unwrap();
//! let query = candor_kb::read_term("(onDate Levodopa Wednesday)", "<doc>").unwrap();
//! let answers = explainer.explain(&Arc::new(kb), &query, &PlanContext::new(), 3).unwrap();
//! let Outcome::Justified(explanations) = &answers[0].outcome else { panic!() };
//! assert!(explanations[0].trace.contains("(atTime appt afternoon)", "Rule fired"));
//! assert!(answers[0].english.ends_with("you should take it in the morning."));
//! ```
#![warn(missing_docs)]

mod aggregate;
mod answer;
mod chain;
mod contrast;
mod error;
mod explainer;
mod help;
mod json;
mod judge;
mod plan;
mod removal;
mod rules;
mod session;

pub use answer::SpokenAnswer;
pub use chain::{Line, LineKind, Score};
pub use contrast::WhyNotAnswer;
pub use error::ExplainError;
pub use explainer::{Explained, Explainer, Explanation, MissingPremise, Outcome};
pub use help::HelpAnswer;
pub use judge::Verdict;
pub use plan::{Alternative, HelpJustification, PlanContext};
pub use rules::{
    task_knowledge, ExplanationRules, LookupBounds, BUNDLED_ORIGIN, BUNDLED_RULES, RULES_ROLE,
    TASK_ROLE,
};
