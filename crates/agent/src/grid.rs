//! The organizer as the agent sees it: which pills are in which of the
//! 7 x 4 compartments, kept in step with the `(pillAt MED DAY SLOT)` and
//! `(pillCount MED DAY SLOT N)` facts,
//! and drawn as an ASCII picture.

use std::collections::BTreeMap;
use std::ops::ControlFlow;

use candor_kb::{Context, Pred, Symbol, Term};

/// The pills in the organizer, by (day index, slot index).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Grid {
    days: Vec<Symbol>,
    slots: Vec<Symbol>,
    cells: BTreeMap<(usize, usize), Vec<Symbol>>,
}

/// The symbols of `pred` facts `(pred NAME INDEX)`, in index order.
fn indexed(kb: &Context, pred: &str) -> Vec<Symbol> {
    let mut found: Vec<(i64, Symbol)> = Vec::new();
    let _ = kb.for_each_fact(
        Pred {
            name: Symbol::new(pred),
            arity: 2,
        },
        &[],
        &mut |_, fact| {
            if let [Term::Sym(name), Term::Int(i)] = fact.args() {
                found.push((*i, *name));
            }
            ControlFlow::Continue(())
        },
    );
    found.sort();
    found.dedup();
    found.into_iter().map(|(_, s)| s).collect()
}

impl Grid {
    /// The days and slots of `kb`'s `dayIndex` and `slotIndex` facts, and the
    /// pills of its `pillAt` facts (one pill per fact).
    pub fn from_kb(kb: &Context) -> Grid {
        let mut grid = Grid {
            days: indexed(kb, "dayIndex"),
            slots: indexed(kb, "slotIndex"),
            cells: BTreeMap::new(),
        };
        let mut pills = Vec::new();
        let _ = kb.for_each_fact(
            Pred {
                name: Symbol::new("pillAt"),
                arity: 3,
            },
            &[],
            &mut |_, fact| {
                if let [Term::Sym(m), Term::Sym(d), Term::Sym(s)] = fact.args() {
                    pills.push((*m, *d, *s));
                }
                ControlFlow::Continue(())
            },
        );
        for (med, day, slot) in pills {
            grid.add(med, day, slot);
        }
        // Two or more pills in one compartment are counted.
        let mut counted = Vec::new();
        let _ = kb.for_each_fact(
            Pred {
                name: Symbol::new("pillCount"),
                arity: 4,
            },
            &[],
            &mut |_, fact| {
                if let [Term::Sym(m), Term::Sym(d), Term::Sym(s), Term::Int(n)] = fact.args() {
                    counted.push((*m, *d, *s, usize::try_from(*n).unwrap_or(0)));
                }
                ControlFlow::Continue(())
            },
        );
        for (med, day, slot, n) in counted {
            while grid.count(med, day, slot) > n && grid.remove(med, day, slot) {}
            while grid.count(med, day, slot) < n && grid.add(med, day, slot) {}
        }
        grid
    }

    /// The day's index, Sunday 0.
    pub fn day_index(&self, day: Symbol) -> Option<usize> {
        self.days.iter().position(|d| *d == day)
    }

    /// The slot's index, morning 0.
    pub fn slot_index(&self, slot: Symbol) -> Option<usize> {
        self.slots.iter().position(|s| *s == slot)
    }

    /// The day at `index`.
    pub fn day(&self, index: usize) -> Option<Symbol> {
        self.days.get(index).copied()
    }

    /// The slot at `index`.
    pub fn slot(&self, index: usize) -> Option<Symbol> {
        self.slots.get(index).copied()
    }

    /// Puts one `med` in (day, slot); false when the day or slot is unknown.
    pub fn add(&mut self, med: Symbol, day: Symbol, slot: Symbol) -> bool {
        match (self.day_index(day), self.slot_index(slot)) {
            (Some(d), Some(s)) => {
                self.cells.entry((d, s)).or_default().push(med);
                true
            }
            _ => false,
        }
    }

    /// Takes one `med` out of (day, slot); false when there is none there.
    pub fn remove(&mut self, med: Symbol, day: Symbol, slot: Symbol) -> bool {
        let (Some(d), Some(s)) = (self.day_index(day), self.slot_index(slot)) else {
            return false;
        };
        let Some(cell) = self.cells.get_mut(&(d, s)) else {
            return false;
        };
        let Some(at) = cell.iter().position(|m| *m == med) else {
            return false;
        };
        cell.remove(at);
        if cell.is_empty() {
            self.cells.remove(&(d, s));
        }
        true
    }

