//! The study's arms: what the agent is given and what it may remember.

use std::collections::BTreeMap;

use crate::error::StudyError;
use crate::person::{Person, Preference};

/// One arm of the study.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Arm {
    /// The full agent, with the person's user model kept across weeks.
    Candor,
    /// The same agent with a fresh user model every week.
    NoMemory,
    /// A fresh agent each week, told as stated preferences what a plain
    /// counter has seen the person confirm at least k times.
    Frequency,
    /// A fresh agent each week told the hidden preferences (the upper bound).
    Oracle,
}

impl Arm {
    /// Every arm, in the order the tables show them.
    pub const ALL: [Arm; 4] = [Arm::Candor, Arm::NoMemory, Arm::Frequency, Arm::Oracle];

    /// The arm's name on the command line and in the outputs.
    pub fn name(self) -> &'static str {
        match self {
            Arm::Candor => "candor",
            Arm::NoMemory => "no-memory",
            Arm::Frequency => "frequency",
            Arm::Oracle => "oracle",
        }
    }

    /// Reads an arm's name.
    pub fn parse(name: &str) -> Result<Arm, StudyError> {
        Arm::ALL
            .into_iter()
            .find(|a| a.name() == name.trim())
            .ok_or_else(|| {
                StudyError::Usage(format!(
                    "unknown arm {name:?}: the arms are candor, no-memory, frequency, oracle"
                ))
            })
    }

    /// Reads a comma-separated list of arms.
    pub fn parse_list(list: &str) -> Result<Vec<Arm>, StudyError> {
        let mut arms = Vec::new();
        for name in list.split(',').filter(|s| !s.trim().is_empty()) {
            let arm = Arm::parse(name)?;
            if !arms.contains(&arm) {
                arms.push(arm);
            }
        }
        if arms.is_empty() {
            return Err(StudyError::Usage("no arm given".into()));
        }
        Ok(arms)
    }

    /// Whether the person's user model is kept across weeks.
    pub fn remembers(self) -> bool {
        self == Arm::Candor
    }
}

/// The frequency baseline: a plain counter over the preferences the person
/// confirmed (after a correction or a statement), adopting one once seen k
/// times. No analogy, no inference.
#[derive(Clone, Debug, Default)]
pub struct Counter {
    seen: BTreeMap<String, usize>,
    k: usize,
}

impl Counter {
    /// A counter adopting after `k` sightings.
    pub fn new(k: usize) -> Counter {
        Counter {
            seen: BTreeMap::new(),
            k,
        }
    }

    /// One more sighting of a preference (printed term).
    pub fn saw(&mut self, term: &str) {
        *self.seen.entry(term.to_owned()).or_insert(0) += 1;
    }

    /// The preferences adopted so far, as the person's preference objects.
    /// Only terms of the person's own kinds can be written into a case; the
    /// counter learns what the person confirmed, which is what they hold.
    pub fn adopted(&self, person: &Person) -> Vec<Preference> {
        person
            .preferences
            .iter()
            .filter(|p| self.seen.get(&p.term()).is_some_and(|n| *n >= self.k))
            .cloned()
            .collect()
    }

    /// How many times a preference was seen.
    pub fn count(&self, term: &str) -> usize {
        self.seen.get(term).copied().unwrap_or(0)
    }
}

/// The preferences an arm gives the agent as stated ones in a week's case.
pub fn stated(arm: Arm, person: &Person, counter: &Counter) -> Vec<Preference> {
    match arm {
        Arm::Candor | Arm::NoMemory => Vec::new(),
        Arm::Frequency => counter.adopted(person),
        Arm::Oracle => person.preferences_to_learn().into_iter().cloned().collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arms_read_by_name_and_unknown_ones_are_named() {
        assert_eq!(
            Arm::parse_list("candor,no-memory,frequency,oracle").unwrap(),
            Arm::ALL
        );
        let err = Arm::parse_list("candor,magic").unwrap_err().to_string();
        assert!(err.contains("magic"), "{err}");
    }

    #[test]
    fn the_counter_adopts_after_k_sightings() {
        let mut c = Counter::new(3);
        let t = "(prefers user (sortOrder byDay))";
        c.saw(t);
        c.saw(t);
        assert_eq!(c.count(t), 2);
        c.saw(t);
        assert_eq!(c.count(t), 3);
    }
}
