//! The JSON API of the explorer. Each endpoint takes a JSON object naming the bicycle
//! (`"bicycle"`: see `bike_core::bicycles::from_spec`) and the options of the CLI command of
//! its name, runs that command's own analysis and JSON (so a response is what
//! `bike CMD --format json` prints for the same input), off the async runtime with at most
//! one job per core, and answers 400 with `{"error": "one line"}` for bad input.
//!
//! A job whose client goes away (its connection closes, so the server drops the request) is
//! cancelled: its flag is set and the analysis stops at its next check. Beyond
//! [`AppState::max_queued`] jobs waiting or running, a request is answered 503 with
//! `Retry-After`.

use super::AppState;
use super::cache::AnswerCache;
use super::reply::{ApiError, Reply, json_response};
use super::request::{MAX_BODY, arguments, bicycle, limit, log_frequencies, object};
use crate::commands::{eig, sim, sweep, turns};
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde_json::{Map, Value, json};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The most speeds an eigenvalue request may ask for.
pub const MAX_SPEEDS: usize = 100_001;
/// The most Monte Carlo samples one eigenvalue request may ask for (10,000 over 1,001 speeds
/// take about a second).
pub const MAX_MONTE_CARLO_SAMPLES: usize = 20_000;
/// The most samples a simulation request may ask for.
pub const MAX_SAMPLES: f64 = 100_000.0;
/// The most bicycle-speed pairs a sweep request may ask for.
pub const MAX_SWEEP_WORK: usize = 2_000_000;
/// The most points per family a steady-turn request may ask for.
pub const MAX_FAMILY_POINTS: usize = 5_000;
/// The most frequencies of a frequency response.
pub const MAX_FREQUENCIES: usize = 10_000;

/// Run `work` on a blocking thread once a job slot is free.
async fn job(
    state: Arc<AppState>,
    body: Result<Bytes, BytesRejection>,
    work: fn(Map<String, Value>, &AtomicBool) -> Result<Reply, ApiError>,
) -> Response {
    let request = match object(body) {
        Ok(request) => request,
        Err(e) => return e.into_response(),
    };
    match compute(&state, move |cancel| work(request, cancel)).await {
        Ok(reply) => reply.into_response(),
        Err(e) => e.into_response(),
    }
}

/// A job counted in [`AppState::queued`] while it waits or runs: held by the request until
/// the work starts, then by the work, so the count (and the job permit, held alongside) is
/// given back when the CPU is, not when a client goes away.
struct Slot(Arc<AtomicUsize>);

impl Drop for Slot {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::Relaxed);
    }
}

/// Sets a job's cancellation flag when dropped: with the request's future, when its client
/// goes away (the server drops the request), or once the answer is in.
struct CancelOnDrop(Arc<AtomicBool>);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// `work` on a blocking thread once a job slot is free, with its answer or error; `work`
/// is handed the flag that is set if the request is dropped before it ends. Refused with
/// 503 when [`AppState::max_queued`] jobs wait or run already.
async fn compute<T: Send + 'static>(
    state: &AppState,
    work: impl FnOnce(&AtomicBool) -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    if state.queued.fetch_add(1, Ordering::Relaxed) >= state.max_queued {
        state.queued.fetch_sub(1, Ordering::Relaxed);
        return Err(ApiError::busy(state.max_queued));
    }
    let slot = Slot(state.queued.clone());
    let cancel = CancelOnDrop(Arc::new(AtomicBool::new(false)));
    let Ok(permit) = state.jobs.clone().acquire_owned().await else {
        return Err(ApiError::bad("the server is shutting down"));
    };
    let flag = cancel.0.clone();
    tokio::task::spawn_blocking(move || {
        let answer = work(&flag);
        drop((permit, slot));
        answer
    })
    .await
    .unwrap_or_else(|_| {
        Err(ApiError::with_status(
            StatusCode::INTERNAL_SERVER_ERROR,
            "the computation failed unexpectedly",
        ))
    })
}

