//! One person's session with the robot: the knowledge it reasons over (the
//! domain, the case, the person's preferences, the organizer), the cues of
//! the need model, the dialogue, and what it does with each event.
//!
//! Knowledge is layered: the domain folder is the root context, the case
//! file a child of it, and the session's own layer on top holds what changes
//! while the person works: `(pillAt ...)` facts from perception (source
//! `Observed`), preferences from the user model and from what the person
//! confirms (source `Given preference`), and calendar corrections (source
//! `calendar`).

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::Arc;

use candor_assist::{set_pill_count, Advice};
use candor_dialogue::{say, understand, Act, DialogueContext, Lexicon, Placement};
use candor_explain::{PlanContext, SpokenAnswer};
use candor_htn::pill::{PillPlan, PillPlans};
use candor_kb::{Context, Pred, Source, Symbol, Term};

use crate::cues::CueTracker;
use crate::error::AgentError;
use crate::grid::Grid;
use crate::learning::Learning;
use crate::mind::Mind;
use crate::protocol::{Action, BadLine, Event, EventKind, EventLines, Point};
use crate::speech::text_of;
use crate::store::{preference_key, LogKind, PersonId, Provenance, UserStore};

/// The source label of perceived grid facts.
const OBSERVED: &str = "Observed";
/// The source label of the person's preferences.
const GIVEN_PREFERENCE: &str = "Given preference";
/// The source label of preferences inferred by analogy and not yet confirmed.
const INFERRED_BY_ANALOGY: &str = "Inferred by analogy";
/// The source label of calendar facts.
const CALENDAR: &str = "calendar";

/// What a session is opened on, besides the mind every session shares.
#[derive(Clone, Debug)]
pub struct SessionConfig {
    /// The case file: the person, their medications, calendar and organizer.
    pub case: PathBuf,
    /// The user database; `None` keeps nothing on disk.
    pub db: Option<PathBuf>,
    /// The person's name in the user database.
    pub person: String,
}

/// Who said a line of the dialogue.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Speaker {
    /// The person sorting the pills.
    Person,
    /// The robot.
    Robot,
}

/// A change the robot has asked the person to confirm.
#[derive(Clone, Debug, PartialEq)]
enum Pending {
    /// A preference to store and use, with the correction it came from.
    Preference {
        term: Term,
        provenance: Provenance,
        correction: Option<Term>,
    },
    /// Calendar facts to replace.
    Calendar {
        retract: Vec<Term>,
        assert: Vec<Term>,
    },
}

/// The plan the hints come from, with its steps.
#[derive(Clone, Debug)]
pub struct CurrentPlan {
    /// The plan under the person's preferences.
    pub plan: PillPlan,
    /// Its steps in order, such as `(removePill Levodopa 3 1)`.
    pub steps: Vec<Term>,
}

/// One person's session.
pub struct Session {
    mind: Arc<Mind>,
    kb: Context,
    user: Option<(UserStore, PersonId)>,
    /// The Preference Reasoner, when there is a user database to keep its cases.
    learning: Option<Learning>,
    session_id: String,
    grid: Grid,
    cues: CueTracker,
    dialogue: DialogueContext,
    history: Vec<(Speaker, String)>,
    pending: Option<Pending>,
    plan: Option<CurrentPlan>,
    plan_stale: bool,
    /// The plan with its alternatives, made for an explanation of this state.
    explained_plan: Option<PillPlans>,
    last_hint: Option<(Term, Symbol)>,
    last_explanation: Option<SpokenAnswer>,
    said_done: bool,
    /// The organizer problem the robot last spoke about at the end of a plan.
    last_problem: Option<Term>,
    /// The medication the robot asked where to place, until the person answers.
    open_question: Option<Symbol>,
    /// What opening the session had to report, said with the first event's actions.
    at_open: Vec<Action>,
    /// The event lines read so far, for checking each line's time.
    lines: EventLines,
    /// The person's stored preferences put in force at open.
    remembered: Vec<Remembered>,
}

/// A stored preference the session put in force when it opened, and the
/// case file's preferences it replaced: stored preferences win over the
/// case file's, so a caller can say which are in force.
#[derive(Clone, Debug, PartialEq)]
pub struct Remembered {
    /// The preference, `(prefers user …)`.
    pub preference: Term,
    /// Its source label in the session: given by the person or inferred.
    pub label: &'static str,
    /// The case file's preferences with the same key it replaced.
    pub replaces: Vec<Term>,
}

fn pred(name: &str, arity: usize) -> Pred {
    Pred {
        name: Symbol::new(name),
        arity,
    }
}

