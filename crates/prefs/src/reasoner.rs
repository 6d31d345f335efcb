//! The Preference Reasoner: what the person said, corrected and confirmed,
//! what their first placements show, and what analogy with their past
//! episodes (and other people's) suggests, kept in a [`PreferenceStore`].

use std::cell::OnceCell;
use std::sync::Arc;

use candor_analogy::{MacFacParams, SageParams, Vocabulary};
use candor_kb::{Context, Source, Symbol, Term};
use rustc_hash::{FxHashMap, FxHashSet};

use crate::episode::{probe_case, Episode, EpisodeKind, Situation, EVIDENCE_PREDICATES};
use crate::error::PrefsError;
use crate::knowledge::PrefsKnowledge;
use crate::pools::OwnerPools;
use crate::record::{preference_parts, PreferenceRecord, Provenance};
use crate::sort_order::{sort_order_shown, Placement};
use crate::speech::{fill, preference_phrase, spoken, weekday, weeks_ago};
use crate::store::{PreferenceStore, StoredCase};

/// The owner name of the pool every person's cases also go into.
pub const POPULATION: &str = "population";

/// A question for the person, with the preferences it asks about.
#[derive(Clone, Debug, PartialEq)]
pub struct Question {
    /// The question in English.
    pub text: String,
    /// The preferences it asks about: the two contradicting ones, or the one to confirm.
    pub options: Vec<Term>,
}

/// What stating a preference did.
#[derive(Clone, Debug, PartialEq)]
pub enum Statement {
    /// It was recorded, replacing these (inferred or observed) preferences.
    Recorded {
        /// The preferences it overrode.
        overrode: Vec<Term>,
    },
    /// It contradicts a preference the person gave before: ask which holds.
    Ask(Question),
}

/// A preference suggested by analogy, and what became of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Hypothesis {
    /// The preference, in the new situation's names.
    pub preference: Term,
    /// The confidence: how much of the probe the mapping covers, weighted by pool and competition.
    pub confidence: f64,
    /// The pool member it came from: a SAGE generalization or an example case.
    pub member: String,
    /// The episode cited for it: the member itself or the newest case generalized in it.
    pub case: Option<String>,
    /// True when it reached the confidence threshold and is now a preference.
    pub used: bool,
    /// Below the threshold: the confirmation question to ask.
    pub question: Option<Question>,
}

/// What forgetting a preference withdrew.
#[derive(Clone, Debug, PartialEq)]
pub struct Forgetting {
    /// The person's cases that showed the preference, now forgotten: they
    /// leave the person's and the population's pools.
    pub cases: Vec<String>,
    /// The person's preferences inferred by analogy from those cases,
    /// retired with it.
    pub inferred: Vec<Term>,
    /// Other people's preferences inferred from those cases through the
    /// population pool, as (person, preference): retired too, since the
    /// person asked that their episode no longer teach anything.
    pub inferred_for_others: Vec<(String, Term)>,
    /// The facts truth maintenance withdrew with them.
    pub withdrawn: Vec<Term>,
    /// The withdrawn facts whose predicates the plan rests on (`replanWhenWithdrawn`): re-plan these.
    pub replan: Vec<Term>,
}

/// An explanation of where a preference came from.
#[derive(Clone, Debug, PartialEq)]
pub struct SourceExplanation {
    /// The sentence.
    pub text: String,
    /// The source label: `Given preference`, `Inferred by analogy` or `Observed`.
    pub label: &'static str,
    /// The case cited, for preferences inferred by analogy.
    pub case: Option<String>,
}

/// The reasoner over a store.
pub struct Reasoner<S: PreferenceStore> {
    knowledge: PrefsKnowledge,
    store: S,
    vocabulary: Vocabulary,
    sage: SageParams,
    macfac: MacFacParams,
    pools: FxHashMap<String, OwnerPools>,
    episodes: OnceCell<EpisodeIndex>,
}

/// The stored episodes, with the newest of each person and label found at once.
#[derive(Default)]
struct EpisodeIndex {
    episodes: Vec<Episode>,
    by_name: FxHashMap<String, usize>,
    newest: FxHashMap<(String, Term), usize>,
    newest_anyone: FxHashMap<Term, usize>,
}

