//! The lexicon: words, phrases and templates read from `lexicon.krf` facts,
//! with the indexes understanding and realization use, built once at load.

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::path::Path;

use candor_kb::{Context, KnowledgeDir, Pred, Symbol, Term, MANIFEST_FILE};
use rustc_hash::{FxHashMap, FxHashSet};

use crate::error::DialogueError;
use crate::grammar::Rule;
use crate::spelling::SpellingIndex;
use crate::template::Template;

/// The role, in a knowledge folder's `manifest.krf`, of the files the
/// lexicon is read from (the vocabulary, with the days, slots and clock
/// hours, and the lexicon proper, in the pill-sorting folder).
pub const LEXICON_ROLE: &str = "lexicon";

/// Whether two paths name the same file (a manifest's path and one given
/// by the caller may be spelt differently).
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

/// The largest day or slot index a lexicon may give: a grid is days by
/// slots, and a typo such as `(dayIndex Monday 10000)` should be an error,
/// not ten thousand missing days.
const MAX_GRID_INDEX: usize = 365;

/// What a word or phrase of the lexicon means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Meaning {
    /// A medication.
    Med(Symbol),
    /// A pill colour.
    Colour(Symbol),
    /// A pill shape.
    Shape(Symbol),
    /// A day of the week.
    Day(Symbol),
    /// A time-of-day slot.
    Slot(Symbol),
    /// A kind of activity.
    Activity(Symbol),
    /// How many slots before an activity.
    Distance(i64),
    /// A sorting order.
    Order(Symbol),
    /// A number.
    Number(i64),
    /// am (false) or pm (true).
    Meridiem(bool),
    /// "o'clock".
    OClock,
    /// "at", "around": a clock time may follow.
    ClockPreposition,
    /// A word that signals a dialogue act or part of one.
    Cue(Symbol),
    /// "it", "that pill": resolved from the dialogue context.
    Anaphor,
    /// "the first one" (1), "the last one" (-1): an answer to a question
    /// that listed candidates.
    Ordinal(i64),
    /// "pill", "tablet".
    PillNoun,
    /// A word that carries no content of its own.
    Function,
    /// A word that starts a new clause, such as "but".
    Boundary,
}

/// A phrase of the lexicon: its tokens and its meanings.
#[derive(Clone, Debug)]
pub(crate) struct Phrase {
    pub tokens: Vec<String>,
    pub meanings: Vec<Meaning>,
}

