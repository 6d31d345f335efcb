//! The limits a search runs under (time, search nodes, proof steps inside
//! preconditions, memory) and why a search stopped.
//!
//! One `Budget` is shared by the search and every proof it asks for, so a
//! precondition whose rules recurse without end is stopped by the same
//! clock as the decomposition around it.

use std::cell::{Cell, RefCell};
use std::fmt;
use std::time::{Duration, Instant};

/// A limit that stopped a search.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Limit {
    /// The time limit.
    Time(Duration),
    /// The most search nodes (decomposition steps).
    Nodes(u64),
    /// The most proof steps (goals tried inside preconditions).
    ProofSteps(u64),
    /// The most memory the process may hold, in bytes.
    Memory(u64),
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Limit::Time(d) => write!(f, "the time limit of {} s", d.as_secs_f64()),
            Limit::Nodes(n) => write!(f, "the node limit of {n} search nodes"),
            Limit::ProofSteps(n) => write!(f, "the proof-step limit of {n} goals"),
            Limit::Memory(b) => write!(f, "the memory limit of {} MiB", b >> 20),
        }
    }
}

/// Why a search stopped.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// It found the plans it was asked for (the first, or N of them).
    Enough,
    /// It looked everywhere; `deepest_failure` says where it failed deepest
    /// when it found no plan.
    Exhausted {
        /// The deepest point where the search failed, if it failed.
        deepest_failure: Option<String>,
    },
    /// A limit stopped it.
    Limit {
        /// Which limit.
        limit: Limit,
        /// The method or rule that had the most open instances when it
        /// stopped: what was growing.
        growing: Option<String>,
        /// The deepest point where the search had failed so far.
        deepest_failure: Option<String>,
    },
    /// The problem's initial tasks are not ground.
    NotGround,
}

impl StopReason {
    /// True when a limit stopped the search.
    pub fn is_limit(&self) -> bool {
        matches!(self, StopReason::Limit { .. })
    }

    /// The deepest failure recorded, if any.
    pub fn deepest_failure(&self) -> Option<&str> {
        match self {
            StopReason::Exhausted { deepest_failure }
            | StopReason::Limit {
                deepest_failure, ..
            } => deepest_failure.as_deref(),
            _ => None,
        }
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StopReason::Enough => write!(f, "found the plans asked for"),
            StopReason::NotGround => write!(f, "no plan: the problem's tasks are not ground"),
            StopReason::Exhausted { deepest_failure } => {
                write!(f, "no plan")?;
                if let Some(d) = deepest_failure {
                    write!(f, "; deepest failure: {d}")?;
                }
                Ok(())
            }
            StopReason::Limit {
                limit,
                growing,
                deepest_failure,
            } => {
                write!(f, "no plan within the limits: stopped by {limit}")?;
                if let Some(g) = growing {
                    write!(f, " while {g} was growing")?;
                }
                if let Some(d) = deepest_failure {
                    write!(f, "; deepest failure: {d}")?;
                }
                Ok(())
            }
        }
    }
}

/// The default limits: generous for a person's plan, small enough that a
/// runaway search leaves a 2-core, 24 GB machine responsive.
pub mod defaults {
    use std::time::Duration;
    /// 60 seconds.
    pub const TIME: Duration = Duration::from_secs(60);
    /// 50 million search nodes.
    pub const NODES: u64 = 50_000_000;
    /// 2 000 million proof steps (about a minute of proving).
    pub const PROOF_STEPS: u64 = 2_000_000_000;
    /// 4 GiB resident.
    pub const MEMORY: u64 = 4 << 30;
}

/// How often (in ticks) the clock and the memory are looked at.
const CLOCK_EVERY: u64 = 1024;
const MEMORY_EVERY: u64 = 64 * 1024;

/// The running account of one search against its limits.
pub struct Budget {
    start: Instant,
    time: Option<Duration>,
    max_nodes: u64,
    max_steps: u64,
    max_memory: Option<u64>,
    nodes: Cell<u64>,
    steps: Cell<u64>,
    ticks: Cell<u64>,
    hit: RefCell<Option<Limit>>,
    growing: RefCell<Option<String>>,
}

