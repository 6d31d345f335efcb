//! The cues of the need model, tracked from events: task progress and
//! pace, standing errors and errors repeated after a hint, hesitation, help
//! requests and gaze; and the Hint Engine's memory of its last hint (for
//! escalating and fading).

use candor_assist::{AssistState, Cues, Gaze};

/// Keeps the cues up to date as events come in.
#[derive(Clone, Debug, Default)]
pub struct CueTracker {
    now: f64,
    right_steps: u32,
    last_progress_at: f64,
    hesitation: f64,
    help: u32,
    gaze: Option<Gaze>,
    errors_after_hint: u32,
    assist: AssistState,
}

impl CueTracker {
    /// Moves the clock to `t` (never back).
    pub fn at(&mut self, t: f64) {
        if t > self.now {
            self.now = t;
        }
    }

    /// Session seconds now.
    pub fn now(&self) -> f64 {
        self.now
    }

    /// A placement or removal; `error` when the plan would undo it.
    pub fn acted(&mut self, error: bool) {
        self.hesitation = 0.0;
        if error {
            if self.assist.last_hint_at.is_some() {
                self.errors_after_hint += 1;
            }
            self.assist.steps_right_alone = 0;
        } else {
            self.right_steps += 1;
            self.last_progress_at = self.now;
            self.help = 0;
            self.assist.progress_since_hint = true;
            self.assist.steps_right_alone += 1;
        }
    }

    /// The person paused for `seconds`.
    pub fn hesitated(&mut self, seconds: f64) {
        self.hesitation += seconds.max(0.0);
    }

    /// The person asked for help: they are no longer doing it alone, so the
    /// help is not faded below what they asked for.
    pub fn asked_for_help(&mut self) {
        self.help += 1;
        self.assist.steps_right_alone = 0;
    }

    /// The person looked at `target`: `robot`, the `organizer` (or `task`), or away.
    pub fn looked_at(&mut self, target: &str) {
        self.gaze = Some(match target {
            "robot" => Gaze::Robot,
            "organizer" | "task" | "pills" => Gaze::Task,
            _ => Gaze::Away,
        });
    }

    /// The robot gave a hint at level `rank` now.
    pub fn hint_given(&mut self, rank: u8) {
        self.assist = AssistState {
            last_rank: Some(rank),
            last_hint_at: Some(self.now),
            progress_since_hint: false,
            steps_right_alone: 0,
        };
        self.errors_after_hint = 0;
    }

    /// What the Hint Engine remembers of its last hint.
    pub fn assist_state(&self) -> &AssistState {
        &self.assist
    }

    /// The cues now. The current plan gives the rest: `in_place` pills it
    /// keeps, `total` the finished organizer holds and `standing_errors`
    /// placements it would undo.
    pub fn snapshot(&self, in_place: u32, total: u32, standing_errors: u32) -> Cues {
        let minutes = self.now / 60.0;
        Cues {
            placed_right: in_place,
            pills_total: total,
            progress_per_minute: (minutes > 0.0 && self.right_steps > 0)
                .then(|| f64::from(self.right_steps) / minutes),
            errors: standing_errors,
            errors_after_hint: self.errors_after_hint,
            hesitation_seconds: self.hesitation,
            seconds_since_progress: self.now - self.last_progress_at,
            help_requests: self.help,
            gaze: self.gaze,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_after_a_hint_are_counted_apart_and_progress_resets_hesitation() {
        let mut cues = CueTracker::default();
        cues.at(10.0);
        cues.acted(true);
        cues.hesitated(8.0);
        cues.asked_for_help();
        let before = cues.snapshot(3, 10, 1);
        assert_eq!((before.errors, before.errors_after_hint), (1, 0));
        assert_eq!(before.hesitation_seconds, 8.0);
        assert_eq!(before.help_requests, 1);
        assert_eq!(cues.assist_state().last_hint_at, None);

        cues.hint_given(3);
        cues.at(25.0);
        cues.acted(true);
        cues.looked_at("robot");
        let after = cues.snapshot(3, 10, 2);
        assert_eq!(after.errors_after_hint, 1);
        assert_eq!(after.hesitation_seconds, 0.0);
        assert_eq!(after.gaze, Some(Gaze::Robot));
        assert!(!cues.assist_state().progress_since_hint);

        cues.at(30.0);
        cues.acted(false);
        let state = cues.assist_state();
        assert!(state.progress_since_hint);
        assert_eq!(state.steps_right_alone, 1);
        assert_eq!(cues.snapshot(4, 10, 0).seconds_since_progress, 0.0);
        cues.looked_at("window");
        assert_eq!(cues.snapshot(4, 10, 0).gaze, Some(Gaze::Away));
    }
}
