//! The page's files, compiled into the binary and served with their content types.

use axum::extract::Path;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};

/// `(name, content type, bytes)` of every asset under `/assets/`.
const ASSETS: [(&str, &str, &[u8]); 12] = [
    (
        "app.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/app.js"),
    ),
    (
        "design.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/design.js"),
    ),
    (
        "eigen.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/eigen.js"),
    ),
    (
        "plots.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/plots.js"),
    ),
    (
        "response.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/response.js"),
    ),
    (
        "side-view.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/side-view.js"),
    ),
    (
        "simulation.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/simulation.js"),
    ),
    (
        "state.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/state.js"),
    ),
    (
        "sweep.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/sweep.js"),
    ),
    (
        "turns.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/turns.js"),
    ),
    (
        "uncertainty.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/uncertainty.js"),
    ),
    (
        "style.css",
        "text/css; charset=utf-8",
        include_bytes!("../../web/style.css"),
    ),
];

const INDEX: &[u8] = include_bytes!("../../web/index.html");

/// `GET /`: the page.
pub async fn index() -> Response {
    ([(header::CONTENT_TYPE, "text/html; charset=utf-8")], INDEX).into_response()
}

/// `GET /assets/NAME`.
pub async fn asset(Path(name): Path<String>) -> Response {
    match ASSETS.iter().find(|(n, _, _)| *n == name) {
        Some((_, kind, bytes)) => ([(header::CONTENT_TYPE, *kind)], *bytes).into_response(),
        None => not_found().await,
    }
}

/// Anything else: 404 with a JSON line.
pub async fn not_found() -> Response {
    super::reply::json_response(
        StatusCode::NOT_FOUND,
        &serde_json::json!({"error": "no such page or endpoint"}),
    )
}