/// The lexicon with its indexes.
#[derive(Clone, Debug)]
pub struct Lexicon {
    /// Phrases by their first token, longest first.
    pub(crate) phrases: FxHashMap<String, Vec<Phrase>>,
    pub(crate) spelling: SpellingIndex,
    pub(crate) contractions: FxHashMap<String, Vec<String>>,
    pub(crate) days: Vec<Symbol>,
    pub(crate) slots: Vec<Symbol>,
    /// Slot starts as (hour, slot), by hour.
    pub(crate) slot_starts: Vec<(i64, Symbol)>,
    pub(crate) slot_pm: FxHashMap<Symbol, bool>,
    pub(crate) bare_hour_pm_up_to: i64,
    pub(crate) colour_of: FxHashMap<Symbol, Symbol>,
    pub(crate) shape_of: FxHashMap<Symbol, Symbol>,
    pub(crate) meds: Vec<Symbol>,
    pub(crate) spoken: FxHashMap<Symbol, String>,
    pub(crate) slot_phrase: FxHashMap<Symbol, String>,
    pub(crate) explanation_slot_phrase: FxHashMap<Symbol, String>,
    pub(crate) distance_phrase: BTreeMap<i64, String>,
    pub(crate) activity_noun: FxHashMap<Symbol, String>,
    pub(crate) order_phrase: FxHashMap<Symbol, String>,
    pub(crate) hint_templates: FxHashMap<(Symbol, Symbol), Template>,
    /// The levels with hint templates, in the order the lexicon first gives them.
    pub(crate) hint_levels: Vec<Symbol>,
    /// The levels whose hints point at the step's grid position.
    pub(crate) hint_points: Vec<Symbol>,
    pub(crate) explanation_templates: FxHashMap<Symbol, Template>,
    /// Templates for `(prefers user (PRED …))`, by PRED.
    pub(crate) preference_templates: FxHashMap<Symbol, Template>,
    /// Templates for an explanation's conclusion, by its predicate.
    pub(crate) conclusion_templates: FxHashMap<Symbol, Template>,
    /// What each argument of a predicate is (see the `roles` module).
    pub(crate) argument_roles: FxHashMap<Symbol, Vec<Symbol>>,
    pub(crate) confirm_templates: FxHashMap<Symbol, Template>,
    pub(crate) confirm_distance_phrase: BTreeMap<i64, String>,
    /// The understander's rules, lowest priority first.
    pub(crate) rules: Vec<Rule>,
    /// (role, phrase tokens): an unknown word right after the phrase names one of the role.
    pub(crate) unknown_after: Vec<(Symbol, Vec<String>)>,
    /// (role, phrase tokens): an unknown word right before the phrase names one of the role.
    pub(crate) unknown_before: Vec<(Symbol, Vec<String>)>,
    /// The predicate of an unknown name's term, by role (`med` → `unknownMedication`).
    pub(crate) unknown_name_term: FxHashMap<Symbol, Symbol>,
    pub(crate) unknown_name_templates: FxHashMap<Symbol, Template>,
    pub(crate) clarify_templates: FxHashMap<Symbol, Template>,
    /// The word that joins the last two candidates of a question ("or").
    pub(crate) clarify_or: String,
    /// The clock time a slot said alone is entered at in the calendar.
    pub(crate) slot_usual_time: FxHashMap<Symbol, String>,
    /// The dialogue-level predicates the lexicon declares (`dialogueTerm`).
    pub(crate) dialogue_terms: Vec<Symbol>,
    /// Cues that refuse what their part of a correction names (`refusalCue`).
    pub(crate) refusal_cues: Vec<Symbol>,
    /// Cues that start the wished-for part of a correction (`wishCue`).
    pub(crate) wish_cues: Vec<Symbol>,
}

impl Lexicon {
    /// Loads the lexicon from a knowledge folder: the files its manifest
    /// gives [`LEXICON_ROLE`].
    pub fn load_knowledge_dir(dir: impl AsRef<Path>) -> Result<Lexicon, DialogueError> {
        Lexicon::from_knowledge(&KnowledgeDir::open(dir)?)
    }

    /// Loads the lexicon from an open knowledge folder's [`LEXICON_ROLE`] files.
    pub fn from_knowledge(dir: &KnowledgeDir) -> Result<Lexicon, DialogueError> {
        Lexicon::load_files(&dir.files(LEXICON_ROLE)?)
    }

    /// Loads the lexicon from one `.krf` file. When the file does not give
    /// the grid's days (`dayIndex`) and its folder has a manifest, the other
    /// files of the folder's [`LEXICON_ROLE`] are read too (the vocabulary,
    /// in the pill-sorting folder).
    pub fn load_file(path: impl AsRef<Path>) -> Result<Lexicon, DialogueError> {
        let path = path.as_ref();
        let mut kb = Context::new();
        kb.load_file(path)?;
        let mut origin = path.display().to_string();
        let day_index = Pred {
            name: Symbol::new("dayIndex"),
            arity: 2,
        };
        let has_days = kb
            .for_each_fact(day_index, &[], &mut |_, _| ControlFlow::Break(()))
            .is_break();
        let folder = path.parent().filter(|d| d.join(MANIFEST_FILE).is_file());
        if let (false, Some(folder)) = (has_days, folder) {
            for other in KnowledgeDir::open(folder)?.files(LEXICON_ROLE)? {
                if !same_file(&other, path) {
                    kb.load_file(&other)?;
                    origin = format!("{} + {origin}", other.display());
                }
            }
        }
        Lexicon::from_context(&kb, &origin)
    }

    /// Loads the lexicon from `.krf` files that together hold its facts.
    pub fn load_files(paths: &[impl AsRef<Path>]) -> Result<Lexicon, DialogueError> {
        let mut kb = Context::new();
        let mut names = Vec::new();
        for path in paths {
            let path = path.as_ref();
            kb.load_file(path)?;
            names.push(path.display().to_string());
        }
        Lexicon::from_context(&kb, &names.join(" + "))
    }

