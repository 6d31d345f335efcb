//! The paper's case, loaded from the repository's knowledge files.

use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

use candor_commonsense::Index;
use candor_dialogue::Lexicon;
use candor_explain::{Explainer, PlanContext};
use candor_kb::{read_term, Context, Term};

/// A file of the repository.
pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join(path)
}

/// A term from text.
pub fn term(text: &str) -> Term {
    read_term(text, "<test>").unwrap()
}

/// The bundled commonsense subset as an index in memory, built once per test binary.
pub fn index() -> Arc<Index> {
    static INDEX: OnceLock<Arc<Index>> = OnceLock::new();
    Arc::clone(INDEX.get_or_init(|| Arc::new(candor_commonsense::bundled_index().unwrap())))
}

/// The explainer with the bundled rules and the pill-sorting lexicon.
pub fn explainer() -> Explainer {
    let lexicon = Lexicon::load_knowledge_dir(repo("knowledge/pill-sorting")).unwrap();
    Explainer::new(index(), lexicon).unwrap()
}

/// The domain and a case file.
pub fn case(file: &str) -> Arc<Context> {
    let folder = candor_kb::KnowledgeDir::open(repo("knowledge/pill-sorting")).unwrap();
    let mut kb = candor_explain::task_knowledge(&folder).unwrap();
    kb.load_file(repo(file)).unwrap();
    Arc::new(kb)
}

/// The paper's state8 case.
pub fn state8() -> Arc<Context> {
    case("scenarios/paper/state8.krf")
}

/// The paper's plan, alternative and deciding preference (distance 1).
pub fn paper_plan() -> PlanContext {
    PlanContext::new()
        .with_plan(term("(planFor state8 ((preference beforeActivity 1)) ((removePill Levodopa 3 1) (addPill Levodopa 3 0) (addPill Levodopa 5 2)))"))
        .unwrap()
        .with_deciding(term("(prefers user (medicationBeforeActivityBy Levodopa 1))"))
        .unwrap()
        .with_alternative(
            term("(alternativePlanFor state8 ((preference beforeActivity 0)) ((addPill Levodopa 5 3)))"),
            term("(prefers user (medicationBeforeActivityBy Levodopa 0))"),
        )
        .unwrap()
}
