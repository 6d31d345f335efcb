//! The population's distributions, read from `knowledge/study/population.krf`,
//! and the draws the generator makes from them.

use std::collections::BTreeMap;
use std::path::Path;

use candor_kb::Term;
use rand::Rng;

use crate::error::StudyError;
use crate::facts::read_facts;

/// A categorical distribution: values with weights.
#[derive(Clone, Debug, Default)]
pub struct Weighted {
    /// The values, with their weights, in file order.
    pub choices: Vec<(Term, f64)>,
}

impl Weighted {
    /// Draws one value.
    pub fn draw(&self, rng: &mut impl Rng) -> &Term {
        let total: f64 = self.choices.iter().map(|(_, w)| w).sum();
        let mut at = rng.random::<f64>() * total;
        for (value, weight) in &self.choices {
            if at < *weight {
                return value;
            }
            at -= weight;
        }
        &self.choices[self.choices.len() - 1].0
    }

    /// Draws up to `n` distinct values, none of `exclude`, each by weight.
    pub fn draw_distinct(&self, n: usize, exclude: &[Term], rng: &mut impl Rng) -> Vec<Term> {
        let mut left: Vec<(Term, f64)> = self
            .choices
            .iter()
            .filter(|(v, _)| !exclude.contains(v))
            .cloned()
            .collect();
        let mut out = Vec::new();
        while out.len() < n && !left.is_empty() {
            let pick = Weighted {
                choices: left.clone(),
            }
            .draw(rng)
            .clone();
            left.retain(|(v, _)| *v != pick);
            out.push(pick);
        }
        out
    }
}

/// The population file: distributions, rates and ranges, by name.
#[derive(Clone, Debug, Default)]
pub struct Population {
    weights: BTreeMap<String, Weighted>,
    rates: BTreeMap<String, f64>,
    ranges: BTreeMap<String, (i64, i64)>,
    /// Medications everyone in the cohort takes.
    pub cohort_medications: Vec<String>,
    /// Activity kind -> the class the agent knows it by (`PhysicalActivity`).
    pub activity_classes: BTreeMap<String, String>,
    /// The days activities fall on.
    pub activity_days: Vec<String>,
    file: String,
}

impl Population {
    /// Reads `population.krf`.
    pub fn load(path: &Path) -> Result<Population, StudyError> {
        let mut population = Population {
            file: path.display().to_string(),
            ..Population::default()
        };
        for fact in read_facts(path)? {
            match fact.name() {
                "weight" => {
                    fact.arity(3)?;
                    let weight = fact.num(2)?;
                    if weight < 0.0 {
                        return Err(fact.bad("a weight cannot be negative"));
                    }
                    population
                        .weights
                        .entry(fact.sym(0)?)
                        .or_default()
                        .choices
                        .push((fact.term.args()[1].clone(), weight));
                }
                "rate" => {
                    fact.arity(2)?;
                    let p = fact.num(1)?;
                    if !(0.0..=1.0).contains(&p) {
                        return Err(fact.bad("a rate is a probability, from 0 to 1"));
                    }
                    population.rates.insert(fact.sym(0)?, p);
                }
                "range" => {
                    fact.arity(3)?;
                    let (low, high) = (fact.num(1)? as i64, fact.num(2)? as i64);
                    if low > high {
                        return Err(fact.bad("a range's low end is above its high end"));
                    }
                    population.ranges.insert(fact.sym(0)?, (low, high));
                }
                "cohortMedication" => population.cohort_medications.push(fact.arity(1)?.sym(0)?),
                "activityClass" => {
                    fact.arity(2)?;
                    population
                        .activity_classes
                        .insert(fact.sym(0)?, fact.sym(1)?);
                }
                "activityDay" => population.activity_days.push(fact.arity(1)?.sym(0)?),
                other => return Err(fact.bad(format!("the population has no predicate {other}"))),
            }
        }
        for name in population.weights.keys() {
            if population.weights[name]
                .choices
                .iter()
                .all(|(_, w)| *w == 0.0)
            {
                return Err(StudyError::Missing {
                    file: population.file.clone(),
                    message: format!("the distribution {name} has no value of weight above 0"),
                });
            }
        }
        Ok(population)
    }

    fn missing(&self, what: &str, name: &str) -> StudyError {
        StudyError::Missing {
            file: self.file.clone(),
            message: format!("no ({what} {name} ...)"),
        }
    }

    /// The distribution `name`.
    pub fn weights(&self, name: &str) -> Result<&Weighted, StudyError> {
        self.weights
            .get(name)
            .ok_or_else(|| self.missing("weight", name))
    }

    /// The probability `name`.
    pub fn rate(&self, name: &str) -> Result<f64, StudyError> {
        self.rates
            .get(name)
            .copied()
            .ok_or_else(|| self.missing("rate", name))
    }

    /// The range `name`.
    pub fn range(&self, name: &str) -> Result<(i64, i64), StudyError> {
        self.ranges
            .get(name)
            .copied()
            .ok_or_else(|| self.missing("range", name))
    }

    /// Checks every name the generator draws on is there, so a missing one
    /// is reported before any person is made.
    pub fn check_complete(&self) -> Result<(), StudyError> {
        for name in [
            "medicationsPerPerson",
            "otherMedication",
            "activitiesPerWeek",
            "activityKind",
            "activityHour",
            "slotsBeforeActivity",
            "sortOrder",
        ] {
            self.weights(name)?;
        }
        for name in RATES {
            self.rate(name)?;
        }
        for name in ["skillPercent", "hesitationSeconds"] {
            self.range(name)?;
        }
        if self.activity_days.is_empty() {
            return Err(self.missing("activityDay", ""));
        }
        Ok(())
    }
}

/// The rates the simulated person's behaviour reads.
pub const RATES: [&str; 12] = [
    "prefersOwnTime",
    "slipWrongSlot",
    "slipWrongDay",
    "slipExtraPill",
    "slipForgottenPill",
    "practiceFactor",
    "hesitatesBeforeHardStep",
    "looksAtRobotWhenHesitating",
    "asksWhyAfterHint",
    "statesPreferenceUpFront",
    "correctsRobot",
    "startsPartlyFilled",
];
