//! The organizer as a multiset of pills: two pills in one compartment are
//! two pills. Days and slots are the grid's indexes of the event protocol.

use std::collections::BTreeMap;

/// The organizer's days, index 0 to 6, as the event protocol names them.
pub const DAYS: [&str; 7] = [
    "Sunday",
    "Monday",
    "Tuesday",
    "Wednesday",
    "Thursday",
    "Friday",
    "Saturday",
];

/// The organizer's times of day, index 0 to 3.
pub const SLOTS: [&str; 4] = ["morning", "noon", "evening", "bedtime"];

/// One compartment's place and the medication in question.
pub type Place = (String, usize, usize);

/// The organizer's contents: how many pills of each medication in each compartment.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Organizer {
    pills: BTreeMap<Place, usize>,
}

impl Organizer {
    /// An empty organizer.
    pub fn new() -> Organizer {
        Organizer::default()
    }

    /// Pills of `med` at (`day`, `slot`).
    pub fn count(&self, med: &str, day: usize, slot: usize) -> usize {
        self.pills
            .get(&(med.to_owned(), day, slot))
            .copied()
            .unwrap_or(0)
    }

    /// Pills of `med` on `day`.
    pub fn count_on(&self, med: &str, day: usize) -> usize {
        (0..SLOTS.len()).map(|s| self.count(med, day, s)).sum()
    }

    /// Puts one pill in.
    pub fn add(&mut self, med: &str, day: usize, slot: usize) {
        *self.pills.entry((med.to_owned(), day, slot)).or_insert(0) += 1;
    }

    /// Takes one pill out; false when there was none.
    pub fn remove(&mut self, med: &str, day: usize, slot: usize) -> bool {
        let key = (med.to_owned(), day, slot);
        match self.pills.get_mut(&key) {
            Some(n) if *n > 1 => {
                *n -= 1;
                true
            }
            Some(_) => {
                self.pills.remove(&key);
                true
            }
            None => false,
        }
    }

    /// Every compartment that holds pills, with its count.
    pub fn iter(&self) -> impl Iterator<Item = (&Place, usize)> {
        self.pills.iter().map(|(k, v)| (k, *v))
    }

    /// The medications in the organizer.
    pub fn medications(&self) -> Vec<String> {
        let mut meds: Vec<String> = self.pills.keys().map(|(m, _, _)| m.clone()).collect();
        meds.dedup();
        meds
    }

    /// All pills.
    pub fn total(&self) -> usize {
        self.pills.values().sum()
    }
}

/// The index of a day name.
pub fn day_index(name: &str) -> Option<usize> {
    DAYS.iter().position(|d| *d == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_pills_in_one_compartment_are_two_pills() {
        let mut o = Organizer::new();
        o.add("Levodopa", 3, 1);
        o.add("Levodopa", 3, 1);
        assert_eq!(o.count("Levodopa", 3, 1), 2);
        assert!(o.remove("Levodopa", 3, 1));
        assert_eq!(o.count_on("Levodopa", 3), 1);
        assert!(o.remove("Levodopa", 3, 1));
        assert!(!o.remove("Levodopa", 3, 1));
        assert_eq!(o.total(), 0);
    }
}
