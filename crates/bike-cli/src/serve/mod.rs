//! `bike serve`: the design explorer, a single page in the browser over a JSON API.
//!
//! The server is a shell like the rest of the CLI: its endpoints ([`api`]) parse a request,
//! run the analysis of the CLI command of the same name and answer that command's JSON. The
//! page's HTML, CSS and JavaScript modules are compiled into the binary (the `assets`
//! module); nothing is fetched from elsewhere. CPU work runs on blocking threads, at most one
//! job per core, so a long request (the steady-turn families) leaves the other cores to the
//! sliders. Ctrl-C (or SIGTERM) lets the requests in progress finish and stops.

pub mod api;
mod assets;
mod cache;
mod reply;
mod request;

use crate::Failure;
use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::routing::{get, post};
use clap::Args;
use std::io::Write;
use std::sync::Arc;

#[derive(Debug, Args)]
pub struct ServeArgs {
    /// The bicycle the page opens with: a preset name or a parameter or design file.
    #[arg(long, default_value = "benchmark")]
    bicycle: String,
    /// Address to listen on (loopback unless given).
    #[arg(long, default_value = "127.0.0.1")]
    host: String,
    /// Port to listen on; 0 takes a free one.
    #[arg(long, default_value_t = 8765)]
    port: u16,
    /// Open the page in the default browser.
    #[arg(long)]
    open: bool,
    /// The most computations that may wait or run at once; beyond them a request is
    /// answered 503 with Retry-After.
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..))]
    max_queued: u32,
}

/// What the handlers share.
pub struct AppState {
    /// One permit per core: the CPU jobs that may run at once.
    pub jobs: Arc<tokio::sync::Semaphore>,
    /// The permits `jobs` started with (the cores).
    pub job_slots: usize,
    /// The CPU jobs waiting for a permit or running.
    pub queued: Arc<std::sync::atomic::AtomicUsize>,
    /// The most jobs that may wait or run (`--max-queued`).
    pub max_queued: usize,
    /// The bicycle the page opens with, as a request names it.
    pub default_spec: serde_json::Value,
    /// The last eigenvalue answers.
    pub answers: cache::AnswerCache,
}

/// The explorer's routes: the page and its assets, and the API.
pub fn app(state: Arc<AppState>) -> Router {
    Router::new()
        .route("/", get(assets::index))
        .route("/assets/{name}", get(assets::asset))
        .route("/api/presets", get(api::presets))
        .route("/api/status", get(api::status))
        .route("/api/eig", post(api::eig))
        .route("/api/sim", post(api::sim))
        .route("/api/turns", post(api::turns))
        .route("/api/sweep", post(api::sweep))
        .route("/api/design", post(api::design))
        .route("/api/response", post(api::response))
        .fallback(assets::not_found)
        .layer(DefaultBodyLimit::max(request::MAX_BODY))
        .layer(axum::middleware::from_fn(request::refuse_declared_oversize))
        .with_state(state)
}

/// The state of a server whose page opens with `bicycle` (resolved here, where files may be
/// read: the operator named it).
pub fn state(bicycle: &str, max_queued: usize) -> Result<Arc<AppState>, Failure> {
    let b = crate::commands::load_bicycle(&crate::args::BicycleArgs::named(bicycle))?;
    let default_spec = match (bike_core::bicycles::preset(bicycle), &b.design) {
        (Some(_), _) => serde_json::Value::String(bicycle.to_string()),
        (None, Some(d)) => {
            let mut design = serde_json::to_value(d).expect("a design serializes");
            design["name"] = b.label.clone().into();
            serde_json::json!({"base": "road-bike", "design": design})
        }
        (None, None) => b.parameters.to_json_value(),
    };
    let slots = std::thread::available_parallelism().map_or(1, |n| n.get());
    Ok(Arc::new(AppState {
        jobs: Arc::new(tokio::sync::Semaphore::new(slots)),
        job_slots: slots,
        queued: Arc::default(),
        max_queued,
        default_spec,
        answers: cache::AnswerCache::default(),
    }))
}

/// Connections that may wait to be accepted. The operating system's default of 128 drops
/// the rest of a burst (its clients retry a second later); a page with several viewers, or a
/// script, sends hundreds at once.
const BACKLOG: u32 = 1024;

/// A listener on the first address `host` resolves to that takes it.
async fn listen_on(host: &str, port: u16) -> std::io::Result<tokio::net::TcpListener> {
    let mut last = None;
    for address in tokio::net::lookup_host((host, port)).await? {
        let socket = if address.is_ipv4() {
            tokio::net::TcpSocket::new_v4()?
        } else {
            tokio::net::TcpSocket::new_v6()?
        };
        socket.set_reuseaddr(true)?;
        match socket.bind(address).and_then(|()| socket.listen(BACKLOG)) {
            Ok(listener) => return Ok(listener),
            Err(e) => last = Some(e),
        }
    }
    Err(last.unwrap_or_else(|| std::io::Error::other("the host has no address")))
}

pub fn run(a: ServeArgs) -> Result<(), Failure> {
    let state = state(&a.bicycle, a.max_queued as usize)?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(|e| Failure::input(format!("cannot start the server: {e}")))?;
    runtime.block_on(async move {
        let listener = listen_on(&a.host, a.port)
            .await
            .map_err(|e| Failure::input(format!("cannot listen on {}:{}: {e}", a.host, a.port)))?;
        let address = listener
            .local_addr()
            .map_err(|e| Failure::input(format!("cannot listen: {e}")))?;
        if !address.ip().is_loopback() {
            eprintln!(
                "warning: listening on {address}, not loopback: anyone who reaches this address can use the explorer"
            );
        }
        // Listen for Ctrl-C (and a termination request) before saying where we serve, so
        // that a signal sent as soon as the address is known stops the server cleanly.
        use tokio::signal::unix::{SignalKind, signal};
        let listen = |kind| {
            signal(kind).map_err(|e| Failure::input(format!("cannot listen for signals: {e}")))
        };
        let (mut interrupt, mut terminate) =
            (listen(SignalKind::interrupt())?, listen(SignalKind::terminate())?);
        let url = format!("http://{address}/");
        println!("serving on {url}");
        let _ = std::io::stdout().flush();
        if a.open {
            // The desktop's opener, if there is one; the URL is printed either way.
            let _ = std::process::Command::new("xdg-open")
                .arg(&url)
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .spawn();
        }
        axum::serve(listener, app(state))
            .with_graceful_shutdown(async move {
                tokio::select! {
                    _ = interrupt.recv() => {}
                    _ = terminate.recv() => {}
                }
            })
            .await
            .map_err(|e| Failure::input(format!("the server stopped: {e}")))
    })
}
