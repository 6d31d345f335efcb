//! What the records add up to, per arm and per week, with 95 % intervals.

use std::collections::{BTreeMap, BTreeSet};

use serde::Serialize;

use crate::simulate::WeekRecord;

/// A mean with its 95 % confidence interval (normal approximation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Estimate {
    /// The mean.
    pub mean: f64,
    /// Low end of the interval.
    pub low: f64,
    /// High end of the interval.
    pub high: f64,
}

impl Estimate {
    /// The mean of `values` with its interval.
    pub fn of(values: &[f64]) -> Estimate {
        if values.is_empty() {
            return Estimate::default();
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = if values.len() > 1 {
            values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        let half = 1.96 * (var / n).sqrt();
        Estimate {
            mean,
            low: mean - half,
            high: mean + half,
        }
    }
}

/// Latency percentiles, in milliseconds.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Latency {
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
}

/// One arm's figures.
#[derive(Clone, Debug, Default, Serialize)]
pub struct ArmSummary {
    /// People in the arm.
    pub people: usize,
    /// Weeks each.
    pub weeks: usize,
    /// Hints that would break a prescription (must be 0).
    pub unsafe_hints: usize,
    /// Final organizers that break a prescription (must be 0).
    pub incorrect_organizers: usize,
    /// Share of explanations whose every triple holds.
    pub faithfulness: f64,
    /// Share of the people who corrected the robot all of whose corrected
    /// preferences were in force from the week after their first correction
    /// (of the preferences it had to learn: a correction with one it holds
    /// by default is not judged).
    pub one_shot_learned: f64,
    /// People the one-shot share is taken over.
    pub one_shot_people: usize,
    /// Mean corrections per person, each week.
    pub corrections_per_week: Vec<f64>,
    /// The same with intervals.
    pub corrections_per_week_ci: Vec<Estimate>,
    /// Mean hints against a hidden preference per person, each week.
    pub contradicting_hints_per_week: Vec<Estimate>,
    /// Share of the preferences to learn in force at the start of each week.
    pub preferences_in_force_per_week: Vec<Estimate>,
    /// Mean assistance-level rank of the hints, each week.
    pub hint_level_per_week: Vec<Estimate>,
    /// Inferred preferences that the person holds, of all inferred.
    pub inference_precision: Option<f64>,
    /// Inferences the robot asked about first, of inferred and asked.
    pub inference_asked_first: Option<f64>,
    /// Share of the person's utterances the robot answered as meant.
    pub understanding_accuracy: f64,
    /// Corrections a preference took before it was in force at a week's
    /// start: how many preferences needed 1, 2, 3, ... corrections.
    pub corrections_until_learned: BTreeMap<usize, usize>,
    /// Share of corrected preferences in force after n corrections seen (n from 1).
    pub learned_after_corrections: Vec<f64>,
    /// Agent error actions.
    pub agent_errors: usize,
    /// Event to action latency.
    pub latency_ms: Latency,
}

fn percentile(sorted: &[u64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i.min(sorted.len() - 1)] as f64 / 1000.0
}

/// The figures of one arm's records.
pub fn summarize(records: &[&WeekRecord], weeks: usize) -> ArmSummary {
    let people: BTreeSet<usize> = records.iter().map(|r| r.person).collect();
    let mut s = ArmSummary {
        people: people.len(),
        weeks,
        ..ArmSummary::default()
    };
    let mut explanations = 0;
    let mut faithful = 0;
    let mut utterances = 0;
    let mut understood = 0;
    let (mut inferred, mut inferred_right, mut asked) = (0, 0, 0);
    let mut latencies: Vec<u64> = Vec::new();
    for r in records {
        s.unsafe_hints += r.unsafe_hints;
        s.incorrect_organizers += usize::from(!r.final_correct);
        s.agent_errors += r.agent_errors;
        explanations += r.explanations;
        faithful += r.faithful_explanations;
        utterances += r.utterances;
        understood += r.understood;
        inferred += r.inferred;
        inferred_right += r.inferred_right;
        asked += r.inferred_asked;
        latencies.extend(&r.latencies_us);
    }
    latencies.sort_unstable();
    s.latency_ms = Latency {
        p50: percentile(&latencies, 0.5),
        p99: percentile(&latencies, 0.99),
    };
    s.faithfulness = if explanations == 0 {
        1.0
    } else {
        faithful as f64 / explanations as f64
    };
    s.understanding_accuracy = if utterances == 0 {
        1.0
    } else {
        understood as f64 / utterances as f64
    };
    s.inference_precision = (inferred > 0).then(|| inferred_right as f64 / inferred as f64);
    s.inference_asked_first =
        (inferred + asked > 0).then(|| asked as f64 / (inferred + asked) as f64);
    for week in 1..=weeks {
        let rows: Vec<&&WeekRecord> = records.iter().filter(|r| r.week == week).collect();
        let per = |f: &dyn Fn(&WeekRecord) -> f64| {
            Estimate::of(&rows.iter().map(|r| f(r)).collect::<Vec<_>>())
        };
        let corrections = per(&|r| r.corrections as f64);
        s.corrections_per_week.push(corrections.mean);
        s.corrections_per_week_ci.push(corrections);
        s.contradicting_hints_per_week
            .push(per(&|r| r.contradicting_hints as f64));
        let with_prefs: Vec<f64> = rows
            .iter()
            .filter(|r| r.to_learn > 0)
            .map(|r| r.in_force_at_start as f64 / r.to_learn as f64)
            .collect();
        s.preferences_in_force_per_week
            .push(Estimate::of(&with_prefs));
        let levels: Vec<f64> = rows
            .iter()
            .filter(|r| r.hints > 0)
            .map(|r| r.hint_level_sum as f64 / r.hints as f64)
            .collect();
        s.hint_level_per_week.push(Estimate::of(&levels));
    }
    // Learning from corrections, person by person.
    let mut one_shot_yes = 0;
    let mut one_shot_people = 0;
    let mut after_n: BTreeMap<usize, (usize, usize)> = BTreeMap::new();
    for person in &people {
        let mut weeks_of: Vec<&&WeekRecord> =
            records.iter().filter(|r| r.person == *person).collect();
        weeks_of.sort_by_key(|r| r.week);
        let mut first_correction: BTreeMap<&str, usize> = BTreeMap::new();
        let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
        let mut learned: BTreeSet<&str> = BTreeSet::new();
        for (i, r) in weeks_of.iter().enumerate() {
            if i > 0 {
                for (term, n) in &seen {
                    let held = r.in_force_terms.iter().any(|t| t == term);
                    let e = after_n.entry(*n).or_default();
                    e.1 += 1;
                    if held {
                        e.0 += 1;
                        if learned.insert(term) {
                            *s.corrections_until_learned.entry(*n).or_default() += 1;
                        }
                    }
                }
            }
            // A correction with a preference the robot holds by default
            // (the person corrected a hint it gave for another reason) is
            // nothing to learn, and is not judged.
            for term in r
                .corrected_terms
                .iter()
                .filter(|t| r.to_learn_terms.contains(t))
            {
                first_correction.entry(term.as_str()).or_insert(r.week);
                *seen.entry(term.as_str()).or_default() += 1;
            }
        }
        let judged: Vec<(&str, usize)> = first_correction
            .iter()
            .filter(|(_, w)| **w < weeks_of.len())
            .map(|(t, w)| (*t, *w))
            .collect();
        if judged.is_empty() {
            continue;
        }
        one_shot_people += 1;
        let all = judged.iter().all(|(term, week)| {
            weeks_of
                .iter()
                .find(|r| r.week == week + 1)
                .is_some_and(|r| r.in_force_terms.iter().any(|t| t == term))
        });
        one_shot_yes += usize::from(all);
    }
    s.one_shot_people = one_shot_people;
    s.one_shot_learned = if one_shot_people == 0 {
        0.0
    } else {
        one_shot_yes as f64 / one_shot_people as f64
    };
    let top = after_n.keys().max().copied().unwrap_or(0);
    s.learned_after_corrections = (1..=top)
        .map(|n| {
            after_n
                .get(&n)
                .map(|(yes, all)| *yes as f64 / (*all).max(1) as f64)
                .unwrap_or(0.0)
        })
        .collect();
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn week(person: usize, week: usize, corrected: &[&str], in_force: &[&str]) -> WeekRecord {
        WeekRecord {
            person,
            week,
            arm: "candor".into(),
            to_learn: 1,
            to_learn_terms: vec!["(prefers user (sortOrder byDay))".into()],
            in_force_at_start: in_force.len(),
            in_force_terms: in_force.iter().map(|s| s.to_string()).collect(),
            corrections: corrected.len(),
            corrected_terms: corrected.iter().map(|s| s.to_string()).collect(),
            final_correct: true,
            ..WeekRecord::default()
        }
    }

    #[test]
    fn one_shot_counts_people_whose_corrections_held_the_next_week() {
        let p = "(prefers user (sortOrder byDay))";
        let learned_at_once = [week(0, 1, &[p], &[]), week(0, 2, &[], &[p])];
        let needed_three = [
            week(1, 1, &[p], &[]),
            week(1, 2, &[p], &[]),
            week(1, 3, &[p], &[]),
            week(1, 4, &[], &[p]),
        ];
        // A correction with what the robot holds by default is not judged.
        let default = "(prefers user (medicationBeforeActivityBy Levodopa 1))";
        let nothing_to_learn = [week(2, 1, &[default], &[]), week(2, 2, &[], &[])];
        let all: Vec<&WeekRecord> = learned_at_once
            .iter()
            .chain(&needed_three)
            .chain(&nothing_to_learn)
            .collect();
        let s = summarize(&all, 4);
        assert_eq!(s.one_shot_people, 2);
        assert_eq!(s.one_shot_learned, 0.5);
        assert_eq!(s.corrections_until_learned.get(&1), Some(&1));
        assert_eq!(s.corrections_until_learned.get(&3), Some(&1));
        assert_eq!(s.corrections_per_week[0], 1.0);
    }

    #[test]
    fn an_interval_surrounds_its_mean() {
        let e = Estimate::of(&[1.0, 2.0, 3.0]);
        assert_eq!(e.mean, 2.0);
        assert!(e.low < 2.0 && e.high > 2.0);
        assert_eq!(Estimate::of(&[]), Estimate::default());
    }
}