/// `GET /api/presets`: the presets, the server's default bicycle (as a spec), the keys.
pub async fn presets(State(state): State<Arc<AppState>>) -> Response {
    let list: Vec<Value> = bike_core::PRESETS
        .iter()
        .filter_map(|name| bike_core::bicycles::preset(name))
        .map(|b| json!({"name": b.label, "design": b.design.is_some()}))
        .collect();
    let units: Map<String, Value> = bike_core::PARAMETER_KEYS
        .iter()
        .map(|k| {
            (
                k.to_string(),
                bike_core::parameters::parameter_unit(k).into(),
            )
        })
        .collect();
    let design_units: Map<String, Value> = bike_core::DESIGN_KEYS
        .iter()
        .map(|k| {
            (
                k.to_string(),
                bike_core::geometry::design::design_unit(k).into(),
            )
        })
        .collect();
    json_response(
        StatusCode::OK,
        &json!({
            "presets": list,
            "default": state.default_spec,
            "parameter_keys": bike_core::PARAMETER_KEYS,
            "parameter_units": units,
            "design_keys": bike_core::DESIGN_KEYS,
            "design_units": design_units,
            "limits": {
                "body_bytes": MAX_BODY, "speeds": MAX_SPEEDS, "samples": MAX_SAMPLES,
                "sweep_work": MAX_SWEEP_WORK, "family_points": MAX_FAMILY_POINTS,
                "frequencies": MAX_FREQUENCIES,
            },
        }),
    )
}

/// `GET /api/status`: the CPU jobs waiting or running (`queued`), those running
/// (`running`), and the most that may wait or run (`max_queued`).
pub async fn status(State(state): State<Arc<AppState>>) -> Response {
    let running = state.job_slots - state.jobs.available_permits();
    json_response(
        StatusCode::OK,
        &json!({
            "queued": state.queued.load(Ordering::Relaxed),
            "running": running,
            "max_queued": state.max_queued,
        }),
    )
}

/// `POST /api/eig`: `bike eig --format json`. An answer asked for again (the same request)
/// comes from the cache, also for requests that arrive while it is computed. Refusals are
/// not kept: each is checked again (that is cheap).
pub async fn eig(
    State(state): State<Arc<AppState>>,
    body: Result<Bytes, BytesRejection>,
) -> Response {
    let request = match object(body) {
        Ok(r) => r,
        Err(e) => return e.into_response(),
    };
    let key = Value::Object(request.clone()).to_string();
    let cell = state.answers.cell(&key);
    let answer = cell
        .get_or_try_init(|| compute(&state, move |cancel| eig_work(request, cancel)))
        .await;
    match answer {
        Ok(bytes) => {
            if !AnswerCache::keeps(&key, bytes.len()) {
                state.answers.forget(&key);
            }
            (
                StatusCode::OK,
                [(header::CONTENT_TYPE, "application/json")],
                bytes.clone(),
            )
                .into_response()
        }
        Err(e) => {
            state.answers.forget(&key);
            e.into_response()
        }
    }
}

fn eig_work(request: Map<String, Value>, cancel: &AtomicBool) -> Result<Bytes, ApiError> {
    let b = bicycle(&request)?;
    b.parameters.validate_linear()?;
    let args: eig::EigArgs = arguments(
        &request,
        &[
            "speeds",
            "handlebar",
            "uncertainty",
            "samples",
            "seed",
            "budget",
        ],
        &[],
    )?;
    limit("speeds", eig::speed_count(&args) as f64, MAX_SPEEDS as f64)?;
    if args.uncertainty.as_deref() == Some("monte-carlo") {
        limit(
            "samples",
            args.samples as f64,
            MAX_MONTE_CARLO_SAMPLES as f64,
        )?;
    }
    let (sweep, critical) = eig::analyse(&b.parameters, &args, Some(cancel))?;
    let (uncertainty, budget) = eig::uncertainty_of(
        &b.parameters,
        &args,
        &b.label,
        b.uncertainty.as_ref(),
        &sweep,
        &critical,
    )?;
    let mut report = eig::json_report(&b.parameters, &sweep, &critical);
    report.uncertainty = uncertainty.as_ref();
    report.budget = budget.as_ref();
    Ok(Bytes::from(
        serde_json::to_vec(&report).expect("JSON of finite numbers"),
    ))
}

