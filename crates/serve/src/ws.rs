//! `WebSocket /v1/sessions?person=ID&case=NAME[&session=SID]`: one event of
//! the protocol per text frame in, the agent's actions back one per text
//! frame, in order. The session's id comes back in the handshake's
//! `x-candor-session` header; connecting again with `session=SID` resumes it.

use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{Query, State};
use axum::http::{HeaderMap, HeaderValue};
use axum::response::Response;
use serde::Deserialize;

use crate::app::{bearer, Shared};
use crate::error::ApiError;
use crate::live;

/// The query of a session's URL.
#[derive(Debug, Deserialize)]
pub struct SessionQuery {
    person: Option<String>,
    case: Option<String>,
    session: Option<String>,
}

/// Opens (or resumes) a session and upgrades to its WebSocket.
pub async fn sessions(
    State(app): State<Shared>,
    Query(query): Query<SessionQuery>,
    headers: HeaderMap,
    upgrade: WebSocketUpgrade,
) -> Result<Response, ApiError> {
    let token = bearer(&headers).or_else(|| crate::page::protocol_token(&headers));
    let caller = app.caller(token).await?;
    let person = query
        .person
        .ok_or_else(|| ApiError::BadRequest("the query needs person=ID".into()))?;
    let case = query.case.unwrap_or_default();
    if case.is_empty() && query.session.is_none() {
        return Err(ApiError::BadRequest("the query needs case=NAME".into()));
    }
    let id = live::open_or_resume(&app, &caller, &person, &case, query.session.as_deref()).await?;
    let header = HeaderValue::from_str(&id).map_err(|e| ApiError::Internal(e.to_string()))?;
    let session = id.clone();
    let mut response = upgrade
        .protocols([crate::page::PAGE_PROTOCOL])
        .on_failed_upgrade({
            let app = app.clone();
            let id = id.clone();
            move |_| live::detach(&app, &id)
        })
        .on_upgrade(move |socket| run(app, session, socket));
    response.headers_mut().insert("x-candor-session", header);
    Ok(response)
}

async fn run(app: Shared, id: String, mut socket: WebSocket) {
    let mut stopping = app.stopping.clone();
    loop {
        let message = tokio::select! {
            message = socket.recv() => message,
            _ = stopping.wait_for(|s| *s) => break,
        };
        let text = match message {
            Some(Ok(Message::Text(text))) => text.to_string(),
            Some(Ok(Message::Binary(_))) => {
                let error = candor_agent::Action::Error {
                    line: None,
                    message: "a binary frame is not an event: send one JSON event per text frame"
                        .into(),
                };
                if socket
                    .send(Message::Text(error.to_json_line().into()))
                    .await
                    .is_err()
                {
                    break;
                }
                continue;
            }
            Some(Ok(Message::Close(_))) | None | Some(Err(_)) => break,
            Some(Ok(_)) => continue,
        };
        let actions = match live::event(&app, &id, text).await {
            Ok(actions) => actions,
            Err(error) => {
                tracing::error!(session = id, %error, "event not handled");
                break;
            }
        };
        let mut sent = true;
        for action in actions {
            if socket
                .send(Message::Text(action.to_json_line().into()))
                .await
                .is_err()
            {
                sent = false;
                break;
            }
        }
        if !sent {
            break;
        }
    }
    let _ = socket.send(Message::Close(None)).await;
    live::detach(&app, &id);
}
