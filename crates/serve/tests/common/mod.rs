//! What the service's tests share: a service started in this process on
//! free ports over a fresh database (SQLite, or PostgreSQL when asked), with
//! tokens of every role, and small HTTP and WebSocket clients.

#![allow(dead_code)]

use std::net::SocketAddr;
use std::path::PathBuf;

use candor_agent::store::UserStore;
use candor_serve::{create_token, Bound, Role, ServeConfig};
use futures_util::{SinkExt, StreamExt};
use serde_json::Value;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;
use tokio::sync::oneshot;
use tokio_tungstenite::tungstenite::client::IntoClientRequest;
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::{MaybeTlsStream, WebSocketStream};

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

/// The events of a scenario's `.events.jsonl`, one line each.
pub fn events(path: &str) -> Vec<String> {
    std::fs::read_to_string(scenario(path))
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(str::to_owned)
        .collect()
}

/// The tokens the tests use: a robot and a caregiver for ann, the same for
/// bob, and an admin.
pub struct Tokens {
    pub robot_ann: String,
    pub robot_bob: String,
    pub caregiver_ann: String,
    pub caregiver_bob: String,
    pub admin: String,
}

/// A running service.
pub struct Service {
    pub bound: Bound,
    pub tokens: Tokens,
    pub db: String,
    stop: Option<oneshot::Sender<()>>,
    done: Option<tokio::task::JoinHandle<Result<(), candor_serve::ServeError>>>,
    _dir: tempfile::TempDir,
}

/// A fresh PostgreSQL schema for one test, from `CANDOR_TEST_POSTGRES`.
pub fn postgres_db() -> String {
    let url = std::env::var("CANDOR_TEST_POSTGRES").unwrap_or_else(|_| {
        panic!(
            "CANDOR_TEST_POSTGRES is not set: give it a postgres:// URL (the CI starts a server)"
        )
    });
    let schema = format!(
        "serve{}_{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos()
    );
    candor_agent::store::schema_url(&url, &schema).unwrap()
}

/// Makes the test tokens in the database at `db`.
pub fn make_tokens(db: &str) -> Tokens {
    let mut store = UserStore::open(db).unwrap();
    for person in ["ann", "bob"] {
        store.person(person).unwrap();
    }
    let mut token = |role, people: &[&str]| {
        let people: Vec<String> = people.iter().map(|p| p.to_string()).collect();
        create_token(&mut store, role, &people).unwrap()
    };
    Tokens {
        robot_ann: token(Role::Robot, &["ann"]),
        robot_bob: token(Role::Robot, &["bob"]),
        caregiver_ann: token(Role::Caregiver, &["ann"]),
        caregiver_bob: token(Role::Caregiver, &["bob"]),
        admin: token(Role::Admin, &[]),
    }
}

impl Service {
    /// Starts a service over a new SQLite database, with the paper's cases.
    pub async fn start() -> Service {
        let dir = tempfile::tempdir().unwrap();
        let db = dir.path().join("users.db").display().to_string();
        Service::start_on(db, dir).await
    }

    /// Starts a service over a new PostgreSQL schema.
    pub async fn start_postgres() -> Service {
        Service::start_on(postgres_db(), tempfile::tempdir().unwrap()).await
    }

    async fn start_on(db: String, dir: tempfile::TempDir) -> Service {
        let tokens = {
            let db = db.clone();
            tokio::task::spawn_blocking(move || make_tokens(&db))
                .await
                .unwrap()
        };
        let config = ServeConfig {
            listen: "127.0.0.1:0".parse().unwrap(),
            rosbridge: Some("127.0.0.1:0".parse().unwrap()),
            cases: vec![
                ("state8".into(), scenario("paper/state8.krf")),
                ("intro-before1".into(), scenario("paper/intro-before1.krf")),
            ],
            upload_dir: dir.path().join("uploads"),
            db: PathBuf::from(&db),
            knowledge_dir: knowledge(),
            workers: 2,
        };
        let (bound_tx, bound_rx) = oneshot::channel();
        let (stop, stopped) = oneshot::channel::<()>();
        let done = tokio::spawn(candor_serve::serve(
            config,
            move |bound| {
                let _ = bound_tx.send(bound);
            },
            async move {
                let _ = stopped.await;
            },
        ));
        let bound = bound_rx.await.expect("the service did not start");
        Service {
            bound,
            tokens,
            db,
            stop: Some(stop),
            done: Some(done),
            _dir: dir,
        }
    }

    /// The rosbridge address.
    pub fn rosbridge(&self) -> SocketAddr {
        self.bound.rosbridge.unwrap()
    }

