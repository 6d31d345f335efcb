//! The assistance model: from need level and the plan's first action to a
//! level of help and the robot action that gives it, escalating when a hint
//! brings no progress and fading as the person does steps right alone.

use std::path::Path;
use std::sync::Arc;

use candor_kb::{read_term, Context, Symbol, Term};

use crate::error::AssistError;
use crate::need::Need;

/// What the robot remembers of its last hint, for escalating and fading.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AssistState {
    /// The rank of the last hint's level, if one was given.
    pub last_rank: Option<u8>,
    /// When it was given, in session seconds.
    pub last_hint_at: Option<f64>,
    /// Whether the person has made progress since.
    pub progress_since_hint: bool,
    /// Steps the person has done right without a hint since the last one.
    pub steps_right_alone: u32,
}

/// The help chosen for one moment.
#[derive(Clone, Debug, PartialEq)]
pub struct Assistance {
    /// The level's name, such as `directive`.
    pub level: Symbol,
    /// Its rank, 1 (supportive) to 5 (demonstration).
    pub rank: u8,
    /// The robot action type, such as `say` or `point`.
    pub robot_action: Symbol,
    /// The user action type the help is for: `addPill`, `removePill` or `move`.
    pub user_action: Symbol,
    /// The plan step the help is about.
    pub focus: Term,
    /// Why this level: the need level, and any escalation or fading.
    pub reason: String,
}

/// The assistance model, loaded from `assistance.krf`.
#[derive(Debug)]
pub struct AssistanceModel {
    kb: Arc<Context>,
    levels: Vec<(Symbol, u8)>,
    escalate_after: f64,
    fade_after: u32,
    origin: String,
}

impl AssistanceModel {
    /// Loads the levels, action types, `provides` facts and timings.
    pub fn load(path: impl AsRef<Path>) -> Result<AssistanceModel, AssistError> {
        let origin = path.as_ref().display().to_string();
        let mut kb = Context::new();
        kb.load_file(path.as_ref())?;
        let missing = |what: &str| AssistError::Model {
            file: origin.clone(),
            what: what.to_string(),
        };
        let mut levels = Vec::new();
        for answer in kb.query(&read_term("(assistanceLevel ?name ?rank)", "<assist>")?)? {
            if let (Some(Term::Sym(name)), Some(Term::Int(rank))) =
                (answer.binding("name"), answer.binding("rank"))
            {
                if (0..=5).contains(rank) {
                    levels.push((*name, *rank as u8));
                }
            }
        }
        if levels.is_empty() {
            return Err(missing(
                "no (assistanceLevel NAME RANK) facts with ranks 0 to 5",
            ));
        }
        let number = |kb: &Context, goal: &str| -> Result<Option<f64>, AssistError> {
            Ok(kb
                .first_answer(&read_term(goal, "<assist>")?)?
                .and_then(|a| a.binding("n").and_then(Term::as_number)))
        };
        let escalate_after = number(&kb, "(escalateAfterSeconds ?n)")?
            .ok_or_else(|| missing("no (escalateAfterSeconds N) fact"))?;
        let fade_after = number(&kb, "(fadeAfterStepsRightAlone ?n)")?
            .ok_or_else(|| missing("no (fadeAfterStepsRightAlone N) fact"))?
            as u32;
        Ok(AssistanceModel {
            kb: Arc::new(kb),
            levels,
            escalate_after,
            fade_after,
            origin,
        })
    }

    fn level_of_rank(&self, rank: u8) -> Option<Symbol> {
        self.levels
            .iter()
            .find(|(_, r)| *r == rank)
            .map(|(n, _)| *n)
    }

    /// The help to give now for the first step of `plan`, or `None` when the
    /// level comes to none (or the plan is empty).
    pub fn choose(
        &self,
        need: &Need,
        plan: &[Term],
        state: &AssistState,
        now: f64,
    ) -> Result<Option<Assistance>, AssistError> {
        let Some(focus) = plan.first() else {
            return Ok(None);
        };
        let top = self.levels.iter().map(|(_, r)| *r).max().unwrap_or(0);
        let mut rank = need.level.min(top);
        let mut reason = format!("need level {}", need.level);
        if let (Some(last), Some(at)) = (state.last_rank, state.last_hint_at) {
            if !state.progress_since_hint && now - at >= self.escalate_after && last < top {
                if last + 1 > rank {
                    rank = last + 1;
                    reason = format!(
                        "no progress {:.0} s after a hint at level {last}: one level more",
                        now - at
                    );
                }
            } else if state.steps_right_alone >= self.fade_after && last > 0 && rank >= last {
                rank = last - 1;
                reason = format!(
                    "{} steps done right alone: one level less",
                    state.steps_right_alone
                );
            }
        }
        let Some(level) = self.level_of_rank(rank) else {
            return Err(AssistError::Model {
                file: self.origin.clone(),
                what: format!("no assistance level has rank {rank}"),
            });
        };
        if rank == 0 {
            return Ok(None);
        }
        let next = plan.get(1).cloned().unwrap_or_else(|| Term::sym("none"));
        let goal = Term::app("focusActionType", [focus.clone(), next, Term::var("type")]);
        let user_action = self
            .kb
            .first_answer(&goal)?
            .and_then(|a| a.binding("type").and_then(Term::as_sym))
            .ok_or_else(|| AssistError::Model {
                file: self.origin.clone(),
                what: format!("no focusActionType rule says what kind of step {focus} is"),
            })?;
        let goal = Term::app(
            "provides",
            [
                Term::var("action"),
                Term::Sym(level),
                Term::Sym(user_action),
            ],
        );
        let robot_action = self
            .kb
            .first_answer(&goal)?
            .and_then(|a| a.binding("action").and_then(Term::as_sym))
            .ok_or_else(|| AssistError::Model {
                file: self.origin.clone(),
                what: format!("no robot action provides {level} help for {user_action}"),
            })?;
        Ok(Some(Assistance {
            level,
            rank,
            robot_action,
            user_action,
            focus: focus.clone(),
            reason,
        }))
    }
}
