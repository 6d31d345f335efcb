//! Hint levels, the grid's size and what facts say are knowledge: a level
//! or a kind of fact added to the lexicon, or days added to the vocabulary,
//! are spoken with no code change.

use candor_dialogue::{confirm, explain, say, Lexicon, LEXICON_ROLE};
use candor_kb::read_term;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");

/// The bundled lexicon with `extra` facts after it.
fn lexicon_with(extra: &str) -> Result<Lexicon, candor_dialogue::DialogueError> {
    let files = candor_kb::KnowledgeDir::open(DIR)
        .unwrap()
        .files(LEXICON_ROLE)
        .unwrap();
    let bundled: Vec<(String, String)> = files
        .iter()
        .map(|f| {
            let text = std::fs::read_to_string(f).unwrap();
            (text, f.display().to_string())
        })
        .collect();
    let mut texts: Vec<(&str, &str)> = bundled
        .iter()
        .map(|(text, name)| (text.as_str(), name.as_str()))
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

#[test]
fn a_new_kind_of_medication_fact_is_explained_from_its_roles_and_template() {
    let fact = read_term("(takenWithWater Levodopa 2)", "t").unwrap();
    let conclusion = read_term("(inSlot Levodopa Wednesday morning)", "t").unwrap();
    let plain = lexicon_with("").unwrap();
    let unsaid = explain(&plain, std::slice::from_ref(&fact), &conclusion).unwrap();
    assert_eq!(unsaid.unspoken, std::slice::from_ref(&fact));

    let taught = lexicon_with(
        r#"(argumentRoles takenWithWater (med number))
           (explanationTemplate takenWithWater "{med} is taken with {number} glasses of water")"#,
    )
    .unwrap();
    let said = explain(&taught, std::slice::from_ref(&fact), &conclusion).unwrap();
    assert_eq!(
        said.text,
        "Levodopa is taken with 2 glasses of water, so you should take it in the morning."
    );
    assert!(said.unspoken.is_empty());

    let odd = read_term("(swallowed Levodopa)", "t").unwrap();
    let err = explain(&taught, &[], &odd).unwrap_err().to_string();
    assert!(err.contains("conclusionTemplate"), "{err}");
    let removal = read_term("(removePill Levodopa 3 1)", "t").unwrap();
    let said = explain(&taught, &[], &removal).unwrap();
    assert_eq!(said.text, "It should not be taken in the afternoon.");
}

#[test]
fn a_new_kind_of_preference_is_explained_and_asked_back_from_facts() {
    let preference = read_term("(prefers user (pillsWithBreakfast Levodopa))", "t").unwrap();
    let lexicon = lexicon_with(
        r#"(argumentRoles pillsWithBreakfast (med))
           (preferenceTemplate pillsWithBreakfast "you like your pills with breakfast")
           (confirmTemplate pillsWithBreakfast "So you like your {med} with breakfast?")"#,
    )
    .unwrap();
    let conclusion = read_term("(inSlot Levodopa Wednesday morning)", "t").unwrap();
    let said = explain(&lexicon, std::slice::from_ref(&preference), &conclusion).unwrap();
    assert_eq!(
        said.text,
        "Since you like your pills with breakfast, you should take it in the morning."
    );
    assert_eq!(
        confirm(&lexicon, &preference).unwrap(),
        "So you like your Levodopa with breakfast?"
    );
    let twice = lexicon_with("(argumentRoles takenAt (med))")
        .unwrap_err()
        .to_string();
    assert!(twice.contains("given twice"), "{twice}");
}