/// `POST /api/sim`: `bike sim --format json`; `"trajectory": true` adds the samples for
/// plots, `"format": "mcap"` answers the run as an MCAP file.
pub async fn sim(state: State<Arc<AppState>>, body: Result<Bytes, BytesRejection>) -> Response {
    job(state.0, body, sim_work).await
}

const SIM_OPTIONS: [&str; 13] = [
    "speed",
    "lean",
    "steer",
    "lean_rate",
    "steer_rate",
    "duration",
    "rate",
    "steer_torque",
    "lean_torque",
    "controller",
    "rtol",
    "atol",
    "linear",
];

fn sim_work(request: Map<String, Value>, cancel: &AtomicBool) -> Result<Reply, ApiError> {
    let b = bicycle(&request)?;
    b.parameters.validate()?;
    let args: sim::SimArgs = arguments(&request, &SIM_OPTIONS, &["trajectory", "format"])?;
    limit(
        "samples (duration times rate)",
        sim::samples(&args),
        MAX_SAMPLES,
    )?;
    if sim::reads_files(&args) {
        return Err(ApiError::bad(
            "torque tables (csv:PATH) name files on the server: give the torque as a value or a signal",
        ));
    }
    let format = request
        .get("format")
        .and_then(Value::as_str)
        .unwrap_or("json");
    let control = bike_core::simulate::RunControl {
        cancel: Some(cancel),
        ..Default::default()
    };
    let run = sim::simulate(&b.parameters, &args, &control)?;
    match format {
        "mcap" => {
            let meta = std::collections::BTreeMap::from([(
                "options".to_string(),
                sim::options_json(&args).to_string(),
            )]);
            let bytes = bike_core::io::mcap::simulation_bytes(&run.bike, &run.run, meta)
                .map_err(|e| ApiError::bad(e.to_string()))?;
            Ok(Reply::File(
                bytes,
                "application/octet-stream",
                format!("{}.mcap", b.label),
            ))
        }
        "json" => {
            let mut v = sim::summary_json(&run.run, run.linear.as_ref());
            if request.get("trajectory") == Some(&Value::Bool(true)) {
                v["trajectory"] = sim::trajectory_json(&run.run, run.linear.as_ref());
            }
            Ok(Reply::Json(v))
        }
        other => Err(ApiError::bad(format!(
            "format `{other}` is not offered (json, mcap)"
        ))),
    }
}

/// `POST /api/turns`: `bike turns families --format json`.
pub async fn turns(state: State<Arc<AppState>>, body: Result<Bytes, BytesRejection>) -> Response {
    job(state.0, body, turns_work).await
}

fn turns_work(request: Map<String, Value>, cancel: &AtomicBool) -> Result<Reply, ApiError> {
    let b = bicycle(&request)?;
    b.parameters.validate()?;
    let args: turns::FamiliesArgs = arguments(&request, &["max_step", "min_points"], &[])?;
    limit(
        "min_points",
        turns::family_points(&args) as f64,
        MAX_FAMILY_POINTS as f64,
    )?;
    let (t, fams, _) = turns::families_of(&b.parameters, &args, Some(cancel))?;
    Ok(Reply::Json(turns::families_json(&b.parameters, &t, &fams)))
}

/// `POST /api/sweep`: `bike sweep --format json`.
pub async fn sweep(state: State<Arc<AppState>>, body: Result<Bytes, BytesRejection>) -> Response {
    job(state.0, body, sweep_work).await
}

fn sweep_work(request: Map<String, Value>, cancel: &AtomicBool) -> Result<Reply, ApiError> {
    let b = bicycle(&request)?;
    b.parameters.validate_linear()?;
    let args: sweep::SweepArgs = arguments(&request, &["vary", "speeds"], &[])?;
    limit(
        "bicycles times speeds",
        sweep::work(&args) as f64,
        MAX_SWEEP_WORK as f64,
    )?;
    let s = sweep::compute(&b, &args, Some(cancel), None)?;
    Ok(Reply::Json(sweep::json(&s)))
}

/// `POST /api/design`: the bicycle as the page shows it — its parameters (and TOML), its
/// dimensions where it has them, the whole-bicycle and front-assembly quantities, a side view
/// to scale, and what validation warns about.
pub async fn design(state: State<Arc<AppState>>, body: Result<Bytes, BytesRejection>) -> Response {
    job(state.0, body, design_work).await
}

