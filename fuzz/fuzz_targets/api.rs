//! The explorer's JSON API (`bike serve`), driven in process: the first byte picks the
//! endpoint, the rest is the body. Whatever arrives is answered with a success or a refusal
//! (400, 413, 422, 503), never a server fault (500); a request that does not end trips
//! libFuzzer's timeout.
#![no_main]

use axum::body::Body;
use axum::http::{Request, StatusCode};
use bike_cli::serve::{AppState, app, state};
use libfuzzer_sys::fuzz_target;
use std::sync::{Arc, LazyLock};
use tower::ServiceExt;

const ENDPOINTS: [&str; 6] = [
    "/api/eig",
    "/api/sim",
    "/api/turns",
    "/api/sweep",
    "/api/design",
    "/api/response",
];

static RUNTIME: LazyLock<tokio::runtime::Runtime> = LazyLock::new(|| {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("a runtime")
});

static STATE: LazyLock<Arc<AppState>> =
    LazyLock::new(|| state("benchmark", 1024).unwrap_or_else(|f| panic!("{}", f.message)));

fuzz_target!(|data: &[u8]| {
    let Some((&pick, body)) = data.split_first() else {
        return;
    };
    let path = ENDPOINTS[pick as usize % ENDPOINTS.len()];
    let request = Request::post(path)
        .header("content-type", "application/json")
        .body(Body::from(body.to_vec()))
        .expect("a request");
    let response = RUNTIME
        .block_on(app(STATE.clone()).oneshot(request))
        .expect("the router answers");
    assert_ne!(
        response.status(),
        StatusCode::INTERNAL_SERVER_ERROR,
        "{path} {}",
        String::from_utf8_lossy(body)
    );
});
