//! Hint levels and the grid's size are knowledge: a level added to the
//! lexicon, or days added to the vocabulary, are spoken with no code change.

use candor_dialogue::{say, Lexicon, KNOWLEDGE_FILES};
use candor_kb::read_term;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");

/// The bundled lexicon with `extra` facts after it.
fn lexicon_with(extra: &str) -> Result<Lexicon, candor_dialogue::DialogueError> {
    let bundled: Vec<String> = KNOWLEDGE_FILES
        .iter()
        .map(|f| std::fs::read_to_string(format!("{DIR}/{f}")).unwrap())
        .collect();
    let mut texts: Vec<(&str, &str)> = bundled
        .iter()
        .zip(KNOWLEDGE_FILES)
        .map(|(text, name)| (text.as_str(), name))
        .collect();
    texts.push((extra, "extra.krf"));
    Lexicon::from_krf(&texts)
}

#[test]
fn a_hint_level_written_as_facts_is_spoken() {
    let lexicon = lexicon_with(
        r#"(hintTemplate reminder addPill "Remember your {med}[ on {day}].")
           (hintTemplate reminder removePill "One {med} too many[ on {day}].")"#,
    )
    .unwrap();
    let reminder = lexicon
        .hint_level("Reminder")
        .expect("the new level is known");
    let add = read_term("(addPill Levodopa 3 0)", "t").unwrap();
    let said = say(&lexicon, &add, reminder).unwrap();
    assert_eq!(said.text, "Remember your Levodopa on Wednesday.");
    assert_eq!(said.level.as_str(), "reminder");
    assert_eq!(said.point, None);

    let pointing = lexicon_with(
        r#"(hintTemplate reminder addPill "Your {med} goes here.") (hintPoints reminder)"#,
    )
    .unwrap();
    let said = say(&pointing, &add, pointing.hint_level("reminder").unwrap()).unwrap();
    let point = said.point.map(|(d, s)| (d.as_str(), s.as_str()));
    assert_eq!(point, Some(("Wednesday", "morning")));
}

#[test]
fn a_level_without_templates_is_refused_by_name() {
    let lexicon = lexicon_with("").unwrap();
    assert_eq!(lexicon.hint_level("shouting"), None);
    let names: Vec<&str> = lexicon.hint_levels().iter().map(|l| l.as_str()).collect();
    assert_eq!(
        names,
        [
            "supportive",
            "nonDirective",
            "directive",
            "gesture",
            "demonstration"
        ]
    );
    let err = lexicon_with("(hintPoints shouting)")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("extra.krf") && err.contains("no hintTemplate"),
        "{err}"
    );
}

#[test]
fn a_four_week_organizer_is_four_weeks_of_day_facts() {
    let days: String = (7..28)
        .map(|i| format!("(dayIndex Day{} {i}) ", i + 1))
        .collect();
    let lexicon = lexicon_with(&days).unwrap();
    assert_eq!(lexicon.day(27).map(|d| d.as_str()), Some("Day28"));
    let directive = lexicon.hint_level("directive").unwrap();
    let add = read_term("(addPill Levodopa 20 3)", "t").unwrap();
    let said = say(&lexicon, &add, directive).unwrap();
    assert!(said.text.contains("Day21"), "{}", said.text);
    let beyond = read_term("(addPill Levodopa 28 0)", "t").unwrap();
    let err = say(&lexicon, &beyond, directive).unwrap_err().to_string();
    assert!(err.contains("days are 0 (Sunday) to 27"), "{err}");
    let gap = lexicon_with("(dayIndex Day9 8)").unwrap_err().to_string();
    assert!(gap.contains("dayIndex fact for index 7"), "{gap}");
}
