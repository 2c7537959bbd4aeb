//! Simulations, branches of periodic orbits and steady-turn families as MCAP files (Foxglove
//! SDK, built on the `mcap` crate): [`write_simulation`] (and [`simulation_bytes`]),
//! [`write_orbits`] and [`write_steady_families`], each in a file of its own on the channel and
//! file helpers here.
//!
//! A simulation's channels, with log times in nanoseconds of simulated time:
//! - `/bicycle/state` (JSON, schema `bike.State`): time, every coordinate and rate, forward
//!   speed, energy;
//! - `/bicycle/contact_forces` (JSON, `bike.ContactForces`): forces of the ground on the
//!   wheels, N, inertial axes (x forward, y right, z down);
//! - `/bicycle/inputs` (JSON, `bike.Inputs`): lean, steer and drive torques, N m, and the
//!   work they have done since the start, J;
//! - `/tf` (`foxglove.FrameTransforms`): `world` (z up) → `ground` (our inertial axes, z down)
//!   → `rear_frame`, `front_frame` → `rear_wheel`, `front_wheel`;
//! - `/scene` (`foxglove.SceneUpdate`, once): wheels as cylinders, frames as lines, mass
//!   centres as spheres, all locked to their frames.
//!
//! A metadata record `bike` holds the parameters, the options and the tool version. The file
//! is written whole or not at all ([`super::output`]).

mod orbits;
mod simulation;
mod steady;

pub use orbits::{ORBIT_PAUSE, write_orbits};
pub use simulation::{simulation_bytes, write_simulation};
pub use steady::write_steady_families;

use crate::error::OutputError;
use foxglove::messages::{FrameTransform, Quaternion, Timestamp, Vector3};
use foxglove::{ChannelBuilder, Context, McapWriter, Schema};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use serde_json::json;
use std::collections::BTreeMap;
use std::path::Path;

pub(super) fn ns(t: f64) -> u64 {
    (t * 1e9).round().max(0.0) as u64
}

pub(super) fn stamp(t: f64) -> Timestamp {
    let n = ns(t);
    Timestamp::new((n / 1_000_000_000) as u32, (n % 1_000_000_000) as u32)
}

pub(super) fn quaternion(m: &Matrix3<f64>) -> Quaternion {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*m));
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

pub(super) fn vec3(v: &nalgebra::Vector3<f64>) -> Vector3 {
    Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

pub(super) fn transform(
    t: f64,
    parent: &str,
    child: &str,
    p: &nalgebra::Vector3<f64>,
    r: &Matrix3<f64>,
) -> FrameTransform {
    FrameTransform {
        timestamp: Some(stamp(t)),
        parent_frame_id: parent.into(),
        child_frame_id: child.into(),
        translation: Some(vec3(p)),
        rotation: Some(quaternion(r)),
    }
}

pub(super) fn object_schema(title: &str, properties: &[&str]) -> Vec<u8> {
    let props: serde_json::Map<String, serde_json::Value> = properties
        .iter()
        .map(|p| {
            let kind = if p.ends_with("force") {
                json!({"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3})
            } else {
                json!({"type": "number"})
            };
            (p.to_string(), kind)
        })
        .collect();
    serde_json::to_vec(&json!({"title": title, "type": "object", "properties": props}))
        .expect("schema")
}

/// Write an MCAP file at `path` ([`super::output::write_with`]: whole or not at all): `body`
/// builds its channels on the context and logs, and returns the `bike` metadata record.
pub(super) fn write_atomically(
    path: &Path,
    body: impl FnOnce(
        &std::sync::Arc<Context>,
        &dyn Fn(&dyn std::fmt::Display) -> OutputError,
    ) -> Result<BTreeMap<String, String>, OutputError>,
) -> Result<(), OutputError> {
    let fail = |e: &dyn std::fmt::Display| OutputError::Write {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()).into(),
    };
    let mut inner = None;
    let written = super::output::write_with(path, |tmp| {
        let result = std::fs::File::create(tmp)
            .map_err(|e| fail(&e))
            .and_then(|file| write_into(std::io::BufWriter::new(file), &fail, body))
            .map(|_| ());
        // Keep the body's own error (it names what failed) rather than a wrapped copy.
        result.map_err(|e| {
            let text = e.to_string();
            inner = Some(e);
            text
        })
    });
    match (written, inner) {
        (Err(_), Some(e)) => Err(e),
        (result, _) => result,
    }
}

/// Write an MCAP stream into `writer`: `body` builds its channels on the context and logs,
/// and returns the `bike` metadata record (the version is added). Returns the writer.
pub(super) fn write_into<W: std::io::Write + std::io::Seek + Send + 'static>(
    writer: W,
    fail: &dyn Fn(&dyn std::fmt::Display) -> OutputError,
    body: impl FnOnce(
        &std::sync::Arc<Context>,
        &dyn Fn(&dyn std::fmt::Display) -> OutputError,
    ) -> Result<BTreeMap<String, String>, OutputError>,
) -> Result<W, OutputError> {
    let ctx = Context::new();
    let handle = McapWriter::new()
        .context(&ctx)
        .create(writer)
        .map_err(|e| fail(&e))?;
    let mut meta = body(&ctx, fail)?;
    meta.insert("version".into(), env!("CARGO_PKG_VERSION").into());
    handle.write_metadata("bike", meta).map_err(|e| fail(&e))?;
    handle.close().map_err(|e| fail(&e))
}

/// A JSON channel with a JSON schema.
pub(super) fn json_channel(
    ctx: &std::sync::Arc<Context>,
    topic: &str,
    name: &str,
    schema: Vec<u8>,
) -> Result<std::sync::Arc<foxglove::RawChannel>, foxglove::FoxgloveError> {
    ChannelBuilder::new(topic)
        .context(ctx)
        .message_encoding("json")
        .schema(Schema::new(name, "jsonschema", schema))
        .build_raw()
}
