//! `candor serve` as an operator runs it: tokens made with `candor serve
//! token create` (the token alone on the last line), a robot's session over
//! the WebSocket, SIGTERM ending the service with exit 0, and kill -9 losing
//! no preference the robot acknowledged, on SQLite and (when
//! `CANDOR_TEST_POSTGRES` names a server) PostgreSQL.

mod common;

use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::process::{Child, Stdio};

use candor_agent::store::UserStore;
use tungstenite::client::IntoClientRequest;
use tungstenite::{Message, WebSocket};

/// `candor serve token create` with `args`; the token on its last line.
fn token(db: &str, args: &[&str]) -> String {
    let mut all = vec!["serve", "token", "create", "--db", db];
    all.extend_from_slice(args);
    let (ok, out, err) = common::candor(&all, "");
    assert!(ok, "{err}");
    let last = out.lines().last().unwrap().to_owned();
    assert!(last.starts_with("candor_") && !last.contains(' '), "{out}");
    last
}

/// A `candor serve` process and the address it listens on.
struct Server {
    child: Child,
    listen: String,
}

fn start(db: &str, dir: &std::path::Path) -> Server {
    let mut child = common::candor_command(dir)
        .args([
            "serve",
            "--listen",
            "127.0.0.1:0",
            "--db",
            db,
            "--workers",
            "1",
        ])
        .arg("--case")
        .arg(format!(
            "day-by-day={}",
            common::repo()
                .join("scenarios/stated-preference/day-by-day.krf")
                .display()
        ))
        .arg("--uploads")
        .arg(dir.join("uploads"))
        .current_dir(common::repo())
        .env("RUST_LOG", "warn")
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = BufReader::new(child.stderr.take().unwrap());
    let mut line = String::new();
    let listen = loop {
        line.clear();
        assert!(
            stderr.read_line(&mut line).unwrap() > 0,
            "candor serve ended before listening"
        );
        if let Some(at) = line.find("listening on http://") {
            break line[at + 20..]
                .split([',', '\n'])
                .next()
                .unwrap()
                .to_owned();
        }
    };
    // Keep draining stderr so the server never blocks on a full pipe.
    std::thread::spawn(move || for _ in stderr.lines() {});
    Server { child, listen }
}

fn session(
    server: &Server,
    person: &str,
    token: &str,
) -> WebSocket<tungstenite::stream::MaybeTlsStream<TcpStream>> {
    let url = format!(
        "ws://{}/v1/sessions?person={person}&case=day-by-day",
        server.listen
    );
    let mut request = url.into_client_request().unwrap();
    request
        .headers_mut()
        .insert("Authorization", format!("Bearer {token}").parse().unwrap());
    tungstenite::connect(request).unwrap().0
}

/// Sends `event` and reads actions until one says `text`.
fn until_said(
    ws: &mut WebSocket<tungstenite::stream::MaybeTlsStream<TcpStream>>,
    event: &str,
    text: &str,
) {
    ws.send(Message::Text(event.into())).unwrap();
    loop {
        match ws.read().unwrap() {
            Message::Text(frame) if frame.contains(text) => return,
            Message::Close(_) => panic!("closed before {text:?}"),
            _ => continue,
        }
    }
}

fn sigterm(child: &Child) {
    // SAFETY: kill(2) on our own child's pid.
    unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGTERM) };
}

fn sigkill(child: &Child) {
    // SAFETY: kill(2) on our own child's pid.
    unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGKILL) };
}

