//! The REST API under `/v1`, with `/healthz` and `/metrics`. Every route
//! but `/healthz` needs a bearer token; a token that may not see a person
//! gets 403 before anything about the person is looked up, so a refusal
//! never tells whether the person exists.

use std::sync::Arc;

use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, StatusCode};
use axum::response::IntoResponse;
use axum::routing::{get, post};
use axum::{Json, Router};
use candor_agent::store::{PersonId, Provenance, UserStore};
use candor_agent::AgentError;
use serde::Deserialize;
use serde_json::{json, Value};

use crate::app::{bearer, lock, Shared};
use crate::auth::{Caller, Role};
use crate::error::ApiError;
use crate::mind::{forget_preference, ForgetError};

/// The REST routes.
pub fn routes() -> Router<Shared> {
    Router::new()
        .route("/healthz", get(healthz))
        .route("/metrics", get(metrics))
        .route("/v1/people", get(people).post(add_person))
        .route("/v1/people/{person}/preferences", get(preferences))
        .route("/v1/people/{person}/preferences/forget", post(forget))
        .route("/v1/people/{person}/organizer", get(organizer))
        .route("/v1/people/{person}/sessions", get(sessions))
        .route(
            "/v1/people/{person}/sessions/{session}/log",
            get(session_log),
        )
        .route("/v1/cases", get(cases).post(upload_case))
}

async fn healthz() -> &'static str {
    "ok\n"
}

async fn metrics(
    State(app): State<Shared>,
    headers: HeaderMap,
) -> Result<impl IntoResponse, ApiError> {
    app.caller(bearer(&headers)).await?;
    Ok((
        [("content-type", "text/plain; version=0.0.4")],
        app.metrics.render(),
    ))
}

/// The caller, if they may manage `person`.
async fn manager_of(app: &Shared, headers: &HeaderMap, person: &str) -> Result<Caller, ApiError> {
    let caller = app.caller(bearer(headers)).await?;
    if caller.may_manage(person) {
        Ok(caller)
    } else {
        Err(ApiError::Forbidden(format!("read or manage {person:?}")))
    }
}

/// The person's id, or 404.
fn known(store: &UserStore, person: &str) -> Result<Result<PersonId, String>, AgentError> {
    Ok(store
        .find_person(person)?
        .ok_or_else(|| format!("no person {person:?}")))
}

async fn people(State(app): State<Shared>, headers: HeaderMap) -> Result<Json<Value>, ApiError> {
    let caller = app.caller(bearer(&headers)).await?;
    let everyone = app.with_store(|store| store.people()).await?;
    let visible: Vec<Value> = everyone
        .into_iter()
        .filter(|p| caller.may_see(p))
        .map(|p| json!({"id": p}))
        .collect();
    Ok(Json(json!({"people": visible})))
}

#[derive(Deserialize)]
struct NewPerson {
    id: String,
}

async fn add_person(
    State(app): State<Shared>,
    headers: HeaderMap,
    body: Result<Json<NewPerson>, axum::extract::rejection::JsonRejection>,
) -> Result<impl IntoResponse, ApiError> {
    let caller = app.caller(bearer(&headers)).await?;
    if caller.role != Role::Admin {
        return Err(ApiError::Forbidden("add people (admin only)".into()));
    }
    let Json(body) =
        body.map_err(|e| ApiError::BadRequest(format!("the body must be {{\"id\": NAME}}: {e}")))?;
    let name = body.id.trim().to_owned();
    if name.is_empty() || name.len() > 128 {
        return Err(ApiError::BadRequest(
            "a person's id is 1 to 128 characters".into(),
        ));
    }
    let shown = name.clone();
    app.with_store(move |store| store.person(&name).map(drop))
        .await?;
    Ok((StatusCode::CREATED, Json(json!({"id": shown}))))
}

#[derive(Deserialize)]
struct HistoryQuery {
    #[serde(default)]
    history: bool,
}

async fn preferences(
    State(app): State<Shared>,
    Path(person): Path<String>,
    Query(query): Query<HistoryQuery>,
    headers: HeaderMap,
) -> Result<Json<Value>, ApiError> {
    manager_of(&app, &headers, &person).await?;
    let name = person.clone();
    let rows = app
        .with_store(move |store| {
            let Ok(id) = known(store, &name)? else {
                return Ok(None);
            };
            if query.history {
                store.history(id).map(Some)
            } else {
                store.preferences(id).map(Some)
            }
        })
        .await?
        .ok_or_else(|| ApiError::NotFound(format!("no person {person:?}")))?;
    let rows: Vec<Value> = rows
        .into_iter()
        .map(|p| {
            let (case, score) = match &p.provenance {
                Provenance::Analogy { case, score } => (Some(case.clone()), Some(*score)),
                _ => (None, None),
            };
            json!({
                "id": p.id,
                "term": p.term.to_string(),
                "provenance": p.provenance.name(),
                "analogy_case": case,
                "analogy_score": score,
                "detail": p.detail,
                "stated_at": p.stated_at,
                "confirmed_at": p.confirmed_at,
                "superseded_at": p.superseded_at,
            })
        })
        .collect();
    Ok(Json(json!({"person": person, "preferences": rows})))
}