impl Session {
    /// Opens a session: loads the domain and the case, opens the user
    /// database (if any) and puts the person's stored preferences in place
    /// of the case's.
    pub fn open(mind: &Arc<Mind>, config: &SessionConfig) -> Result<Session, AgentError> {
        // Under the plan's limits: a case whose rule grows for ever stops
        // the session's opening as soon as it would stop the first plan.
        let limits = mind.engine.knowledge_limits();
        crate::case_check::check_case_with(mind, &config.case, &limits)?.into_result()?;
        let mut case = Context::child(&mind.domain);
        case.load_file(&config.case)?;
        let case = Arc::new(case);
        let kb = Context::child(&case);
        let user = match &config.db {
            Some(path) => {
                let mut store = UserStore::open(path)?;
                let person = store.person(&config.person)?;
                Some((store, person))
            }
            None => None,
        };
        let grid = Grid::from_kb(&kb);
        let mut session = Session {
            mind: Arc::clone(mind),
            kb,
            learning: match &config.db {
                Some(path) => Some(Learning::open(mind.prefs.clone(), path, &config.person)?),
                None => None,
            },
            user,
            session_id: format!(
                "{}-{}",
                std::process::id(),
                std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .map(|d| d.as_nanos())
                    .unwrap_or(0)
            ),
            grid,
            cues: CueTracker::default(),
            dialogue: DialogueContext::new(),
            history: Vec::new(),
            pending: None,
            plan: None,
            plan_stale: true,
            explained_plan: None,
            last_hint: None,
            last_explanation: None,
            said_done: false,
            last_problem: None,
            open_question: None,
            at_open: Vec::new(),
            lines: EventLines::new(),
            remembered: Vec::new(),
        };
        session.load_stored_preferences()?;
        let mut at_open = Vec::new();
        session.infer_preferences(&mut at_open)?;
        session.sync_dialogue_grid();
        // The robot plans as soon as it sees the organizer, so the first
        // event is judged against a plan and answered without waiting for one.
        if let Err(error) = session.ensure_plan() {
            at_open.push(Action::Error {
                line: None,
                message: error.to_string(),
            });
        }
        // What the knowledge cannot place is asked at once, before any hint.
        if session.pending.is_none() {
            let grid = Arc::new(session.kb.clone());
            let problems = session.mind.engine.safety.problems(&grid)?;
            if session.ask_unknown_placement(&problems, &mut at_open)? {
                session.last_problem = problems.first().cloned();
            }
        }
        session.at_open = at_open;
        Ok(session)
    }

    /// Preferences for this week by analogy with the person's past cases:
    /// a confident one is used at once (marked `Inferred by analogy`), a
    /// doubtful one is put to the person. Preferences already in force for
    /// the same medication are never replaced.
    fn infer_preferences(&mut self, out: &mut Vec<Action>) -> Result<(), AgentError> {
        let Some(learning) = &mut self.learning else {
            return Ok(());
        };
        let hypotheses = learning.infer(&self.kb)?;
        for hypothesis in hypotheses {
            let key = preference_key(&hypothesis.preference);
            let user = Term::sym("user");
            let mut held = false;
            let _ = self
                .kb
                .for_each_fact(pred("prefers", 2), &[(0, &user)], &mut |_, fact| {
                    held |= preference_key(fact) == key;
                    ControlFlow::Continue(())
                });
            if held {
                continue;
            }
            let provenance = Provenance::Analogy {
                case: hypothesis.case.clone().unwrap_or(hypothesis.member.clone()),
                score: hypothesis.confidence,
            };
            // A confident inference is already in the user database: the
            // reasoner committed it with the case it came from.
            if hypothesis.used {
                self.replace_preference(&hypothesis.preference, INFERRED_BY_ANALOGY)?;
            } else if self.pending.is_none() {
                self.propose_preference(hypothesis.preference, provenance, None, out)?;
            }
        }
        Ok(())
    }

    fn load_stored_preferences(&mut self) -> Result<(), AgentError> {
        let Some((store, person)) = &self.user else {
            return Ok(());
        };
        let stored = store.preferences(*person)?;
        for preference in stored {
            let label = match (&preference.provenance, preference.confirmed_at) {
                (Provenance::Analogy { .. }, None) => INFERRED_BY_ANALOGY,
                _ => GIVEN_PREFERENCE,
            };
            let mut replaces = self.replace_preference(&preference.term, label)?;
            replaces.retain(|old| *old != preference.term);
            self.remembered.push(Remembered {
                preference: preference.term,
                label,
                replaces,
            });
        }
        Ok(())
    }

    /// The person's stored preferences this session put in force when it
    /// opened, each with the case file's preferences it replaced.
    pub fn remembered(&self) -> &[Remembered] {
        &self.remembered
    }

    /// The knowledge the session reasons over now.
    pub fn kb(&self) -> &Context {
        &self.kb
    }

    /// The organizer as the robot sees it.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The lexicon the session speaks with.
    pub fn lexicon(&self) -> &Lexicon {
        &self.mind.lexicon
    }

    /// The dialogue so far.
    pub fn history(&self) -> &[(Speaker, String)] {
        &self.history
    }

    /// The current plan, if the planner gave one.
    pub fn plan(&self) -> Option<&CurrentPlan> {
        self.plan.as_ref()
    }

    /// The plan for the state now with the plans the other values of the
    /// deciding preference give, as explanations see them.
    pub fn plans_with_alternatives(&mut self) -> Result<&PillPlans, AgentError> {
        if self.explained_plan.is_none() {
            let view = Arc::new(self.kb.clone());
            self.explained_plan = Some(self.mind.engine.plans(&view)?);
        }
        self.explained_plan
            .as_ref()
            .ok_or_else(|| AgentError::Missing {
                what: "plan".into(),
            })
    }

    /// The organizer drawn as text, each pill by its initials.
    pub fn draw_grid(&self) -> String {
        let initials = |m: Symbol| -> String {
            self.mind
                .lexicon
                .spoken(m)
                .split_whitespace()
                .filter_map(|w| w.chars().next())
                .collect()
        };
        let day = |d: Symbol| self.mind.lexicon.spoken(d).chars().take(3).collect();
        self.grid.draw(&day, &initials)
    }

