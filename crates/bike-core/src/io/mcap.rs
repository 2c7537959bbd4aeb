//! Simulations as MCAP files (Foxglove SDK, built on the `mcap` crate).
//!
//! Channels, with log times in nanoseconds of simulated time:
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

use crate::dynamics::NonlinearModel;
use crate::error::OutputError;
use crate::kinematics::{coordinate::*, pose};
use crate::simulate::Trajectory;
use foxglove::messages::{
    Color, CylinderPrimitive, FrameTransform, FrameTransforms, LinePrimitive, Point3, Pose,
    Quaternion, SceneEntity, SceneUpdate, SpherePrimitive, Timestamp, Vector3,
};
use foxglove::{ChannelBuilder, Context, McapWriter, PartialMetadata, Schema};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use serde_json::json;
use std::collections::BTreeMap;
use std::path::Path;

fn ns(t: f64) -> u64 {
    (t * 1e9).round().max(0.0) as u64
}

fn stamp(t: f64) -> Timestamp {
    let n = ns(t);
    Timestamp::new((n / 1_000_000_000) as u32, (n % 1_000_000_000) as u32)
}

fn quaternion(m: &Matrix3<f64>) -> Quaternion {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*m));
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

fn vec3(v: &nalgebra::Vector3<f64>) -> Vector3 {
    Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn transform(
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

fn object_schema(title: &str, properties: &[&str]) -> Vec<u8> {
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
fn write_atomically(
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
fn write_into<W: std::io::Write + std::io::Seek + Send + 'static>(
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
fn json_channel(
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

/// Write a simulated trajectory as an MCAP file at `path`, with `metadata` (for instance the
/// options and command line) added to the `bike` metadata record.
pub fn write_simulation(
    path: &Path,
    model: &NonlinearModel,
    run: &Trajectory,
    metadata: BTreeMap<String, String>,
) -> Result<(), OutputError> {
    write_atomically(path, |ctx, fail| {
        simulation_channels(ctx, fail, model, run, metadata)
    })
}

/// The MCAP file of [`write_simulation`] as bytes in memory (for a server to send).
pub fn simulation_bytes(
    model: &NonlinearModel,
    run: &Trajectory,
    metadata: BTreeMap<String, String>,
) -> Result<Vec<u8>, OutputError> {
    let fail = |e: &dyn std::fmt::Display| OutputError::Write {
        path: "(memory)".to_string(),
        source: std::io::Error::other(e.to_string()).into(),
    };
    write_into(std::io::Cursor::new(Vec::new()), &fail, |ctx, fail| {
        simulation_channels(ctx, fail, model, run, metadata)
    })
    .map(std::io::Cursor::into_inner)
}

/// The channels and messages of a simulated run; returns the `bike` metadata record.
fn simulation_channels(
    ctx: &std::sync::Arc<Context>,
    fail: &dyn Fn(&dyn std::fmt::Display) -> OutputError,
    model: &NonlinearModel,
    run: &Trajectory,
    metadata: BTreeMap<String, String>,
) -> Result<BTreeMap<String, String>, OutputError> {
    let channels = RunChannels::new(ctx, false).map_err(|e| fail(&e))?;
    log_scene(ctx, model).map_err(|e| fail(&e))?;
    channels.log(model, run, 0.0, None);
    let mut meta = metadata;
    meta.insert(
        "parameters".into(),
        model.parameters().to_json_value().to_string(),
    );
    meta.insert("end_reason".into(), format!("{:?}", run.end_reason));
    Ok(meta)
}

/// The channels of a run's samples: state, contact forces, inputs and the frames' poses.
struct RunChannels {
    state: std::sync::Arc<foxglove::RawChannel>,
    forces: std::sync::Arc<foxglove::RawChannel>,
    inputs: std::sync::Arc<foxglove::RawChannel>,
    tf: foxglove::Channel<FrameTransforms>,
}

impl RunChannels {
    /// The channels; the state's schema has the fields `orbit` and `orbit_time` too when
    /// `orbits` is set (see [`RunChannels::log`]).
    fn new(ctx: &std::sync::Arc<Context>, orbits: bool) -> Result<Self, foxglove::FoxgloveError> {
        let raw = |topic: &str, name: &str, props: &[&str]| {
            json_channel(ctx, topic, name, object_schema(name, props))
        };
        let state_fields: Vec<String> = std::iter::once("time".to_string())
            .chain(NAMES.iter().map(|n| n.to_string()))
            .chain(NAMES.iter().map(|n| format!("{n}_rate")))
            .chain(["speed".to_string(), "energy".to_string()])
            .chain(
                ["orbit", "orbit_time"]
                    .iter()
                    .filter(|_| orbits)
                    .map(|n| n.to_string()),
            )
            .collect();
        let state_refs: Vec<&str> = state_fields.iter().map(String::as_str).collect();
        Ok(RunChannels {
            state: raw("/bicycle/state", "bike.State", &state_refs)?,
            forces: raw(
                "/bicycle/contact_forces",
                "bike.ContactForces",
                &["time", "rear_force", "front_force"],
            )?,
            inputs: raw(
                "/bicycle/inputs",
                "bike.Inputs",
                &[
                    "time",
                    "lean_torque",
                    "steer_torque",
                    "drive_torque",
                    "lean_work",
                    "steer_work",
                    "drive_work",
                ],
            )?,
            tf: ChannelBuilder::new("/tf")
                .context(ctx)
                .build::<FrameTransforms>(),
        })
    }

    /// Log every sample of `run` at its time plus `offset`, s (the `time` fields too); with
    /// `orbit`, each state message also holds that index as `orbit` and the run's own time as
    /// `orbit_time`.
    fn log(&self, model: &NonlinearModel, run: &Trajectory, offset: f64, orbit: Option<usize>) {
        let geo = model.geometry();
        let zero = nalgebra::Vector3::zeros();
        let flip = crate::kinematics::rot_x(std::f64::consts::PI);
        for (i, &run_time) in run.time.iter().enumerate() {
            let t = run_time + offset;
            let (q, u) = (&run.q[i], &run.u[i]);
            let meta = PartialMetadata {
                log_time: Some(ns(t)),
            };
            let mut s = serde_json::Map::new();
            s.insert("time".into(), json!(t));
            for k in 0..8 {
                s.insert(NAMES[k].into(), json!(q[k]));
                s.insert(format!("{}_rate", NAMES[k]), json!(u[k]));
            }
            s.insert("speed".into(), json!(run.speed[i]));
            s.insert("energy".into(), json!(run.energy[i]));
            if let Some(index) = orbit {
                s.insert("orbit".into(), json!(index));
                s.insert("orbit_time".into(), json!(run_time));
            }
            self.state
                .log_with_meta(&serde_json::to_vec(&s).expect("finite JSON"), meta);
            if let Some(f) = run.contact_forces.get(i) {
                let m = json!({"time": t, "rear_force": f.rear, "front_force": f.front});
                self.forces
                    .log_with_meta(&serde_json::to_vec(&m).expect("finite JSON"), meta);
            }
            if let Some(tau) = run.inputs.get(i) {
                let m = json!({"time": t, "lean_torque": tau[0], "steer_torque": tau[1],
                               "drive_torque": tau[2]});
                let mut m = m;
                if let Some(w) = run.work.get(i) {
                    m["lean_work"] = json!(w[0]);
                    m["steer_work"] = json!(w[1]);
                    m["drive_work"] = json!(w[2]);
                }
                self.inputs
                    .log_with_meta(&serde_json::to_vec(&m).expect("finite JSON"), meta);
            }
            let x = pose(geo, q);
            let wheel_offset = geo.front_centre - geo.steer_point;
            self.tf.log_with_time(
                &FrameTransforms {
                    transforms: vec![
                        transform(t, "world", "ground", &zero, &flip),
                        transform(t, "ground", "rear_frame", &x.rear_centre, &x.rear_frame),
                        transform(t, "ground", "front_frame", &x.steer_point, &x.front_frame),
                        transform(
                            t,
                            "rear_frame",
                            "rear_wheel",
                            &zero,
                            &crate::kinematics::rot_y(q[REAR_WHEEL]),
                        ),
                        transform(
                            t,
                            "front_frame",
                            "front_wheel",
                            &wheel_offset,
                            &crate::kinematics::rot_y(q[FRONT_WHEEL]),
                        ),
                    ],
                },
                ns(t),
            );
        }
    }
}

/// The `/scene` channel and its one message at time zero: wheels as cylinders, frames as
/// lines, mass centres as spheres, each locked to its body's frame.
fn log_scene(
    ctx: &std::sync::Arc<Context>,
    model: &NonlinearModel,
) -> Result<(), foxglove::FoxgloveError> {
    let scene = ChannelBuilder::new("/scene")
        .context(ctx)
        .build::<SceneUpdate>();
    let geo = model.geometry();
    let p = model.parameters();
    // The scene, locked to the body frames.
    let grey = Color {
        r: 0.2,
        g: 0.2,
        b: 0.2,
        a: 1.0,
    };
    let blue = Color {
        r: 0.12,
        g: 0.47,
        b: 0.71,
        a: 1.0,
    };
    let red = Color {
        r: 0.84,
        g: 0.15,
        b: 0.16,
        a: 1.0,
    };
    let axle_to_y = quaternion(&crate::kinematics::rot_x(std::f64::consts::FRAC_PI_2));
    let wheel = |frame: &str, radius: f64| SceneEntity {
        timestamp: Some(stamp(0.0)),
        frame_id: frame.into(),
        id: frame.into(),
        frame_locked: true,
        cylinders: vec![CylinderPrimitive {
            pose: Some(Pose {
                position: Some(Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                }),
                orientation: Some(axle_to_y),
            }),
            size: Some(Vector3 {
                x: 2.0 * radius,
                y: 2.0 * radius,
                z: 0.03,
            }),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: Some(grey),
        }],
        ..Default::default()
    };
    let point = |v: nalgebra::Vector3<f64>| Point3 {
        x: v.x,
        y: v.y,
        z: v.z,
    };
    let line = |points: Vec<Point3>, color: &Color| LinePrimitive {
        r#type: 0, // line strip
        pose: Some(Pose {
            position: Some(Vector3 {
                x: 0.0,
                y: 0.0,
                z: 0.0,
            }),
            orientation: Some(Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            }),
        }),
        thickness: 0.03,
        scale_invariant: false,
        points,
        color: Some(*color),
        ..Default::default()
    };
    let sphere = |at: nalgebra::Vector3<f64>, d: f64, color: &Color| SpherePrimitive {
        pose: Some(Pose {
            position: Some(vec3(&at)),
            orientation: Some(Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            }),
        }),
        size: Some(Vector3 { x: d, y: d, z: d }),
        color: Some(*color),
    };
    // Rear frame points relative to the rear hub; front frame points relative to the steer point.
    let head = geo.steer_point - geo.steer_axis * (0.9 * (p.rF + p.rR));
    let rear_b = geo.rear_frame_centre - geo.rear_centre;
    let rear_head = head - geo.rear_centre;
    let front_head = head - geo.steer_point;
    let front_hub = geo.front_centre - geo.steer_point;
    let front_h = geo.front_frame_centre - geo.steer_point;
    let zero = nalgebra::Vector3::zeros();
    let rear_frame = SceneEntity {
        timestamp: Some(stamp(0.0)),
        frame_id: "rear_frame".into(),
        id: "rear_frame".into(),
        frame_locked: true,
        lines: vec![line(
            vec![point(zero), point(rear_b), point(rear_head), point(zero)],
            &blue,
        )],
        spheres: vec![sphere(rear_b, 0.25, &blue)],
        ..Default::default()
    };
    let front_frame = SceneEntity {
        timestamp: Some(stamp(0.0)),
        frame_id: "front_frame".into(),
        id: "front_frame".into(),
        frame_locked: true,
        lines: vec![line(vec![point(front_head), point(front_hub)], &red)],
        spheres: vec![sphere(front_h, 0.08, &red)],
        ..Default::default()
    };
    scene.log_with_time(
        &SceneUpdate {
            deletions: vec![],
            entities: vec![
                wheel("rear_wheel", p.rR),
                wheel("front_wheel", p.rF),
                rear_frame,
                front_frame,
            ],
        },
        0u64,
    );
    Ok(())
}

/// The pause between two orbits played in an MCAP file of [`write_orbits`], s.
pub const ORBIT_PAUSE: f64 = 0.5;

/// Write a branch of periodic orbits as an MCAP file at `path`:
/// - `/orbits/hopf` (JSON, schema `bike.HopfPoint`), once at time zero: the Hopf point the
///   branch is born at (every field of [`HopfPoint`](crate::hopf::HopfPoint));
/// - `/orbits/branch` (JSON, `bike.PeriodicOrbit`), one message per orbit of `orbits`, logged
///   at successive nanoseconds from zero so that Foxglove's plot panel can draw any field
///   against any other: `index`, `period`, `energy`, `mean_speed`, `lean_amplitude`,
///   `steer_amplitude`, `unfolding`, `stable`, `floquet_multipliers` (`[re, im]` pairs),
///   `state` and `speed`;
/// - one period of each orbit of `periods` (pairs of an index into `orbits` and the run, for
///   instance [`PeriodicOrbit::one_period`](crate::periodic::PeriodicOrbit::one_period)),
///   played one after another in the order given: the channels of [`write_simulation`]
///   (`/bicycle/state`, `/bicycle/contact_forces`, `/tf`, `/scene`), the state with two more
///   fields, `orbit` (the index) and `orbit_time` (s since the orbit's start; `time` runs on
///   through the file), and `/orbits/orbit` (`bike.PeriodicOrbit`), the orbit's message of
///   `/orbits/branch` logged at its start with `start_time`, s. Each period starts at the
///   origin with zero yaw, [`ORBIT_PAUSE`] after the end of the one before.
///
/// A metadata record `bike` holds the parameters, `metadata` and the version.
pub fn write_orbits(
    path: &Path,
    model: &NonlinearModel,
    hopf: &crate::hopf::HopfPoint,
    orbits: &[crate::periodic::PeriodicOrbit],
    periods: &[(usize, Trajectory)],
    metadata: BTreeMap<String, String>,
) -> Result<(), OutputError> {
    if let Some((index, _)) = periods.iter().find(|(i, _)| *i >= orbits.len()) {
        return Err(OutputError::Write {
            path: path.display().to_string(),
            source: std::io::Error::other(format!(
                "orbit {index} to play is not among the {} orbits of the branch",
                orbits.len()
            ))
            .into(),
        });
    }
    write_atomically(path, |ctx, fail| {
        let to_vec = |v: &serde_json::Value| serde_json::to_vec(v).expect("finite JSON");
        let number = json!({"type": "number"});
        let pairs = json!({"type": "array", "items": {"type": "array", "items": number}});
        let mut hopf_props = serde_json::Map::new();
        for key in [
            "speed",
            "frequency",
            "period",
            "energy",
            "first_lyapunov_coefficient",
            "lean_amplitude_per_sqrt_alpha",
        ] {
            hopf_props.insert(key.into(), number.clone());
        }
        hopf_props.insert("handlebar".into(), json!({"type": "string"}));
        hopf_props.insert("criticality".into(), json!({"type": "string"}));
        hopf_props.insert("eigenvector".into(), pairs.clone());
        let hopf_schema =
            json!({"title": "bike.HopfPoint", "type": "object", "properties": hopf_props});
        let mut orbit_props = serde_json::Map::new();
        for key in [
            "period",
            "energy",
            "mean_speed",
            "lean_amplitude",
            "steer_amplitude",
            "unfolding",
            "speed",
            "start_time",
        ] {
            orbit_props.insert(key.into(), number.clone());
        }
        orbit_props.insert("index".into(), json!({"type": "integer"}));
        orbit_props.insert("stable".into(), json!({"type": "boolean"}));
        orbit_props.insert("floquet_multipliers".into(), pairs);
        orbit_props.insert(
            "state".into(),
            json!({"type": "array", "items": number, "minItems": 5, "maxItems": 5}),
        );
        let orbit_schema = to_vec(
            &json!({"title": "bike.PeriodicOrbit", "type": "object", "properties": orbit_props}),
        );
        let hopf_channel =
            json_channel(ctx, "/orbits/hopf", "bike.HopfPoint", to_vec(&hopf_schema))
                .map_err(|e| fail(&e))?;
        let branch_channel = json_channel(
            ctx,
            "/orbits/branch",
            "bike.PeriodicOrbit",
            orbit_schema.clone(),
        )
        .map_err(|e| fail(&e))?;
        let orbit_channel = json_channel(ctx, "/orbits/orbit", "bike.PeriodicOrbit", orbit_schema)
            .map_err(|e| fail(&e))?;
        let run_channels = RunChannels::new(ctx, true).map_err(|e| fail(&e))?;
        log_scene(ctx, model).map_err(|e| fail(&e))?;
        let at = |t: u64| PartialMetadata { log_time: Some(t) };
        hopf_channel.log_with_meta(
            &to_vec(&serde_json::to_value(hopf).expect("serializable")),
            at(0),
        );
        let summary = |i: usize| {
            let o = &orbits[i];
            json!({
                "index": i,
                "period": o.period,
                "energy": o.energy,
                "mean_speed": o.mean_speed,
                "lean_amplitude": o.lean_amplitude,
                "steer_amplitude": o.steer_amplitude,
                "unfolding": o.unfolding,
                "stable": o.stable,
                "floquet_multipliers": o.floquet_multipliers,
                "state": o.state,
                "speed": o.speed,
            })
        };
        for i in 0..orbits.len() {
            branch_channel.log_with_meta(&to_vec(&summary(i)), at(i as u64));
        }
        let mut offset = 0.0;
        for (index, run) in periods {
            let mut m = summary(*index);
            m["start_time"] = json!(offset);
            orbit_channel.log_with_meta(&to_vec(&m), at(ns(offset)));
            run_channels.log(model, run, offset, Some(*index));
            offset += run.time.last().copied().unwrap_or(0.0) + ORBIT_PAUSE;
        }
        let mut meta = metadata;
        meta.insert(
            "parameters".into(),
            model.parameters().to_json_value().to_string(),
        );
        meta.insert("orbits".into(), orbits.len().to_string());
        Ok(meta)
    })
}

/// Write hands-free steady-turn families as an MCAP file at `path`:
/// - `/steady/families` (JSON, schema `bike.SteadyFamily`), one message per family: `label`,
///   `handlebar`, `ends` (label, reason, lean, steer, speed, radius), `special_points`, and the
///   number of points;
/// - `/steady/points` (JSON, `bike.SteadyPoint`), one message per point, logged at successive
///   nanoseconds so that Foxglove's plot panel can draw any field against any other: `family`,
///   `index`, and every field of [`SteadyTurn`](crate::steady::SteadyTurn) (eigenvalues as
///   `[re, im]` pairs; infinite radii, which JSON cannot hold, as `null`).
///
/// A metadata record `bike` holds the parameters, gravity, `metadata` and the version.
pub fn write_steady_families(
    path: &Path,
    turns: &crate::steady::SteadyTurns,
    families: &[crate::steady::Family],
    metadata: BTreeMap<String, String>,
) -> Result<(), OutputError> {
    write_atomically(path, |ctx, fail| {
        let family_schema = json!({
            "title": "bike.SteadyFamily",
            "type": "object",
            "properties": {
                "label": {"type": "string"},
                "handlebar": {"type": "string"},
                "points": {"type": "integer"},
                "ends": {"type": "array", "items": {"type": "object"}},
                "special_points": {"type": "array", "items": {"type": "object"}},
            }
        });
        let number = json!({"type": "number"});
        let mut point_props = serde_json::Map::new();
        for key in [
            "lean",
            "steer",
            "pitch",
            "yaw_rate",
            "rear_wheel_rate",
            "front_wheel_rate",
            "speed",
            "front_contact_speed",
            "radius_rear_contact",
            "radius_rear_wheel_centre",
            "radius_front_contact",
            "lean_torque",
            "steer_torque",
        ] {
            point_props.insert(key.into(), number.clone());
        }
        point_props.insert("family".into(), json!({"type": "string"}));
        point_props.insert("index".into(), json!({"type": "integer"}));
        point_props.insert("handlebar".into(), json!({"type": "string"}));
        point_props.insert("stable".into(), json!({"type": "boolean"}));
        point_props.insert(
            "eigenvalues".into(),
            json!({"type": "array", "items": {"type": "array", "items": number}}),
        );
        point_props.insert("friction".into(), json!({"type": "array", "items": number}));
        point_props.insert("contact_forces".into(), json!({"type": "object"}));
        let point_schema =
            json!({"title": "bike.SteadyPoint", "type": "object", "properties": point_props});
        let to_vec = |v: &serde_json::Value| serde_json::to_vec(v).expect("finite JSON");
        let fam_channel = json_channel(
            ctx,
            "/steady/families",
            "bike.SteadyFamily",
            to_vec(&family_schema),
        )
        .map_err(|e| fail(&e))?;
        let point_channel = json_channel(
            ctx,
            "/steady/points",
            "bike.SteadyPoint",
            to_vec(&point_schema),
        )
        .map_err(|e| fail(&e))?;
        let mut clock = 0u64;
        for (k, f) in families.iter().enumerate() {
            let message = json!({
                "label": f.label,
                "handlebar": f.handlebar,
                "points": f.points.len(),
                "ends": f.ends,
                "special_points": f.special_points,
            });
            fam_channel.log_with_meta(
                &to_vec(&message),
                PartialMetadata {
                    log_time: Some(k as u64),
                },
            );
            for (i, t) in f.points.iter().enumerate() {
                let mut m = serde_json::to_value(t).expect("serializable");
                m["family"] = json!(f.label);
                m["index"] = json!(i);
                point_channel.log_with_meta(
                    &to_vec(&m),
                    PartialMetadata {
                        log_time: Some(clock),
                    },
                );
                clock += 1;
            }
        }
        let mut meta = metadata;
        meta.insert(
            "parameters".into(),
            turns.parameters().to_json_value().to_string(),
        );
        meta.insert("gravity".into(), turns.gravity().to_string());
        Ok(meta)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Inputs, Parameters, ReducedState, SimOptions};

    /// The MCAP bytes made in memory are the file written to disk, byte for byte.
    #[test]
    fn bytes_in_memory_equal_the_file() {
        let p = Parameters::benchmark();
        let model = NonlinearModel::new(&p).unwrap();
        let start = ReducedState {
            lean_rate: 0.5,
            ..ReducedState::rolling(4.6, p.rR)
        };
        let opts = SimOptions {
            duration: 0.5,
            ..Default::default()
        };
        let run = model.simulate(&start, &Inputs::default(), &opts).unwrap();
        let meta = BTreeMap::from([("options".to_string(), "test".to_string())]);
        let bytes = simulation_bytes(&model, &run, meta.clone()).unwrap();
        let path = std::env::temp_dir().join(format!("bike-mcap-{}.mcap", std::process::id()));
        write_simulation(&path, &model, &run, meta).unwrap();
        let file = std::fs::read(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert!(bytes.starts_with(b"\x89MCAP0\r\n"));
        assert_eq!(bytes, file);
    }
}