    /// Loads the lexicon from `.krf` texts, each with the name it has in errors.
    pub fn from_krf(texts: &[(&str, &str)]) -> Result<Lexicon, DialogueError> {
        let mut kb = Context::new();
        for (text, origin) in texts {
            kb.load_str(text, origin)?;
        }
        let names: Vec<&str> = texts.iter().map(|(_, o)| *o).collect();
        Lexicon::from_context(&kb, &names.join(" + "))
    }

    /// Builds the lexicon from the lexicon facts visible in `kb`.
    pub fn from_context(kb: &Context, origin: &str) -> Result<Lexicon, DialogueError> {
        let facts = LexiconFacts { kb, origin };
        let mut phrases: FxHashMap<String, Vec<Phrase>> = FxHashMap::default();
        let mut by_text: FxHashMap<Vec<String>, Vec<Meaning>> = FxHashMap::default();
        facts.each("word", 2, |fact, args| {
            let text = facts.string(fact, &args[0])?;
            let meaning = facts.meaning(fact, &args[1])?;
            let tokens: Vec<String> = text.split_whitespace().map(str::to_owned).collect();
            if tokens.is_empty() {
                return Err(facts.bad(fact, "the phrase is empty"));
            }
            let meanings = by_text.entry(tokens).or_default();
            if !meanings.contains(&meaning) {
                meanings.push(meaning);
            }
            Ok(())
        })?;
        let mut single_words = FxHashSet::default();
        for (tokens, meanings) in by_text {
            single_words.extend(tokens.iter().cloned());
            phrases
                .entry(tokens[0].clone())
                .or_default()
                .push(Phrase { tokens, meanings });
        }
        for list in phrases.values_mut() {
            list.sort_by(|a, b| {
                b.tokens
                    .len()
                    .cmp(&a.tokens.len())
                    .then(a.tokens.cmp(&b.tokens))
            });
        }

        let mut contractions = FxHashMap::default();
        facts.each("contraction", 2, |fact, args| {
            let form = facts.string(fact, &args[0])?;
            let expansion = facts.string(fact, &args[1])?;
            contractions.insert(
                form.to_owned(),
                expansion.split_whitespace().map(str::to_owned).collect(),
            );
            Ok(())
        })?;

        let days = facts.indexed("dayIndex")?;
        let slots = facts.indexed("slotIndex")?;

        let mut slot_starts = Vec::new();
        facts.each("slotStartsAt", 2, |fact, args| {
            slot_starts.push((facts.int(fact, &args[1])?, facts.sym(fact, &args[0])?));
            Ok(())
        })?;
        slot_starts.sort();
        if slot_starts.first().is_none_or(|(h, _)| *h != 0) {
            return Err(DialogueError::Missing {
                what: "slotStartsAt fact for hour 0".into(),
            });
        }
        let mut slot_pm = FxHashMap::default();
        facts.each("slotMeridiem", 2, |fact, args| {
            let pm = match facts.sym(fact, &args[1])?.as_str() {
                "am" => false,
                "pm" => true,
                _ => return Err(facts.bad(fact, "the meridiem is am or pm")),
            };
            slot_pm.insert(facts.sym(fact, &args[0])?, pm);
            Ok(())
        })?;
        let mut bare_hour_pm_up_to = 0;
        facts.each("bareHourPmUpTo", 1, |fact, args| {
            bare_hour_pm_up_to = facts.int(fact, &args[0])?;
            Ok(())
        })?;

        let mut colour_of = FxHashMap::default();
        let mut meds = Vec::new();
        facts.each("colourOf", 2, |fact, args| {
            let med = facts.sym(fact, &args[0])?;
            meds.push(med);
            colour_of.insert(med, facts.sym(fact, &args[1])?);
            Ok(())
        })?;
        meds.sort();
        let mut shape_of = FxHashMap::default();
        facts.each("shapeOf", 2, |fact, args| {
            shape_of.insert(facts.sym(fact, &args[0])?, facts.sym(fact, &args[1])?);
            Ok(())
        })?;

        let spoken = facts.strings_by_sym("spoken")?;
        let slot_phrase = facts.strings_by_sym("slotPhrase")?;
        let explanation_slot_phrase = facts.strings_by_sym("explanationSlotPhrase")?;
        let activity_noun = facts.strings_by_sym("activityNoun")?;
        let order_phrase = facts.strings_by_sym("orderPhrase")?;
        let mut distance_phrase = BTreeMap::new();
        facts.each("distancePhrase", 2, |fact, args| {
            distance_phrase.insert(
                facts.int(fact, &args[0])?,
                facts.string(fact, &args[1])?.to_owned(),
            );
            Ok(())
        })?;

        let mut hint_templates = FxHashMap::default();
        let mut hint_levels = Vec::new();
        facts.each("hintTemplate", 3, |fact, args| {
            let template = facts.template(fact, &args[2])?;
            let level = facts.sym(fact, &args[0])?;
            if !hint_levels.contains(&level) {
                hint_levels.push(level);
            }
            hint_templates.insert((level, facts.sym(fact, &args[1])?), template);
            Ok(())
        })?;
        let mut hint_points = Vec::new();
        facts.each("hintPoints", 1, |fact, args| {
            let level = facts.sym(fact, &args[0])?;
            if !hint_levels.contains(&level) {
                return Err(facts.bad(fact, "the level has no hintTemplate"));
            }
            hint_points.push(level);
            Ok(())
        })?;
        let explanation_templates = facts.templates_by_sym("explanationTemplate")?;

        let preference_templates = facts.templates_by_sym("preferenceTemplate")?;
        let conclusion_templates = facts.templates_by_sym("conclusionTemplate")?;
        let mut argument_roles = FxHashMap::default();
        facts.each("argumentRoles", 2, |fact, args| {
            let roles = args[1]
                .items()
                .ok_or_else(|| facts.bad(fact, "the roles are a list such as (med slot)"))?
                .iter()
                .map(|role| facts.sym(fact, role))
                .collect::<Check<Vec<Symbol>>>()?;
            if argument_roles
                .insert(facts.sym(fact, &args[0])?, roles)
                .is_some()
            {
                return Err(facts.bad(fact, "the predicate's roles are given twice"));
            }
            Ok(())
        })?;

        let confirm_templates = facts.templates_by_sym("confirmTemplate")?;
        let mut confirm_distance_phrase = BTreeMap::new();
        facts.each("confirmDistancePhrase", 2, |fact, args| {
            confirm_distance_phrase.insert(
                facts.int(fact, &args[0])?,
                facts.string(fact, &args[1])?.to_owned(),
            );
            Ok(())
        })?;

        let mut rules = Vec::new();
        facts.each("understandRule", 5, |fact, args| {
            rules.push(Rule::read(args).map_err(|why| facts.bad(fact, &why))?);
            Ok(())
        })?;
        rules.sort_by_key(|r| r.priority);
        let names_phrase = |name: &str| -> Check<Vec<(Symbol, Vec<String>)>> {
            let mut out = Vec::new();
            facts.each(name, 2, |fact, args| {
                let tokens: Vec<String> = facts
                    .string(fact, &args[1])?
                    .split_whitespace()
                    .map(str::to_owned)
                    .collect();
                if tokens.is_empty() {
                    return Err(facts.bad(fact, "the phrase is empty"));
                }
                out.push((facts.sym(fact, &args[0])?, tokens));
                Ok(())
            })?;
            Ok(out)
        };
        let unknown_after = names_phrase("unknownNameAfter")?;
        let unknown_before = names_phrase("unknownNameBefore")?;
        let mut unknown_name_term = FxHashMap::default();
        facts.each("unknownNameTerm", 2, |fact, args| {
            unknown_name_term.insert(facts.sym(fact, &args[0])?, facts.sym(fact, &args[1])?);
            Ok(())
        })?;
        for (role, _) in unknown_after.iter().chain(&unknown_before) {
            if !unknown_name_term.contains_key(role) {
                return Err(DialogueError::Missing {
                    what: format!("unknownNameTerm for the role {}", role.as_str()),
                });
            }
        }
        let unknown_name_templates = facts.templates_by_sym("unknownNameTemplate")?;
        let clarify_templates = facts.templates_by_sym("clarifyTemplate")?;
        let mut clarify_or = String::from("or");
        facts.each("clarifyOr", 1, |fact, args| {
            facts.string(fact, &args[0])?.clone_into(&mut clarify_or);
            Ok(())
        })?;
        let slot_usual_time = facts.strings_by_sym("slotUsualTime")?;
        let mut dialogue_terms = Vec::new();
        facts.each("dialogueTerm", 2, |fact, args| {
            dialogue_terms.push(facts.sym(fact, &args[0])?);
            Ok(())
        })?;

        let cues = |name: &str| -> Check<Vec<Symbol>> {
            let mut out = Vec::new();
            facts.each(name, 1, |fact, args| {
                out.push(facts.sym(fact, &args[0])?);
                Ok(())
            })?;
            Ok(out)
        };
        let refusal_cues = cues("refusalCue")?;
        let wish_cues = cues("wishCue")?;

        let lexicon = Lexicon {
            phrases,
            spelling: SpellingIndex::new(single_words.iter().map(String::as_str)),
            contractions,
            days,
            slots,
            slot_starts,
            slot_pm,
            bare_hour_pm_up_to,
            colour_of,
            shape_of,
            meds,
            spoken,
            slot_phrase,
            explanation_slot_phrase,
            distance_phrase,
            activity_noun,
            order_phrase,
            hint_templates,
            hint_levels,
            hint_points,
            explanation_templates,
            preference_templates,
            conclusion_templates,
            argument_roles,
            confirm_templates,
            confirm_distance_phrase,
            rules,
            unknown_after,
            unknown_before,
            unknown_name_term,
            unknown_name_templates,
            clarify_templates,
            clarify_or,
            slot_usual_time,
            dialogue_terms,
            refusal_cues,
            wish_cues,
        };
        lexicon.check_usual_times(origin)?;
        Ok(lexicon)
    }