    /// Handles one event line (numbered from 1): a malformed line, or one
    /// whose time is absurd or goes back, gets an error action and the
    /// session goes on.
    pub fn handle_line(&mut self, text: &str, line: usize) -> Vec<Action> {
        match self.lines.read(text, line) {
            Ok(event) => self.handle(&event),
            Err(error) => self.handle_bad_line(&error, text),
        }
    }

    /// Handles one event line given as bytes, which may not be UTF-8.
    pub fn handle_line_bytes(&mut self, bytes: &[u8], line: usize) -> Vec<Action> {
        match self.lines.read_bytes(bytes, line) {
            Ok(event) => self.handle(&event),
            Err(error) => self.handle_bad_line(&error, &String::from_utf8_lossy(bytes)),
        }
    }

    /// Answers a line that is not an event with its error action; `text` is logged.
    fn handle_bad_line(&mut self, error: &BadLine, text: &str) -> Vec<Action> {
        self.log(LogKind::Event, None, text);
        let mut actions = std::mem::take(&mut self.at_open);
        actions.push(error.to_action());
        self.log_actions(&mut actions);
        actions
    }

    /// Handles one event and returns what the robot does.
    pub fn handle(&mut self, event: &Event) -> Vec<Action> {
        self.cues.at(event.t);
        let json = serde_json::to_string(event).unwrap_or_default();
        self.log(LogKind::Event, Some(event.t), &json);
        let mut out = std::mem::take(&mut self.at_open);
        let result = match &event.kind {
            EventKind::Placed { med, day, slot } => {
                self.on_grid_change(med, day, slot, true, &mut out)
            }
            EventKind::Removed { med, day, slot } => {
                self.on_grid_change(med, day, slot, false, &mut out)
            }
            EventKind::Hesitated { seconds } => {
                self.cues.hesitated(*seconds);
                self.consider_hint(false, &mut out)
            }
            EventKind::Gaze { target } => {
                self.cues.looked_at(target);
                self.consider_hint(false, &mut out)
            }
            EventKind::Said { text } => self.on_said(text, &mut out),
            EventKind::Tick => self.consider_hint(false, &mut out),
        };
        if let Err(error) = result {
            out.push(Action::Error {
                line: None,
                message: error.to_string(),
            });
        }
        self.log_actions(&mut out);
        out
    }

    fn now(&self) -> f64 {
        self.cues.now()
    }

    fn log(&mut self, kind: LogKind, t: Option<f64>, body: &str) {
        if let Some((store, person)) = &mut self.user {
            // A failed log write is reported by the next action's commit; the
            // session itself goes on.
            let _ = store.log(*person, &self.session_id, t, kind, body);
        }
    }

    fn log_actions(&mut self, actions: &mut [Action]) {
        for action in actions.iter() {
            if let Action::Say { text, .. }
            | Action::Confirm { text, .. }
            | Action::Ask { text, .. }
            | Action::Explain { text, .. } = action
            {
                self.history.push((Speaker::Robot, text.clone()));
            }
            let line = action.to_json_line();
            let t = match action {
                Action::Say { t, .. }
                | Action::Point { t, .. }
                | Action::Explain { t, .. }
                | Action::Confirm { t, .. }
                | Action::Ask { t, .. } => Some(*t),
                Action::Error { .. } => None,
            };
            self.log(LogKind::Action, t, &line);
        }
    }

    fn ask(
        &mut self,
        kind: &str,
        values: &[(&str, String)],
        out: &mut Vec<Action>,
    ) -> Result<(), AgentError> {
        let text = self.mind.phrases.say(kind, values)?;
        out.push(Action::Ask {
            t: self.now(),
            text,
        });
        Ok(())
    }

    fn reply(&mut self, kind: &str, out: &mut Vec<Action>) -> Result<(), AgentError> {
        let text = self.mind.phrases.say(kind, &[])?;
        self.dialogue = std::mem::take(&mut self.dialogue).after_saying(&text, Term::sym(kind));
        out.push(Action::Say {
            t: self.now(),
            text,
            level: None,
            focus: None,
            plan: None,
            point: None,
        });
        Ok(())
    }

    // ---------------------------------------------------------------- names

    /// The symbol a `kind` word (`med`, `day` or `slot`) names: the symbol
    /// itself when the knowledge knows it, else a lexicon word for one.
    fn resolve(&self, kind: &str, text: &str) -> Option<Symbol> {
        let text = text.trim();
        if text.is_empty() {
            return None;
        }
        let sym = Symbol::new(text);
        let known = match kind {
            "med" => self
                .kb
                .holds(&Term::app("isa", [Term::Sym(sym), Term::sym("Pill")]))
                .unwrap_or(false),
            "day" => self.grid.day_index(sym).is_some(),
            _ => self.grid.slot_index(sym).is_some(),
        };
        if known {
            return Some(sym);
        }
        let goal = Term::app(
            "word",
            [
                Term::string(&text.to_lowercase()),
                Term::app(kind, [Term::var("x")]),
            ],
        );
        self.mind
            .words
            .first_answer(&goal)
            .ok()
            .flatten()
            .and_then(|a| a.binding("x").and_then(Term::as_sym))
    }

