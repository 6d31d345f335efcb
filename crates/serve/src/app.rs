//! What every handler shares: the configuration, the user database, the
//! tokens, the worker pool, the live sessions, the cases and the counters.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, PoisonError};

use axum::http::HeaderMap;
use candor_agent::store::UserStore;
use rand::RngCore;
use tokio::sync::watch;

use crate::auth::{AuthError, Caller, Tokens};
use crate::cases::Cases;
use crate::error::ApiError;
use crate::metrics::Metrics;
use crate::mind::MindConfig;
use crate::workers::Workers;

/// A live session as the service knows it.
#[derive(Clone, Debug)]
pub struct LiveSession {
    /// The person.
    pub person: String,
    /// The case it was opened on.
    pub case: String,
    /// Whether a connection is attached now (a second one is refused).
    pub attached: bool,
    /// Bumped at each attach and detach, so a stale close timer does nothing.
    pub generation: u64,
}

/// The shared state.
pub struct App {
    /// The user database, for tokens and the REST API (sessions open their own).
    pub store: Mutex<UserStore>,
    /// Token checking.
    pub tokens: Tokens,
    /// The agent's workers.
    pub workers: Workers,
    /// The live sessions by id.
    pub sessions: Mutex<HashMap<String, LiveSession>>,
    /// Each person's latest session id, for their organizer's state.
    pub latest: Mutex<HashMap<String, String>>,
    /// The named cases.
    pub cases: Cases,
    /// The counters.
    pub metrics: Metrics,
    /// What sessions are opened with.
    pub mind: MindConfig,
    /// Becomes true when the service is shutting down.
    pub stopping: watch::Receiver<bool>,
}

/// The shared state as handlers hold it.
pub type Shared = Arc<App>;

/// Locks `m`, taking over a lock a panicked thread left.
pub fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

/// A new session id: 128 random bits in hex.
pub fn new_session_id() -> String {
    let mut bytes = [0u8; 16];
    rand::rngs::OsRng.fill_bytes(&mut bytes);
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The bearer token of a request's headers, if any.
pub fn bearer(headers: &HeaderMap) -> Option<String> {
    let value = headers
        .get(axum::http::header::AUTHORIZATION)?
        .to_str()
        .ok()?;
    let (scheme, token) = value.split_once(' ')?;
    scheme
        .eq_ignore_ascii_case("bearer")
        .then(|| token.trim().to_owned())
}

impl App {
    /// The caller holding `token`, checked off the async threads.
    pub async fn caller(self: &Arc<Self>, token: Option<String>) -> Result<Caller, ApiError> {
        let token = token.ok_or(ApiError::Auth(AuthError::Missing))?;
        let app = self.clone();
        let checked = tokio::task::spawn_blocking(move || app.tokens.check(&app.store, &token))
            .await
            .map_err(|e| ApiError::Internal(e.to_string()))?;
        checked.map_err(|e| {
            if matches!(e, AuthError::Store(_)) {
                self.metrics.database_error();
            }
            ApiError::Auth(e)
        })
    }

    /// Runs `f` on the user database off the async threads.
    pub async fn with_store<T: Send + 'static>(
        self: &Arc<Self>,
        f: impl FnOnce(&mut UserStore) -> Result<T, candor_agent::AgentError> + Send + 'static,
    ) -> Result<T, ApiError> {
        let app = self.clone();
        let done = tokio::task::spawn_blocking(move || f(&mut lock(&app.store)))
            .await
            .map_err(|e| ApiError::Internal(e.to_string()))?;
        done.map_err(|e| {
            self.metrics.database_error();
            ApiError::Store(e)
        })
    }
}
