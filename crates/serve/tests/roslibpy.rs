//! The real ROS client: roslibpy 2.x (in the virtual environment `.ci/run`
//! makes) drives the paper's state8 week over the rosbridge endpoint and
//! must get the paper's hint and an explanation with its trace. Ignored
//! unless `CANDOR_ROSLIBPY` names that environment's python, so it shows as
//! ignored, never as a silent pass.

mod common;

use common::Service;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs CANDOR_ROSLIBPY=/path/to/venv/bin/python with roslibpy 2.x (.ci/run makes one)"]
async fn roslibpy_gets_the_paper_s_hint_and_explanation() {
    let python = std::env::var("CANDOR_ROSLIBPY")
        .expect("CANDOR_ROSLIBPY is not set: give it a python with roslibpy 2.x installed");
    let service = Service::start().await;
    let ros = service.rosbridge();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/roslibpy_state8.py");
    let events = common::scenario("paper/state8.events.jsonl");
    let token = service.tokens.robot_ann.clone();
    let out = tokio::process::Command::new(python)
        .arg(script)
        .arg(ros.ip().to_string())
        .arg(ros.port().to_string())
        .arg(token)
        .arg(events)
        .output()
        .await
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "roslibpy failed:\n{stdout}\n{stderr}");
    assert!(
        stdout.contains("Try removing a Levodopa from Wednesday."),
        "{stdout}"
    );
    assert!(stdout.lines().any(|l| l == "ok"), "{stdout}");
    service.stop().await;
}
