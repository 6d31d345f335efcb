//! The need model: cues in, need level out, with its justification.

use std::path::Path;
use std::sync::Arc;

use candor_kb::{read_term, Context, Source, Term, Trace};

use crate::error::AssistError;

/// Where the person is looking.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Gaze {
    /// At the robot, as if for help.
    Robot,
    /// Away from the task.
    Away,
    /// At the organizer.
    Task,
}

/// What the robot has observed that bears on the person's need for help.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cues {
    /// Pills correctly placed so far.
    pub placed_right: u32,
    /// Pills the finished organizer holds.
    pub pills_total: u32,
    /// Pills placed right per minute, over the session.
    pub progress_per_minute: Option<f64>,
    /// Placements the plan would undo.
    pub errors: u32,
    /// Such errors made after the last hint.
    pub errors_after_hint: u32,
    /// How long the person has paused, in seconds.
    pub hesitation_seconds: f64,
    /// Seconds since the last right placement.
    pub seconds_since_progress: f64,
    /// Times the person asked for help since the last right placement.
    pub help_requests: u32,
    /// Where the person looks, when known.
    pub gaze: Option<Gaze>,
}

impl Cues {
    /// The cues as facts about `user`, as `need.krf` reads them.
    pub fn facts(&self) -> Vec<Term> {
        let user = || Term::sym("user");
        let number = |v: f64| match candor_kb::Decimal::new(v) {
            Some(d) if v.fract() != 0.0 => Term::Dec(d),
            _ => Term::Int(v as i64),
        };
        let mut facts = vec![
            Term::app(
                "taskProgress",
                [
                    user(),
                    Term::Int(self.placed_right.into()),
                    Term::Int(self.pills_total.into()),
                ],
            ),
            Term::app("errors", [user(), Term::Int(self.errors.into())]),
            Term::app(
                "errorsAfterHint",
                [user(), Term::Int(self.errors_after_hint.into())],
            ),
            Term::app(
                "hesitationSeconds",
                [user(), number(self.hesitation_seconds)],
            ),
            Term::app(
                "secondsSinceProgress",
                [user(), number(self.seconds_since_progress)],
            ),
            Term::app(
                "helpRequests",
                [user(), Term::Int(self.help_requests.into())],
            ),
        ];
        if let Some(rate) = self.progress_per_minute {
            facts.push(Term::app("progressRate", [user(), number(rate)]));
        }
        if let Some(gaze) = self.gaze {
            let target = match gaze {
                Gaze::Robot => "robot",
                Gaze::Away => "away",
                Gaze::Task => "task",
            };
            facts.push(Term::app("gazeAt", [user(), Term::sym(target)]));
        }
        facts
    }
}

/// A need level with the reasons for it.
#[derive(Clone, Debug)]
pub struct Need {
    /// From 0 (no help needed) to 5.
    pub level: u8,
    /// Every cue that holds, as `(needCue user CUE LEVEL)` terms.
    pub cues: Vec<Term>,
    /// The proofs of the cues and of the level, in the paper's trace format.
    pub trace: Trace,
}

/// The need model, loaded from `need.krf`.
#[derive(Debug)]
pub struct NeedModel {
    kb: Arc<Context>,
    origin: String,
}

impl NeedModel {
    /// Loads the model's rules and thresholds.
    pub fn load(path: impl AsRef<Path>) -> Result<NeedModel, AssistError> {
        let mut kb = Context::new();
        kb.load_file(path.as_ref())?;
        Ok(NeedModel {
            kb: Arc::new(kb),
            origin: path.as_ref().display().to_string(),
        })
    }

    /// The need level the cues call for.
    pub fn assess(&self, cues: &Cues) -> Result<Need, AssistError> {
        let mut observed = Context::child(&self.kb);
        for fact in cues.facts() {
            observed.assert(fact, Source::labelled("Observed"))?;
        }
        let goal = read_term("(needLevel user ?level)", "<need>")?;
        let answer = observed
            .first_answer(&goal)?
            .ok_or_else(|| AssistError::Model {
                file: self.origin.clone(),
                what: "no rule concludes (needLevel user ?level) for these cues".into(),
            })?;
        let level = match answer.binding("level") {
            Some(Term::Int(n)) if (0..=5).contains(n) => *n as u8,
            other => {
                return Err(AssistError::Model {
                    file: self.origin.clone(),
                    what: format!(
                        "the need level must be a whole number from 0 to 5, not {}",
                        other.map(Term::to_string).unwrap_or_default()
                    ),
                })
            }
        };
        // The level's proof names only the strongest cue; the person may ask
        // about all of them, so every cue that holds is justified too.
        let mut trace = Trace::default();
        let mut cues = Vec::new();
        for cue in observed.query(&read_term("(needCue user ?cue ?level)", "<need>")?)? {
            for proof in &cue.proofs {
                cues.push(proof.goal.clone());
                trace.extend(proof.trace());
            }
        }
        for proof in &answer.proofs {
            trace.extend(proof.trace());
        }
        Ok(Need { level, cues, trace })
    }
}
