//! SAGE generalization pools (Kuehne, Forbus, Gentner and Quinn 2000;
//! McLure, Friedman and Forbus 2015): cases that match well enough merge into
//! generalizations whose facts carry probabilities; the rest stay examples.

use std::fmt::Write as _;
use std::path::Path;

use candor_kb::{read_knowledge, Location, Statement, Symbol, Term};
use rustc_hash::FxHashMap;

use crate::case::{Case, ItemId, ItemKind};
use crate::error::{origin_only, AnalogyError};
use crate::macfac::ContentVector;
use crate::sme::{match_cases, Mapping, SmeParams};
use crate::vocabulary::Vocabulary;

/// The parameters of a pool.
#[derive(Clone, Debug, PartialEq)]
pub struct SageParams {
    /// A case joins a generalization (or example) when their normalized similarity reaches this.
    pub assimilation_threshold: f64,
    /// Facts less probable than this drop out of a generalization's summary.
    pub probability_cutoff: f64,
    /// At most this many members, the closest by content vectors, are compared with a new case by SME.
    pub candidates: usize,
    /// The parameters SME matches with.
    pub sme: SmeParams,
}

impl Default for SageParams {
    fn default() -> Self {
        SageParams {
            assimilation_threshold: 0.6,
            probability_cutoff: 0.2,
            candidates: 10,
            sme: SmeParams::default(),
        }
    }
}

/// A generalization: the merged facts of several cases, each with how many held it.
#[derive(Clone, Debug)]
pub struct Generalization {
    case: Case,
    size: usize,
    counts: FxHashMap<ItemId, usize>,
}

impl Generalization {
    fn from_example(case: Case) -> Generalization {
        let counts = case.facts.iter().map(|&f| (f, 1)).collect();
        let mut generalization = Generalization {
            case,
            size: 1,
            counts,
        };
        generalization.update_probabilities();
        generalization
    }

    /// The generalization's name.
    pub fn name(&self) -> &str {
        self.case.name()
    }

    /// How many cases it generalizes.
    pub fn size(&self) -> usize {
        self.size
    }

    /// The generalization as a case whose facts carry their probabilities.
    pub fn case(&self) -> &Case {
        &self.case
    }

    /// Every fact with its probability (how many of the cases held it, over the size).
    pub fn facts(&self) -> Vec<(Term, f64)> {
        self.case.facts_with_probability()
    }

    /// The facts at least as probable as `cutoff`.
    pub fn summary(&self, cutoff: f64) -> Vec<(Term, f64)> {
        self.facts()
            .into_iter()
            .filter(|(_, p)| *p >= cutoff)
            .collect()
    }

    fn update_probabilities(&mut self) {
        for &fact in &self.case.facts {
            let count = self.counts.get(&fact).copied().unwrap_or(0);
            self.case.probability[fact as usize] = count as f64 / self.size as f64;
        }
    }

    /// Merges `case` in, through `mapping` from this generalization (base) to the case (target).
    fn assimilate(
        &mut self,
        case: &Case,
        mapping: &Mapping,
        vocabulary: &Vocabulary,
    ) -> Result<(), AnalogyError> {
        let mut into: FxHashMap<ItemId, ItemId> = FxHashMap::default();
        for &(g, c) in &mapping.correspondences {
            into.insert(c, g);
        }
        let mut counted = rustc_hash::FxHashSet::default();
        for &fact in &case.facts {
            let g = self.translate(case, fact, &mut into, vocabulary)?;
            self.case.mark_fact(g);
            if counted.insert(g) {
                *self.counts.entry(g).or_default() += 1;
            }
        }
        self.size += 1;
        self.update_probabilities();
        Ok(())
    }