impl Budget {
    /// A budget starting now.
    pub fn new(
        time: Option<Duration>,
        max_nodes: u64,
        max_steps: u64,
        max_memory: Option<u64>,
    ) -> Budget {
        Budget {
            start: Instant::now(),
            time,
            max_nodes,
            max_steps,
            max_memory,
            nodes: Cell::new(0),
            steps: Cell::new(0),
            ticks: Cell::new(0),
            hit: RefCell::new(None),
            growing: RefCell::new(None),
        }
    }

    /// A budget with no limits (for one-off proofs such as checking a plan).
    pub fn unlimited() -> Budget {
        Budget::new(None, u64::MAX, u64::MAX, None)
    }

    /// The limit that stopped the search, once one has.
    pub fn hit(&self) -> Option<Limit> {
        self.hit.borrow().clone()
    }

    /// True once a limit has stopped the search.
    pub fn stopped(&self) -> bool {
        self.hit.borrow().is_some()
    }

    /// What was growing when a limit stopped the search, as recorded first.
    pub fn growing(&self) -> Option<String> {
        self.growing.borrow().clone()
    }

    /// Records what was growing, unless something already was.
    pub fn note_growing(&self, what: impl FnOnce() -> String) {
        let mut g = self.growing.borrow_mut();
        if g.is_none() {
            *g = Some(what());
        }
    }

    /// Search nodes counted so far.
    pub fn nodes(&self) -> u64 {
        self.nodes.get()
    }

    /// Proof steps counted so far.
    pub fn steps(&self) -> u64 {
        self.steps.get()
    }

    /// Counts a search node; true when a limit stops the search.
    pub fn node(&self) -> bool {
        let n = self.nodes.get() + 1;
        self.nodes.set(n);
        if n > self.max_nodes {
            self.stop(Limit::Nodes(self.max_nodes));
        }
        self.tick()
    }

    /// Counts a proof step; true when a limit stops the search.
    pub fn step(&self) -> bool {
        let n = self.steps.get() + 1;
        self.steps.set(n);
        if n > self.max_steps {
            self.stop(Limit::ProofSteps(self.max_steps));
        }
        self.tick()
    }

    fn stop(&self, limit: Limit) {
        let mut hit = self.hit.borrow_mut();
        if hit.is_none() {
            *hit = Some(limit);
        }
    }

    fn tick(&self) -> bool {
        if self.stopped() {
            return true;
        }
        let t = self.ticks.get() + 1;
        self.ticks.set(t);
        if t.is_multiple_of(CLOCK_EVERY) {
            if let Some(limit) = self.time {
                if self.start.elapsed() > limit {
                    self.stop(Limit::Time(limit));
                }
            }
        }
        if t.is_multiple_of(MEMORY_EVERY) {
            if let (Some(max), Some(used)) = (self.max_memory, resident_bytes()) {
                if used > max {
                    self.stop(Limit::Memory(max));
                }
            }
        }
        self.stopped()
    }
}

/// The process's resident memory, where the system says (Linux's /proc).
pub fn resident_bytes() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    // Linux's page size on the machines Candor runs on; /proc gives pages.
    Some(pages * 4096)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_node_limit_stops_and_is_named() {
        let b = Budget::new(None, 2, u64::MAX, None);
        assert!(!b.node());
        assert!(!b.node());
        assert!(b.node());
        assert_eq!(b.hit(), Some(Limit::Nodes(2)));
        assert_eq!(
            b.hit().unwrap().to_string(),
            "the node limit of 2 search nodes"
        );
    }

    #[test]
    fn the_time_limit_stops_proofs() {
        let b = Budget::new(Some(Duration::ZERO), u64::MAX, u64::MAX, None);
        let mut stopped = false;
        for _ in 0..CLOCK_EVERY {
            stopped |= b.step();
        }
        assert!(stopped);
        assert_eq!(b.hit(), Some(Limit::Time(Duration::ZERO)));
    }

    #[test]
    fn the_message_names_the_limit_and_what_grew() {
        let s = StopReason::Limit {
            limit: Limit::Time(Duration::from_secs(5)),
            growing: Some("method `count-up`".into()),
            deepest_failure: None,
        };
        assert_eq!(
            s.to_string(),
            "no plan within the limits: stopped by the time limit of 5 s while method `count-up` was growing"
        );
    }
}
