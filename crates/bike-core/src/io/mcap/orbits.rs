//! A branch of periodic orbits as MCAP channels, with one period of some of its orbits played
//! one after another.

use super::simulation::{RunChannels, log_scene};
use super::{json_channel, ns, write_atomically};
use crate::dynamics::NonlinearModel;
use crate::error::OutputError;
use crate::simulate::Trajectory;
use foxglove::PartialMetadata;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::Path;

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
///   played one after another in the order given: the channels of [`write_simulation`](super::write_simulation)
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
