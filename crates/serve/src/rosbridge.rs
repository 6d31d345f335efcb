//! The rosbridge v2.0 protocol on its own port, path `/`, so a robot's
//! roslibpy or roslibjs client connects as it would to `rosbridge_server`.
//!
//! Topics `/candor/<person>/events` (the robot publishes the protocol's
//! events) and `/candor/<person>/actions` (it subscribes to the agent's
//! actions), both `std_msgs/String` with the protocol's JSON in `data`;
//! services `/candor/<person>/open` (args `{"case": NAME}`, optionally
//! `"session"` to resume), `/candor/<person>/explain` (asks "Why?", answers
//! the explanation with its trace) and `/candor/<person>/preferences`. The
//! token comes in the handshake's `Authorization: Bearer` header or in the
//! `auth` op (`mac` or `token`). Anything refused or not understood gets a
//! `status` message of level `error`, with the request's `id`.

use std::collections::{HashMap, HashSet};

use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use axum::routing::get;
use axum::Router;
use candor_agent::Action;
use serde_json::{json, Value};

use crate::app::{bearer, Shared};
use crate::auth::Caller;
use crate::error::ApiError;
use crate::live;

/// The message type of both topics.
const STRING_TYPE: &str = "std_msgs/String";

/// The rosbridge endpoint's routes.
pub fn routes() -> Router<Shared> {
    Router::new().route("/", get(upgrade))
}

async fn upgrade(
    State(app): State<Shared>,
    headers: HeaderMap,
    upgrade: WebSocketUpgrade,
) -> Result<Response, ApiError> {
    let caller = match bearer(&headers) {
        Some(token) => Some(app.caller(Some(token)).await?),
        None => None,
    };
    Ok(upgrade.on_upgrade(move |socket| run(app, caller, socket)))
}

/// One rosbridge connection.
struct Connection {
    app: Shared,
    caller: Option<Caller>,
    /// Each person's session on this connection.
    sessions: HashMap<String, String>,
    /// Topics subscribed to.
    subscribed: HashSet<String>,
    /// Topics advertised.
    advertised: HashSet<String>,
    /// Messages to send, in order.
    out: Vec<Value>,
}

/// Splits `/candor/<person>/<leaf>`.
fn person_and_leaf(name: &str) -> Option<(&str, &str)> {
    let rest = name.strip_prefix("/candor/")?;
    let (person, leaf) = rest.rsplit_once('/')?;
    (!person.is_empty() && !person.contains('/')).then_some((person, leaf))
}

fn status(level: &str, msg: impl Into<String>, id: Option<&Value>) -> Value {
    let mut status = json!({"op": "status", "level": level, "msg": msg.into()});
    if let Some(id) = id {
        status["id"] = id.clone();
    }
    status
}

async fn run(app: Shared, caller: Option<Caller>, mut socket: WebSocket) {
    let mut connection = Connection {
        app: app.clone(),
        caller,
        sessions: HashMap::new(),
        subscribed: HashSet::new(),
        advertised: HashSet::new(),
        out: Vec::new(),
    };
    let mut stopping = app.stopping.clone();
    loop {
        let message = tokio::select! {
            message = socket.recv() => message,
            _ = stopping.wait_for(|s| *s) => break,
        };
        match message {
            Some(Ok(Message::Text(text))) => connection.handle(&text).await,
            Some(Ok(Message::Binary(_))) => connection.out.push(status(
                "error",
                "binary frames are not supported: send rosbridge JSON in text frames",
                None,
            )),
            Some(Ok(Message::Close(_))) | None | Some(Err(_)) => break,
            Some(Ok(_)) => continue,
        }
        let mut failed = false;
        for message in connection.out.drain(..) {
            if socket
                .send(Message::Text(message.to_string().into()))
                .await
                .is_err()
            {
                failed = true;
                break;
            }
        }
        if failed {
            break;
        }
    }
    let _ = socket.send(Message::Close(None)).await;
    for session in connection.sessions.values() {
        live::detach(&app, session);
    }
}

