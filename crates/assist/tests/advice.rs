//! The Hint Engine's advice over the pill planner: the paper's hint. The
//! safety property is proved where the robot runs it, through the agent's
//! session (crates/agent/tests/safety.rs).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use candor_assist::{AssistState, Cues, HintEngine};
use candor_htn::pill::{load_pill_domain, PillDomain};
use candor_kb::Context;

fn domain_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting")
}

fn view(domain: &PillDomain, case: &str) -> Arc<Context> {
    let mut ctx = Context::child(&Arc::new(domain.knowledge.clone()));
    ctx.load_str(case, "<case>").unwrap();
    Arc::new(ctx)
}

#[test]
fn the_papers_hint_is_to_remove_the_wednesday_levodopa() {
    let engine = HintEngine::load(domain_dir()).unwrap();
    let domain = load_pill_domain(&domain_dir()).unwrap();
    let case =
        std::fs::read_to_string(domain_dir().join("../../scenarios/paper/state8.krf")).unwrap();
    let view = view(&domain, &case);
    let cues = Cues {
        errors: 1,
        hesitation_seconds: 8.0,
        ..Cues::default()
    };
    let plans = engine.plans(&view).unwrap();
    let advice = engine
        .advise(
            &view,
            &plans.main.steps(),
            &cues,
            &AssistState::default(),
            45.0,
        )
        .unwrap();
    assert_eq!(
        plans.lines(),
        [
            "(planFor state8 ((preference beforeActivity 1)) ((removePill Levodopa 3 1) (addPill Levodopa 3 0) (addPill Levodopa 5 2)))",
            "(alternativePlanFor state8 ((preference beforeActivity 0)) ((addPill Levodopa 5 3)))",
        ]
    );
    assert_eq!(
        advice.focus.unwrap().to_string(),
        "(removePill Levodopa 3 1)"
    );
    let help = advice.assistance.unwrap();
    assert_eq!(help.level.as_str(), "directive");
    assert!(advice.refused.is_empty());
}
