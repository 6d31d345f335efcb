//! The service's errors, and how the REST API shows them:
//! `{"error": {"code": ..., "message": ...}}` with the matching HTTP status.

use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use axum::Json;
use candor_agent::AgentError;

use crate::auth::AuthError;
use crate::cases::CaseError;

/// Why the service could not start or run.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// An address could not be listened on.
    #[error("cannot listen on {addr}: {source}")]
    Listen {
        /// The address.
        addr: String,
        /// Why.
        source: std::io::Error,
    },
    /// The user database could not be opened.
    #[error(transparent)]
    Store(#[from] AgentError),
    /// A case given at start is unusable.
    #[error(transparent)]
    Case(#[from] CaseError),
    /// Something else failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

/// Why a request failed.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    /// No token, or not a valid one.
    #[error(transparent)]
    Auth(#[from] AuthError),
    /// The token may not do this.
    #[error("this token may not {0}")]
    Forbidden(String),
    /// No such thing.
    #[error("{0}")]
    NotFound(String),
    /// The request is malformed.
    #[error("{0}")]
    BadRequest(String),
    /// A case was refused.
    #[error(transparent)]
    Case(#[from] CaseError),
    /// The user database failed.
    #[error(transparent)]
    Store(AgentError),
    /// The service is shutting down.
    #[error("the service is shutting down")]
    Stopping,
    /// Anything else.
    #[error("internal error: {0}")]
    Internal(String),
}

impl ApiError {
    /// The HTTP status and the short code of the error.
    pub fn status_and_code(&self) -> (StatusCode, &'static str) {
        match self {
            ApiError::Auth(AuthError::Store(_)) => (StatusCode::SERVICE_UNAVAILABLE, "database"),
            ApiError::Auth(_) => (StatusCode::UNAUTHORIZED, "unauthorized"),
            ApiError::Forbidden(_) => (StatusCode::FORBIDDEN, "forbidden"),
            ApiError::NotFound(_) => (StatusCode::NOT_FOUND, "not_found"),
            ApiError::BadRequest(_) => (StatusCode::BAD_REQUEST, "bad_request"),
            ApiError::Case(CaseError::Unknown(_)) => (StatusCode::NOT_FOUND, "unknown_case"),
            ApiError::Case(CaseError::BadName(_)) => (StatusCode::BAD_REQUEST, "bad_case_name"),
            ApiError::Case(CaseError::BadKnowledge(_)) => {
                (StatusCode::UNPROCESSABLE_ENTITY, "bad_knowledge")
            }
            ApiError::Case(CaseError::Exists(_)) => (StatusCode::CONFLICT, "case_exists"),
            ApiError::Case(CaseError::Io(_)) => (StatusCode::INTERNAL_SERVER_ERROR, "storage"),
            ApiError::Store(AgentError::Locked { .. }) => {
                (StatusCode::SERVICE_UNAVAILABLE, "database_locked")
            }
            ApiError::Store(_) => (StatusCode::INTERNAL_SERVER_ERROR, "database"),
            ApiError::Stopping => (StatusCode::SERVICE_UNAVAILABLE, "stopping"),
            ApiError::Internal(_) => (StatusCode::INTERNAL_SERVER_ERROR, "internal"),
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let (status, code) = self.status_and_code();
        let body = serde_json::json!({"error": {"code": code, "message": self.to_string()}});
        (status, Json(body)).into_response()
    }
}
