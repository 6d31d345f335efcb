//! Times the phases of planning the paper's case: finding the relevant
//! predicates, adding the rules, building the state, and the whole plan.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use candor_htn::pill::{load_pill_domain, plan_pills, relevant_preds, state_of, with_rules};
use candor_htn::Options;
use candor_kb::Context;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let pill = load_pill_domain(&root.join("knowledge/pill-sorting")).unwrap();
    let mut ctx = Context::child(&Arc::new(pill.knowledge.clone()));
    ctx.load_file(root.join("scenarios/paper/state8.krf"))
        .unwrap();
    let n = 200;
    let time = |name: &str, f: &mut dyn FnMut()| {
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        println!("{name}: {:?}", t.elapsed() / n);
    };
    let relevant = relevant_preds(&pill.domain, &ctx);
    time("relevant predicates", &mut || {
        drop(std::hint::black_box(relevant_preds(&pill.domain, &ctx)))
    });
    time("domain with rules", &mut || {
        drop(std::hint::black_box(with_rules(
            &pill.domain,
            &ctx,
            &relevant,
        )))
    });
    time("state", &mut || {
        drop(std::hint::black_box(state_of(&ctx, &relevant)))
    });
    time("whole plan", &mut || {
        drop(std::hint::black_box(
            plan_pills(&pill.domain, &ctx, &Options::default()).unwrap(),
        ))
    });
}