    /// The generalization's item for a case item, adding what it lacks.
    fn translate(
        &mut self,
        case: &Case,
        id: ItemId,
        into: &mut FxHashMap<ItemId, ItemId>,
        vocabulary: &Vocabulary,
    ) -> Result<ItemId, AnalogyError> {
        if let Some(&g) = into.get(&id) {
            return Ok(g);
        }
        let g = match &case.items[id as usize].kind {
            ItemKind::Entity(name) => {
                // An entity new to the generalization keeps its name unless that is taken.
                let mut fresh = name.clone();
                let mut n = 1;
                while self.case.find(&fresh).is_some() {
                    n += 1;
                    fresh = Term::sym(&format!("{name}-{n}"));
                }
                self.case.add_entity(fresh)
            }
            ItemKind::Expr { functor, args } => {
                let mut translated = Vec::with_capacity(args.len());
                for &a in args.iter() {
                    translated.push(self.translate(case, a, into, vocabulary)?);
                }
                let location = origin_only(self.case.name());
                self.case
                    .add_expr(*functor, translated, vocabulary, &location)?
            }
        };
        into.insert(id, g);
        Ok(g)
    }
}

/// What adding a case to a pool did.
#[derive(Clone, Debug, PartialEq)]
pub enum Assimilation {
    /// The case merged into an existing generalization.
    Joined {
        /// The generalization's name.
        generalization: String,
        /// The normalized similarity that let it in.
        similarity: f64,
    },
    /// The case and an example became a new generalization.
    Formed {
        /// The new generalization's name.
        generalization: String,
        /// The example it merged with.
        example: String,
        /// Their normalized similarity.
        similarity: f64,
    },
    /// Nothing was similar enough; the case stays an example.
    Kept {
        /// The best similarity found, if the pool held anything.
        best_similarity: Option<f64>,
    },
}

/// A generalization pool: generalizations and the examples not yet generalized.
#[derive(Clone, Debug)]
pub struct Pool {
    name: String,
    params: SageParams,
    vocabulary: Vocabulary,
    generalizations: Vec<Generalization>,
    examples: Vec<Case>,
    formed: usize,
}

impl Pool {
    /// An empty pool.
    pub fn new(name: &str, params: SageParams, vocabulary: Vocabulary) -> Pool {
        Pool {
            name: name.to_owned(),
            params,
            vocabulary,
            generalizations: Vec::new(),
            examples: Vec::new(),
            formed: 0,
        }
    }

    /// The pool's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The pool's parameters.
    pub fn params(&self) -> &SageParams {
        &self.params
    }

    /// Changes the pool's parameters for the cases added from now on.
    pub fn set_params(&mut self, params: SageParams) {
        self.params = params;
    }

    /// The generalizations.
    pub fn generalizations(&self) -> &[Generalization] {
        &self.generalizations
    }

    /// The examples not merged into any generalization.
    pub fn examples(&self) -> &[Case] {
        &self.examples
    }

