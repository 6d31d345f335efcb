//! The load generator of `bench/serve.sh`: N concurrent WebSocket sessions
//! on loopback, each playing the same recorded week, against a running
//! `candor serve`.
//!
//! Usage: load ADDR TOKEN EVENTS N [PACE_MS] [TIME_LIMIT_S]
//!
//! Sessions open first (people p0..pN-1 on case `week`), then all play,
//! each sending its next event `PACE_MS` after the last one's actions came
//! (0: at once); with a pace, session n starts n/N of a pace after the
//! first, as people who do not act in step. After each event a marker frame follows; the
//! session's error answer to it closes the event's actions, so the time to
//! it is the event→action latency and the actions between are the event's.
//! A solo session played first gives the expected actions: an event whose
//! actions differ in count is a loss, one whose actions carry another
//! event's time is a reordering. Prints one `key value` per line.

use std::sync::Arc;
use std::time::{Duration, Instant};

use futures_util::{SinkExt, StreamExt};
use tokio::net::TcpStream;
use tokio::sync::Barrier;
use tokio_tungstenite::tungstenite::client::IntoClientRequest;
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::{MaybeTlsStream, WebSocketStream};

const MARKER: &str = r#"{"event": "marker"}"#;

type Ws = WebSocketStream<MaybeTlsStream<TcpStream>>;

/// One session's week: per event, its actions' (kind, t) and its latency.
struct Played {
    actions: Vec<Vec<(String, Option<f64>)>>,
    latencies: Vec<Duration>,
}

async fn connect(addr: &str, token: &str, person: &str) -> Result<Ws, String> {
    let url = format!("ws://{addr}/v1/sessions?person={person}&case=week");
    let mut request = url.into_client_request().map_err(|e| e.to_string())?;
    let bearer = format!("Bearer {token}")
        .parse()
        .map_err(|e| format!("{e}"))?;
    request.headers_mut().insert("Authorization", bearer);
    let (ws, _) = tokio_tungstenite::connect_async(request)
        .await
        .map_err(|e| format!("{person}: {e}"))?;
    // A robot's client sends each event at once, as the service does.
    if let tokio_tungstenite::MaybeTlsStream::Plain(tcp) = ws.get_ref() {
        tcp.set_nodelay(true).map_err(|e| e.to_string())?;
    }
    Ok(ws)
}

async fn play(ws: &mut Ws, events: &[String], pace: Duration) -> Result<Played, String> {
    let mut played = Played {
        actions: Vec::new(),
        latencies: Vec::new(),
    };
    for event in events {
        let start = Instant::now();
        ws.send(Message::Text(event.as_str().into()))
            .await
            .map_err(|e| e.to_string())?;
        ws.send(Message::Text(MARKER.into()))
            .await
            .map_err(|e| e.to_string())?;
        let mut actions = Vec::new();
        loop {
            let frame = ws
                .next()
                .await
                .ok_or("the session closed")?
                .map_err(|e| e.to_string())?;
            let Message::Text(text) = frame else { continue };
            let action: serde_json::Value =
                serde_json::from_str(&text).map_err(|e| e.to_string())?;
            let kind = action["action"].as_str().unwrap_or("").to_owned();
            if kind == "error"
                && action["message"]
                    .as_str()
                    .is_some_and(|m| m.contains("marker"))
            {
                break;
            }
            actions.push((kind, action["t"].as_f64()));
        }
        played.latencies.push(start.elapsed());
        played.actions.push(actions);
        if !pace.is_zero() {
            tokio::time::sleep(pace).await;
        }
    }
    Ok(played)
}

fn percentile(sorted: &[Duration], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let at = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[at].as_secs_f64() * 1e3
}

#[tokio::main]
async fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 5 {
        return Err("usage: load ADDR TOKEN EVENTS N [PACE_MS] [TIME_LIMIT_S]".into());
    }
    let (addr, token) = (args[1].clone(), args[2].clone());
    let events: Vec<String> = std::fs::read_to_string(&args[3])
        .map_err(|e| format!("{}: {e}", args[3]))?
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(str::to_owned)
        .collect();
    let sessions: usize = args[4].parse().map_err(|e| format!("N: {e}"))?;
    let pace = Duration::from_millis(
        args.get(5)
            .map_or(Ok(0), |p| p.parse())
            .map_err(|e| format!("PACE_MS: {e}"))?,
    );
    let limit = Duration::from_secs(
        args.get(6)
            .map_or(Ok(600), |p| p.parse())
            .map_err(|e| format!("TIME_LIMIT_S: {e}"))?,
    );

    // The expected actions, from a session played alone.
    let mut solo = connect(&addr, &token, "solo").await?;
    let reference = play(&mut solo, &events, Duration::ZERO).await?;
    drop(solo);

    let opened = Instant::now();
    let mut sockets = Vec::new();
    for chunk in (0..sessions).collect::<Vec<_>>().chunks(50) {
        let connects = chunk.iter().map(|n| {
            let (addr, token) = (addr.clone(), token.clone());
            async move { connect(&addr, &token, &format!("p{n}")).await }
        });
        for ws in futures_util::future::join_all(connects).await {
            sockets.push(ws?);
        }
    }
    println!("sessions {sessions}");
    println!("open_seconds {:.1}", opened.elapsed().as_secs_f64());

    let barrier = Arc::new(Barrier::new(sessions));
    let events = Arc::new(events);
    let started = Instant::now();
    let tasks: Vec<_> = sockets
        .into_iter()
        .enumerate()
        .map(|(n, mut ws)| {
            let (barrier, events) = (barrier.clone(), events.clone());
            // Paced people do not act in step: session n starts n/N of a
            // pace after the first, so the events arrive spread evenly.
            let stagger = pace.mul_f64(n as f64 / sessions as f64);
            tokio::spawn(async move {
                barrier.wait().await;
                tokio::time::sleep(stagger).await;
                let played = play(&mut ws, &events, pace).await;
                let _ = ws.close(None).await;
                played
            })
        })
        .collect();
    let all = tokio::time::timeout(limit, futures_util::future::join_all(tasks))
        .await
        .map_err(|_| format!("the sessions did not finish within {limit:?}"))?;
    let elapsed = started.elapsed();

    let (mut latencies, mut lost, mut reordered, mut failed) = (Vec::new(), 0usize, 0usize, 0usize);
    let times: Vec<Option<f64>> = events
        .iter()
        .map(|e| {
            serde_json::from_str::<serde_json::Value>(e)
                .ok()
                .and_then(|v| v["t"].as_f64())
        })
        .collect();
    for played in all {
        let Ok(Ok(played)) = played else {
            failed += 1;
            continue;
        };
        latencies.extend(played.latencies.iter().copied());
        for (n, actions) in played.actions.iter().enumerate() {
            let expected = reference.actions[n].len();
            lost += expected.saturating_sub(actions.len());
            reordered += actions
                .iter()
                .filter(|(kind, t)| kind != "error" && t.is_some() && *t != times[n])
                .count();
        }
    }
    latencies.sort();
    println!("events {}", latencies.len());
    println!("failed_sessions {failed}");
    println!("seconds {:.1}", elapsed.as_secs_f64());
    println!(
        "events_per_second {:.0}",
        latencies.len() as f64 / elapsed.as_secs_f64()
    );
    println!("p50_ms {:.2}", percentile(&latencies, 0.50));
    println!("p99_ms {:.2}", percentile(&latencies, 0.99));
    println!("max_ms {:.2}", percentile(&latencies, 1.0));
    println!("lost_actions {lost}");
    println!("reordered_actions {reordered}");
    Ok(())
}