impl EpisodeIndex {
    fn push(&mut self, episode: Episode) {
        let at = self.episodes.len();
        let label = episode.generic_label();
        let newer = |slot: &mut usize, episodes: &[Episode]| {
            if episodes[*slot].at <= episode.at {
                *slot = at;
            }
        };
        self.by_name.insert(episode.name.clone(), at);
        let key = (episode.person.clone(), label.clone());
        match self.newest.get_mut(&key) {
            Some(slot) => newer(slot, &self.episodes),
            None => {
                self.newest.insert(key, at);
            }
        }
        match self.newest_anyone.get_mut(&label) {
            Some(slot) => newer(slot, &self.episodes),
            None => {
                self.newest_anyone.insert(label, at);
            }
        }
        self.episodes.push(episode);
    }
}

/// The pools of a person (or of [`POPULATION`]) are stored under this prefix and the name.
const POOL_PREFIX: &str = "prefs-";

fn person_pool(person: &str) -> String {
    format!("{POOL_PREFIX}{person}")
}

impl<S: PreferenceStore> Reasoner<S> {
    /// A reasoner reading `knowledge`, keeping what it learns in `store`.
    pub fn new(knowledge: PrefsKnowledge, store: S) -> Reasoner<S> {
        let sage = SageParams {
            assimilation_threshold: knowledge.assimilation_threshold,
            ..SageParams::default()
        };
        Reasoner {
            knowledge,
            store,
            vocabulary: Vocabulary::default(),
            sage,
            macfac: MacFacParams {
                ubiquitous: EVIDENCE_PREDICATES.iter().map(|p| Symbol::new(p)).collect(),
                ..MacFacParams::default()
            },
            pools: FxHashMap::default(),
            episodes: OnceCell::new(),
        }
    }

    /// The knowledge it reads.
    pub fn knowledge(&self) -> &PrefsKnowledge {
        &self.knowledge
    }

    /// The store.
    pub fn store(&self) -> &S {
        &self.store
    }

    /// The store, to hand back to its owner.
    pub fn into_store(self) -> S {
        self.store
    }

    /// The person's preferences that hold now, oldest first.
    pub fn preferences(&self, person: &str) -> Result<Vec<PreferenceRecord>, PrefsError> {
        Ok(self
            .store
            .history(person)?
            .into_iter()
            .filter(PreferenceRecord::is_current)
            .collect())
    }

    /// True when `a` and `b` give different values to a single-valued preference.
    pub fn contradicts(&self, a: &Term, b: &Term) -> bool {
        let (Ok(a), Ok(b)) = (preference_parts(a), preference_parts(b)) else {
            return false;
        };
        let Some(position) = self.knowledge.exclusive_position(a.pred) else {
            return false;
        };
        a.who == b.who
            && a.pred == b.pred
            && a.args.len() == b.args.len()
            && a.args.len() >= position
            && a.args
                .iter()
                .zip(b.args)
                .enumerate()
                .all(|(i, (x, y))| (i + 1 == position) != (x == y))
    }

    /// Records what the person said. A preference they gave before that it
    /// contradicts makes a question instead; inferred ones it overrides.
    pub fn state(
        &mut self,
        person: &str,
        preference: Term,
        said: &str,
        at: f64,
    ) -> Result<Statement, PrefsError> {
        preference_parts(&preference)?;
        let current = self.preferences(person)?;
        if let Some(given) = current
            .iter()
            .find(|r| r.is_given() && self.contradicts(&r.term, &preference))
        {
            let first = preference_phrase(&self.knowledge, &given.term)?;
            let second = preference_phrase(&self.knowledge, &preference)?;
            let text = fill(
                &self.knowledge,
                "questionTemplate",
                "contradiction",
                &[("first", first), ("second", second)],
            )?;
            return Ok(Statement::Ask(Question {
                text,
                options: vec![given.term.clone(), preference],
            }));
        }
        if current.iter().any(|r| r.is_given() && r.term == preference) {
            return Ok(Statement::Recorded { overrode: vec![] });
        }
        let record = PreferenceRecord::new(
            preference,
            Provenance::Stated {
                said: said.to_owned(),
            },
            at,
        );
        let overrode = self.replace(person, record)?;
        Ok(Statement::Recorded { overrode })
    }