#[derive(Deserialize)]
struct ForgetBody {
    preference: String,
}

async fn forget(
    State(app): State<Shared>,
    Path(person): Path<String>,
    headers: HeaderMap,
    body: Result<Json<ForgetBody>, axum::extract::rejection::JsonRejection>,
) -> Result<Json<Value>, ApiError> {
    manager_of(&app, &headers, &person).await?;
    let Json(body) = body.map_err(|e| {
        ApiError::BadRequest(format!("the body must be {{\"preference\": TERM}}: {e}"))
    })?;
    let config = app.mind.clone();
    let done =
        tokio::task::spawn_blocking(move || forget_preference(&config, &person, &body.preference))
            .await
            .map_err(|e| ApiError::Internal(e.to_string()))?;
    match done {
        Ok(gone) => Ok(Json(json!(gone))),
        Err(ForgetError::Kb(e)) => Err(ApiError::BadRequest(e.to_string())),
        Err(ForgetError::Prefs(e)) => Err(ApiError::NotFound(e.to_string())),
        Err(ForgetError::Store(e)) => {
            app.metrics.database_error();
            Err(ApiError::Store(e))
        }
    }
}

async fn organizer(
    State(app): State<Shared>,
    Path(person): Path<String>,
    headers: HeaderMap,
) -> Result<Json<Value>, ApiError> {
    manager_of(&app, &headers, &person).await?;
    let latest = lock(&app.latest).get(&person).cloned();
    let Some(session) = latest else {
        return Err(ApiError::NotFound(format!(
            "{person:?} has no live session"
        )));
    };
    let (compartments, drawing) = app
        .workers
        .organizer(&session)
        .await
        .map_err(|_| ApiError::Stopping)?
        .ok_or_else(|| ApiError::NotFound(format!("{person:?} has no live session")))?;
    Ok(Json(json!({
        "person": person,
        "session": session,
        "compartments": compartments,
        "drawing": drawing,
    })))
}

async fn sessions(
    State(app): State<Shared>,
    Path(person): Path<String>,
    headers: HeaderMap,
) -> Result<Json<Value>, ApiError> {
    manager_of(&app, &headers, &person).await?;
    let name = person.clone();
    let sessions = app
        .with_store(move |store| match known(store, &name)? {
            Ok(id) => store.sessions(id).map(Some),
            Err(_) => Ok(None),
        })
        .await?
        .ok_or_else(|| ApiError::NotFound(format!("no person {person:?}")))?;
    let sessions: Vec<Value> = sessions
        .into_iter()
        .map(|s| {
            json!({"id": s.id, "first_at": s.first_at, "last_at": s.last_at,
                   "events": s.events, "actions": s.actions})
        })
        .collect();
    Ok(Json(json!({"person": person, "sessions": sessions})))
}

async fn session_log(
    State(app): State<Shared>,
    Path((person, session)): Path<(String, String)>,
    headers: HeaderMap,
) -> Result<Json<Value>, ApiError> {
    manager_of(&app, &headers, &person).await?;
    let (name, sid) = (person.clone(), session.clone());
    let lines = app
        .with_store(move |store| match known(store, &name)? {
            Ok(id) => store.session_log(id, &sid),
            Err(_) => Ok(Vec::new()),
        })
        .await?;
    if lines.is_empty() {
        return Err(ApiError::NotFound(format!(
            "{person:?} has no session {session:?}"
        )));
    }
    let lines: Vec<Value> = lines
        .into_iter()
        .map(|(kind, body)| {
            let body: Value = serde_json::from_str(&body).unwrap_or(Value::String(body));
            json!({"kind": kind, "body": body})
        })
        .collect();
    Ok(Json(
        json!({"person": person, "session": session, "log": lines}),
    ))
}

async fn cases(State(app): State<Shared>, headers: HeaderMap) -> Result<Json<Value>, ApiError> {
    app.caller(bearer(&headers)).await?;
    Ok(Json(json!({"cases": app.cases.names()})))
}

#[derive(Deserialize)]
struct NewCase {
    name: String,
    krf: String,
}

async fn upload_case(
    State(app): State<Shared>,
    headers: HeaderMap,
    body: Result<Json<NewCase>, axum::extract::rejection::JsonRejection>,
) -> Result<impl IntoResponse, ApiError> {
    let caller = app.caller(bearer(&headers)).await?;
    if caller.role == Role::Robot {
        return Err(ApiError::Forbidden(
            "upload cases (caregivers and admins only)".into(),
        ));
    }
    let Json(body) = body.map_err(|e| {
        ApiError::BadRequest(format!(
            "the body must be {{\"name\": NAME, \"krf\": TEXT}}: {e}"
        ))
    })?;
    let app2 = Arc::clone(&app);
    let name = body.name.clone();
    tokio::task::spawn_blocking(move || app2.cases.upload(&body.name, &body.krf))
        .await
        .map_err(|e| ApiError::Internal(e.to_string()))??;
    Ok((StatusCode::CREATED, Json(json!({"name": name}))))
}
