//! Reading a request: the body as a JSON object, its bicycle, and its options parsed by the
//! CLI command's own parser (defaults, units and checks as on the command line).

use super::api::MAX_FREQUENCIES;
use super::reply::ApiError;
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::http::StatusCode;
use bike_core::Bicycle;
use clap::{Args, FromArgMatches};
use serde_json::{Map, Value};

/// The largest request body, bytes.
pub const MAX_BODY: usize = 1 << 20;
/// The refusal of a body over [`MAX_BODY`].
fn too_large() -> ApiError {
    ApiError::with_status(
        StatusCode::PAYLOAD_TOO_LARGE,
        format!("the request body is larger than the limit of {MAX_BODY} bytes"),
    )
}

/// Refuse a request whose `Content-Length` declares more than [`MAX_BODY`] at once, from its
/// header: before its body is read, so that a client that sent `Expect: 100-continue` gets
/// the 413 instead of a `100 Continue` (which reading the body would send first).
pub(super) async fn refuse_declared_oversize(
    request: axum::extract::Request,
    next: axum::middleware::Next,
) -> axum::response::Response {
    use axum::response::IntoResponse;
    let declared = request
        .headers()
        .get(axum::http::header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.trim().parse::<u64>().ok());
    if declared.is_some_and(|n| n > MAX_BODY as u64) {
        return too_large().into_response();
    }
    next.run(request).await
}

/// Parse the body as a JSON object.
pub(super) fn object(body: Result<Bytes, BytesRejection>) -> Result<Map<String, Value>, ApiError> {
    let body = body.map_err(|e| match e {
        BytesRejection::FailedToBufferBody(_) => too_large(),
        other => ApiError::bad(format!("cannot read the request body: {other}")),
    })?;
    let text = std::str::from_utf8(&body).map_err(|_| ApiError::bad("the body is not UTF-8"))?;
    let text = if text.trim().is_empty() { "{}" } else { text };
    match serde_json::from_str::<Value>(text) {
        Ok(Value::Object(map)) => Ok(map),
        Ok(_) => Err(ApiError::bad("the body must be a JSON object")),
        Err(e) => Err(ApiError::bad(format!("malformed JSON: {e}"))),
    }
}

/// The request's bicycle (the benchmark when it names none).
pub(super) fn bicycle(request: &Map<String, Value>) -> Result<Bicycle, ApiError> {
    let spec = request
        .get("bicycle")
        .cloned()
        .unwrap_or_else(|| Value::String("benchmark".into()));
    Ok(bike_core::bicycles::from_spec(&spec)?)
}

/// The command-line arguments of a request's options: `{"speeds": "0:10:0.01"}` becomes
/// `--speeds=0:10:0.01`, `true` a flag, an array a repeated option. Only the `allowed` keys
/// (and `bicycle` and the server's own `extra` keys) may appear.
pub(super) fn flags(
    request: &Map<String, Value>,
    allowed: &[&str],
    extra: &[&str],
) -> Result<Vec<String>, ApiError> {
    let mut out = vec!["bike".to_string()];
    for (key, value) in request {
        if key == "bicycle" || extra.contains(&key.as_str()) {
            continue;
        }
        if !allowed.contains(&key.as_str()) {
            return Err(ApiError::bad(format!(
                "unknown option `{key}` (options: {})",
                allowed.join(", ")
            )));
        }
        let flag = format!("--{}", key.replace('_', "-"));
        let values = match value {
            Value::Array(items) => items.clone(),
            other => vec![other.clone()],
        };
        for v in values {
            match v {
                Value::Bool(true) => out.push(flag.clone()),
                Value::Bool(false) => {}
                Value::String(s) => out.push(format!("{flag}={s}")),
                Value::Number(n) => out.push(format!("{flag}={n}")),
                other => {
                    return Err(ApiError::bad(format!(
                        "option `{key}` must be a string, number or boolean, got {other}"
                    )));
                }
            }
        }
    }
    Ok(out)
}

/// A command's arguments from a request, parsed by the command's own parser (defaults,
/// units and checks exactly as on the command line).
pub(super) fn arguments<A: Args + FromArgMatches>(
    request: &Map<String, Value>,
    allowed: &[&str],
    extra: &[&str],
) -> Result<A, ApiError> {
    let command = A::augment_args(clap::Command::new("bike").no_binary_name(false));
    let matches = command
        .try_get_matches_from(flags(request, allowed, extra)?)
        .map_err(|e| {
            let text = e.to_string();
            let line = text
                .lines()
                .map(str::trim)
                .find(|l| !l.is_empty())
                .unwrap_or("invalid options")
                .trim_start_matches("error: ")
                .replace("--", "");
            ApiError::bad(line)
        })?;
    A::from_arg_matches(&matches).map_err(|e| ApiError::bad(e.to_string()))
}

pub(super) fn limit(what: &str, asked: f64, most: f64) -> Result<(), ApiError> {
    if asked > most {
        return Err(ApiError::bad(format!(
            "{what}: {asked} is more than the limit of {most} for one request"
        )));
    }
    Ok(())
}

/// `FROM:TO:POINTS` frequencies (rad/s), log spaced.
pub(super) fn log_frequencies(spec: &str) -> Result<Vec<f64>, ApiError> {
    let bad = || {
        ApiError::bad(format!(
            "frequencies: expected FROM:TO:POINTS with 0 < FROM < TO (rad/s) and 2 to {MAX_FREQUENCIES} points, got `{spec}`"
        ))
    };
    let parts: Vec<&str> = spec.split(':').collect();
    let [from, to, n] = parts[..] else {
        return Err(bad());
    };
    let (from, to, n) = (
        from.trim().parse::<f64>().map_err(|_| bad())?,
        to.trim().parse::<f64>().map_err(|_| bad())?,
        n.trim().parse::<usize>().map_err(|_| bad())?,
    );
    if !(from > 0.0 && to > from && to.is_finite() && (2..=MAX_FREQUENCIES).contains(&n)) {
        return Err(bad());
    }
    let (a, b) = (from.ln(), to.ln());
    Ok((0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect())
}