    /// The person confirmed `preference` (or chose it when asked which holds):
    /// it holds, given, and whatever contradicts it goes.
    pub fn confirm(
        &mut self,
        person: &str,
        preference: Term,
        at: f64,
    ) -> Result<Vec<Term>, PrefsError> {
        preference_parts(&preference)?;
        let existing = self
            .preferences(person)?
            .into_iter()
            .find(|r| r.term == preference);
        let mut record = match existing {
            Some(r) => {
                self.store.retire(person, &r.term, at)?;
                r
            }
            None => PreferenceRecord::new(
                preference,
                Provenance::Stated {
                    said: String::new(),
                },
                at,
            ),
        };
        record.confirmed_at = Some(at);
        record.retired_at = None;
        self.replace(person, record)
    }

    /// Commits `record`, retiring the current preferences it contradicts or repeats.
    fn replace(&mut self, person: &str, record: PreferenceRecord) -> Result<Vec<Term>, PrefsError> {
        let mut overrode = Vec::new();
        for old in self.preferences(person)? {
            if self.contradicts(&old.term, &record.term) {
                self.store.retire(person, &old.term, record.at)?;
                overrode.push(old.term);
            } else if old.term == record.term {
                self.store.retire(person, &old.term, record.at)?;
            }
        }
        self.store.commit(person, &record)?;
        Ok(overrode)
    }

    /// Learns from one episode: its case joins the person's pool and the
    /// population pool; a correction also becomes a preference.
    pub fn learn(&mut self, episode: &Episode) -> Result<Vec<Term>, PrefsError> {
        preference_parts(&episode.preference)?;
        self.store.add_case(&StoredCase {
            person: episode.person.clone(),
            name: episode.name.clone(),
            krf: episode.to_krf(),
        })?;
        if let Some(index) = self.episodes.get_mut() {
            index.push(episode.clone());
        }
        for owner in [person_pool(&episode.person), person_pool(POPULATION)] {
            self.load_pools(&owner)?;
            let (sage, vocabulary) = (&self.sage, &self.vocabulary);
            if let Some(pools) = self.pools.get_mut(&owner) {
                pools.add(episode, sage, vocabulary)?;
                pools.save(&mut self.store)?;
            }
        }
        if episode.kind != EpisodeKind::Correction {
            return Ok(vec![]);
        }
        let placed = |n: i64| {
            Term::app(
                "placedSlotsBefore",
                [
                    Term::Sym(episode.medication.name),
                    Term::Sym(episode.activity.name),
                    Term::Int(n),
                ],
            )
        };
        let correction = Term::app(
            "correction",
            [
                placed(episode.refused_slots_before.unwrap_or(episode.slots_before)),
                placed(episode.slots_before),
            ],
        );
        let record = PreferenceRecord::new(
            episode.preference.clone(),
            Provenance::Corrected { correction },
            episode.at,
        );
        self.replace(&episode.person, record)
    }

    fn load_pools(&mut self, owner: &str) -> Result<(), PrefsError> {
        if !self.pools.contains_key(owner) {
            let pools = OwnerPools::load(owner, &self.store, &self.sage, &self.vocabulary)?;
            self.pools.insert(owner.to_owned(), pools);
        }
        Ok(())
    }

    /// Gives the pools of `owner` (a person, or [`POPULATION`]) directly, such as generated ones.
    pub fn set_pools(&mut self, owner: &str, pools: OwnerPools) {
        self.pools.insert(person_pool(owner), pools);
    }

    /// Infers preferences for a new situation by analogy: a probe per
    /// medication (with the week's first activity) is matched by MAC/FAC
    /// against the person's pool and the population pool. Confident
    /// inferences become preferences marked `Inferred by analogy`; the rest
    /// come back with a confirmation question. Preferences the person gave
    /// are never overridden.
    pub fn infer(
        &mut self,
        person: &str,
        situation: &Situation,
        at: f64,
    ) -> Result<Vec<Hypothesis>, PrefsError> {
        self.infer_admissible(person, situation, at, &|_| true)
    }