    fn resolve_position(
        &mut self,
        med: &str,
        day: &str,
        slot: &str,
        out: &mut Vec<Action>,
    ) -> Result<Option<(Symbol, Symbol, Symbol)>, AgentError> {
        let Some(m) = self.resolve("med", med) else {
            self.ask("unknownMedication", &[("name", med.to_owned())], out)?;
            return Ok(None);
        };
        let Some(d) = self.resolve("day", day) else {
            self.ask("unknownDay", &[("name", day.to_owned())], out)?;
            return Ok(None);
        };
        let Some(s) = self.resolve("slot", slot) else {
            self.ask("unknownSlot", &[("name", slot.to_owned())], out)?;
            return Ok(None);
        };
        Ok(Some((m, d, s)))
    }

    fn sync_dialogue_grid(&mut self) {
        self.dialogue.grid = self
            .grid
            .placements()
            .into_iter()
            .map(|(med, day, slot)| Placement { med, day, slot })
            .collect();
    }

    // ---------------------------------------------------------------- the organizer

    fn on_grid_change(
        &mut self,
        med: &str,
        day: &str,
        slot: &str,
        placed: bool,
        out: &mut Vec<Action>,
    ) -> Result<(), AgentError> {
        let Some((m, d, s)) = self.resolve_position(med, day, slot, out)? else {
            return Ok(());
        };
        if placed {
            self.grid.add(m, d, s);
        } else {
            if self.grid.count(m, d, s) == 0 {
                let values = [
                    ("med", self.mind.lexicon.spoken(m)),
                    ("day", self.mind.lexicon.spoken(d)),
                    (
                        "slot",
                        text_of(&self.mind.words, "slotPhrase", &Term::Sym(s)).unwrap_or_default(),
                    ),
                ];
                return self.ask("notInOrganizer", &values, out);
            }
            self.grid.remove(m, d, s);
        }
        let count = u32::try_from(self.grid.count(m, d, s)).unwrap_or(u32::MAX);
        set_pill_count(&mut self.kb, m, d, s, count, Source::labelled(OBSERVED))?;
        self.sync_dialogue_grid();
        self.open_question = None;
        // "it" and "that pill" now mean the pill just handled.
        self.dialogue = std::mem::take(&mut self.dialogue).after_handling(Placement {
            med: m,
            day: d,
            slot: s,
        });
        // The plan made before this step says whether the step was right: a
        // placement it does not ask for, or a removal of a pill it keeps, is
        // one it would undo.
        let error = match (&self.plan, self.grid.day_index(d), self.grid.slot_index(s)) {
            (Some(plan), Some(di), Some(si)) if !self.plan_stale => {
                let cell = [Term::Sym(m), Term::Int(di as i64), Term::Int(si as i64)];
                let effect = if placed { "add" } else { "remove" };
                !plan
                    .steps
                    .iter()
                    .any(|step| step.args() == cell && self.step_effect(step) == Some(effect))
            }
            _ => false,
        };
        self.cues.acted(error);
        self.state_changed();
        self.consider_hint(false, out)
    }

    // ---------------------------------------------------------------- hints

    /// What a plan step does to the organizer, `add` or `remove`, by the
    /// knowledge's `(gridAction STEP EFFECT)`.
    fn step_effect(&self, step: &Term) -> Option<&str> {
        self.mind
            .grid_actions
            .get(&step.functor()?)
            .map(|e| e.as_str())
    }

    /// The organizer, the preferences or the calendar changed: plans made
    /// before no longer hold.
    fn state_changed(&mut self) {
        self.plan_stale = true;
        self.explained_plan = None;
    }

    /// Re-plans when the state changed.
    fn ensure_plan(&mut self) -> Result<(), AgentError> {
        if !self.plan_stale && self.plan.is_some() {
            return Ok(());
        }
        self.plan = None;
        let plan = self.mind.engine.plan(&self.kb)?;
        let steps = plan.steps();
        self.plan = Some(CurrentPlan { plan, steps });
        self.plan_stale = false;
        Ok(())
    }

    /// Gives a hint if the Hint Engine says the person needs one. `asked`:
    /// the person asked for help, so even the same hint is said again.
    fn consider_hint(&mut self, asked: bool, out: &mut Vec<Action>) -> Result<(), AgentError> {
        if self.pending.is_some() || (self.open_question.is_some() && !asked) {
            return Ok(());
        }
        self.ensure_plan()?;
        let Some(current) = self.plan.clone() else {
            return Ok(());
        };
        let steps = &current.steps;
        if steps.is_empty() {
            return self.at_end_of_plan(asked, out);
        }
        self.said_done = false;
        let count = |effect: &str| {
            steps
                .iter()
                .filter(|a| self.step_effect(a) == Some(effect))
                .count() as u32
        };
        let standing = count("remove");
        let in_place = (self.grid.pills() as u32).saturating_sub(standing);
        let cues = self
            .cues
            .snapshot(in_place, in_place + count("add"), standing);
        let grid = Arc::new(self.kb.clone());
        let advice: Advice =
            self.mind
                .engine
                .advise(&grid, steps, &cues, self.cues.assist_state(), self.now())?;
        let Some(help) = advice.assistance else {
            return Ok(());
        };
        if !asked && self.last_hint.as_ref() == Some(&(help.focus.clone(), help.level)) {
            return Ok(());
        }
        let utterance = say(&self.mind.lexicon, &help.focus, help.level)?;
        let points = self.mind.lexicon.hint_points(help.level);
        let point = utterance
            .point
            .or_else(|| points.then(|| self.position_of(&help.focus)).flatten())
            .map(|(day, slot)| Point {
                day: day.as_str().to_owned(),
                slot: slot.as_str().to_owned(),
            });
        out.push(Action::Say {
            t: self.now(),
            text: utterance.text.clone(),
            level: Some(help.level.as_str().to_owned()),
            focus: Some(help.focus.to_string()),
            plan: Some(current.plan.to_term("planFor").to_string()),
            point,
        });
        self.dialogue =
            std::mem::take(&mut self.dialogue).after_saying(&utterance.text, help.focus.clone());
        self.cues.hint_given(help.rank);
        self.last_hint = Some((help.focus, help.level));
        Ok(())
    }

