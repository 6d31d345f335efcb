//! candor-htn: the HTN planner. SHOP-style total-order forward
//! decomposition (SHOP2/SHOP3 semantics) over a state built from the
//! knowledge base, so its rules and the person's preferences take part in
//! preconditions; readers for SHOP3 and the total-order fragment of HDDL;
//! plans with decomposition trees and provenance; printers (SHOP, IPC 2020);
//! a plan checker; and the pill-sorting domain binding the Hint Engine uses.
//!
//! It does not own the knowledge base (candor-kb), the domain knowledge
//! (`knowledge/pill-sorting/`), hint selection or explanations.

#![warn(missing_docs)]

pub mod check;
pub mod compile;
pub mod domain;
pub mod error;
pub mod hddl;
pub mod lift;
pub mod limits;
pub mod network;
pub mod pattern;
pub mod pill;
pub mod plan;
pub mod planner;
pub mod prover;
mod search;
pub mod sexpr;
pub mod shop;
pub mod state;
pub mod tables;
pub mod validate;

pub use domain::{Domain, Problem};
pub use error::{HtnError, Result, Span};
pub use limits::{Limit, StopReason};
pub use plan::Plan;
pub use planner::{plan, Mode, Options, Outcome};
pub use state::State;
