//! Sessions over `WebSocket /v1/sessions`: the paper's state8 week played
//! frame by frame gets the paper's hint and explanation; a malformed frame
//! gets the protocol's error and the session goes on; a reconnect with the
//! session id resumes the same session; sessions are independent.

mod common;

use common::{exchange, next_json, send, websocket, Service};

fn url(service: &Service, query: &str) -> String {
    format!("ws://{}/v1/sessions?{query}", service.bound.listen)
}

/// A new session for `person` on state8 with `token`.
async fn open(service: &Service, person: &str, token: &str) -> (common::Ws, String) {
    let (ws, id) = websocket(
        &url(service, &format!("person={person}&case=state8")),
        Some(token),
    )
    .await
    .unwrap();
    (ws, id.unwrap())
}

const REMOVED: &str =
    r#"{"t": 60.0, "event": "removed", "med": "Levodopa", "day": "Wednesday", "slot": "noon"}"#;
const HESITATED: &str = r#"{"t": 45.0, "event": "hesitated", "seconds": 8}"#;
const HINT: &str = "Try removing a Levodopa from Wednesday.";

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_state8_week_gets_the_paper_s_hint_and_explanation() {
    let service = Service::start().await;
    let (mut ws, session) = open(&service, "ann", &service.tokens.robot_ann).await;
    assert_eq!(session.len(), 32);
    let events = common::events("paper/state8.events.jsonl");
    let hint = exchange(&mut ws, &events[0]).await;
    let say = hint.iter().find(|a| a["action"] == "say").expect("a hint");
    assert_eq!(say["text"], "Try removing a Levodopa from Wednesday.");
    assert_eq!(say["focus"], "(removePill Levodopa 3 1)");
    let why = exchange(&mut ws, &events[1]).await;
    let explain = why
        .iter()
        .find(|a| a["action"] == "explain")
        .expect("an explanation");
    let sources: Vec<&str> = explain["trace"]
        .as_array()
        .unwrap()
        .iter()
        .map(|fact| fact[1].as_str().unwrap())
        .collect();
    for source in [
        "Given",
        "ConceptNet",
        "Given preference",
        "calendar",
        "Rule fired",
    ] {
        assert!(sources.contains(&source), "no {source} fact in {sources:?}");
    }
    service.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_malformed_frame_gets_an_error_and_the_session_goes_on() {
    let service = Service::start().await;
    let (mut ws, _) = open(&service, "ann", &service.tokens.robot_ann).await;
    send(&mut ws, "{not json").await;
    let error = next_json(&mut ws, 120).await.unwrap();
    // The session's opening plan may speak first; the error is among the first answers.
    let error = if error["action"] == "error" {
        error
    } else {
        next_json(&mut ws, 120).await.unwrap()
    };
    assert_eq!(error["action"], "error");
    assert_eq!(error["line"], 1);
    let hint = exchange(&mut ws, HESITATED).await;
    assert!(hint.iter().any(|a| a["text"] == HINT), "{hint:?}");
    service.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_reconnect_with_the_session_id_resumes_the_same_organizer() {
    let service = Service::start().await;
    let (mut ws, session) = open(&service, "ann", &service.tokens.robot_ann).await;
    exchange(&mut ws, REMOVED).await;
    drop(ws);
    // A second connection for the same session is refused while the first is attached,
    // so wait for the server to see the first one go.
    let mut resumed = None;
    for _ in 0..100 {
        match websocket(
            &url(&service, &format!("person=ann&session={session}")),
            Some(&service.tokens.robot_ann),
        )
        .await
        {
            Ok((ws, id)) => {
                assert_eq!(id.as_deref(), Some(session.as_str()));
                resumed = Some(ws);
                break;
            }
            Err(400) => tokio::time::sleep(std::time::Duration::from_millis(50)).await,
            Err(status) => panic!("resume refused with {status}"),
        }
    }
    let _ws = resumed.expect("the session could be resumed");
    let organizer = common::http(
        service.bound.listen,
        "GET",
        "/v1/people/ann/organizer",
        Some(&service.tokens.caregiver_ann),
        None,
    )
    .await;
    assert_eq!(organizer.status, 200, "{}", organizer.body);
    let body = organizer.json();
    assert_eq!(body["session"], session.as_str());
    let on_wednesday_noon = body["compartments"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c["med"] == "Levodopa" && c["day"] == "Wednesday" && c["slot"] == "noon");
    assert!(!on_wednesday_noon, "the removal was lost on resume: {body}");
    // Another robot's person cannot take the session over.
    let stolen = websocket(
        &url(&service, &format!("person=bob&session={session}")),
        Some(&service.tokens.robot_bob),
    )
    .await;
    assert!(stolen.is_err());
    service.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn two_people_s_sessions_do_not_share_an_organizer() {
    let service = Service::start().await;
    let (mut ann, _) = open(&service, "ann", &service.tokens.robot_ann).await;
    let (mut bob, _) = open(&service, "bob", &service.tokens.robot_bob).await;
    exchange(&mut ann, REMOVED).await;
    let hint = exchange(&mut bob, HESITATED).await;
    assert!(
        hint.iter().any(|a| a["text"] == HINT),
        "bob's organizer changed with ann's: {hint:?}"
    );
    service.stop().await;
}