    /// The words an explanation says for the argument of `term` in `role`
    /// (`distance` of `(medicationBeforeActivityBy Levodopa 1)` is "a few
    /// hours before"), by its predicate's `argumentRoles`.
    pub fn argument_words(&self, term: &Term, role: &str) -> Option<String> {
        let roles = self.argument_roles.get(&term.functor()?)?;
        let at = roles.iter().position(|r| r.as_str() == role)?;
        crate::roles::role_words(
            self,
            role,
            term.args().get(at)?,
            crate::roles::Register::Explanation,
        )
    }

    /// Each `slotUsualTime` must be a clock time in its own slot, or the
    /// calendar would file an activity under another time of day.
    fn check_usual_times(&self, origin: &str) -> Result<(), DialogueError> {
        for (slot, time) in &self.slot_usual_time {
            let read = crate::reading::read(self, time);
            let clock = match read.units.as_slice() {
                [unit] => unit.time,
                _ => None,
            };
            let fits = clock.is_some_and(|c| self.slot_of_hour(c.hour) == *slot);
            if !fits {
                return Err(DialogueError::BadLexicon {
                    origin: origin.to_owned(),
                    fact: format!("(slotUsualTime {} {time:?})", slot.as_str()),
                    why: "the time should be a clock time such as \"9am\" within that slot".into(),
                });
            }
        }
        Ok(())
    }