impl Connection {
    async fn handle(&mut self, text: &str) {
        let message: Value = match serde_json::from_str(text) {
            Ok(Value::Object(m)) => Value::Object(m),
            Ok(_) => {
                self.out.push(status(
                    "error",
                    "a rosbridge message is a JSON object",
                    None,
                ));
                return;
            }
            Err(e) => {
                self.out
                    .push(status("error", format!("malformed JSON: {e}"), None));
                return;
            }
        };
        let id = message.get("id").cloned();
        let op = message
            .get("op")
            .and_then(Value::as_str)
            .unwrap_or_default();
        tracing::debug!(op, "rosbridge message");
        if let Err(why) = self.dispatch(op, &message).await {
            self.out.push(status("error", why, id.as_ref()));
        }
    }

    async fn dispatch(&mut self, op: &str, message: &Value) -> Result<(), String> {
        match op {
            "auth" => self.auth(message).await,
            "set_level" | "status" => Ok(()),
            "advertise" | "unadvertise" | "publish" | "subscribe" | "unsubscribe"
            | "call_service" | "service_response" => {
                let caller = self
                    .caller
                    .clone()
                    .ok_or("not authenticated: send an 'auth' op or an Authorization header")?;
                self.authorized(op, message, &caller).await
            }
            "" => Err("the message has no 'op'".into()),
            other => Err(format!("unknown op {other:?}")),
        }
    }

    async fn auth(&mut self, message: &Value) -> Result<(), String> {
        let token = message
            .get("token")
            .or_else(|| message.get("mac"))
            .and_then(Value::as_str)
            .ok_or("auth needs the token in 'mac' (or 'token')")?;
        match self.app.caller(Some(token.to_owned())).await {
            Ok(caller) => {
                self.caller = Some(caller);
                Ok(())
            }
            Err(e) => Err(e.to_string()),
        }
    }