    /// Nothing is left to do by the plan: the week is sorted only if the
    /// knowledge's check over the whole organizer finds no problem; else the
    /// robot asks what it needs to know, or says the week is not finished.
    fn at_end_of_plan(&mut self, asked: bool, out: &mut Vec<Action>) -> Result<(), AgentError> {
        let grid = Arc::new(self.kb.clone());
        let problems = self.mind.engine.safety.problems(&grid)?;
        if problems.is_empty() {
            if !self.said_done {
                self.said_done = true;
                self.reply("taskDone", out)?;
            }
            return Ok(());
        }
        self.said_done = false;
        let repeat = asked || self.last_problem.as_ref() != problems.first();
        if !repeat {
            return Ok(());
        }
        self.last_problem = problems.first().cloned();
        if self.ask_unknown_placement(&problems, out)? {
            return Ok(());
        }
        let what = problems
            .first()
            .map(|p| self.problem_words(p))
            .unwrap_or_default();
        self.ask("weekNotFinished", &[("what", what)], out)
    }

    /// Asks about the first medication whose place the knowledge cannot
    /// decide, by the question its reason names; false when there is none.
    fn ask_unknown_placement(
        &mut self,
        problems: &[Term],
        out: &mut Vec<Action>,
    ) -> Result<bool, AgentError> {
        let unknown = problems.iter().find_map(|p| match p.args() {
            [Term::Sym(kind), Term::Sym(med), Term::Sym(reason), about]
                if kind.as_str() == "unknownPlacement" =>
            {
                Some((*med, *reason, about.clone()))
            }
            _ => None,
        });
        let Some((med, reason, about)) = unknown else {
            return Ok(false);
        };
        let mut values = vec![("med", self.mind.lexicon.spoken(med))];
        values.extend(self.activity_words(&about));
        self.ask(reason.as_str(), &values, out)?;
        // The answer is about this medication, not the pill handled before
        // the question: "right before" binds to it.
        self.dialogue.last_term = Some(Term::app("takenBeforeActivity", [Term::Sym(med)]));
        self.dialogue.last_handled = None;
        self.open_question = Some(med);
        Ok(true)
    }

    /// The words for an activity of the calendar: its noun, day and slot.
    fn activity_words(&self, activity: &Term) -> Vec<(&'static str, String)> {
        let mut values = Vec::new();
        let first = |pred: &str| {
            self.kb
                .first_answer(&Term::app(pred, [activity.clone(), Term::var("x")]))
                .ok()
                .flatten()
                .and_then(|a| a.binding("x").cloned())
        };
        let goal = Term::app(
            "activityAt",
            [activity.clone(), Term::var("day"), Term::var("slot")],
        );
        if let Ok(Some(at)) = self.kb.first_answer(&goal) {
            if let Some(day) = at.binding("day").and_then(Term::as_sym) {
                values.push(("day", self.mind.lexicon.spoken(day)));
            }
            if let Some(slot) = at.binding("slot") {
                if let Some(words) = text_of(&self.mind.words, "slotPhrase", slot) {
                    values.push(("slot", words));
                }
            }
        }
        let noun = self
            .activity_kinds(activity)
            .into_iter()
            .find_map(|kind| text_of(&self.mind.words, "activityWord", &kind));
        if let Some(noun) = noun.or_else(|| first("isa").map(|k| k.to_string())) {
            values.push(("activity", noun));
        }
        values
    }

    /// The classes an activity is an instance of, most specific first.
    fn activity_kinds(&self, activity: &Term) -> Vec<Term> {
        let mut kinds = Vec::new();
        let _ = self
            .kb
            .for_each_fact(pred("isa", 2), &[(0, activity)], &mut |_, fact| {
                kinds.push(fact.args()[1].clone());
                ControlFlow::Continue(())
            });
        kinds
    }

    /// A problem of the organizer in the person's words.
    fn problem_words(&self, problem: &Term) -> String {
        let [Term::Sym(kind), Term::Sym(med), day, slot] = problem.args() else {
            return String::new();
        };
        let mut values = vec![("med", self.mind.lexicon.spoken(*med))];
        if let Some(day) = day.as_sym() {
            values.push(("day", self.mind.lexicon.spoken(day)));
        }
        if let Some(words) = text_of(&self.mind.words, "slotPhrase", slot) {
            values.push(("slot", words));
        }
        let kind = format!("problem_{kind}");
        self.mind
            .phrases
            .say(&kind, &values)
            .or_else(|_| self.mind.phrases.say("problem_other", &values))
            .unwrap_or_default()
    }

