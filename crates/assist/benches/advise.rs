//! Event to hint: the Hint Engine's advice (plan, alternative plans, safety
//! guard, need, assistance) on the paper's case.

use std::path::Path;
use std::sync::Arc;

use candor_assist::{AssistState, Cues, HintEngine};
use candor_htn::pill::load_pill_domain;
use candor_kb::Context;
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn advise(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting");
    let engine = HintEngine::load(&dir).unwrap();
    let domain = load_pill_domain(&dir).unwrap();
    let mut view = Context::child(&Arc::new(domain.knowledge.clone()));
    view.load_file(dir.join("../../scenarios/paper/state8.krf"))
        .unwrap();
    let view = Arc::new(view);
    let cues = Cues {
        errors: 1,
        hesitation_seconds: 8.0,
        ..Cues::default()
    };
    c.bench_function("plan and advise on state8", |b| {
        b.iter(|| {
            let plan = engine.plan(&view).unwrap();
            let advice = engine
                .advise(&view, &plan.steps(), &cues, &AssistState::default(), 45.0)
                .unwrap();
            black_box(advice.focus)
        })
    });
    let focus = candor_kb::read_term("(removePill Levodopa 3 1)", "<bench>").unwrap();
    c.bench_function("safety guard, one hint", |b| {
        b.iter(|| black_box(engine.check_safe(&view, &focus).is_ok()))
    });
    c.bench_function("need and assistance", |b| {
        b.iter(|| {
            let need = engine.assess_need(&cues).unwrap();
            black_box(
                engine
                    .choose(
                        &need,
                        std::slice::from_ref(&focus),
                        &AssistState::default(),
                        45.0,
                    )
                    .unwrap(),
            )
        })
    });
}

criterion_group!(benches, advise);
criterion_main!(benches);