    /// Stops the service as SIGTERM would and waits for it.
    pub async fn stop(mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(done) = self.done.take() {
            done.await.unwrap().unwrap();
        }
    }
}

/// An HTTP response: the status and the body (as JSON when it is).
#[derive(Debug)]
pub struct Reply {
    pub status: u16,
    pub body: String,
}

impl Reply {
    /// The body as JSON.
    pub fn json(&self) -> Value {
        serde_json::from_str(&self.body).unwrap_or_else(|e| panic!("{e}: {}", self.body))
    }
}

/// One HTTP/1.1 request.
pub async fn http(
    addr: SocketAddr,
    method: &str,
    path: &str,
    token: Option<&str>,
    body: Option<&str>,
) -> Reply {
    let mut stream = TcpStream::connect(addr).await.unwrap();
    let mut request = format!("{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n");
    if let Some(token) = token {
        request.push_str(&format!("Authorization: Bearer {token}\r\n"));
    }
    let body = body.unwrap_or("");
    if !body.is_empty() {
        request.push_str("Content-Type: application/json\r\n");
    }
    request.push_str(&format!("Content-Length: {}\r\n\r\n{body}", body.len()));
    stream.write_all(request.as_bytes()).await.unwrap();
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).await.unwrap();
    let raw = String::from_utf8_lossy(&raw).into_owned();
    let status: u16 = raw.split_whitespace().nth(1).unwrap().parse().unwrap();
    let (head, body) = raw.split_once("\r\n\r\n").unwrap_or((&raw, ""));
    let body = if head
        .to_ascii_lowercase()
        .contains("transfer-encoding: chunked")
    {
        dechunk(body)
    } else {
        body.to_owned()
    };
    Reply { status, body }
}

fn dechunk(mut body: &str) -> String {
    let mut out = String::new();
    while let Some((size, rest)) = body.split_once("\r\n") {
        let size = usize::from_str_radix(size.trim(), 16).unwrap_or(0);
        if size == 0 {
            break;
        }
        out.push_str(&rest[..size]);
        body = rest[size..].trim_start_matches("\r\n");
    }
    out
}

/// A WebSocket client.
pub type Ws = WebSocketStream<MaybeTlsStream<TcpStream>>;

/// Opens a WebSocket to `url` with the bearer `token`; the handshake's
/// failure status when refused, else the socket and the session id header.
pub async fn websocket(url: &str, token: Option<&str>) -> Result<(Ws, Option<String>), u16> {
    let mut request = url.into_client_request().unwrap();
    if let Some(token) = token {
        request
            .headers_mut()
            .insert("Authorization", format!("Bearer {token}").parse().unwrap());
    }
    match tokio_tungstenite::connect_async(request).await {
        Ok((socket, response)) => {
            let session = response
                .headers()
                .get("x-candor-session")
                .and_then(|v| v.to_str().ok())
                .map(str::to_owned);
            Ok((socket, session))
        }
        Err(tokio_tungstenite::tungstenite::Error::Http(response)) => {
            Err(response.status().as_u16())
        }
        Err(e) => panic!("websocket {url}: {e}"),
    }
}

/// Sends a text frame.
pub async fn send(ws: &mut Ws, text: &str) {
    ws.send(Message::Text(text.into())).await.unwrap();
}

/// The next text frame as JSON, waiting at most `seconds`.
pub async fn next_json(ws: &mut Ws, seconds: u64) -> Option<Value> {
    loop {
        let next = tokio::time::timeout(std::time::Duration::from_secs(seconds), ws.next()).await;
        match next {
            Ok(Some(Ok(Message::Text(text)))) => return Some(serde_json::from_str(&text).unwrap()),
            Ok(Some(Ok(Message::Close(_)))) | Ok(None) | Ok(Some(Err(_))) | Err(_) => return None,
            Ok(Some(Ok(_))) => continue,
        }
    }
}

/// A frame that is not an event: the session answers it with exactly one
/// error action, after every action of the events before it.
pub const MARKER: &str = r#"{"event": "marker"}"#;

/// Sends one event and returns the actions it gets: everything before the
/// error action a following [`MARKER`] frame gets.
pub async fn exchange(ws: &mut Ws, event: &str) -> Vec<Value> {
    send(ws, event).await;
    send(ws, MARKER).await;
    let mut actions = Vec::new();
    while let Some(action) = next_json(ws, 120).await {
        let is_marker = action["action"] == "error"
            && action["message"]
                .as_str()
                .is_some_and(|m| m.contains("marker"));
        if is_marker {
            return actions;
        }
        actions.push(action);
    }
    panic!("the session closed before answering; got {actions:?}")
}
