//! Opening, resuming, feeding and leaving live sessions: what the WebSocket
//! endpoint and the rosbridge endpoint share.

use std::sync::Arc;
use std::time::{Duration, Instant};

use candor_agent::Action;

use crate::app::{lock, new_session_id, LiveSession, Shared};
use crate::auth::Caller;
use crate::error::ApiError;

/// How long a session left without a connection waits for a reconnect.
pub const RESUME_WINDOW: Duration = Duration::from_secs(600);

/// Opens a session for `person` on `case`, or resumes session `resume` if
/// it is the same person's; returns its id. Only a robot assigned to the
/// person may.
pub async fn open_or_resume(
    app: &Shared,
    caller: &Caller,
    person: &str,
    case: &str,
    resume: Option<&str>,
) -> Result<String, ApiError> {
    if !caller.may_run(person) {
        return Err(ApiError::Forbidden(format!("run a session for {person:?}")));
    }
    if *app.stopping.borrow() {
        return Err(ApiError::Stopping);
    }
    if let Some(id) = resume {
        let mut sessions = lock(&app.sessions);
        if let Some(live) = sessions.get_mut(id) {
            if live.person != person {
                return Err(ApiError::Forbidden(format!(
                    "resume session {id} for {person:?}"
                )));
            }
            if live.attached {
                return Err(ApiError::BadRequest(format!(
                    "session {id} has a connection already"
                )));
            }
            live.attached = true;
            live.generation += 1;
            tracing::debug!(session = id, person, "session resumed");
            return Ok(id.to_owned());
        }
    }
    let file = app.cases.file(case)?;
    let id = match resume {
        Some(id) if valid_id(id) => id.to_owned(),
        Some(id) => return Err(ApiError::BadRequest(format!("{id:?} is not a session id"))),
        None => new_session_id(),
    };
    let opened = app
        .workers
        .open(&id, person, file)
        .await
        .map_err(|_| ApiError::Stopping)?;
    if let Err(error) = opened {
        tracing::error!(session = id, person, %error, "session could not open");
        if matches!(
            error,
            candor_agent::AgentError::Locked { .. }
                | candor_agent::AgentError::Database { .. }
                | candor_agent::AgentError::Corrupt { .. }
        ) {
            app.metrics.database_error();
        }
        return Err(ApiError::Store(error));
    }
    app.metrics.session_opened();
    lock(&app.sessions).insert(
        id.clone(),
        LiveSession {
            person: person.to_owned(),
            case: case.to_owned(),
            attached: true,
            generation: 0,
        },
    );
    lock(&app.latest).insert(person.to_owned(), id.clone());
    tracing::debug!(session = id, person, case, "session opened");
    Ok(id)
}

fn valid_id(id: &str) -> bool {
    !id.is_empty() && id.len() <= 64 && id.chars().all(|c| c.is_ascii_alphanumeric() || c == '-')
}

/// Hands session `id` one event line and returns its actions.
pub async fn event(app: &Shared, id: &str, text: String) -> Result<Vec<Action>, ApiError> {
    let start = Instant::now();
    let actions = app
        .workers
        .line(id, text)
        .await
        .map_err(|_| ApiError::Stopping)?
        .ok_or_else(|| ApiError::NotFound(format!("no session {id}")))?;
    app.metrics.event(start.elapsed(), actions.len());
    for action in &actions {
        if let Action::Error { message, .. } = action {
            if message.contains("user database") {
                app.metrics.database_error();
                tracing::error!(session = id, message, "database error in session");
            }
        }
    }
    tracing::debug!(session = id, actions = actions.len(), "event handled");
    Ok(actions)
}

/// The connection of session `id` went away: keep it for a reconnect for
/// [`RESUME_WINDOW`], then close it.
pub fn detach(app: &Shared, id: &str) {
    let generation = {
        let mut sessions = lock(&app.sessions);
        let Some(live) = sessions.get_mut(id) else {
            return;
        };
        live.attached = false;
        live.generation += 1;
        live.generation
    };
    let app = Arc::clone(app);
    let id = id.to_owned();
    tokio::spawn(async move {
        tokio::time::sleep(RESUME_WINDOW).await;
        let expired = {
            let mut sessions = lock(&app.sessions);
            let expired = sessions
                .get(&id)
                .is_some_and(|s| !s.attached && s.generation == generation);
            if expired {
                sessions.remove(&id);
            }
            expired
        };
        if expired {
            app.workers.close(&id);
            app.metrics.session_closed();
            tracing::debug!(session = id, "session closed after its resume window");
        }
    });
}
