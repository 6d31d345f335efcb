//! Clock times in speech: 12- and 24-hour forms, numbers as words, and the
//! slot each time falls in (before 11am morning, to 5pm noon, to 8pm evening,
//! then bedtime).

use std::path::Path;

use candor_dialogue::{understand, DialogueContext, Lexicon};

fn lexicon() -> Lexicon {
    Lexicon::load_knowledge_dir(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../knowledge/pill-sorting"),
    )
    .expect("the lexicon loads")
}

#[test]
fn spoken_times_become_calendar_times() {
    let lexicon = lexicon();
    let none = DialogueContext::new();
    for (said, time) in [
        ("at 1pm", "1pm"),
        ("at 1 PM", "1pm"),
        ("at 1 p.m.", "1pm"),
        ("at 13:00", "1pm"),
        ("at one pm", "1pm"),
        ("at one o'clock", "1pm"),
        ("at 00:30", "12:30am"),
        ("at 12am", "12am"),
        // A time of day said alone is the slot's usual clock time (slotUsualTime).
        ("at noon", "12pm"),
        ("at eight in the evening", "8pm"),
        ("at eight in the morning", "8am"),
        ("at half past", ""),
        ("at forty five", ""),
        ("at six thirty pm", "6:30pm"),
        ("at 6:30", "6:30pm"),
        ("at 9:15", "9:15am"),
        ("at 23:59", "11:59pm"),
        ("at 24:00", ""),
        ("at 7:75pm", ""),
    ] {
        let got = understand(&lexicon, &format!("I have yoga on Monday {said}"), &none);
        let printed = got.term.to_string();
        if time.is_empty() {
            assert!(!printed.contains("atTime"), "{said}: {printed}");
        } else {
            assert!(
                printed.contains(&format!("(atTime yogaMonday \"{time}\")")),
                "{said}: {printed}"
            );
        }
    }
}

#[test]
fn clock_times_fall_into_the_architecture_slots() {
    let lexicon = lexicon();
    let ctx = DialogueContext::from_krf(
        "(robotSaid \"Try removing a Levodopa from Wednesday.\") (robotTerm (removePill Levodopa 3 1))",
        "<test>",
    )
    .unwrap();
    for (time, slot) in [
        ("10:59am", "morning"),
        ("11am", "noon"),
        ("1pm", "noon"),
        ("4:59pm", "noon"),
        ("5pm", "evening"),
        ("6pm", "evening"),
        ("8pm", "bedtime"),
        ("23:00", "bedtime"),
        ("00:15", "morning"),
    ] {
        let got = understand(&lexicon, &format!("why not at {time}?"), &ctx);
        assert_eq!(
            got.term.to_string(),
            format!("(inSlot Levodopa Wednesday {slot})"),
            "{time}"
        );
    }
}