    /// As [`Reasoner::infer`], keeping only the inferences `admissible`
    /// accepts, before any is used, asked about or stored: an analogy may
    /// carry a preference onto a medication it cannot apply to (a distance
    /// before activity for one not taken before activity), and what may
    /// bind what is the caller's knowledge, not the reasoner's.
    pub fn infer_admissible(
        &mut self,
        person: &str,
        situation: &Situation,
        at: f64,
        admissible: &dyn Fn(&Term) -> bool,
    ) -> Result<Vec<Hypothesis>, PrefsError> {
        let Some(activity) = situation.activities.first() else {
            return Ok(vec![]);
        };
        let owners = [
            (person_pool(person), 1.0),
            (person_pool(POPULATION), self.knowledge.population_weight),
        ];
        for (owner, _) in &owners {
            self.load_pools(owner)?;
        }
        let mut hypotheses = Vec::new();
        // A distance before activity is a preference only a medication
        // taken before activity can have (the study found analogy giving
        // one to Atorvastatin and Metoprolol).
        for medication in situation
            .medications
            .iter()
            .filter(|m| m.taken_before_activity())
        {
            let probe = probe_case(medication, activity, &self.vocabulary)?;
            // The best confidence of each inferred term, with where it came from.
            let mut best: Vec<(Term, f64, String, Term, String)> = Vec::new();
            for (owner, weight) in &owners {
                let Some(pools) = self.pools.get_mut(owner) else {
                    continue;
                };
                for reminder in pools.retrieve(&probe, &self.macfac) {
                    for inference in reminder.inferences.iter().filter(|i| admissible(i)) {
                        let confidence = reminder.score * weight;
                        match best.iter_mut().find(|b| &b.0 == inference) {
                            Some(b) if b.1 >= confidence => {}
                            Some(b) => {
                                *b = (
                                    inference.clone(),
                                    confidence,
                                    reminder.member.clone(),
                                    reminder.label.clone(),
                                    owner.clone(),
                                )
                            }
                            None => best.push((
                                inference.clone(),
                                confidence,
                                reminder.member.clone(),
                                reminder.label.clone(),
                                owner.clone(),
                            )),
                        }
                    }
                }
            }
            for (term, confidence, member, label, owner) in &best {
                // Competing values for the same single-valued preference share the belief.
                let rivals: f64 = best
                    .iter()
                    .filter(|b| self.contradicts(&b.0, term))
                    .map(|b| b.1)
                    .fold(0.0, f64::max);
                let confidence = confidence * confidence / (confidence + rivals);
                let case = self.cite(owner, member, label)?;
                hypotheses.push(self.settle(person, term.clone(), confidence, member, case, at)?);
            }
        }
        Ok(hypotheses)
    }

    /// Uses or asks about one hypothesis.
    fn settle(
        &mut self,
        person: &str,
        preference: Term,
        confidence: f64,
        member: &str,
        case: Option<String>,
        at: f64,
    ) -> Result<Hypothesis, PrefsError> {
        let current = self.preferences(person)?;
        let given = current.iter().any(|r| {
            r.is_given() && (r.term == preference || self.contradicts(&r.term, &preference))
        });
        // An inference the person had the robot forget is asked about, not
        // used again silently, however confident the analogy is.
        let forgotten = !current.iter().any(|r| r.term == preference)
            && self.store.history(person)?.iter().any(|r| {
                r.term == preference
                    && !r.is_current()
                    && matches!(r.provenance, Provenance::Analogy { .. })
            });
        let used = !given && !forgotten && confidence >= self.knowledge.confidence_threshold;
        let question = if used || given {
            None
        } else {
            let phrase = preference_phrase(&self.knowledge, &preference)?;
            Some(Question {
                text: fill(
                    &self.knowledge,
                    "questionTemplate",
                    "confirm",
                    &[("preference", phrase)],
                )?,
                options: vec![preference.clone()],
            })
        };
        let already = current.iter().any(|r| {
            r.term == preference
                && matches!(&r.provenance, Provenance::Analogy { case: c, .. } if Some(c) == case.as_ref())
        });
        if used && !already {
            let record = PreferenceRecord::new(
                preference.clone(),
                Provenance::Analogy {
                    case: case.clone().unwrap_or_else(|| member.to_owned()),
                    score: confidence,
                },
                at,
            );
            self.replace(person, record)?;
        }
        Ok(Hypothesis {
            preference,
            confidence,
            member: member.to_owned(),
            case,
            used,
            question,
        })
    }

