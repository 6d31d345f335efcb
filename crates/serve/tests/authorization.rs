//! The authorization matrix: every endpoint and every rosbridge topic and
//! service for ann, tried with a token of the wrong person and of the wrong
//! role (and with none, and a forged one), is refused (403, 401, or a
//! rosbridge error status) and the answer carries none of ann's data.

mod common;

use common::{exchange, next_json, send, websocket, Service};
use serde_json::json;

/// Words any of ann's data would contain.
const ANN_S_DATA: [&str; 4] = ["prefers", "Levodopa", "sortOrder", "hesitated"];

fn leaks(body: &str, session: &str) -> bool {
    ANN_S_DATA.iter().any(|w| body.contains(w)) || body.contains(session)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn no_wrong_token_reaches_another_person_s_data() {
    let service = Service::start().await;
    let t = &service.tokens;
    // Give ann data: a stored preference, a session with a logged event.
    {
        let db = service.db.clone();
        tokio::task::spawn_blocking(move || {
            let mut store = candor_agent::store::UserStore::open(&db).unwrap();
            let ann = store.person("ann").unwrap();
            let term = candor_kb::read_term("(prefers user (sortOrder byDay))", "<t>").unwrap();
            store
                .commit_preference(ann, &term, &candor_agent::store::Provenance::Stated, true)
                .unwrap();
        })
        .await
        .unwrap();
    }
    let listen = service.bound.listen;
    let (mut ws, session) = websocket(
        &format!("ws://{listen}/v1/sessions?person=ann&case=state8"),
        Some(&t.robot_ann),
    )
    .await
    .unwrap();
    let session = session.unwrap();
    exchange(
        &mut ws,
        r#"{"t": 45.0, "event": "hesitated", "seconds": 8}"#,
    )
    .await;
    // The agent's own session id as the log keeps it.
    let sessions = common::http(
        listen,
        "GET",
        "/v1/people/ann/sessions",
        Some(&t.caregiver_ann),
        None,
    )
    .await;
    assert_eq!(sessions.status, 200, "{}", sessions.body);
    let logged = sessions.json()["sessions"][0]["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let log_path = format!("/v1/people/ann/sessions/{logged}/log");

    // Each of ann's endpoints, with who may use it.
    let forget = json!({"preference": "(prefers user (sortOrder byDay))"}).to_string();
    let endpoints: Vec<(&str, &str, Option<&str>)> = vec![
        ("GET", "/v1/people/ann/preferences", None),
        ("GET", "/v1/people/ann/preferences?history=true", None),
        (
            "POST",
            "/v1/people/ann/preferences/forget",
            Some(forget.as_str()),
        ),
        ("GET", "/v1/people/ann/organizer", None),
        ("GET", "/v1/people/ann/sessions", None),
        ("GET", &log_path, None),
    ];
    let forged = format!("{}x", t.caregiver_ann);
    for (method, path, body) in &endpoints {
        // The right caregiver and the admin may (checked first, so the refusals below mean something).
        if *method == "GET" {
            for token in [&t.caregiver_ann, &t.admin] {
                let reply = common::http(listen, method, path, Some(token), *body).await;
                assert_eq!(reply.status, 200, "{method} {path}: {}", reply.body);
            }
        }
        for (who, token, status) in [
            ("wrong person", Some(t.caregiver_bob.as_str()), 403),
            ("wrong role", Some(t.robot_ann.as_str()), 403),
            ("other robot", Some(t.robot_bob.as_str()), 403),
            ("no token", None, 401),
            ("forged token", Some(forged.as_str()), 401),
        ] {
            let reply = common::http(listen, method, path, token, *body).await;
            assert_eq!(
                reply.status, status,
                "{who}: {method} {path}: {}",
                reply.body
            );
            assert!(
                !leaks(&reply.body, &session),
                "{who}: {method} {path} leaked: {}",
                reply.body
            );
            assert!(reply.json()["error"]["code"].is_string(), "{}", reply.body);
        }
    }
    // The forget endpoint works for the right caregiver (it was refused to everyone else).
    let reply = common::http(
        listen,
        "POST",
        "/v1/people/ann/preferences/forget",
        Some(&t.caregiver_ann),
        Some(&forget),
    )
    .await;
    assert_eq!(reply.status, 200, "{}", reply.body);

    // Managing people and cases needs the role.
    let person = json!({"id": "carol"}).to_string();
    for token in [&t.caregiver_ann, &t.robot_ann] {
        let reply = common::http(listen, "POST", "/v1/people", Some(token), Some(&person)).await;
        assert_eq!(reply.status, 403, "{}", reply.body);
    }
    let case = json!({"name": "week9", "krf": "(isa user Patient)"}).to_string();
    let reply = common::http(listen, "POST", "/v1/cases", Some(&t.robot_ann), Some(&case)).await;
    assert_eq!(reply.status, 403, "{}", reply.body);
    // Listing people shows only one's own.
    let reply = common::http(listen, "GET", "/v1/people", Some(&t.caregiver_bob), None).await;
    assert_eq!(reply.status, 200);
    assert_eq!(reply.json()["people"], json!([{"id": "bob"}]));
    // Metrics need a token; health does not.
    assert_eq!(
        common::http(listen, "GET", "/metrics", None, None)
            .await
            .status,
        401
    );
    assert_eq!(
        common::http(listen, "GET", "/healthz", None, None)
            .await
            .status,
        200
    );

    // Sessions: only a robot assigned to ann.
    for (who, token, status) in [
        ("wrong person", Some(t.robot_bob.as_str()), 403),
        ("caregiver", Some(t.caregiver_ann.as_str()), 403),
        ("admin", Some(t.admin.as_str()), 403),
        ("no token", None, 401),
    ] {
        let url = format!("ws://{listen}/v1/sessions?person=ann&case=state8");
        assert_eq!(websocket(&url, token).await.err(), Some(status), "{who}");
        let url = format!("ws://{listen}/v1/sessions?person=ann&session={session}");
        assert_eq!(
            websocket(&url, token).await.err(),
            Some(status),
            "{who} resuming"
        );
    }

    // rosbridge: every topic and service of ann's, with the wrong tokens.
    let ros = format!("ws://{}/", service.rosbridge());
    let requests = [
        json!({"op": "subscribe", "id": 1, "topic": "/candor/ann/actions", "type": "std_msgs/String"}),
        json!({"op": "advertise", "id": 2, "topic": "/candor/ann/events", "type": "std_msgs/String"}),
        json!({"op": "publish", "id": 3, "topic": "/candor/ann/events", "msg": {"data": "{\"t\": 1, \"event\": \"tick\"}"}}),
        json!({"op": "call_service", "id": 4, "service": "/candor/ann/open", "args": {"case": "state8"}}),
        json!({"op": "call_service", "id": 5, "service": "/candor/ann/open", "args": {"case": "state8", "session": session}}),
        json!({"op": "call_service", "id": 6, "service": "/candor/ann/explain", "args": {}}),
        json!({"op": "call_service", "id": 7, "service": "/candor/ann/preferences", "args": {}}),
    ];
    for (who, token) in [
        ("wrong person", &t.robot_bob),
        ("wrong role", &t.caregiver_ann),
        ("admin", &t.admin),
    ] {
        for header in [true, false] {
            let (mut ws, _) = websocket(&ros, header.then_some(token.as_str()))
                .await
                .unwrap();
            if !header {
                send(&mut ws, &json!({"op": "auth", "mac": token}).to_string()).await;
            }
            for request in &requests {
                send(&mut ws, &request.to_string()).await;
                let answer = next_json(&mut ws, 60).await.expect("an answer");
                assert_eq!(answer["op"], "status", "{who}: {request} got {answer}");
                assert_eq!(answer["level"], "error", "{who}: {request}");
                assert_eq!(answer["id"], request["id"]);
                assert!(
                    !leaks(&answer.to_string(), &session),
                    "{who}: {request} leaked {answer}"
                );
            }
        }
    }
    service.stop().await;
}
