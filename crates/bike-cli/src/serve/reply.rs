//! What the API answers: JSON with a status, a file to download, or an error as
//! `{"error": "one line"}` (400 for bad input, 422 for a numerical failure on valid input).

use crate::Failure;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde_json::{Value, json};

/// A JSON body with its status.
pub fn json_response(status: StatusCode, value: &Value) -> Response {
    (
        status,
        [(header::CONTENT_TYPE, "application/json")],
        serde_json::to_vec(value).expect("JSON of finite numbers"),
    )
        .into_response()
}

/// An answer that is not a success: its status and one line.
#[derive(Debug)]
pub struct ApiError {
    status: StatusCode,
    message: String,
}

impl ApiError {
    /// An answer of `status` with one line.
    pub fn with_status(status: StatusCode, message: impl Into<String>) -> Self {
        ApiError {
            status,
            message: message.into(),
        }
    }

    /// Too many jobs waiting already (503, with `Retry-After`).
    pub fn busy(max_queued: usize) -> Self {
        ApiError {
            status: StatusCode::SERVICE_UNAVAILABLE,
            message: format!(
                "the server is busy: {max_queued} requests are waiting or running; retry in a second"
            ),
        }
    }

    /// Bad input (400).
    pub fn bad(message: impl Into<String>) -> Self {
        ApiError {
            status: StatusCode::BAD_REQUEST,
            message: message.into(),
        }
    }
}

impl From<Failure> for ApiError {
    fn from(f: Failure) -> Self {
        ApiError {
            // Numerical failures on valid input are no bad request, but no server fault
            // either: the request cannot be answered.
            status: if f.code == 1 {
                StatusCode::UNPROCESSABLE_ENTITY
            } else {
                StatusCode::BAD_REQUEST
            },
            message: f.message.replace('\n', " "),
        }
    }
}

impl From<bike_core::ParameterError> for ApiError {
    fn from(e: bike_core::ParameterError) -> Self {
        Failure::from(e).into()
    }
}

impl From<bike_core::BikeError> for ApiError {
    fn from(e: bike_core::BikeError) -> Self {
        Failure::from(e).into()
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let mut response = json_response(self.status, &json!({"error": self.message}));
        if self.status == StatusCode::SERVICE_UNAVAILABLE {
            response
                .headers_mut()
                .insert(header::RETRY_AFTER, header::HeaderValue::from_static("1"));
        }
        response
    }
}

/// What an endpoint answers: JSON, or a file to download.
pub enum Reply {
    /// A JSON body.
    Json(Value),
    /// A file: its bytes, content type and name.
    File(Vec<u8>, &'static str, String),
}

impl IntoResponse for Reply {
    fn into_response(self) -> Response {
        match self {
            Reply::Json(v) => json_response(StatusCode::OK, &v),
            Reply::File(bytes, kind, name) => (
                [
                    (header::CONTENT_TYPE, kind.to_string()),
                    (
                        header::CONTENT_DISPOSITION,
                        format!("attachment; filename=\"{name}\""),
                    ),
                ],
                bytes,
            )
                .into_response(),
        }
    }
}