    /// The dialogue-level predicates the lexicon declares with `dialogueTerm`.
    pub fn dialogue_terms(&self) -> &[Symbol] {
        &self.dialogue_terms
    }

    /// The hint levels, in the order the lexicon first gives their templates.
    pub fn hint_levels(&self) -> &[Symbol] {
        &self.hint_levels
    }

    /// The hint level called `name`, compared without case or punctuation,
    /// so that `non-directive` finds `nonDirective`.
    pub fn hint_level(&self, name: &str) -> Option<Symbol> {
        let folded = |text: &str| -> String {
            text.chars()
                .filter(|c| c.is_alphanumeric())
                .flat_map(char::to_lowercase)
                .collect()
        };
        let wanted = folded(name);
        self.hint_levels
            .iter()
            .copied()
            .find(|level| folded(level.as_str()) == wanted)
    }

    /// True when a hint at `level` points at the step's grid position.
    pub fn hint_points(&self, level: Symbol) -> bool {
        self.hint_points.contains(&level)
    }

    /// "days are 0 (Sunday) to 6", from the grid's own names.
    pub(crate) fn index_range(&self, what: &str, names: &[Symbol]) -> String {
        match names.first() {
            Some(first) => format!("{what} are 0 ({}) to {}", first.as_str(), names.len() - 1),
            None => format!("the lexicon has no {what}"),
        }
    }

