//! One reader of clock times: the knowledge base's `clockHour`, the
//! planner's prover and the dialogue's understanding of a spoken time read
//! the same text as the same hour, and refuse the same text.

use std::path::Path;

use candor_dialogue::{understand, DialogueContext, Lexicon};
use candor_kb::{builtin::clock_hour, read_term, Context, Term};

/// Clock texts: ordinary ones, edge ones, and ones that are no time.
const TEXTS: [&str; 14] = [
    "1pm", "8:30pm", "12am", "12pm", "9:15am", "11:59pm", "13:00", "00:30", "23:59", "13pm", "0am",
    "7:75pm", "12:60am", "25:00",
];

fn goal(text: &str) -> Term {
    read_term(&format!("(clockHour {text:?} ?h)"), "<test>").unwrap()
}

/// `(clockHour SYMBOL ?h)`: a symbol such as `noon` is read as text is.
fn symbol_goal(name: &str) -> Term {
    read_term(&format!("(clockHour {name} ?h)"), "<test>").unwrap()
}

/// The kb's answer; a string that is no clock time is an error there.
fn kb_hour(goal: &Term) -> Option<String> {
    let kb = Context::new();
    let answers = kb.query(goal).ok()?;
    answers.first()?.binding("h").map(|h| h.to_string())
}

/// The planner's prover's answer, over an empty domain and state.
fn planner_hour(goal: &Term) -> Option<String> {
    use candor_htn::compile::Compiler;
    use candor_htn::prover::Prover;
    let domain = candor_htn::Domain::default();
    let state = candor_htn::State::new(Vec::new());
    let defined = Default::default();
    let mut c = Compiler::new(&defined);
    let cond = c.atom(goal);
    let vars = c.vars;
    let mut p = Prover::new(&domain, &state);
    let base = p.env.alloc(vars.len());
    let answer = p.answers(&cond, base, 1).into_iter().next()?;
    p.env.restore(&answer.bindings);
    p.env.value(0, base).map(|t| t.to_string())
}

/// The hour of the time the dialogue hears in "… at TEXT", as the calendar
/// fact it writes is read back.
fn dialogue_hour(lexicon: &Lexicon, text: &str) -> Option<String> {
    let said = format!("I have yoga on Monday at {text}");
    let understood = understand(lexicon, &said, &DialogueContext::new());
    let printed = understood.term.to_string();
    let (_, after) = printed.split_once("(atTime yogaMonday \"")?;
    let (time, _) = after.split_once('"')?;
    clock_hour(time).map(|h| h.to_string())
}

#[test]
fn the_kb_the_planner_and_the_dialogue_read_clock_times_alike() {
    let lexicon = Lexicon::load_knowledge_dir(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting"),
    )
    .unwrap();
    let mut read = 0;
    for text in TEXTS {
        let kb = kb_hour(&goal(text));
        assert_eq!(planner_hour(&goal(text)), kb, "the planner reads {text:?}");
        assert_eq!(
            dialogue_hour(&lexicon, text),
            kb,
            "the dialogue hears {text:?}"
        );
        read += usize::from(kb.is_some());
    }
    assert_eq!(read, 9, "nine of the texts are clock times");
    for (name, hour) in [
        ("noon", Some("12")),
        ("midnight", Some("0")),
        ("afternoon", None),
    ] {
        let goal = symbol_goal(name);
        assert_eq!(kb_hour(&goal).as_deref(), hour, "the kb reads {name}");
        assert_eq!(
            planner_hour(&goal).as_deref(),
            hour,
            "the planner reads {name}"
        );
    }
}
