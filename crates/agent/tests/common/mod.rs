//! What the integration tests share: paths to the real knowledge and
//! scenarios, and a test double of the planner for sessions that need plans
//! before candor-htn is part of the build.

#![allow(dead_code)]

use std::path::PathBuf;

use candor_agent::hooks::{PlanOutcome, Planner};
use candor_agent::{AgentError, Hooks, Session, SessionConfig};
use candor_kb::{Context, Term};

/// The repository's pill-sorting knowledge.
pub fn knowledge() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../knowledge/pill-sorting"
    ))
}

/// A scenario file under `scenarios/`.
pub fn scenario(path: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios")).join(path)
}

/// A test double of the planner: the goal organizer is what the case's
/// rules say (`beforeActivity` placements, and `takenAt` slots every day,
/// the person's `takenAt` preference first), and the plan takes out what
/// the goal lacks, then adds what it needs, in the person's sort order.
pub struct GoalPlanner;

fn answers(kb: &Context, goal: &str, vars: &[&str]) -> Vec<Vec<Term>> {
    let goal = candor_kb::read_term(goal, "<double>").unwrap();
    kb.query(&goal)
        .unwrap()
        .into_iter()
        .map(|a| vars.iter().map(|v| a.binding(v).unwrap().clone()).collect())
        .collect()
}

fn index(kb: &Context, pred: &str, name: &Term) -> i64 {
    let found = answers(kb, &format!("({pred} {name} ?i)"), &["i"]);
    match found.first().map(|v| &v[0]) {
        Some(Term::Int(i)) => *i,
        _ => panic!("no {pred} for {name}"),
    }
}

impl Planner for GoalPlanner {
    fn plan(&self, kb: &Context) -> Result<PlanOutcome, AgentError> {
        let mut goal: Vec<(Term, i64, i64)> = Vec::new();
        for v in answers(kb, "(beforeActivity ?m ?d ?s ?a)", &["m", "d", "s"]) {
            goal.push((
                v[0].clone(),
                index(kb, "dayIndex", &v[1]),
                index(kb, "slotIndex", &v[2]),
            ));
        }
        let preferred = answers(kb, "(prefers user (takenAt ?m ?s))", &["m", "s"]);
        let mut taken = preferred.clone();
        for v in answers(kb, "(takenAt ?m ?s)", &["m", "s"]) {
            if !preferred.iter().any(|p| p[0] == v[0]) && !taken.contains(&v) {
                taken.push(v);
            }
        }
        for v in taken {
            for d in 0..7 {
                goal.push((v[0].clone(), d, index(kb, "slotIndex", &v[1])));
            }
        }
        let mut have: Vec<(Term, i64, i64)> = answers(kb, "(pillAt ?m ?d ?s)", &["m", "d", "s"])
            .into_iter()
            .map(|v| {
                (
                    v[0].clone(),
                    index(kb, "dayIndex", &v[1]),
                    index(kb, "slotIndex", &v[2]),
                )
            })
            .collect();
        let mut adds = Vec::new();
        for g in &goal {
            match have.iter().position(|h| h == g) {
                Some(i) => {
                    have.remove(i);
                }
                None => adds.push(g.clone()),
            }
        }
        let by_day = !answers(kb, "(prefers user (sortOrder byDay))", &[]).is_empty();
        let key = |p: &(Term, i64, i64)| {
            if by_day {
                (p.1, p.2, p.0.to_string())
            } else {
                (0, 0, p.0.to_string())
            }
        };
        adds.sort_by(|a, b| key(a).cmp(&key(b)).then((a.1, a.2).cmp(&(b.1, b.2))));
        have.sort_by_key(|h| (h.1, h.2));
        let step = |name: &str, p: &(Term, i64, i64)| {
            Term::app(name, [p.0.clone(), Term::Int(p.1), Term::Int(p.2)])
        };
        let actions: Vec<Term> = have
            .iter()
            .map(|h| step("removePill", h))
            .chain(adds.iter().map(|a| step("addPill", a)))
            .collect();
        let plan = Term::app(
            "planFor",
            [
                Term::sym("goalDouble"),
                Term::list([]),
                Term::list(actions.clone()),
            ],
        );
        Ok(PlanOutcome {
            plan,
            alternatives: Vec::new(),
            actions,
        })
    }
}

/// The hooks of this build, with the planner double in place of a missing planner.
pub fn hooks_with_planner_double() -> Hooks {
    let mut hooks = Hooks::available(&knowledge()).unwrap();
    hooks.planner = Box::new(GoalPlanner);
    hooks
}

/// A session on `case` with the planner double and the database `db`.
pub fn session(case: &str, db: Option<PathBuf>) -> Session {
    let config = SessionConfig {
        knowledge_dir: knowledge(),
        case: scenario(case),
        db,
        person: "user".into(),
    };
    Session::open(&config, hooks_with_planner_double()).unwrap()
}
