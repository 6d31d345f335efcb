//! What the organizer page asks of the service: who a token is, and a
//! person's organizer as the page draws it, only for the robots and
//! caregivers assigned to that person.

mod common;

use common::{http, Service};

const PAGE: &str = "/v1/people/ann/page?case=state8";

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_token_learns_its_role_and_people() {
    let service = Service::start().await;
    let addr = service.bound.listen;
    let me = http(
        addr,
        "GET",
        "/v1/whoami",
        Some(&service.tokens.robot_ann),
        None,
    )
    .await;
    assert_eq!(me.status, 200, "{}", me.body);
    assert_eq!(me.json()["role"], "robot");
    assert_eq!(me.json()["people"], serde_json::json!(["ann"]));
    assert_eq!(
        http(addr, "GET", "/v1/whoami", None, None).await.status,
        401
    );
    assert_eq!(
        http(addr, "GET", "/v1/whoami", Some("candor_1_forged"), None)
            .await
            .status,
        401
    );
    service.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_page_view_of_state8_has_the_week_the_plan_and_its_alternative() {
    let service = Service::start().await;
    let addr = service.bound.listen;
    let reply = http(addr, "GET", PAGE, Some(&service.tokens.caregiver_ann), None).await;
    assert_eq!(reply.status, 200, "{}", reply.body);
    let view = reply.json();
    assert_eq!(view["days"].as_array().map(Vec::len), Some(7), "{view}");
    assert_eq!(view["slots"][1], "noon");
    assert_eq!(view["live"], false, "no robot is at ann's organizer");
    assert_eq!(view["spoken"]["VitaminD"], "Vitamin D");
    let compartments = view["compartments"].as_array().expect("compartments");
    assert!(compartments.iter().any(|c| c["med"] == "Levodopa"
        && c["day"] == "Wednesday"
        && c["slot"] == "noon"
        && c["count"] == 1));
    assert_eq!(
        view["plan"]["plan"],
        "(planFor state8 ((preference beforeActivity 1)) ((removePill Levodopa 3 1) (addPill Levodopa 3 0) (addPill Levodopa 5 2)))"
    );
    assert_eq!(
        view["plan"]["alternatives"][0],
        "(alternativePlanFor state8 ((preference beforeActivity 0)) ((addPill Levodopa 5 3)))"
    );
    assert!(view["plan"]["tree"]["roots"]
        .as_array()
        .is_some_and(|r| !r.is_empty()));
    // The robot assigned to ann sees it too.
    let robot = http(addr, "GET", PAGE, Some(&service.tokens.robot_ann), None).await;
    assert_eq!(robot.status, 200, "{}", robot.body);
    service.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn no_one_else_sees_the_page_view_and_a_request_names_its_case() {
    let service = Service::start().await;
    let addr = service.bound.listen;
    let t = &service.tokens;
    for (who, token) in [
        ("bob's robot", &t.robot_bob),
        ("bob's caregiver", &t.caregiver_bob),
    ] {
        let reply = http(addr, "GET", PAGE, Some(token), None).await;
        assert_eq!(reply.status, 403, "{who}: {}", reply.body);
        assert!(
            !reply.body.contains("Levodopa"),
            "{who} sees ann's week: {}",
            reply.body
        );
    }
    assert_eq!(http(addr, "GET", PAGE, None, None).await.status, 401);
    let no_case = http(
        addr,
        "GET",
        "/v1/people/ann/page",
        Some(&t.caregiver_ann),
        None,
    )
    .await;
    assert_eq!(no_case.status, 400, "{}", no_case.body);
    let unknown = http(
        addr,
        "GET",
        "/v1/people/ann/page?case=nowhere",
        Some(&t.caregiver_ann),
        None,
    )
    .await;
    assert_eq!(unknown.status, 404, "{}", unknown.body);
    service.stop().await;
}
