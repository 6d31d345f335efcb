//! candor-serve: the service a care home or a lab deploys. One process
//! holds many live sessions of the robot's mind (candor-agent), each a
//! person at an organizer with a robot, and speaks:
//!
//! - Candor's event protocol over `WebSocket /v1/sessions?person=ID&case=NAME`
//!   (one JSON event per text frame in, the actions back one per frame, in
//!   order; `&session=SID` resumes a session after a reconnect);
//! - rosbridge v2.0 on its own port, path `/` ([`rosbridge`]), so a ROS
//!   robot's roslibpy or roslibjs client connects as to `rosbridge_server`;
//! - REST under `/v1` for caregivers ([`rest`]), `/healthz` and `/metrics`.
//!
//! Every request but `/healthz` carries a bearer token of a role (robot,
//! caregiver, admin) assigned to people ([`auth`]); tokens are kept as
//! argon2 hashes in the user database, which is SQLite or PostgreSQL
//! (candor-agent's `UserStore`). The agent runs on worker threads
//! ([`workers`]), never on the async runtime's; every call into it goes
//! through [`mind`], the one module that knows the agent's API.
//!
//! **The web page's hook.** `/` and `/web/<path>` serve the files under the
//! repository's `web/` folder, embedded when the crate is built
//! (`include_dir`): put `index.html` and its scripts and styles there; no
//! Rust change is needed. The routes are [`web::routes`]; the page talks to
//! the REST API and the session WebSocket with a token.
//!
//! SIGTERM stops accepting connections, lets each session finish the event
//! it is on, and returns; a second SIGTERM exits at once.

pub mod app;
pub mod auth;
pub mod cases;
pub mod error;
pub mod live;
pub mod metrics;
pub mod mind;
pub mod page;
pub mod rest;
pub mod rosbridge;
pub mod web;
pub mod workers;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use axum::serve::ListenerExt;
use axum::Router;
use candor_agent::store::UserStore;
use tokio::net::TcpListener;
use tokio::sync::watch;

pub use crate::auth::{create_token, Role};
pub use crate::error::{ApiError, ServeError};

use crate::app::{App, Shared};
use crate::cases::Cases;
use crate::metrics::Metrics;
use crate::mind::MindConfig;
use crate::workers::Workers;

/// How the service is started.
#[derive(Clone, Debug)]
pub struct ServeConfig {
    /// Where the HTTP and WebSocket API listens.
    pub listen: SocketAddr,
    /// Where the rosbridge endpoint listens, if anywhere.
    pub rosbridge: Option<SocketAddr>,
    /// The cases sessions may be opened on, by name.
    pub cases: Vec<(String, PathBuf)>,
    /// Where uploaded cases are kept.
    pub upload_dir: PathBuf,
    /// The user database: a file or a `postgres://` URL.
    pub db: PathBuf,
    /// The domain knowledge folder.
    pub knowledge_dir: PathBuf,
    /// How many worker threads run the agent (0: one per core).
    pub workers: usize,
}

/// The addresses a started service listens on (useful with port 0).
#[derive(Clone, Copy, Debug)]
pub struct Bound {
    /// The HTTP and WebSocket API.
    pub listen: SocketAddr,
    /// The rosbridge endpoint.
    pub rosbridge: Option<SocketAddr>,
}

/// The whole HTTP application: the REST API, the session WebSocket and the page.
pub fn router(app: Shared) -> Router {
    rest::routes()
        .route("/v1/sessions", axum::routing::get(ws::sessions))
        .merge(page::routes())
        .merge(web::routes())
        .layer(axum::middleware::from_fn(log_request))
        .with_state(app)
}

mod ws;

async fn log_request(
    request: axum::extract::Request,
    next: axum::middleware::Next,
) -> axum::response::Response {
    let method = request.method().clone();
    let path = request.uri().path().to_owned();
    let response = next.run(request).await;
    tracing::debug!(%method, path, status = response.status().as_u16(), "request");
    response
}

/// Runs the service until `shutdown` resolves: binds, reports the bound
/// addresses through `on_bound`, serves, then lets every session finish
/// its current event and stops the workers.
pub async fn serve(
    config: ServeConfig,
    on_bound: impl FnOnce(Bound),
    shutdown: impl std::future::Future<Output = ()> + Send + 'static,
) -> Result<(), ServeError> {
    let store = {
        let db = config.db.clone();
        tokio::task::spawn_blocking(move || UserStore::open(db))
            .await
            .map_err(|e| std::io::Error::other(e.to_string()))??
    };
    let workers = if config.workers == 0 {
        std::thread::available_parallelism().map_or(2, |n| n.get())
    } else {
        config.workers
    };
    let mind = MindConfig {
        knowledge_dir: config.knowledge_dir.clone(),
        db: config.db.clone(),
    };
    let loaded = {
        let mind = mind.clone();
        tokio::task::spawn_blocking(move || crate::mind::load(&mind))
            .await
            .map_err(|e| std::io::Error::other(e.to_string()))??
    };
    let (stop, stopping) = watch::channel(false);
    let app: Shared = Arc::new(App {
        store: Mutex::new(store),
        tokens: Default::default(),
        workers: Workers::start(workers, &loaded)?,
        sessions: Default::default(),
        latest: Default::default(),
        cases: Cases::new(config.cases.clone(), config.upload_dir.clone())?,
        metrics: Metrics::default(),
        mind,
        stopping,
    });
    let bind = |addr: SocketAddr| async move {
        TcpListener::bind(addr)
            .await
            .map_err(|source| ServeError::Listen {
                addr: addr.to_string(),
                source,
            })
    };
    let http = bind(config.listen).await?;
    let ros = match config.rosbridge {
        Some(addr) => Some(bind(addr).await?),
        None => None,
    };
    on_bound(Bound {
        listen: http.local_addr()?,
        rosbridge: ros.as_ref().map(|l| l.local_addr()).transpose()?,
    });
    tracing::info!(listen = %http.local_addr()?, "serving");
    // Stop accepting and tell every connection to finish its current event.
    let (done_tx, done_rx) = watch::channel(false);
    tokio::spawn(async move {
        shutdown.await;
        tracing::info!("shutting down: finishing current events");
        let _ = stop.send(true);
        let _ = done_tx.send(true);
    });
    let until_stopped = |mut rx: watch::Receiver<bool>| async move {
        let _ = rx.wait_for(|s| *s).await;
    };
    // Each action goes out as soon as it is written: with Nagle's algorithm
    // a small frame after another waits for the peer's delayed ACK, 40 ms.
    let no_delay = |tcp: &mut tokio::net::TcpStream| {
        if let Err(error) = tcp.set_nodelay(true) {
            tracing::warn!(%error, "could not set TCP_NODELAY");
        }
    };
    let http = http.tap_io(no_delay);
    let ros = ros.map(|ros| ros.tap_io(no_delay));
    let http_server = axum::serve(http, router(app.clone()))
        .with_graceful_shutdown(until_stopped(done_rx.clone()));
    match ros {
        Some(ros) => {
            let ros_app = rosbridge::routes()
                .layer(axum::middleware::from_fn(log_request))
                .with_state(app.clone());
            let ros_server =
                axum::serve(ros, ros_app).with_graceful_shutdown(until_stopped(done_rx));
            let (a, b) = tokio::join!(http_server, ros_server);
            a?;
            b?;
        }
        None => http_server.await?,
    }
    // Every connection is gone; the workers finish what they hold.
    tokio::task::spawn_blocking(move || app.workers.stop())
        .await
        .map_err(|e| std::io::Error::other(e.to_string()))?;
    tracing::info!("stopped");
    Ok(())
}