    /// The (day, slot) of a grid action with indexes.
    fn position_of(&self, action: &Term) -> Option<(Symbol, Symbol)> {
        match action.args() {
            [_, Term::Int(d), Term::Int(s)] => Some((
                self.grid.day(usize::try_from(*d).ok()?)?,
                self.grid.slot(usize::try_from(*s).ok()?)?,
            )),
            _ => None,
        }
    }

    // ---------------------------------------------------------------- speech

    fn on_said(&mut self, text: &str, out: &mut Vec<Action>) -> Result<(), AgentError> {
        self.history.push((Speaker::Person, text.to_owned()));
        // An answer to the robot's question about a medication is about it,
        // whatever was hinted since.
        if let Some(med) = self.open_question.take() {
            self.dialogue.last_term = Some(Term::app("takenBeforeActivity", [Term::Sym(med)]));
        }
        let heard = understand(&self.mind.lexicon, text, &self.dialogue);
        match heard.act {
            Act::Why | Act::WhyNot => self.explain(heard.term, heard.act == Act::WhyNot, out),
            Act::Correction => self.on_correction(&heard.term, out),
            Act::StatedPreference => {
                self.propose_preference(heard.term, Provenance::Stated, None, out)
            }
            Act::Calendar => self.on_calendar(&heard.term, out),
            Act::Affirm => self.on_affirm(out),
            Act::Deny => match self.pending.take() {
                Some(_) => self.reply("declined", out),
                None if self.last_explanation.is_some() => self.ask("whatWasWrong", &[], out),
                None => Ok(()),
            },
            Act::HelpRequest => {
                self.cues.asked_for_help();
                self.consider_hint(true, out)
            }
            Act::Acknowledge | Act::Hint => Ok(()),
            // A name the robot does not know, or words that could mean
            // several things, are asked back; the answer completes them.
            Act::Unknown if candor_dialogue::needs_clarifying(&self.mind.lexicon, &heard.term) => {
                let text = candor_dialogue::clarify(&self.mind.lexicon, &heard.term)?;
                self.dialogue =
                    std::mem::take(&mut self.dialogue).after_saying(&text, heard.term.clone());
                out.push(Action::Ask {
                    t: self.now(),
                    text,
                });
                Ok(())
            }
            Act::Unknown => self.ask("notUnderstood", &[], out),
        }
    }

    fn explain(
        &mut self,
        query: Term,
        contrast: bool,
        out: &mut Vec<Action>,
    ) -> Result<(), AgentError> {
        // Alternative plans are made only now (hints do not need them), once
        // for each state of the task.
        let plan = plan_context(Some(self.plans_with_alternatives()?))?;
        let view = Arc::new(self.kb.clone());
        let explanation = self.mind.explainer.answer(&view, &query, contrast, &plan)?;
        out.push(Action::Explain {
            t: self.now(),
            text: explanation.text.clone(),
            triples: explanation.triples.iter().map(Term::to_string).collect(),
            trace: explanation
                .trace
                .iter()
                .map(|(fact, label)| (fact.to_string(), label.clone()))
                .collect(),
        });
        self.dialogue = std::mem::take(&mut self.dialogue).after_saying(&explanation.text, query);
        self.last_explanation = Some(explanation);
        Ok(())
    }

    /// A correction of a placement: the preference it implies, by the
    /// knowledge's `correctionImplies` rules, is put to the person.
    fn on_correction(
        &mut self,
        correction: &Term,
        out: &mut Vec<Action>,
    ) -> Result<(), AgentError> {
        let goal = Term::app(
            "correctionImplies",
            [correction.clone(), Term::var("preference")],
        );
        let implied = if correction.is_ground() {
            self.kb
                .first_answer(&goal)?
                .and_then(|a| a.binding("preference").cloned())
        } else {
            None
        };
        match implied {
            Some(preference) => {
                let term = Term::app("prefers", [Term::sym("user"), preference]);
                self.propose_preference(term, Provenance::Corrected, Some(correction.clone()), out)
            }
            None if self.last_explanation.is_some() => self.ask("whatWasWrong", &[], out),
            None => self.ask("notAPreference", &[], out),
        }
    }

    fn propose_preference(
        &mut self,
        term: Term,
        provenance: Provenance,
        correction: Option<Term>,
        out: &mut Vec<Action>,
    ) -> Result<(), AgentError> {
        // Only a whole preference the lexicon can ask back is put to the person.
        let asked = term
            .is_ground()
            .then(|| candor_dialogue::confirm(&self.mind.lexicon, &term).ok())
            .flatten();
        let Some(mut text) = asked else {
            return self.ask("notAPreference", &[], out);
        };
        // The prescription bounds what a preference may choose: one it does
        // not allow is refused, with the knowledge's reason.
        if let Some(inner) = term.args().get(1) {
            let goal = Term::app("preferenceRefused", [inner.clone(), Term::var("reason")]);
            let refused = self
                .kb
                .first_answer(&goal)?
                .and_then(|a| a.binding("reason").and_then(Term::as_sym));
            if let Some(reason) = refused {
                let values = self.preference_words(inner);
                return self.ask(reason.as_str(), &values, out);
            }
            if let Some(moved) = self.dose_moved_by(&term)? {
                text = moved;
            }
        }
        out.push(Action::Confirm {
            t: self.now(),
            text: text.clone(),
            term: term.to_string(),
        });
        self.dialogue = std::mem::take(&mut self.dialogue).after_saying(&text, term.clone());
        self.pending = Some(Pending::Preference {
            term,
            provenance,
            correction,
        });
        Ok(())
    }