    /// The day with grid index `index` (Sunday = 0).
    pub fn day(&self, index: i64) -> Option<Symbol> {
        usize::try_from(index)
            .ok()
            .and_then(|i| self.days.get(i))
            .copied()
    }

    /// The slot with grid index `index` (morning = 0).
    pub fn slot(&self, index: i64) -> Option<Symbol> {
        usize::try_from(index)
            .ok()
            .and_then(|i| self.slots.get(i))
            .copied()
    }

    /// The grid index of a day.
    pub fn day_index(&self, day: Symbol) -> Option<i64> {
        self.days.iter().position(|d| *d == day).map(|i| i as i64)
    }

    /// The grid index of a slot.
    pub fn slot_index(&self, slot: Symbol) -> Option<i64> {
        self.slots.iter().position(|s| *s == slot).map(|i| i as i64)
    }

    /// The slot a clock time (24-hour) falls in.
    pub fn slot_of_hour(&self, hour: i64) -> Symbol {
        self.slot_starts
            .iter()
            .rev()
            .find(|(start, _)| *start <= hour)
            .or(self.slot_starts.first())
            .map(|(_, slot)| *slot)
            .unwrap_or_else(|| Symbol::new("morning"))
    }

    /// The medications whose colour (when given) and shape (when given) match.
    pub fn meds_looking(&self, colour: Option<Symbol>, shape: Option<Symbol>) -> Vec<Symbol> {
        self.meds
            .iter()
            .copied()
            .filter(|m| colour.is_none_or(|c| self.colour_of.get(m) == Some(&c)))
            .filter(|m| shape.is_none_or(|s| self.shape_of.get(m) == Some(&s)))
            .collect()
    }

    /// How a symbol is spoken: its `spoken` form, or its name.
    pub fn spoken(&self, sym: Symbol) -> String {
        self.spoken
            .get(&sym)
            .cloned()
            .unwrap_or_else(|| sym.as_str().to_owned())
    }

    /// The words for a distance in slots: the phrase of the largest distance
    /// in the lexicon not above it.
    pub fn distance_words(&self, distance: i64) -> Option<&str> {
        nearest_below(&self.distance_phrase, distance)
    }

    /// As [`Lexicon::distance_words`], in conversation ("right before").
    pub fn confirm_distance_words(&self, distance: i64) -> Option<&str> {
        nearest_below(&self.confirm_distance_phrase, distance)
            .or_else(|| self.distance_words(distance))
    }
}

/// The phrase of the largest key not above `key`, or of the smallest key.
fn nearest_below(phrases: &BTreeMap<i64, String>, key: i64) -> Option<&str> {
    phrases
        .range(..=key)
        .next_back()
        .or_else(|| phrases.iter().next())
        .map(|(_, p)| p.as_str())
}

/// Reading typed lexicon facts, with errors that name the fact.
struct LexiconFacts<'a> {
    kb: &'a Context,
    origin: &'a str,
}

type Check<T> = Result<T, DialogueError>;