    fn field<'m>(message: &'m Value, name: &str) -> Result<&'m str, String> {
        message
            .get(name)
            .and_then(Value::as_str)
            .ok_or_else(|| format!("the message needs a string '{name}'"))
    }

    /// The person a topic or service names, if the caller may work for them
    /// and the leaf is one of `leaves`.
    fn person_of<'m>(
        name: &'m str,
        leaves: &[&str],
        caller: &Caller,
    ) -> Result<(&'m str, &'m str), String> {
        let (person, leaf) = person_and_leaf(name)
            .filter(|(_, leaf)| leaves.contains(leaf))
            .ok_or_else(|| format!("no such topic or service {name:?} (see /candor/<person>/events, actions, open, explain, preferences)"))?;
        if caller.may_run(person) {
            Ok((person, leaf))
        } else {
            Err(format!("this token may not work for {person:?}"))
        }
    }

    fn check_type(message: &Value) -> Result<(), String> {
        match message.get("type").and_then(Value::as_str) {
            None | Some(STRING_TYPE) | Some("std_msgs/msg/String") => Ok(()),
            Some(other) => Err(format!("the topic's type is {STRING_TYPE}, not {other}")),
        }
    }

    async fn authorized(
        &mut self,
        op: &str,
        message: &Value,
        caller: &Caller,
    ) -> Result<(), String> {
        match op {
            "advertise" => {
                let topic = Self::field(message, "topic")?;
                Self::person_of(topic, &["events"], caller)?;
                Self::check_type(message)?;
                self.advertised.insert(topic.to_owned());
                Ok(())
            }
            "unadvertise" => {
                let topic = Self::field(message, "topic")?;
                self.advertised.remove(topic);
                Ok(())
            }
            "subscribe" => {
                let topic = Self::field(message, "topic")?;
                Self::person_of(topic, &["actions"], caller)?;
                Self::check_type(message)?;
                self.subscribed.insert(topic.to_owned());
                Ok(())
            }
            "unsubscribe" => {
                let topic = Self::field(message, "topic")?;
                self.subscribed.remove(topic);
                Ok(())
            }
            "publish" => {
                let topic = Self::field(message, "topic")?;
                let (person, _) = Self::person_of(topic, &["events"], caller)?;
                let data = message
                    .pointer("/msg/data")
                    .and_then(Value::as_str)
                    .ok_or("a publish on an events topic needs msg.data, the event's JSON")?;
                let session = self.session_of(person)?;
                let actions = live::event(&self.app, &session, data.to_owned())
                    .await
                    .map_err(|e| e.to_string())?;
                self.publish_actions(person, &actions);
                Ok(())
            }
            "call_service" => self.call_service(message, caller).await,
            "service_response" => Err(
                "this server calls no client services; nothing awaits a service_response".into(),
            ),
            _ => Err(format!("unknown op {op:?}")),
        }
    }

    fn session_of(&self, person: &str) -> Result<String, String> {
        self.sessions.get(person).cloned().ok_or_else(|| {
            format!(
                "no session for {person:?} on this connection: call /candor/{person}/open first"
            )
        })
    }

    fn publish_actions(&mut self, person: &str, actions: &[Action]) {
        let topic = format!("/candor/{person}/actions");
        if !self.subscribed.contains(&topic) {
            return;
        }
        for action in actions {
            self.out.push(json!({
                "op": "publish",
                "topic": topic,
                "msg": {"data": action.to_json_line()},
            }));
        }
    }

    async fn call_service(&mut self, message: &Value, caller: &Caller) -> Result<(), String> {
        let service = Self::field(message, "service")?.to_owned();
        let (person, leaf) =
            Self::person_of(&service, &["open", "explain", "preferences"], caller)?;
        let person = person.to_owned();
        let args = message.get("args").cloned().unwrap_or(Value::Null);
        let values = match leaf {
            "open" => {
                let case = args
                    .get("case")
                    .and_then(Value::as_str)
                    .ok_or("open needs args {\"case\": NAME}")?;
                let resume = args.get("session").and_then(Value::as_str);
                let id = live::open_or_resume(&self.app, caller, &person, case, resume)
                    .await
                    .map_err(|e| e.to_string())?;
                self.sessions.insert(person.clone(), id.clone());
                json!({"session": id})
            }
            "explain" => self.explain(&person, &args).await?,
            _ => self.preferences(&person).await?,
        };
        let mut response = json!({
            "op": "service_response",
            "service": service,
            "values": values,
            "result": true,
        });
        if let Some(id) = message.get("id") {
            response["id"] = id.clone();
        }
        self.out.push(response);
        Ok(())
    }

    async fn explain(&mut self, person: &str, args: &Value) -> Result<Value, String> {
        let session = self.session_of(person)?;
        let question = args
            .get("question")
            .and_then(Value::as_str)
            .unwrap_or("Why?");
        let mut event = json!({"event": "said", "text": question});
        if let Some(t) = args.get("t").and_then(Value::as_f64) {
            event["t"] = json!(t);
        }
        let actions = live::event(&self.app, &session, event.to_string())
            .await
            .map_err(|e| e.to_string())?;
        self.publish_actions(person, &actions);
        actions
            .iter()
            .find_map(|a| match a {
                Action::Explain {
                    text,
                    triples,
                    trace,
                    ..
                } => Some(json!({"text": text, "triples": triples, "trace": trace})),
                _ => None,
            })
            .ok_or_else(|| {
                let said: Vec<String> = actions.iter().map(Action::to_json_line).collect();
                format!(
                    "the robot gave no explanation; it answered {}",
                    said.join(" ")
                )
            })
    }

    async fn preferences(&mut self, person: &str) -> Result<Value, String> {
        let name = person.to_owned();
        let rows = self
            .app
            .with_store(move |store| match store.find_person(&name)? {
                Some(id) => store.preferences(id),
                None => Ok(Vec::new()),
            })
            .await
            .map_err(|e| e.to_string())?;
        let rows: Vec<Value> = rows
            .iter()
            .map(|p| json!({"term": p.term.to_string(), "provenance": p.provenance.name(), "confirmed_at": p.confirmed_at}))
            .collect();
        Ok(json!({"preferences": rows}))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn topics_name_one_person_and_a_leaf() {
        assert_eq!(
            person_and_leaf("/candor/ann/events"),
            Some(("ann", "events"))
        );
        assert_eq!(person_and_leaf("/candor//events"), None);
        assert_eq!(person_and_leaf("/candor/a/b/events"), None);
        assert_eq!(person_and_leaf("/other/ann/events"), None);
    }
}
