//! What the organizer page (`web/`) asks of the service beyond the REST
//! API: `GET /v1/whoami` (the token's role and people, so the page shows
//! only what the token may use) and `GET /v1/people/{person}/page?case=NAME`
//! (the person's organizer as the page draws it: the case's days and times
//! of day, spoken names, medications, the compartments, the prescriptions
//! broken now, and the plan with its alternative and decomposition tree;
//! for a caregiver also the sentence that says where each preference came
//! from).
//!
//! The organizer is the person's live session on that case if a robot is
//! at it now; otherwise the week as the case gives it, planned with what
//! Candor believes about the person now (so a forgotten preference is gone
//! from this plan at once).

use std::path::Path;
use std::sync::{Arc, OnceLock};

use axum::extract::{Path as UrlPath, Query, State};
use axum::http::HeaderMap;
use axum::routing::get;
use axum::{Json, Router};
use candor_agent::Session;
use candor_assist::SafetyGuard;
use candor_kb::{Context, Symbol, Term};
use serde::Deserialize;
use serde_json::{json, Value};

use crate::app::{bearer, lock, Shared};
use crate::error::ApiError;
use crate::mind::MindConfig;

/// The page's routes.
pub fn routes() -> Router<Shared> {
    Router::new()
        .route("/v1/whoami", get(whoami))
        .route("/v1/people/{person}/page", get(page))
}

async fn whoami(State(app): State<Shared>, headers: HeaderMap) -> Result<Json<Value>, ApiError> {
    let caller = app.caller(bearer(&headers)).await?;
    Ok(Json(
        json!({"role": caller.role.name(), "people": caller.people}),
    ))
}

#[derive(Deserialize)]
struct PageQuery {
    case: Option<String>,
}

async fn page(
    State(app): State<Shared>,
    UrlPath(person): UrlPath<String>,
    Query(query): Query<PageQuery>,
    headers: HeaderMap,
) -> Result<Json<Value>, ApiError> {
    let caller = app.caller(bearer(&headers)).await?;
    if !(caller.may_run(&person) || caller.may_manage(&person)) {
        return Err(ApiError::Forbidden(format!("see {person:?}'s organizer")));
    }
    let case = query
        .case
        .filter(|c| !c.is_empty())
        .ok_or_else(|| ApiError::BadRequest("the query needs case=NAME".into()))?;
    let knowledge = app.mind.knowledge_dir.clone();
    let live = attached_session(&app, &person, &case);
    let view = match live {
        Some(id) => {
            let knowledge = knowledge.clone();
            let view = app
                .workers
                .visit(&id, move |session| {
                    session.map(|s| organizer_view(&knowledge, s.session_mut()))
                })
                .await
                .map_err(|_| ApiError::Stopping)?;
            view.map(|v| v.map(|v| with_live(v, Some(&id))))
        }
        None => None,
    };
    let view = match view {
        Some(view) => view,
        None => {
            let file = app.cases.file(&case)?;
            let opened = app
                .workers
                .fresh(&person, file, move |session| {
                    session.map(|s| organizer_view(&knowledge, s.session_mut()))
                })
                .await
                .map_err(|_| ApiError::Stopping)?
                .map_err(ApiError::Store)?;
            opened.map(|v| with_live(v, None))
        }
    };
    let mut view = view.map_err(ApiError::Internal)?;
    if caller.may_manage(&person) {
        let sentences = preference_sentences(&app.mind, &person).await?;
        view["preferenceSentences"] = sentences;
    }
    view["person"] = json!(person);
    view["case"] = json!(case);
    Ok(Json(view))
}

/// The id of the person's session on `case` that a connection is attached to now.
fn attached_session(app: &Shared, person: &str, case: &str) -> Option<String> {
    let id = lock(&app.latest).get(person).cloned()?;
    let sessions = lock(&app.sessions);
    let live = sessions.get(&id)?;
    (live.attached && live.case == case).then_some(id)
}

fn with_live(mut view: Value, session: Option<&str>) -> Value {
    view["live"] = json!(session.is_some());
    view["session"] = json!(session);
    view
}