    /// The words for a preference's medication, its slot and its prescribed
    /// times and doses, for the sentences that answer it.
    fn preference_words(&self, inner: &Term) -> Vec<(&'static str, String)> {
        let mut values = Vec::new();
        let Some(med) = inner.args().first().cloned() else {
            return values;
        };
        values.push(("med", self.speak(&med)));
        if let Some(slot) = inner.args().get(1) {
            if let Some(words) = text_of(&self.mind.words, "slotPhrase", slot) {
                values.push(("slot", words));
            }
        }
        let times: Vec<String> = self
            .answers(&Term::app("takenAt", [med.clone(), Term::var("x")]))
            .iter()
            .filter_map(|slot| text_of(&self.mind.words, "slotPhrase", slot))
            .collect();
        if !times.is_empty() {
            values.push(("times", times.join(" and ")));
        }
        if let Some(doses) = self
            .answers(&Term::app("dosesPerDay", [med, Term::var("x")]))
            .first()
            .and_then(|n| text_of(&self.mind.words, "dosesPhrase", n))
        {
            values.push(("doses", doses));
        }
        values
    }

    /// A term spoken by the lexicon, or as written.
    fn speak(&self, term: &Term) -> String {
        term.as_sym()
            .map(|s| self.mind.lexicon.spoken(s))
            .unwrap_or_else(|| term.to_string())
    }

    /// Every binding of `?x` in `goal`.
    fn answers(&self, goal: &Term) -> Vec<Term> {
        self.kb
            .query(goal)
            .unwrap_or_default()
            .into_iter()
            .filter_map(|a| a.binding("x").cloned())
            .collect()
    }

    /// For a preferred time of a medication taken several times a day, the
    /// question that says which dose it moves and which it keeps.
    fn dose_moved_by(&self, preference: &Term) -> Result<Option<String>, AgentError> {
        let Some(inner) = preference.args().get(1) else {
            return Ok(None);
        };
        let (Some(med), Some(slot)) = (inner.args().first(), inner.args().get(1)) else {
            return Ok(None);
        };
        let base = Arc::new(self.kb.clone());
        let mut what_if = Context::child(&base);
        what_if.assert(preference.clone(), Source::labelled(GIVEN_PREFERENCE))?;
        let first = |goal: Term| -> Result<Vec<Term>, AgentError> {
            Ok(what_if
                .query(&goal)?
                .into_iter()
                .filter_map(|a| a.binding("x").cloned())
                .collect())
        };
        let displaced = first(Term::app("displacedTime", [med.clone(), Term::var("x")]))?;
        let Some(displaced) = displaced.first() else {
            return Ok(None);
        };
        let kept: Vec<String> = first(Term::app("scheduledAt", [med.clone(), Term::var("x")]))?
            .iter()
            .filter(|s| *s != slot)
            .filter_map(|s| text_of(&self.mind.words, "slotWord", s))
            .collect();
        // A medication taken once a day simply moves: the usual question asks it.
        if kept.is_empty() {
            return Ok(None);
        }
        let mut values = self.preference_words(inner);
        values.push(("kept", kept.join(" and ")));
        if let Some(words) = text_of(&self.mind.words, "slotWord", displaced) {
            values.push(("displaced", words));
        }
        if let Some(words) = text_of(&self.mind.words, "slotWord", slot) {
            values.push(("to", words));
        }
        Ok(Some(self.mind.phrases.say("moveOneDose", &values)?))
    }

    /// Calendar feedback: the event it names (by its kind) gets the new day
    /// or time, once the person confirms.
    fn on_calendar(&mut self, said: &Term, out: &mut Vec<Action>) -> Result<(), AgentError> {
        let parts: Vec<&Term> = match said.functor().map(|f| f.as_str()) {
            Some("and") => said.args().iter().collect(),
            _ => vec![said],
        };
        let find = |name: &str| {
            parts
                .iter()
                .find(|p| p.functor().map(|f| f.as_str()) == Some(name))
                .and_then(|p| p.args().get(1).cloned())
        };
        let (Some(kind), time, day) = (find("isa"), find("atTime"), find("onDay")) else {
            return self.ask("unknownActivity", &[], out);
        };
        let event = self.calendar_event(&kind, day.as_ref())?;
        let Some(event) = event else {
            return self.ask("unknownActivity", &[], out);
        };
        let mut retract = Vec::new();
        let mut assert = Vec::new();
        for (name, value) in [("atTime", &time), ("onDay", &day)] {
            let Some(value) = value else { continue };
            let goal = Term::app(name, [event.clone(), Term::var("old")]);
            for answer in self.kb.query(&goal)? {
                if let Some(old) = answer.binding("old") {
                    retract.push(Term::app(name, [event.clone(), old.clone()]));
                }
            }
            assert.push(Term::app(name, [event.clone(), value.clone()]));
        }
        let shown_day = day.or_else(|| {
            self.kb
                .first_answer(&Term::app("onDay", [event.clone(), Term::var("d")]))
                .ok()
                .flatten()
                .and_then(|a| a.binding("d").cloned())
        });
        let shown_time = time.or_else(|| {
            self.kb
                .first_answer(&Term::app("atTime", [event.clone(), Term::var("t")]))
                .ok()
                .flatten()
                .and_then(|a| a.binding("t").cloned())
        });
        let mut values = Vec::new();
        if let Some(noun) = text_of(&self.mind.words, "activityNoun", &kind) {
            values.push(("activity", noun));
        }
        if let Some(Term::Str(t)) = &shown_time {
            values.push(("time", t.to_string()));
        }
        if let Some(d) = shown_day.as_ref().and_then(Term::as_sym) {
            values.push(("day", self.mind.lexicon.spoken(d)));
        }
        let text = self.mind.phrases.say("confirmCalendar", &values)?;
        let term = match assert.as_slice() {
            [one] => one.clone(),
            _ => Term::app("and", assert.clone()),
        };
        out.push(Action::Confirm {
            t: self.now(),
            text: text.clone(),
            term: term.to_string(),
        });
        self.dialogue = std::mem::take(&mut self.dialogue).after_saying(&text, term);
        self.pending = Some(Pending::Calendar { retract, assert });
        Ok(())
    }

