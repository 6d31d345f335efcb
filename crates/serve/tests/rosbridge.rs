//! The rosbridge v2 endpoint driven by a plain WebSocket client, message by
//! message as roslibpy sends them: open a person's session, subscribe to
//! the actions, advertise and publish the events, call the explain service;
//! and every refusal or unknown op answered by a `status` of level `error`
//! with the request's `id`.

mod common;

use common::{next_json, send, websocket, Service, Ws};
use serde_json::{json, Value};

async fn ros(service: &Service, token: Option<&str>) -> Ws {
    websocket(&format!("ws://{}/", service.rosbridge()), token)
        .await
        .unwrap()
        .0
}

async fn call(ws: &mut Ws, message: Value) -> Value {
    send(ws, &message.to_string()).await;
    next_json(ws, 120).await.expect("an answer")
}

/// Publishes one event and reads the actions published back, up to the
/// error a following marker event gets.
async fn publish(ws: &mut Ws, person: &str, event: &str) -> Vec<Value> {
    let topic = format!("/candor/{person}/events");
    for data in [event, common::MARKER] {
        let message =
            json!({"op": "publish", "id": "publish:1", "topic": topic, "msg": {"data": data}});
        send(ws, &message.to_string()).await;
    }
    let mut actions = Vec::new();
    loop {
        let message = next_json(ws, 120).await.expect("actions");
        assert_eq!(message["op"], "publish", "{message}");
        assert_eq!(message["topic"], format!("/candor/{person}/actions"));
        let action: Value = serde_json::from_str(message["msg"]["data"].as_str().unwrap()).unwrap();
        if action["action"] == "error" && action["message"].as_str().unwrap().contains("marker") {
            return actions;
        }
        actions.push(action);
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_state8_week_over_rosbridge() {
    let service = Service::start().await;
    let mut ws = ros(&service, Some(&service.tokens.robot_ann)).await;
    let opened = call(
        &mut ws,
        json!({"op": "call_service", "id": "call_service:/candor/ann/open:1",
               "service": "/candor/ann/open", "args": {"case": "state8"}}),
    )
    .await;
    assert_eq!(opened["op"], "service_response", "{opened}");
    assert_eq!(opened["id"], "call_service:/candor/ann/open:1");
    assert_eq!(opened["result"], true);
    assert!(opened["values"]["session"].is_string());
    for message in [
        json!({"op": "subscribe", "id": "subscribe:/candor/ann/actions:1", "topic": "/candor/ann/actions", "type": "std_msgs/String"}),
        json!({"op": "advertise", "id": "advertise:/candor/ann/events:1", "topic": "/candor/ann/events", "type": "std_msgs/String"}),
    ] {
        send(&mut ws, &message.to_string()).await;
    }
    let actions = publish(
        &mut ws,
        "ann",
        r#"{"t": 45.0, "event": "hesitated", "seconds": 8}"#,
    )
    .await;
    assert!(
        actions
            .iter()
            .any(|a| a["text"] == "Try removing a Levodopa from Wednesday."),
        "{actions:?}"
    );
    let explained = call(
        &mut ws,
        json!({"op": "call_service", "id": "why-1", "service": "/candor/ann/explain", "args": {"t": 47.0}}),
    )
    .await;
    // The explanation's action is published to the subscriber first, then the service answers.
    let explained = if explained["op"] == "publish" {
        loop {
            let next = next_json(&mut ws, 120).await.unwrap();
            if next["op"] == "service_response" {
                break next;
            }
        }
    } else {
        explained
    };
    assert_eq!(explained["id"], "why-1");
    assert_eq!(explained["result"], true, "{explained}");
    let trace = explained["values"]["trace"].as_array().unwrap();
    assert!(trace.iter().any(|f| f[1] == "calendar"), "{trace:?}");
    assert!(explained["values"]["text"]
        .as_str()
        .unwrap()
        .contains("Levodopa"));
    let prefs = call(
        &mut ws,
        json!({"op": "call_service", "id": "p", "service": "/candor/ann/preferences"}),
    )
    .await;
    assert_eq!(prefs["result"], true, "{prefs}");
    assert!(prefs["values"]["preferences"].is_array());
    service.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn unknown_ops_and_malformed_messages_get_an_error_status_with_their_id() {
    let service = Service::start().await;
    let mut ws = ros(&service, None).await;
    let status = call(
        &mut ws,
        json!({"op": "subscribe", "id": "s1", "topic": "/candor/ann/actions"}),
    )
    .await;
    assert_eq!(
        (status["op"].as_str(), status["level"].as_str()),
        (Some("status"), Some("error"))
    );
    assert_eq!(status["id"], "s1");
    assert!(status["msg"]
        .as_str()
        .unwrap()
        .contains("not authenticated"));
    let status = call(&mut ws, json!({"op": "auth", "mac": "candor_1_wrong"})).await;
    assert_eq!(status["level"], "error");
    // A good auth is not answered (as rosbridge does); the next request is served.
    send(
        &mut ws,
        &json!({"op": "auth", "mac": service.tokens.robot_ann}).to_string(),
    )
    .await;
    let status = call(&mut ws, json!({"op": "fly", "id": 7})).await;
    assert_eq!(status["level"], "error");
    assert_eq!(status["id"], 7);
    assert!(status["msg"].as_str().unwrap().contains("fly"));
    send(&mut ws, "{not json").await;
    let status = next_json(&mut ws, 30).await.unwrap();
    assert_eq!(status["level"], "error");
    let status = call(
        &mut ws,
        json!({"op": "publish", "id": "p", "topic": "/candor/ann/events", "msg": {"data": "{}"}}),
    )
    .await;
    assert_eq!(status["level"], "error");
    assert!(status["msg"].as_str().unwrap().contains("open"), "{status}");
    let status = call(&mut ws, json!({"op": "advertise", "id": "a", "topic": "/candor/ann/events", "type": "geometry_msgs/Twist"})).await;
    assert_eq!(status["level"], "error");
    let status = call(
        &mut ws,
        json!({"op": "service_response", "id": "r", "service": "/x", "values": {}}),
    )
    .await;
    assert_eq!(status["level"], "error");
    service.stop().await;
}