/// The organizer of `session` as the page draws it.
fn organizer_view(knowledge: &Path, session: &mut Session) -> Result<Value, String> {
    let plan = plan_view(session);
    let grid = session.grid();
    let lexicon = session.lexicon();
    let kb = session.kb();
    let days: Vec<Symbol> = (0..).map_while(|i| grid.day(i)).collect();
    let slots: Vec<Symbol> = (0..).map_while(|i| grid.slot(i)).collect();
    let mut compartments: Vec<Value> = Vec::new();
    for (med, day, slot) in grid.placements() {
        let (med, day, slot) = (med.as_str(), day.as_str(), slot.as_str());
        let found = compartments
            .iter_mut()
            .find(|c| c["med"] == med && c["day"] == day && c["slot"] == slot);
        match found {
            Some(c) => c["count"] = json!(c["count"].as_u64().unwrap_or(0) + 1),
            None => compartments.push(json!({"med": med, "day": day, "slot": slot, "count": 1})),
        }
    }
    let medications = medications(kb, &grid.placements())?;
    let mut spoken = serde_json::Map::new();
    for sym in days.iter().chain(&slots).chain(&medications) {
        spoken.insert(sym.as_str().to_owned(), json!(lexicon.spoken(*sym)));
    }
    let view = Arc::new(kb.clone());
    let violations = safety_guard(knowledge)?
        .violations(&view)
        .map_err(|e| e.to_string())?
        .into_iter()
        .filter_map(|v| {
            let args: Vec<String> = v.fact.args().iter().map(Term::to_string).collect();
            let [kind, med, day, slot] = args.as_slice() else {
                return None;
            };
            Some(json!({"kind": kind, "med": med, "day": day, "slot": slot, "fact": v.fact.to_string()}))
        })
        .collect::<Vec<_>>();
    Ok(json!({
        "days": days.iter().map(|d| d.as_str()).collect::<Vec<_>>(),
        "slots": slots.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        "spoken": spoken,
        "medications": medications.iter().map(|m| m.as_str()).collect::<Vec<_>>(),
        "compartments": compartments,
        "violations": violations,
        "plan": plan,
    }))
}

/// The plan under the person's preferences, the alternatives under the
/// other values of the deciding one, and the plan's decomposition; or why
/// there is none.
fn plan_view(session: &mut Session) -> Value {
    match session.plans_with_alternatives() {
        Ok(plans) => json!({
            "plan": plans.main.to_term("planFor").to_string(),
            "alternatives": plans
                .alternatives
                .iter()
                .map(|a| a.to_term("alternativePlanFor").to_string())
                .collect::<Vec<_>>(),
            "tree": plans.main.plan.to_json(),
        }),
        Err(e) => json!({"error": e.to_string()}),
    }
}

/// The case's pills: whatever is a `Pill` (through `genls`), and whatever
/// is in the organizer, in the order the knowledge gives them.
fn medications(
    kb: &Context,
    placements: &[(Symbol, Symbol, Symbol)],
) -> Result<Vec<Symbol>, String> {
    let goal = Term::list([Term::sym("isa"), Term::var("pill"), Term::sym("Pill")]);
    let answers = kb.query(&goal).map_err(|e| e.to_string())?;
    let mut out: Vec<Symbol> = Vec::new();
    let found = answers.iter().filter_map(|a| match a.binding("pill") {
        Some(Term::Sym(pill)) => Some(*pill),
        _ => None,
    });
    for med in found.chain(placements.iter().map(|(med, _, _)| *med)) {
        if !out.contains(&med) {
            out.push(med);
        }
    }
    Ok(out)
}

/// The safety guard of the service's knowledge folder, read once.
fn safety_guard(knowledge: &Path) -> Result<&'static SafetyGuard, String> {
    static GUARD: OnceLock<Result<SafetyGuard, String>> = OnceLock::new();
    GUARD
        .get_or_init(|| SafetyGuard::load(knowledge).map_err(|e| e.to_string()))
        .as_ref()
        .map_err(Clone::clone)
}

/// Each of the person's preferences in force, with the sentence that says
/// where it came from ("You confirmed on Monday that ..."), by its printed term.
async fn preference_sentences(config: &MindConfig, person: &str) -> Result<Value, ApiError> {
    let config = config.clone();
    let person = person.to_owned();
    tokio::task::spawn_blocking(move || -> Result<Value, String> {
        let knowledge = candor_prefs::PrefsKnowledge::load_dir(&config.knowledge_dir)
            .map_err(|e| e.to_string())?;
        let store =
            candor_agent::store::UserStore::open_existing(&config.db).map_err(|e| e.to_string())?;
        let reasoner = candor_prefs::Reasoner::new(knowledge, store);
        let now = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0.0, |d| d.as_secs_f64());
        let mut out = serde_json::Map::new();
        for record in reasoner.preferences(&person).map_err(|e| e.to_string())? {
            let sentence = reasoner
                .explain(&person, &record.term, now)
                .map_err(|e| e.to_string())?;
            out.insert(record.term.to_string(), json!(sentence.text));
        }
        Ok(Value::Object(out))
    })
    .await
    .map_err(|e| ApiError::Internal(e.to_string()))?
    .map_err(ApiError::Internal)
}

/// The token a page sends as the WebSocket subprotocol `candor.bearer.TOKEN`:
/// a browser's script cannot set an Authorization header on a WebSocket.
pub fn protocol_token(headers: &HeaderMap) -> Option<String> {
    headers
        .get_all(axum::http::header::SEC_WEBSOCKET_PROTOCOL)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .find_map(|p| p.trim().strip_prefix(PROTOCOL_TOKEN_PREFIX))
        .map(str::to_owned)
}

/// The subprotocol a page's session socket carries its token in, before the token.
pub const PROTOCOL_TOKEN_PREFIX: &str = "candor.bearer.";

/// The subprotocol the service answers a page's session socket with.
pub const PAGE_PROTOCOL: &str = "candor";
