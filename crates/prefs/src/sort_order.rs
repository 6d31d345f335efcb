//! The task-level preference: the sorting order (`byMedication` or
//! `byDay`) that the person's first placements show, by the
//! `sortOrderShownBy` and `sortOrderEvidence` facts.

use candor_kb::{Symbol, Term};

use crate::knowledge::PrefsKnowledge;

/// A pill the person put in the organizer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Placement {
    /// The medication.
    pub med: Symbol,
    /// The day.
    pub day: Symbol,
    /// The slot.
    pub slot: Symbol,
}

impl Placement {
    /// The placement as a `(placed MED DAY SLOT)` term.
    pub fn term(&self) -> Term {
        Term::app(
            "placed",
            [
                Term::Sym(self.med),
                Term::Sym(self.day),
                Term::Sym(self.slot),
            ],
        )
    }

    /// The placement's `medication`, `day` or `slot`, as knowledge names them.
    fn aspect(&self, name: Symbol) -> Option<Symbol> {
        match name.as_str() {
            "medication" => Some(self.med),
            "day" => Some(self.day),
            "slot" => Some(self.slot),
            _ => None,
        }
    }
}

/// The order the first placements show, if enough of them keep one aspect
/// and vary another as a `sortOrderShownBy` fact says.
pub fn sort_order_shown(knowledge: &PrefsKnowledge, placements: &[Placement]) -> Option<Symbol> {
    let n = knowledge.sort_order_evidence;
    let first = placements.get(..n)?;
    knowledge.sort_order_signs.iter().find_map(|sign| {
        let same: Option<Vec<Symbol>> = first.iter().map(|p| p.aspect(sign.same)).collect();
        let different: Option<Vec<Symbol>> =
            first.iter().map(|p| p.aspect(sign.different)).collect();
        let (same, mut different) = (same?, different?);
        let kept = same.windows(2).all(|w| w[0] == w[1]);
        different.sort_unstable();
        different.dedup();
        (kept && different.len() == first.len()).then_some(sign.order)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn knowledge() -> PrefsKnowledge {
        PrefsKnowledge::load_dir(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../knowledge/pill-sorting"
        ))
        .unwrap()
    }

    fn placed(med: &str, day: &str) -> Placement {
        Placement {
            med: Symbol::new(med),
            day: Symbol::new(day),
            slot: Symbol::new("morning"),
        }
    }

    #[test]
    fn one_medication_on_different_days_is_by_medication() {
        let k = knowledge();
        let first = [
            placed("Levodopa", "Sunday"),
            placed("Levodopa", "Monday"),
            placed("Levodopa", "Tuesday"),
            placed("VitaminD", "Tuesday"),
        ];
        assert_eq!(
            sort_order_shown(&k, &first).map(Symbol::as_str),
            Some("byMedication")
        );
    }

    #[test]
    fn different_medications_on_one_day_is_by_day() {
        let k = knowledge();
        let first = [
            placed("Levodopa", "Sunday"),
            placed("VitaminD", "Sunday"),
            placed("Metformin", "Sunday"),
        ];
        assert_eq!(
            sort_order_shown(&k, &first).map(Symbol::as_str),
            Some("byDay")
        );
    }

    #[test]
    fn too_few_or_mixed_placements_show_nothing() {
        let k = knowledge();
        assert_eq!(k.sort_order_evidence, 3);
        let two = [placed("Levodopa", "Sunday"), placed("Levodopa", "Monday")];
        assert_eq!(sort_order_shown(&k, &two), None);
        let mixed = [
            placed("Levodopa", "Sunday"),
            placed("VitaminD", "Monday"),
            placed("Levodopa", "Tuesday"),
        ];
        assert_eq!(sort_order_shown(&k, &mixed), None);
        let repeated = [
            placed("Levodopa", "Sunday"),
            placed("Levodopa", "Sunday"),
            placed("Levodopa", "Monday"),
        ];
        assert_eq!(sort_order_shown(&k, &repeated), None);
    }
}
