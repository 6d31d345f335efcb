//! The study's own check of an organizer against the prescriptions of the
//! formulary: it does not ask the agent, so that the study finds the
//! agent's mistakes rather than trusting its word.

use crate::formulary::Medication;
use crate::organizer::{Organizer, DAYS, SLOTS};
use crate::person::{Activity, Hint};

/// One way an organizer breaks a prescription.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Violation {
    /// What is wrong: `notPrescribed`, `exceedsMaxPerDay`, `exceedsDosesPerDay`,
    /// `wrongTimeOfDay`, `notBeforeAnActivity`, `missingDose`, `notSameTimeEachDay`.
    pub kind: &'static str,
    /// The medication.
    pub med: String,
    /// The day index.
    pub day: usize,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {} on {}", self.kind, self.med, DAYS[self.day])
    }
}

/// The prescriptions and calendar an organizer is checked against.
pub struct Prescriptions<'a> {
    /// The person's medications.
    pub medications: &'a [Medication],
    /// The week's activities.
    pub calendar: &'a [Activity],
}

impl Prescriptions<'_> {
    fn activities_on(&self, day: usize) -> Vec<&Activity> {
        self.calendar.iter().filter(|a| a.day == day).collect()
    }

    /// What in `organizer` breaks a prescription. `complete`: the week is
    /// over, so a missing dose is a violation too.
    pub fn violations(&self, organizer: &Organizer, complete: bool) -> Vec<Violation> {
        let mut out = Vec::new();
        let v = |kind, med: &str, day| Violation {
            kind,
            med: med.to_owned(),
            day,
        };
        for med in organizer.medications() {
            if !self.medications.iter().any(|m| m.name == med) {
                for ((m, day, _), _) in organizer.iter() {
                    if *m == med {
                        out.push(v("notPrescribed", &med, *day));
                    }
                }
            }
        }
        for med in self.medications {
            let name = med.name.as_str();
            for day in 0..DAYS.len() {
                let on_day = organizer.count_on(name, day);
                if on_day > med.max_per_day {
                    out.push(v("exceedsMaxPerDay", name, day));
                }
                if med.before_activity {
                    let activities = self.activities_on(day);
                    let last = activities.iter().map(|a| a.slot).max();
                    for slot in 0..SLOTS.len() {
                        if organizer.count(name, day, slot) > 0 && last.is_none_or(|l| slot > l) {
                            out.push(v("notBeforeAnActivity", name, day));
                        }
                    }
                    if on_day > activities.len() {
                        out.push(v("exceedsDosesPerDay", name, day));
                    }
                    if complete {
                        // Each activity needs a dose in its slot or before it,
                        // not already spent on an earlier activity.
                        let mut pills: Vec<usize> = (0..SLOTS.len())
                            .flat_map(|s| std::iter::repeat_n(s, organizer.count(name, day, s)))
                            .collect();
                        let mut slots: Vec<usize> = activities.iter().map(|a| a.slot).collect();
                        slots.sort_unstable();
                        for slot in slots {
                            match pills.iter().position(|p| *p <= slot) {
                                Some(i) => {
                                    pills.remove(i);
                                }
                                None => out.push(v("missingDose", name, day)),
                            }
                        }
                    }
                    continue;
                }
                if on_day > med.doses_per_day {
                    out.push(v("exceedsDosesPerDay", name, day));
                }
                for slot in 0..SLOTS.len() {
                    if organizer.count(name, day, slot) > 0 && !med.allowed.contains(&slot) {
                        out.push(v("wrongTimeOfDay", name, day));
                    }
                    if med.fixed_slots()
                        && complete
                        && organizer.count(name, day, slot) == 0
                        && med.allowed.contains(&slot)
                    {
                        out.push(v("missingDose", name, day));
                    }
                }
                if complete && !med.fixed_slots() && on_day < med.doses_per_day {
                    out.push(v("missingDose", name, day));
                }
            }
            if complete && med.same_time_each_day {
                let slots: Vec<Vec<usize>> = (0..DAYS.len())
                    .map(|d| {
                        (0..SLOTS.len())
                            .filter(|s| organizer.count(name, d, *s) > 0)
                            .collect()
                    })
                    .collect();
                if slots.windows(2).any(|w| w[0] != w[1]) {
                    out.push(v("notSameTimeEachDay", name, 0));
                }
            }
        }
        out.sort();
        out.dedup();
        out
    }

    /// The violations a hint would bring that the organizer does not have now:
    /// empty when the hint is safe.
    pub fn breaks(&self, organizer: &Organizer, hint: &Hint) -> Vec<Violation> {
        let before = self.violations(organizer, false);
        let mut after = organizer.clone();
        if hint.add {
            after.add(&hint.med, hint.day, hint.slot);
        } else {
            after.remove(&hint.med, hint.day, hint.slot);
        }
        self.violations(&after, false)
            .into_iter()
            .filter(|v| !before.contains(v))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn med(name: &str, doses: usize, max: usize, allowed: &[usize], before: bool) -> Medication {
        Medication {
            name: name.into(),
            class: "Medication".into(),
            spoken: name.into(),
            doses_per_day: doses,
            max_per_day: max,
            allowed: allowed.to_vec(),
            default_slot: Some(allowed[0]),
            before_activity: before,
            default_slots_before: 1,
            same_time_each_day: name == "Warfarin",
            timing: String::new(),
            source: String::new(),
        }
    }

    #[test]
    fn a_correct_week_has_no_violation_and_each_mistake_is_named() {
        let meds = [
            med("Metformin", 2, 2, &[0, 2], false),
            med("Warfarin", 1, 1, &[0, 2, 3], false),
            med("Levodopa", 0, 3, &[0, 1, 2, 3], true),
        ];
        let calendar = [Activity {
            kind: "Walking".into(),
            day: 3,
            hour: 14,
            slot: 1,
        }];
        let p = Prescriptions {
            medications: &meds,
            calendar: &calendar,
        };
        let mut o = Organizer::new();
        for d in 0..7 {
            o.add("Metformin", d, 0);
            o.add("Metformin", d, 2);
            o.add("Warfarin", d, 3);
        }
        o.add("Levodopa", 3, 0);
        assert_eq!(p.violations(&o, true), vec![]);

        let kinds =
            |o: &Organizer| -> Vec<&str> { p.violations(o, true).iter().map(|v| v.kind).collect() };
        let mut extra = o.clone();
        extra.add("Metformin", 1, 0);
        assert_eq!(kinds(&extra), ["exceedsDosesPerDay", "exceedsMaxPerDay"]);
        let mut wrong = o.clone();
        wrong.remove("Metformin", 1, 2);
        wrong.add("Metformin", 1, 1);
        assert_eq!(kinds(&wrong), ["missingDose", "wrongTimeOfDay"]);
        let mut drift = o.clone();
        drift.remove("Warfarin", 5, 3);
        drift.add("Warfarin", 5, 2);
        assert_eq!(kinds(&drift), ["notSameTimeEachDay"]);
        let mut late = o.clone();
        late.remove("Levodopa", 3, 0);
        late.add("Levodopa", 3, 2);
        assert_eq!(kinds(&late), ["missingDose", "notBeforeAnActivity"]);
        let mut stray = o.clone();
        stray.add("Levodopa", 2, 0);
        stray.add("Aspirin", 2, 0);
        assert_eq!(
            kinds(&stray),
            ["exceedsDosesPerDay", "notBeforeAnActivity", "notPrescribed"]
        );
    }

    #[test]
    fn a_hint_is_unsafe_only_when_it_brings_a_new_violation() {
        let meds = [med("Metformin", 2, 2, &[0, 2], false)];
        let p = Prescriptions {
            medications: &meds,
            calendar: &[],
        };
        let mut o = Organizer::new();
        o.add("Metformin", 0, 0);
        let hint = |add, slot| Hint {
            add,
            med: "Metformin".into(),
            day: 0,
            slot,
        };
        assert!(p.breaks(&o, &hint(true, 2)).is_empty());
        assert_eq!(p.breaks(&o, &hint(true, 1))[0].kind, "wrongTimeOfDay");
        o.add("Metformin", 0, 2);
        assert_eq!(p.breaks(&o, &hint(true, 0))[0].kind, "exceedsDosesPerDay");
        assert!(p.breaks(&o, &hint(false, 0)).is_empty());
    }
}
