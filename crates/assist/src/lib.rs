//! candor-assist: the Hint Engine, which decides how much help the person
//! needs and which robot action gives it.
//!
//! It owns three models, each read from knowledge files rather than written
//! in Rust:
//! - the need model (`knowledge/pill-sorting/need.krf`): observed cues become
//!   a need level from 0 to 5, with the proof that justifies it;
//! - the assistance model (`assistance.krf`): levels of help, which robot
//!   action gives which level for which user action, and when help escalates
//!   or fades;
//! - the safety guard (`safety.krf`): prescription constraints a hint must
//!   never break.
//!
//! It binds the domain model: [`HintEngine::advise`] plans the rest of the
//! task with candor-htn under the person's preferences and under the other
//! values of the deciding preference, takes the first safe step as the focus
//! and chooses the help for it. It does not word the hint (candor-dialogue),
//! explain it (candor-explain) or keep the session (candor-agent).
//!
//! ```
//! use candor_assist::{AssistState, Cues, HintEngine};
//! use candor_kb::read_term;
//! let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../knowledge/pill-sorting");
//! let engine = HintEngine::load(dir).unwrap();
//! let cues = Cues { hesitation_seconds: 8.0, errors: 1, ..Cues::default() };
//! let need = engine.assess_need(&cues).unwrap();
//! assert_eq!(need.level, 3);
//! let plan = [read_term("(removePill Levodopa 3 1)", "<doc>").unwrap(),
//!             read_term("(addPill Levodopa 3 0)", "<doc>").unwrap()];
//! let help = engine.choose(&need, &plan, &AssistState::default(), 45.0).unwrap().unwrap();
//! assert_eq!(help.level.as_str(), "directive");
//! assert_eq!(help.robot_action.as_str(), "say");
//! ```

#![warn(missing_docs)]

mod advice;
mod assistance;
mod error;
mod need;
mod safety;

use std::path::Path;
use std::time::Duration;

use candor_htn::{Domain, Options};
use candor_kb::KnowledgeDir;

pub use advice::{Advice, Refusal};
pub use assistance::{AssistState, Assistance, AssistanceModel};
pub use error::AssistError;
pub use need::{Cues, Gaze, Need, NeedModel};
pub use safety::{
    apply, pill_count, set_pill_count, SafetyGuard, Violation, PRESCRIPTION_ROLE, SAFETY_ROLE,
};

/// The role, in a knowledge folder's `manifest.krf`, of the need model's file.
pub const NEED_ROLE: &str = "need";

/// The role, in a knowledge folder's `manifest.krf`, of the assistance model's file.
pub const ASSISTANCE_ROLE: &str = "assistance";

/// The three models and the domain model together, as the agent uses them.
pub struct HintEngine {
    /// Cues to need level.
    pub need: NeedModel,
    /// Need and focus to robot action.
    pub assistance: AssistanceModel,
    /// Prescription constraints.
    pub safety: SafetyGuard,
    /// The task's HTN (`sorting.shop`), planned over the session's knowledge.
    htn: Domain,
    /// The planner's limits for one plan.
    plan_options: Options,
}

impl std::fmt::Debug for HintEngine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HintEngine")
            .field("need", &self.need)
            .field("assistance", &self.assistance)
            .field("safety", &self.safety)
            .finish_non_exhaustive()
    }
}

/// The longest one plan may take before the Hint Engine gives up on it.
pub const PLAN_TIME_LIMIT: Duration = Duration::from_secs(5);

impl HintEngine {
    /// Loads the engine from a knowledge folder, through its manifest (see
    /// [`from_knowledge`](Self::from_knowledge)).
    pub fn load(dir: impl AsRef<Path>) -> Result<HintEngine, AssistError> {
        HintEngine::from_knowledge(&KnowledgeDir::open(dir)?)
    }

    /// Loads the engine from the files the manifest gives each model: the
    /// need model ([`NEED_ROLE`]), the assistance model
    /// ([`ASSISTANCE_ROLE`]), the safety guard ([`SAFETY_ROLE`] with
    /// [`PRESCRIPTION_ROLE`]) and the HTN (`candor_htn::pill::HTN_ROLE`).
    pub fn from_knowledge(dir: &KnowledgeDir) -> Result<HintEngine, AssistError> {
        Ok(HintEngine {
            need: NeedModel::load(dir.file(NEED_ROLE)?)?,
            assistance: AssistanceModel::load(dir.file(ASSISTANCE_ROLE)?)?,
            safety: SafetyGuard::from_knowledge(dir)?,
            htn: candor_htn::pill::load_task_network(dir)?,
            plan_options: Options {
                max_time: Some(PLAN_TIME_LIMIT),
                ..Options::default()
            },
        })
    }

    /// The limits of the knowledge base's queries a session makes around
    /// its plans (checking the case, say): the plan's time, so that a case
    /// whose rule grows stops as soon as its plan would.
    pub fn knowledge_limits(&self) -> candor_kb::Limits {
        self.plan_options.knowledge_limits()
    }

    /// How much help the cues call for.
    pub fn assess_need(&self, cues: &Cues) -> Result<Need, AssistError> {
        self.need.assess(cues)
    }

    /// The help to give for the plan's first action, or `None` when the
    /// level comes to none.
    pub fn choose(
        &self,
        need: &Need,
        plan: &[candor_kb::Term],
        state: &AssistState,
        now: f64,
    ) -> Result<Option<Assistance>, AssistError> {
        self.assistance.choose(need, plan, state, now)
    }

    /// Checks that following `hint` in the organizer `grid` (the case with
    /// its `pillAt` facts) breaks no prescription constraint.
    pub fn check_safe(
        &self,
        grid: &std::sync::Arc<candor_kb::Context>,
        hint: &candor_kb::Term,
    ) -> Result<(), AssistError> {
        self.safety.check(grid, hint)
    }
}