    /// How many `med` pills are in (day, slot).
    pub fn count(&self, med: Symbol, day: Symbol, slot: Symbol) -> usize {
        match (self.day_index(day), self.slot_index(slot)) {
            (Some(d), Some(s)) => self
                .cells
                .get(&(d, s))
                .map_or(0, |c| c.iter().filter(|m| **m == med).count()),
            _ => 0,
        }
    }

    /// Every pill in the organizer.
    pub fn pills(&self) -> usize {
        self.cells.values().map(Vec::len).sum()
    }

    /// Every pill as (med, day, slot), by day then slot.
    pub fn placements(&self) -> Vec<(Symbol, Symbol, Symbol)> {
        let mut out = Vec::new();
        for (&(d, s), meds) in &self.cells {
            for med in meds {
                out.push((*med, self.days[d], self.slots[s]));
            }
        }
        out
    }

    /// The organizer as text: a row per slot, a column per day, each pill by
    /// its `initials`.
    pub fn draw(
        &self,
        day_label: &dyn Fn(Symbol) -> String,
        initials: &dyn Fn(Symbol) -> String,
    ) -> String {
        const WIDTH: usize = 7;
        let label_width = self
            .slots
            .iter()
            .map(|s| s.as_str().len())
            .max()
            .unwrap_or(0)
            + 1;
        let mut out = format!("{:label_width$}", "");
        for day in &self.days {
            let label: String = day_label(*day).chars().take(WIDTH - 1).collect();
            out.push_str(&format!("|{label:^width$}", width = WIDTH - 1));
        }
        out.push_str("|\n");
        let rule = format!(
            "{}{}+\n",
            "-".repeat(label_width),
            format!("+{}", "-".repeat(WIDTH - 1)).repeat(self.days.len())
        );
        out.push_str(&rule);
        for (s, slot) in self.slots.iter().enumerate() {
            out.push_str(&format!("{:label_width$}", slot.as_str()));
            for d in 0..self.days.len() {
                let text = self
                    .cells
                    .get(&(d, s))
                    .map(|meds| {
                        meds.iter()
                            .map(|m| initials(*m))
                            .collect::<Vec<_>>()
                            .join(" ")
                    })
                    .unwrap_or_default();
                let text: String = text.chars().take(WIDTH - 1).collect();
                out.push_str(&format!("|{text:^width$}", width = WIDTH - 1));
            }
            out.push_str("|\n");
        }
        out.push_str(&rule);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kb() -> Context {
        let mut kb = Context::new();
        kb.load_str(
            "(dayIndex Monday 1) (dayIndex Sunday 0) (slotIndex morning 0) (slotIndex noon 1)
             (pillAt VitaminD Sunday morning) (pillAt Levodopa Monday noon)",
            "<test>",
        )
        .unwrap();
        kb
    }

    #[test]
    fn the_grid_follows_adds_and_removes() {
        let mut grid = Grid::from_kb(&kb());
        let (l, mon, noon) = (
            Symbol::new("Levodopa"),
            Symbol::new("Monday"),
            Symbol::new("noon"),
        );
        assert_eq!(grid.day_index(mon), Some(1));
        assert_eq!(grid.pills(), 2);
        assert!(grid.add(l, mon, noon));
        assert_eq!(grid.count(l, mon, noon), 2);
        assert!(grid.remove(l, mon, noon));
        assert!(grid.remove(l, mon, noon));
        assert!(!grid.remove(l, mon, noon));
        assert!(!grid.add(l, Symbol::new("Funday"), noon));
        assert_eq!(
            grid.placements(),
            [(
                Symbol::new("VitaminD"),
                Symbol::new("Sunday"),
                Symbol::new("morning")
            )]
        );
    }

    #[test]
    fn the_picture_shows_each_pill_in_its_compartment() {
        let grid = Grid::from_kb(&kb());
        let picture = grid.draw(&|d| d.as_str()[..3].to_string(), &|m| {
            m.as_str()[..1].to_string()
        });
        let lines: Vec<&str> = picture.lines().collect();
        assert_eq!(lines[0], "        | Sun  | Mon  |");
        assert_eq!(lines[2], "morning |  V   |      |");
        assert_eq!(lines[3], "noon    |      |  L   |");
    }
}
