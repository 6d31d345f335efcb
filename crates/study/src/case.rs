//! The case file of one person's week, written in the agent's vocabulary:
//! the prescription, the calendar, the preferences the arm gives as stated
//! ones, and the pills already in the organizer.

use std::fmt::Write;

use crate::organizer::{Organizer, DAYS, SLOTS};
use crate::person::{Person, Preference};
use crate::population::Population;

/// A clock time as the calendar writes it: `"9am"`, `"1pm"`.
pub fn clock(hour: u32) -> String {
    match hour {
        0 => "12am".into(),
        1..=11 => format!("{hour}am"),
        12 => "12pm".into(),
        _ => format!("{}pm", hour - 12),
    }
}

/// The case of `person`'s week `week` (from 1), with `stated` preferences
/// given as the person's and `organizer` already in place.
pub fn case_text(
    person: &Person,
    week: usize,
    stated: &[Preference],
    organizer: &Organizer,
    population: &Population,
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "; {} week {week}, written by candor study",
        person.name
    );
    let _ = writeln!(out, "(in-microtheory StudyWeek)");
    let _ = writeln!(out, "(caseName {}w{week})", person.name);
    let _ = writeln!(out, "(source \"Given\")\n(isa user Patient)");
    for med in &person.prescription {
        let name = &med.name;
        let _ = writeln!(out, "(isa {name} {})", med.class);
        let _ = writeln!(out, "(maxPerDay {name} {})", med.max_per_day);
        if med.before_activity {
            let _ = writeln!(out, "(takenBeforeActivity {name})");
            continue;
        }
        let _ = writeln!(out, "(dosesPerDay {name} {})", med.doses_per_day);
        for slot in med.prescribed_slots() {
            let _ = writeln!(out, "(takenAt {name} {})", SLOTS[slot]);
        }
        // The other times the labelling allows, among which a preference may choose.
        if med.has_time_choice() {
            for slot in &med.allowed {
                let _ = writeln!(out, "(mayBeTakenAt {name} {})", SLOTS[*slot]);
            }
        }
    }
    // The prescriber's default for a medication taken before activity,
    // unless the arm states the person's own.
    for med in person.prescription.iter().filter(|m| m.before_activity) {
        let stated_here = stated
            .iter()
            .any(|p| matches!(p, Preference::SlotsBefore { med: m, .. } if *m == med.name));
        if !stated_here {
            let _ = writeln!(
                out,
                "(prefers user (medicationBeforeActivityBy {} {}))",
                med.name, med.default_slots_before
            );
        }
    }
    let calendar = &person.calendars[week - 1];
    if !calendar.is_empty() {
        let _ = writeln!(out, "(source \"Given knowledge\")");
        let mut kinds: Vec<&str> = calendar.iter().map(|a| a.kind.as_str()).collect();
        kinds.sort_unstable();
        kinds.dedup();
        for kind in kinds {
            let class = population
                .activity_classes
                .get(kind)
                .map(String::as_str)
                .unwrap_or("PhysicalActivity");
            let _ = writeln!(out, "(genls {kind} {class})");
        }
        for (i, a) in calendar.iter().enumerate() {
            let _ = writeln!(out, "(isa activity{} {})", i + 1, a.kind);
        }
        let _ = writeln!(out, "(source \"calendar\")");
        for (i, a) in calendar.iter().enumerate() {
            let _ = writeln!(
                out,
                "(onDay activity{} {}) (atTime activity{} \"{}\")",
                i + 1,
                DAYS[a.day],
                i + 1,
                clock(a.hour)
            );
        }
    }
    if !stated.is_empty() {
        let _ = writeln!(out, "(source \"Given preference\")");
        for p in stated {
            let _ = writeln!(out, "{}", p.term());
        }
    }
    if organizer.total() > 0 {
        let _ = writeln!(out, "(source \"Observed\")");
        for ((med, day, slot), _) in organizer.iter() {
            let _ = writeln!(out, "(pillAt {med} {} {})", DAYS[*day], SLOTS[*slot]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_times_read_as_the_calendar_writes_them() {
        assert_eq!(clock(9), "9am");
        assert_eq!(clock(12), "12pm");
        assert_eq!(clock(13), "1pm");
        assert_eq!(clock(19), "7pm");
    }
}
