//! A simulated run as MCAP channels: state, contact forces, inputs, the frames' poses and a
//! 3-D scene of the bicycle.

use super::{
    json_channel, ns, object_schema, quaternion, stamp, transform, vec3, write_atomically,
    write_into,
};
use crate::dynamics::NonlinearModel;
use crate::error::OutputError;
use crate::kinematics::{coordinate::*, pose};
use crate::simulate::Trajectory;
use foxglove::messages::{
    Color, CylinderPrimitive, FrameTransforms, LinePrimitive, Point3, Pose, Quaternion,
    SceneEntity, SceneUpdate, SpherePrimitive, Vector3,
};
use foxglove::{ChannelBuilder, Context, PartialMetadata};
use serde_json::json;
use std::collections::BTreeMap;
use std::path::Path;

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
pub(super) fn simulation_channels(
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
pub(super) struct RunChannels {
    state: std::sync::Arc<foxglove::RawChannel>,
    forces: std::sync::Arc<foxglove::RawChannel>,
    inputs: std::sync::Arc<foxglove::RawChannel>,
    tf: foxglove::Channel<FrameTransforms>,
}

impl RunChannels {
    /// The channels; the state's schema has the fields `orbit` and `orbit_time` too when
    /// `orbits` is set (see [`RunChannels::log`]).
    pub(super) fn new(
        ctx: &std::sync::Arc<Context>,
        orbits: bool,
    ) -> Result<Self, foxglove::FoxgloveError> {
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
    pub(super) fn log(
        &self,
        model: &NonlinearModel,
        run: &Trajectory,
        offset: f64,
        orbit: Option<usize>,
    ) {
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
pub(super) fn log_scene(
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