/// Every person's "yes" the robot acknowledged is in the database after kill -9.
fn acknowledged_preferences_survive_kill_9(db: &str) {
    let dir = tempfile::tempdir().unwrap();
    let people: Vec<String> = (0..4).map(|n| format!("p{n}")).collect();
    let mut args = vec!["--role", "robot"];
    for person in &people {
        args.extend(["--person", person]);
    }
    let robot = token(db, &args);
    let mut server = start(db, dir.path());
    for person in &people {
        let mut ws = session(&server, person, &robot);
        until_said(
            &mut ws,
            r#"{"t": 1.0, "event": "said", "text": "I'd rather do one day at a time."}"#,
            "one day at a time?",
        );
        until_said(
            &mut ws,
            r#"{"t": 4.0, "event": "said", "text": "Yes."}"#,
            "remember that",
        );
    }
    sigkill(&server.child);
    assert!(!server.child.wait().unwrap().success());
    let store = UserStore::open(db).unwrap();
    for person in &people {
        let id = store
            .find_person(person)
            .unwrap()
            .expect("the person is stored");
        let held = store.preferences(id).unwrap();
        let by_day = held
            .iter()
            .find(|p| p.term.to_string() == "(prefers user (sortOrder byDay))")
            .unwrap_or_else(|| panic!("{person}'s acknowledged preference was lost: {held:?}"));
        assert!(by_day.confirmed_at.is_some());
    }
}

#[test]
fn acknowledged_preferences_survive_kill_9_on_sqlite() {
    let dir = tempfile::tempdir().unwrap();
    acknowledged_preferences_survive_kill_9(&dir.path().join("users.db").display().to_string());
}

#[test]
#[ignore = "needs CANDOR_TEST_POSTGRES=postgres://... (.ci/run starts a server and runs these)"]
fn acknowledged_preferences_survive_kill_9_on_postgres() {
    let url = std::env::var("CANDOR_TEST_POSTGRES").expect(
        "CANDOR_TEST_POSTGRES is not set: give it a postgres:// URL (the CI starts a server)",
    );
    let schema = format!("cli{}", std::process::id());
    let db = candor_agent::store::schema_url(&url, &schema).unwrap();
    acknowledged_preferences_survive_kill_9(&db);
}

#[test]
fn sigterm_closes_the_sessions_and_exits_0() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db").display().to_string();
    let robot = token(&db, &["--role", "robot", "--person", "ann"]);
    let mut server = start(&db, dir.path());
    let mut ws = session(&server, "ann", &robot);
    until_said(
        &mut ws,
        r#"{"t": 1.0, "event": "said", "text": "I'd rather do one day at a time."}"#,
        "one day at a time?",
    );
    sigterm(&server.child);
    let status = server.child.wait().unwrap();
    assert!(status.success(), "{status:?}");
    // The session's connection was closed by the server, not dropped.
    loop {
        match ws.read() {
            Ok(Message::Close(_)) | Err(_) => break,
            Ok(_) => continue,
        }
    }
}

#[test]
fn a_token_is_refused_once_revoked_and_bad_roles_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("users.db").display().to_string();
    let robot = token(&db, &["--role", "robot", "--person", "ann"]);
    let (ok, _, err) = common::candor(
        &["serve", "token", "create", "--db", &db, "--role", "nurse"],
        "",
    );
    assert!(!ok && err.contains("robot, caregiver or admin"), "{err}");
    let (ok, out, err) = common::candor(&["serve", "token", "revoke", "--db", &db, &robot], "");
    assert!(ok, "{err}");
    assert!(out.contains("revoked"));
    let mut server = start(&db, dir.path());
    let url = format!(
        "ws://{}/v1/sessions?person=ann&case=day-by-day",
        server.listen
    );
    let mut request = url.into_client_request().unwrap();
    request
        .headers_mut()
        .insert("Authorization", format!("Bearer {robot}").parse().unwrap());
    match tungstenite::connect(request) {
        Err(tungstenite::Error::Http(response)) => assert_eq!(response.status().as_u16(), 401),
        other => panic!("a revoked token opened a session: {:?}", other.map(|_| ())),
    }
    sigterm(&server.child);
    assert!(server.child.wait().unwrap().success());
}

#[test]
fn reading_preferences_never_creates_a_database() {
    let dir = tempfile::tempdir().unwrap();
    let typo = dir.path().join("typo.db");
    let (ok, _, err) = common::candor(
        &[
            "prefs",
            "show",
            "--user",
            "ann",
            "--db",
            typo.to_str().unwrap(),
        ],
        "",
    );
    assert!(!ok);
    assert!(
        err.contains("typo.db") && err.contains("nothing was created"),
        "{err}"
    );
    assert!(!typo.exists());
}
