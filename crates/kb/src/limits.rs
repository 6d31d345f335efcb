//! Limits on reasoning, so that every query, explanation and forward chaining
//! stops: on time, steps, derived facts, memory and nesting depth.
//!
//! A [`Limits`] value is what a caller gives; a [`Budget`] is one run's
//! spending against it, shared by every solver that run starts (a `count`
//! inside a query spends from the query's budget). The hot path only counts
//! steps; the clock is read every [`CHECK_EVERY`] steps and memory every
//! [`MEMORY_EVERY`], so the checks cost nothing measurable. Work that one
//! step can hide (building an answer's proof, which grows with the answer)
//! reads the clock itself.

use std::fmt;
use std::time::{Duration, Instant};

/// How many steps pass between two readings of the clock.
pub const CHECK_EVERY: u64 = 256;

/// How long passes between two readings of the process's memory.
pub const MEMORY_EVERY: Duration = Duration::from_millis(20);

/// How far one reasoning run may go before it stops with
/// [`KbError::LimitReached`](crate::KbError::LimitReached).
///
/// The defaults keep a 2-core, 24 GB machine responsive while leaving room
/// for every shipped knowledge folder and benchmark (the 1,200-node closure of
/// `bench/closure.sh` derives 719,400 facts in about a second):
///
/// | limit | default | what it counts |
/// | --- | --- | --- |
/// | `time` | 60 s | wall time since the run began |
/// | `steps` | 200,000,000 | goals tried |
/// | `facts` | 10,000,000 | facts derived by forward chaining, or answers added to a query's tables |
/// | `memory` | 8 GiB | the process's resident memory (read from `/proc` on Linux; not enforced elsewhere) |
/// | `depth` | 2,000 | rules applied inside rules (a right-recursive chain nests one a link): what nests terms and proofs, which are copied and dropped recursively |
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Wall time for the whole run.
    pub time: Duration,
    /// Goals tried.
    pub steps: u64,
    /// Facts derived, or answers tabled.
    pub facts: usize,
    /// Resident memory of the process, in bytes.
    pub memory: u64,
    /// How many rule applications may nest.
    pub depth: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            time: Duration::from_secs(60),
            steps: 200_000_000,
            facts: 10_000_000,
            memory: 8 << 30,
            depth: 2_000,
        }
    }
}

/// Which limit stopped a run, with its value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// The time limit.
    Time(Duration),
    /// The step limit.
    Steps(u64),
    /// The derived-facts limit.
    Facts(usize),
    /// The memory limit, in bytes.
    Memory(u64),
    /// The depth limit.
    Depth(usize),
    /// The answer limit of [`QueryOptions`](crate::QueryOptions).
    Answers(usize),
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Limit::Time(limit) => write!(f, "{} s (time limit)", limit.as_secs_f64()),
            Limit::Steps(limit) => write!(f, "{limit} steps (limit)"),
            Limit::Facts(limit) => write!(f, "{limit} derived facts (limit)"),
            Limit::Memory(limit) => write!(f, "{} MB of memory (limit)", limit >> 20),
            Limit::Depth(limit) => write!(f, "depth {limit} (limit)"),
            Limit::Answers(limit) => write!(f, "{limit} answers (limit)"),
        }
    }
}

/// One run's spending against its limits.
#[derive(Debug)]
pub(crate) struct Budget {
    pub(crate) limits: Limits,
    started: Instant,
    /// Goals tried so far.
    pub(crate) steps: u64,
    /// The step count at which to check the clock next.
    pub(crate) next_check: u64,
    /// Facts derived or answers tabled so far.
    pub(crate) facts: usize,
    /// When memory was last read, or the start: a query shorter than
    /// [`MEMORY_EVERY`] never reads it (reading /proc costs more than most
    /// queries).
    memory_read: Instant,
}

impl Budget {
    pub(crate) fn new(limits: &Limits) -> Budget {
        let now = Instant::now();
        Budget {
            limits: limits.clone(),
            started: now,
            steps: 0,
            next_check: CHECK_EVERY.min(limits.steps.saturating_add(1)),
            facts: 0,
            memory_read: now,
        }
    }

    /// Counts one step; checks every limit every [`CHECK_EVERY`] steps.
    #[inline]
    pub(crate) fn step(&mut self) -> Result<(), Limit> {
        self.steps += 1;
        if self.steps >= self.next_check {
            self.check()
        } else {
            Ok(())
        }
    }

    /// Counts `n` new facts or tabled answers.
    pub(crate) fn add_facts(&mut self, n: usize) -> Result<(), Limit> {
        self.facts += n;
        if self.facts > self.limits.facts {
            Err(Limit::Facts(self.limits.facts))
        } else {
            Ok(())
        }
    }

    /// Checks steps, time and (now and then) memory.
    pub(crate) fn check(&mut self) -> Result<(), Limit> {
        self.next_check = self
            .steps
            .saturating_add(CHECK_EVERY)
            .min(self.limits.steps.saturating_add(1));
        if self.steps > self.limits.steps {
            return Err(Limit::Steps(self.limits.steps));
        }
        let now = Instant::now();
        if now.duration_since(self.started) > self.limits.time {
            return Err(Limit::Time(self.limits.time));
        }
        if now.duration_since(self.memory_read) >= MEMORY_EVERY {
            self.memory_read = now;
            if resident_memory().is_some_and(|bytes| bytes > self.limits.memory) {
                return Err(Limit::Memory(self.limits.memory));
            }
        }
        Ok(())
    }
}

/// The process's resident memory in bytes, where the system tells it.
pub fn resident_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: u64 = line
        .trim_start_matches("VmRSS:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_limit_is_exact() {
        let mut budget = Budget::new(&Limits {
            steps: 10,
            ..Limits::default()
        });
        for _ in 0..10 {
            budget.step().unwrap();
        }
        assert_eq!(budget.step(), Err(Limit::Steps(10)));
    }

    #[test]
    fn a_zero_time_limit_stops_at_the_first_check() {
        let mut budget = Budget::new(&Limits {
            time: Duration::ZERO,
            ..Limits::default()
        });
        std::thread::sleep(Duration::from_millis(2));
        assert_eq!(budget.check(), Err(Limit::Time(Duration::ZERO)));
    }

    #[test]
    fn the_facts_limit_counts_what_is_added() {
        let mut budget = Budget::new(&Limits {
            facts: 3,
            ..Limits::default()
        });
        budget.add_facts(3).unwrap();
        assert_eq!(budget.add_facts(1), Err(Limit::Facts(3)));
    }

    #[test]
    fn memory_is_read_on_linux() {
        if cfg!(target_os = "linux") {
            assert!(resident_memory().is_some_and(|b| b > 0));
        }
    }
}