    /// The episode to cite for a pool member: itself, or the newest case of
    /// the owner that showed the member's label.
    fn cite(&self, owner: &str, member: &str, label: &Term) -> Result<Option<String>, PrefsError> {
        let index = self.episode_index()?;
        if index.by_name.contains_key(member) {
            return Ok(Some(member.to_owned()));
        }
        let newest = if owner == person_pool(POPULATION) {
            index.newest_anyone.get(label)
        } else {
            owner
                .strip_prefix(POOL_PREFIX)
                .and_then(|person| index.newest.get(&(person.to_owned(), label.clone())))
        };
        Ok(newest.map(|&at| index.episodes[at].name.clone()))
    }

    fn episode_index(&self) -> Result<&EpisodeIndex, PrefsError> {
        if let Some(index) = self.episodes.get() {
            return Ok(index);
        }
        let mut index = EpisodeIndex::default();
        for case in self.store.cases()? {
            index.push(Episode::parse_krf(&case.krf, &case.name)?);
        }
        Ok(self.episodes.get_or_init(|| index))
    }

    /// Every stored episode, read from the store once.
    pub fn episodes(&self) -> Result<&[Episode], PrefsError> {
        Ok(&self.episode_index()?.episodes)
    }

    /// Reads the sorting order off the person's first placements; when they
    /// show one and the person has not given one, it holds, `Observed`.
    pub fn observe_placements(
        &mut self,
        person: &str,
        placements: &[Placement],
        at: f64,
    ) -> Result<Option<Term>, PrefsError> {
        let Some(order) = sort_order_shown(&self.knowledge, placements) else {
            return Ok(None);
        };
        let preference = Term::app(
            "prefers",
            [
                Term::sym("user"),
                Term::app("sortOrder", [Term::Sym(order)]),
            ],
        );
        let current = self.preferences(person)?;
        if current.iter().any(|r| {
            r.term == preference || (r.is_given() && self.contradicts(&r.term, &preference))
        }) {
            return Ok(None);
        }
        let evidence = placements[..self.knowledge.sort_order_evidence]
            .iter()
            .map(Placement::term)
            .collect();
        let record = PreferenceRecord::new(
            preference.clone(),
            Provenance::Observed {
                placements: evidence,
            },
            at,
        );
        self.replace(person, record)?;
        Ok(Some(preference))
    }

    /// A child of `parent` holding the person's preferences, each with its source label.
    pub fn context(&self, person: &str, parent: &Arc<Context>) -> Result<Context, PrefsError> {
        let mut context = Context::child(parent);
        for record in self.preferences(person)? {
            context.assert(record.term.clone(), Source::labelled(record.source_label()))?;
        }
        Ok(context)
    }

    /// Says where a preference the person holds came from.
    pub fn explain(
        &self,
        person: &str,
        preference: &Term,
        now: f64,
    ) -> Result<SourceExplanation, PrefsError> {
        let record = self
            .preferences(person)?
            .into_iter()
            .find(|r| &r.term == preference)
            .ok_or_else(|| not_held(person, preference))?;
        let phrase = preference_phrase(&self.knowledge, preference)?;
        let k = &self.knowledge;
        let given = |kind: &str, at: f64| -> Result<String, PrefsError> {
            fill(
                k,
                "sourceTemplate",
                kind,
                &[("weekday", weekday(k, at)?), ("preference", phrase.clone())],
            )
        };
        let label = record.source_label();
        let (text, case) = match (&record.provenance, record.confirmed_at) {
            (_, Some(at)) => (given("confirmed", at)?, None),
            (Provenance::Stated { .. }, None) => (given("stated", record.at)?, None),
            (Provenance::Corrected { .. }, None) => (given("corrected", record.at)?, None),
            (Provenance::Observed { .. }, None) => (
                fill(
                    k,
                    "sourceTemplate",
                    "observed",
                    &[("preference", phrase.clone())],
                )?,
                None,
            ),
            (Provenance::Analogy { case, .. }, None) => {
                let episode = self
                    .episodes()?
                    .iter()
                    .find(|e| &e.name == case)
                    .ok_or_else(|| PrefsError::Stored {
                        what: format!("case {case}"),
                        why: "the case this preference was inferred from is not stored".into(),
                    })?;
                let activity = k
                    .text("activityWord", &[Term::Sym(episode.activity.kind)])
                    .unwrap_or_else(|| spoken(k, &Term::Sym(episode.activity.kind)));
                let what = fill(
                    k,
                    "episodePhrase",
                    episode.kind.name(),
                    &[
                        ("med", spoken(k, &Term::Sym(episode.medication.name))),
                        ("activity", activity),
                    ],
                )?;
                let text = fill(
                    k,
                    "sourceTemplate",
                    "analogy",
                    &[
                        ("when", weeks_ago(k, episode.at, now)?),
                        ("episode", what),
                        ("preference", phrase.clone()),
                    ],
                )?;
                (text, Some(case.clone()))
            }
        };
        Ok(SourceExplanation { text, label, case })
    }