    /// The calendar event of `kind` (on `day` when several are), if any.
    fn calendar_event(&self, kind: &Term, day: Option<&Term>) -> Result<Option<Term>, AgentError> {
        let goal = Term::app(
            "and",
            [
                Term::app("isa", [Term::var("event"), kind.clone()]),
                Term::app("onDay", [Term::var("event"), Term::var("day")]),
            ],
        );
        let answers = self.kb.query(&goal)?;
        let on_day = answers
            .iter()
            .find(|a| day.is_some() && a.binding("day") == day)
            .or_else(|| answers.first());
        Ok(on_day.and_then(|a| a.binding("event").cloned()))
    }

    fn on_affirm(&mut self, out: &mut Vec<Action>) -> Result<(), AgentError> {
        let Some(pending) = self.pending.take() else {
            return Ok(());
        };
        if let Err(error) = self.settle(&pending, out) {
            // Nothing was acknowledged: the question stands, so the person's
            // "yes" once the database is free again still counts.
            self.pending = Some(pending);
            return Err(error);
        }
        self.state_changed();
        self.last_hint = None;
        self.consider_hint(false, out)
    }

    /// Does what the person said yes to, and acknowledges it once it is
    /// stored.
    fn settle(&mut self, pending: &Pending, out: &mut Vec<Action>) -> Result<(), AgentError> {
        match pending {
            Pending::Preference {
                term,
                provenance,
                correction,
            } => {
                // One correction is a case to learn from: the next week's
                // medications taken before activity are placed by analogy. The
                // reasoner then commits the preference with its correction;
                // either way it is on disk before the robot says it will remember.
                // A stated or confirmed preference is a case too; the
                // preference itself is committed below as said.
                let learned = match (&correction, &mut self.learning) {
                    (Some(correction), Some(learning)) => {
                        learning.learn_correction(&self.kb, correction)?
                    }
                    (None, Some(learning)) => {
                        learning.learn_statement(&self.kb, term)?;
                        false
                    }
                    _ => false,
                };
                if let (false, Some((store, person))) = (learned, &mut self.user) {
                    store.commit_preference(*person, term, provenance, true)?;
                }
                self.replace_preference(term, GIVEN_PREFERENCE)?;
                self.reply("acknowledgePreference", out)
            }
            Pending::Calendar { retract, assert } => {
                for fact in retract {
                    self.kb.retract(fact);
                }
                for fact in assert {
                    self.kb.assert(fact.clone(), Source::labelled(CALENDAR))?;
                }
                self.reply("acknowledgeCalendar", out)
            }
        }
    }

    /// Puts `preference` in place of every preference with the same key,
    /// and gives back those it replaced.
    fn replace_preference(
        &mut self,
        preference: &Term,
        label: &str,
    ) -> Result<Vec<Term>, AgentError> {
        let key = preference_key(preference);
        let mut old = Vec::new();
        let user = Term::sym("user");
        let _ = self
            .kb
            .for_each_fact(pred("prefers", 2), &[(0, &user)], &mut |_, fact| {
                if preference_key(fact) == key {
                    old.push(fact.clone());
                }
                ControlFlow::Continue(())
            });
        for fact in &old {
            self.kb.retract(fact);
        }
        self.kb
            .assert(preference.clone(), Source::labelled(label))?;
        self.state_changed();
        Ok(old)
    }
}

/// The plans as the Explanation Synthesizer takes them.
fn plan_context(plans: Option<&PillPlans>) -> Result<PlanContext, AgentError> {
    let mut context = PlanContext::new();
    let Some(plans) = plans else {
        return Ok(context);
    };
    context = context.with_plan(plans.main.to_term("planFor"))?;
    if let Some(deciding) = &plans.main.deciding {
        context = context.with_deciding(deciding.clone())?;
    }
    for alternative in &plans.alternatives {
        if let Some(preference) = &alternative.deciding {
            context = context.with_alternative(
                alternative.to_term("alternativePlanFor"),
                preference.clone(),
            )?;
        }
    }
    Ok(context)
}