/// Quick (one bicycle's quantities): not cancelled.
fn design_work(request: Map<String, Value>, _: &AtomicBool) -> Result<Reply, ApiError> {
    if let Some(key) = request.keys().find(|k| *k != "bicycle") {
        return Err(ApiError::bad(format!(
            "unknown option `{key}` (options: bicycle)"
        )));
    }
    let b = bicycle(&request)?;
    let warnings = b.parameters.validate_linear()?;
    bike_core::LinearModel::new(&b.parameters)?;
    let nonlinear = b.parameters.validate().err().map(|e| e.to_string());
    let side_view = match &b.design {
        Some(d) => bike_core::geometry::side_view::SideView::of_design(d)?,
        None => bike_core::geometry::side_view::SideView::of_parameters(&b.parameters),
    };
    let design = b.design.map(|d| {
        let mut v = serde_json::to_value(d).expect("a design serializes");
        v["trail"] = d.trail().into();
        v
    });
    Ok(Reply::Json(json!({
        "label": b.label,
        "bicycle": b.parameters.to_json_value(),
        "toml": b.parameters.to_toml_string(),
        "design": design,
        "design_toml": b.design.as_ref().map(|d| {
            bike_core::geometry::files::DesignFile::to_toml_string(d, Some(&b.label))
        }),
        "whole_bicycle": bike_core::parameters::WholeBicycle::from_benchmark(&b.parameters),
        "side_view": side_view,
        "warnings": warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
        "notes": b.notes.iter().map(|n| n.to_string()).collect::<Vec<_>>(),
        "nonlinear": nonlinear,
    })))
}

/// `POST /api/response`: at one speed, the transfer functions from the steer torque to lean
/// and steer with their frequency response (`"frequencies": "FROM:TO:POINTS"`, rad/s, log
/// spaced; default `0.1:100:200`) and the eigenvalues, eigenvectors (mode shapes) and modes
/// (`weave`, `capsize`, … as `bike eig` labels them).
pub async fn response(
    state: State<Arc<AppState>>,
    body: Result<Bytes, BytesRejection>,
) -> Response {
    job(state.0, body, response_work).await
}

/// Quick (one speed, at most [`MAX_FREQUENCIES`] frequencies): not cancelled.
fn response_work(request: Map<String, Value>, _: &AtomicBool) -> Result<Reply, ApiError> {
    if let Some(key) = request
        .keys()
        .find(|k| !["bicycle", "speed", "frequencies"].contains(&k.as_str()))
    {
        return Err(ApiError::bad(format!(
            "unknown option `{key}` (options: bicycle, speed, frequencies)"
        )));
    }
    let b = bicycle(&request)?;
    let model = bike_core::LinearModel::new(&b.parameters)?;
    let speed = match request.get("speed") {
        None => 5.0,
        Some(v) => v
            .as_f64()
            .ok_or_else(|| ApiError::bad(format!("speed must be a number, got {v}")))?,
    };
    if !speed.is_finite() {
        return Err(ApiError::bad(format!("speed must be finite, got {speed}")));
    }
    let spec = request
        .get("frequencies")
        .and_then(Value::as_str)
        .unwrap_or("0.1:100:200");
    let omegas = log_frequencies(spec)?;
    let eigen = model.eigen(speed)?;
    let modes = model.eigen_modes(speed)?;
    let pair = |z: bike_core::C64| [z.re, z.im];
    let response = model.steer_response(speed, &omegas);
    Ok(Reply::Json(json!({
        "speed": speed,
        "transfer_functions": model.transfer_functions(speed),
        "omega": omegas,
        "lean": response.iter().map(|r| pair(r.lean)).collect::<Vec<_>>(),
        "steer": response.iter().map(|r| pair(r.steer)).collect::<Vec<_>>(),
        "eigenvalues": eigen.values.iter().map(|l| pair(*l)).collect::<Vec<_>>(),
        "eigenvectors": eigen.vectors.iter().map(|v| v.iter().map(|z| pair(*z)).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "modes": modes,
    })))
}