impl LexiconFacts<'_> {
    fn bad(&self, fact: &Term, why: &str) -> DialogueError {
        DialogueError::BadLexicon {
            origin: self.origin.to_owned(),
            fact: fact.to_string(),
            why: why.to_owned(),
        }
    }

    fn each(
        &self,
        name: &str,
        arity: usize,
        mut visit: impl FnMut(&Term, &[Term]) -> Check<()>,
    ) -> Check<()> {
        let mut result = Ok(());
        let pred = Pred {
            name: Symbol::new(name),
            arity,
        };
        let _ = self
            .kb
            .for_each_fact(pred, &[], &mut |_, fact| match visit(fact, fact.args()) {
                Ok(()) => ControlFlow::Continue(()),
                Err(e) => {
                    result = Err(e);
                    ControlFlow::Break(())
                }
            });
        result
    }

    fn string<'t>(&self, fact: &Term, arg: &'t Term) -> Check<&'t str> {
        match arg {
            Term::Str(s) => Ok(s),
            _ => Err(self.bad(fact, &format!("{arg} should be a string"))),
        }
    }

    fn sym(&self, fact: &Term, arg: &Term) -> Check<Symbol> {
        arg.as_sym()
            .ok_or_else(|| self.bad(fact, &format!("{arg} should be a name")))
    }

    fn int(&self, fact: &Term, arg: &Term) -> Check<i64> {
        match arg {
            Term::Int(i) => Ok(*i),
            _ => Err(self.bad(fact, &format!("{arg} should be a whole number"))),
        }
    }

    fn template(&self, fact: &Term, arg: &Term) -> Check<Template> {
        Template::parse(self.string(fact, arg)?, "template").map_err(|why| self.bad(fact, &why))
    }

    /// `(NAME KEY "TEMPLATE")` facts, by KEY.
    fn templates_by_sym(&self, name: &str) -> Check<FxHashMap<Symbol, Template>> {
        let mut out = FxHashMap::default();
        self.each(name, 2, |fact, args| {
            out.insert(self.sym(fact, &args[0])?, self.template(fact, &args[1])?);
            Ok(())
        })?;
        Ok(out)
    }

    fn strings_by_sym(&self, name: &str) -> Check<FxHashMap<Symbol, String>> {
        let mut out = FxHashMap::default();
        self.each(name, 2, |fact, args| {
            out.insert(
                self.sym(fact, &args[0])?,
                self.string(fact, &args[1])?.to_owned(),
            );
            Ok(())
        })?;
        Ok(out)
    }

    /// The names at indexes 0..count of an index predicate such as `dayIndex`.
    /// The names of `name`'s `(NAME INDEX)` facts by index: the indexes
    /// must run 0, 1, 2 … with none missing, however many there are (at
    /// least one: a grid without days or slots holds nothing).
    fn indexed(&self, name: &str) -> Check<Vec<Symbol>> {
        let mut out: Vec<Option<Symbol>> = Vec::new();
        self.each(name, 2, |fact, args| {
            let index = self.int(fact, &args[1])?;
            let at = usize::try_from(index)
                .ok()
                .filter(|&i| i <= MAX_GRID_INDEX)
                .ok_or_else(|| self.bad(fact, &format!("the index is 0 to {MAX_GRID_INDEX}")))?;
            if out.len() <= at {
                out.resize(at + 1, None);
            }
            if out[at].is_some() {
                return Err(self.bad(fact, "another name has this index"));
            }
            out[at] = Some(self.sym(fact, &args[0])?);
            Ok(())
        })?;
        if out.is_empty() {
            out.push(None);
        }
        out.into_iter()
            .enumerate()
            .map(|(i, s)| {
                s.ok_or_else(|| DialogueError::Missing {
                    what: format!("{name} fact for index {i}"),
                })
            })
            .collect()
    }

    fn meaning(&self, fact: &Term, meaning: &Term) -> Check<Meaning> {
        let Some(kind) = meaning.functor() else {
            return Err(self.bad(fact, "the meaning is a term such as (med Levodopa)"));
        };
        let args = meaning.args();
        let one_sym = || match args {
            [Term::Sym(s)] => Ok(*s),
            _ => Err(self.bad(fact, &format!("({kind} …) takes one name"))),
        };
        let one_int = || match args {
            [Term::Int(i)] => Ok(*i),
            _ => Err(self.bad(fact, &format!("({kind} …) takes one whole number"))),
        };
        Ok(match kind.as_str() {
            "med" => Meaning::Med(one_sym()?),
            "colour" => Meaning::Colour(one_sym()?),
            "shape" => Meaning::Shape(one_sym()?),
            "day" => Meaning::Day(one_sym()?),
            "slot" => Meaning::Slot(one_sym()?),
            "activity" => Meaning::Activity(one_sym()?),
            "order" => Meaning::Order(one_sym()?),
            "cue" => Meaning::Cue(one_sym()?),
            "distance" => Meaning::Distance(one_int()?),
            "ordinal" => Meaning::Ordinal(one_int()?),
            "number" => Meaning::Number(one_int()?),
            "meridiem" => match one_sym()?.as_str() {
                "am" => Meaning::Meridiem(false),
                "pm" => Meaning::Meridiem(true),
                _ => return Err(self.bad(fact, "the meridiem is am or pm")),
            },
            "oclock" => Meaning::OClock,
            "clockPreposition" => Meaning::ClockPreposition,
            "anaphor" => Meaning::Anaphor,
            "pillNoun" => Meaning::PillNoun,
            "function" => Meaning::Function,
            "boundary" => Meaning::Boundary,
            other => return Err(self.bad(fact, &format!("unknown kind of meaning {other}"))),
        })
    }
}
