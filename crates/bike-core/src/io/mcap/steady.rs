//! Hands-free steady-turn families as MCAP channels.

use super::{json_channel, write_atomically};
use crate::error::OutputError;
use foxglove::PartialMetadata;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::Path;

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
    families: &[crate::steady::TurnFamily],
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