    /// Adds a case: it joins the most similar generalization or example when
    /// the normalized similarity reaches the assimilation threshold, else it stays an example.
    pub fn add(&mut self, case: Case) -> Result<Assimilation, AnalogyError> {
        let sme = &self.params.sme;
        let members: Vec<(bool, usize, &Case)> = self
            .generalizations
            .iter()
            .map(|g| &g.case)
            .enumerate()
            .map(|(i, c)| (true, i, c))
            .chain(self.examples.iter().enumerate().map(|(i, c)| (false, i, c)))
            .collect();
        // As in SAGE, a large pool is first narrowed by content vectors (MAC);
        // SME then compares the case with the survivors.
        let probe = ContentVector::of(&case, &[]);
        let mut ranked: Vec<(f64, usize)> = members
            .iter()
            .enumerate()
            .map(|(at, (_, _, c))| (ContentVector::of(c, &[]).dot(&probe), at))
            .collect();
        ranked.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        ranked.truncate(self.params.candidates);
        let mut best: Option<(bool, usize, f64)> = None;
        for &(_, at) in &ranked {
            let (is_generalization, index, member) = members[at];
            let similarity = match_cases(member, &case, sme).similarity();
            if best.is_none_or(|(_, _, s)| similarity > s) {
                best = Some((is_generalization, index, similarity));
            }
        }
        let Some((is_generalization, index, similarity)) = best else {
            self.examples.push(case);
            return Ok(Assimilation::Kept {
                best_similarity: None,
            });
        };
        if similarity < self.params.assimilation_threshold {
            self.examples.push(case);
            return Ok(Assimilation::Kept {
                best_similarity: Some(similarity),
            });
        }
        if is_generalization {
            let generalization = &mut self.generalizations[index];
            let comparison = match_cases(&generalization.case, &case, sme);
            if let Some(mapping) = comparison.best() {
                generalization.assimilate(&case, mapping, &self.vocabulary)?;
            }
            return Ok(Assimilation::Joined {
                generalization: generalization.name().to_owned(),
                similarity,
            });
        }
        let example = self.examples.remove(index);
        let example_name = example.name().to_owned();
        self.formed += 1;
        let mut seed = example;
        seed.set_name(&self.fresh_generalization_name());
        let mut generalization = Generalization::from_example(seed);
        let comparison = match_cases(&generalization.case, &case, sme);
        if let Some(mapping) = comparison.best() {
            generalization.assimilate(&case, mapping, &self.vocabulary)?;
        }
        let name = generalization.name().to_owned();
        self.generalizations.push(generalization);
        Ok(Assimilation::Formed {
            generalization: name,
            example: example_name,
            similarity,
        })
    }

    fn fresh_generalization_name(&self) -> String {
        let mut n = self.formed;
        loop {
            let name = format!("{}-gen-{n}", self.name);
            if !self.generalizations.iter().any(|g| g.name() == name) {
                return name;
            }
            n += 1;
        }
    }

    /// The pool as `.krf` text that [`Pool::parse_krf`] reads back.
    pub fn to_krf(&self) -> String {
        let name = Term::sym(&self.name);
        let mut out = String::new();
        let _ = writeln!(out, ";; SAGE generalization pool {name}");
        let _ = writeln!(out, "(sagePool {name})");
        let _ = writeln!(
            out,
            "(sageAssimilationThreshold {name} {})",
            decimal(self.params.assimilation_threshold)
        );
        let _ = writeln!(
            out,
            "(sageProbabilityCutoff {name} {})",
            decimal(self.params.probability_cutoff)
        );
        for g in &self.generalizations {
            let _ = writeln!(
                out,
                "(sageGeneralization {name} {} {})",
                Term::sym(g.name()),
                g.size
            );
        }
        for e in &self.examples {
            let _ = writeln!(out, "(sageExample {name} {})", Term::sym(e.name()));
        }
        for g in &self.generalizations {
            let _ = writeln!(out, "\n(in-microtheory {})", Term::sym(g.name()));
            for &fact in &g.case.facts {
                let count = g.counts.get(&fact).copied().unwrap_or(0);
                let _ = writeln!(out, "(sageFact {} {count})", g.case.term(fact));
            }
        }
        for e in &self.examples {
            let _ = writeln!(out, "\n(in-microtheory {})", Term::sym(e.name()));
            for fact in e.facts() {
                let _ = writeln!(out, "{fact}");
            }
        }
        out
    }

    /// Writes the pool to a `.krf` file.
    pub fn write_krf(&self, path: &Path) -> Result<(), AnalogyError> {
        std::fs::write(path, self.to_krf()).map_err(|source| AnalogyError::Io {
            path: path.display().to_string(),
            source,
        })
    }