    /// Forgets a preference, and what was learned from it, through truth
    /// maintenance. The person's cases that showed the preference are
    /// forgotten, so analogy no longer draws on them, and the preferences
    /// inferred from those cases go with it. The week's context (`week`
    /// holds the domain rules and the week's facts) with the person's
    /// preferences is forward-chained, those preferences are retracted,
    /// and every fact derived from them that has no other support is
    /// withdrawn. The withdrawn facts of the `replanWhenWithdrawn`
    /// predicates are what must be re-planned. The store retires the
    /// preferences and forgets the cases; both stay on record.
    pub fn forget(
        &mut self,
        person: &str,
        preference: &Term,
        week: &Arc<Context>,
        at: f64,
    ) -> Result<Forgetting, PrefsError> {
        let held = self.preferences(person)?;
        if !held.iter().any(|r| &r.term == preference) {
            return Err(not_held(person, preference));
        }
        let cases: Vec<String> = self
            .episode_index()?
            .episodes
            .iter()
            .filter(|e| e.person == person && &e.preference == preference)
            .map(|e| e.name.clone())
            .collect();
        let inferred: Vec<Term> = held
            .iter()
            .filter(|r| {
                &r.term != preference
                    && matches!(&r.provenance, Provenance::Analogy { case, .. } if cases.contains(case))
            })
            .map(|r| r.term.clone())
            .collect();
        let mut context = self.context(person, week)?;
        context.derive()?;
        let derived: Vec<Term> = context
            .derived_facts()
            .into_iter()
            .map(|(t, _)| t)
            .collect();
        for term in std::iter::once(preference).chain(&inferred) {
            context.retract(term);
        }
        let withdrawn: Vec<Term> = derived
            .into_iter()
            .filter(|t| !context.contains(t))
            .collect();
        let replan_preds: FxHashSet<Symbol> = self
            .knowledge
            .values("replanWhenWithdrawn", &[])
            .iter()
            .filter_map(Term::as_sym)
            .collect();
        let replan = withdrawn
            .iter()
            .filter(|t| t.functor().is_some_and(|f| replan_preds.contains(&f)))
            .cloned()
            .collect();
        for term in std::iter::once(preference).chain(&inferred) {
            self.store.retire(person, term, at)?;
        }
        let mut inferred_for_others = Vec::new();
        if !cases.is_empty() {
            for name in &cases {
                self.store.forget_case(name, at)?;
            }
            self.rebuild_pools(person)?;
            for other in self.store.people()? {
                if other == person {
                    continue;
                }
                for record in self.preferences(&other)? {
                    if matches!(&record.provenance, Provenance::Analogy { case, .. } if cases.contains(case))
                    {
                        self.store.retire(&other, &record.term, at)?;
                        inferred_for_others.push((other.clone(), record.term));
                    }
                }
            }
        }
        Ok(Forgetting {
            cases,
            inferred,
            inferred_for_others,
            withdrawn,
            replan,
        })
    }

    /// Builds the pools of `person` and of the population again from the
    /// cases still in use, in the order they were learned, so that they
    /// are what they would be had the forgotten cases never been learned.
    fn rebuild_pools(&mut self, person: &str) -> Result<(), PrefsError> {
        self.episodes = OnceCell::new();
        let episodes = self.episode_index()?.episodes.clone();
        for (owner, whose) in [
            (person_pool(person), Some(person)),
            (person_pool(POPULATION), None),
        ] {
            let mut pools = OwnerPools::new(&owner);
            for episode in episodes
                .iter()
                .filter(|e| whose.is_none_or(|p| e.person == p))
            {
                pools.add(episode, &self.sage, &self.vocabulary)?;
            }
            pools.save(&mut self.store)?;
            self.pools.insert(owner, pools);
        }
        Ok(())
    }
}

fn not_held(person: &str, preference: &Term) -> PrefsError {
    PrefsError::NotAPreference {
        term: preference.to_string(),
        why: format!("{person} holds no such preference"),
    }
}