    /// Reads a pool from a `.krf` file written by [`Pool::write_krf`].
    pub fn read_krf(
        path: &Path,
        sme: SmeParams,
        vocabulary: Vocabulary,
    ) -> Result<Pool, AnalogyError> {
        let text = std::fs::read_to_string(path).map_err(|source| AnalogyError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Pool::parse_krf(&text, &path.display().to_string(), sme, vocabulary)
    }

    /// Reads a pool from `.krf` text.
    pub fn parse_krf(
        text: &str,
        origin: &str,
        sme: SmeParams,
        vocabulary: Vocabulary,
    ) -> Result<Pool, AnalogyError> {
        let mut pool = Pool::new(
            "",
            SageParams {
                sme,
                ..SageParams::default()
            },
            vocabulary,
        );
        let mut sizes: Vec<(Symbol, usize, Location)> = Vec::new();
        let mut example_names: Vec<Symbol> = Vec::new();
        let mut gen_facts: FxHashMap<Symbol, Vec<(Term, usize, Location)>> = FxHashMap::default();
        let mut example_facts: FxHashMap<Symbol, Vec<(Term, Location)>> = FxHashMap::default();
        for item in read_knowledge(text, origin)? {
            let bad = |why: &str| AnalogyError::BadPool {
                location: item.location.clone(),
                why: why.to_owned(),
            };
            let Statement::Fact(fact) = item.statement else {
                return Err(bad("a pool holds facts, not rules"));
            };
            let head = fact.functor().map(Symbol::as_str).unwrap_or("");
            let args = fact.args();
            match (item.microtheory, head) {
                (None, "sagePool") => {
                    pool.name = symbol_arg(args, 0)
                        .ok_or_else(|| bad("sagePool names the pool"))?
                        .to_string()
                }
                (None, "sageAssimilationThreshold") => {
                    pool.params.assimilation_threshold = args
                        .get(1)
                        .and_then(Term::as_number)
                        .ok_or_else(|| bad("the threshold is a number"))?
                }
                (None, "sageProbabilityCutoff") => {
                    pool.params.probability_cutoff = args
                        .get(1)
                        .and_then(Term::as_number)
                        .ok_or_else(|| bad("the cutoff is a number"))?
                }
                (None, "sageGeneralization") => {
                    let g = symbol_arg(args, 1)
                        .ok_or_else(|| bad("sageGeneralization POOL NAME SIZE"))?;
                    let size = args
                        .get(2)
                        .and_then(Term::as_number)
                        .filter(|s| *s >= 1.0)
                        .ok_or_else(|| {
                            bad("a generalization's size is a whole number of at least 1")
                        })?;
                    sizes.push((g, size as usize, item.location.clone()));
                }
                (None, "sageExample") => example_names
                    .push(symbol_arg(args, 1).ok_or_else(|| bad("sageExample POOL NAME"))?),
                (None, _) => {
                    return Err(bad("expected sagePool, sageGeneralization or sageExample"))
                }
                (Some(mt), "sageFact") if sizes.iter().any(|(g, _, _)| *g == mt) => {
                    let [fact, count] = args else {
                        return Err(bad("sageFact FACT COUNT"));
                    };
                    let count = count
                        .as_number()
                        .filter(|c| *c >= 0.0)
                        .ok_or_else(|| bad("a fact's count is a whole number"))?;
                    gen_facts.entry(mt).or_default().push((
                        fact.clone(),
                        count as usize,
                        item.location.clone(),
                    ));
                }
                (Some(mt), _) => example_facts
                    .entry(mt)
                    .or_default()
                    .push((fact.clone(), item.location.clone())),
            }
        }
        if pool.name.is_empty() {
            return Err(AnalogyError::BadPool {
                location: origin_only(origin),
                why: "no (sagePool NAME) statement".into(),
            });
        }
        for (name, size, _) in sizes {
            let mut case = Case::new(name.as_str());
            let mut counts = FxHashMap::default();
            for (fact, count, location) in gen_facts.remove(&name).unwrap_or_default() {
                let id = case.add_fact_at(&fact, &pool.vocabulary, &location)?;
                counts.insert(id, count.min(size));
            }
            let mut generalization = Generalization { case, size, counts };
            generalization.update_probabilities();
            pool.generalizations.push(generalization);
        }
        pool.formed = pool.generalizations.len();
        for name in example_names {
            let mut case = Case::new(name.as_str());
            for (fact, location) in example_facts.remove(&name).unwrap_or_default() {
                case.add_fact_at(&fact, &pool.vocabulary, &location)?;
            }
            pool.examples.push(case);
        }
        Ok(pool)
    }
}

fn symbol_arg(args: &[Term], at: usize) -> Option<Symbol> {
    args.get(at).and_then(Term::as_sym)
}

fn decimal(x: f64) -> String {
    match candor_kb::Decimal::new(x) {
        Some(d) => Term::Dec(d).to_string(),
        None => "0.0".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candor_kb::read_terms;

    fn case(name: &str, text: &str) -> Case {
        let facts: Vec<_> = read_terms(text, name)
            .unwrap()
            .into_iter()
            .map(|s| s.term)
            .collect();
        Case::from_facts(name, &facts, &Vocabulary::default()).unwrap()
    }

    fn morning_case(name: &str, med: &str, extra: &str) -> Case {
        case(
            name,
            &format!(
                "(isa {med} Medication) (takenAt {med} morning) (prefers user (sortOrder byDay)) \
                 (causes (takenAt {med} morning) (prefers user (sortOrder byDay))) {extra}"
            ),
        )
    }

    #[test]
    fn similar_cases_form_a_generalization_with_probabilities() {
        let mut pool = Pool::new("prefs", SageParams::default(), Vocabulary::default());
        assert_eq!(
            pool.add(morning_case("c1", "Levodopa", "(isa appt Walk)"))
                .unwrap(),
            Assimilation::Kept {
                best_similarity: None
            }
        );
        let formed = pool.add(morning_case("c2", "VitaminD", "")).unwrap();
        assert!(
            matches!(formed, Assimilation::Formed { ref example, .. } if example == "c1"),
            "{formed:?}"
        );
        let joined = pool.add(morning_case("c3", "Aspirin", "")).unwrap();
        assert!(matches!(joined, Assimilation::Joined { .. }), "{joined:?}");
        let g = &pool.generalizations()[0];
        assert_eq!(g.size(), 3);
        let probability = |fact: &str| {
            g.facts()
                .into_iter()
                .find(|(t, _)| t.to_string() == fact)
                .map(|(_, p)| p)
        };
        assert_eq!(probability("(prefers user (sortOrder byDay))"), Some(1.0));
        assert_eq!(probability("(isa appt Walk)"), Some(1.0 / 3.0));
        assert!(g
            .summary(0.5)
            .iter()
            .all(|(t, _)| t.to_string() != "(isa appt Walk)"));
        // A dissimilar case stays an example.
        let kept = pool
            .add(case("c4", "(owns bob car) (drives bob car)"))
            .unwrap();
        assert!(matches!(kept, Assimilation::Kept { .. }));
        assert_eq!(pool.examples().len(), 1);
    }

    #[test]
    fn pools_round_trip_through_krf() {
        let mut pool = Pool::new("prefs", SageParams::default(), Vocabulary::default());
        pool.add(morning_case("c1", "Levodopa", "(isa appt Walk)"))
            .unwrap();
        pool.add(morning_case("c2", "VitaminD", "")).unwrap();
        pool.add(case("c4", "(owns bob car)")).unwrap();
        let text = pool.to_krf();
        let back = Pool::parse_krf(
            &text,
            "pool.krf",
            SmeParams::default(),
            Vocabulary::default(),
        )
        .unwrap();
        assert_eq!(back.to_krf(), text);
        assert_eq!(back.generalizations()[0].size(), 2);
        assert_eq!(back.examples()[0].name(), "c4");
    }

    #[test]
    fn bad_pool_statements_name_their_line() {
        let err = Pool::parse_krf(
            "(sagePool p)\n(sageGeneralization p g zero)",
            "p.krf",
            SmeParams::default(),
            Vocabulary::default(),
        )
        .unwrap_err();
        assert!(
            err.to_string().starts_with("p.krf:2:1: bad pool file"),
            "{err}"
        );
    }
}
