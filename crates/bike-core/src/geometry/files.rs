//! Design files: a bicycle by its dimensions, in TOML or JSON.
//!
//! The keys are [`Design`]'s field names (`wheelbase`, `head_angle`, `fork_offset`, …) and an
//! optional `name`; a file gives the dimensions a frame builder knows, and every dimension it
//! leaves out is the road-bike preset's ([`Design::road_bike`]). Angles (`head_angle`,
//! `seat_tube_angle`) are radians, or degrees written as text: `head_angle = "73deg"`.
//!
//! ```toml
//! name = "touring"
//! wheelbase = 1.06
//! head_angle = "71deg"
//! fork_offset = 0.05
//! rider_mass = 85.0
//! ```

use super::Design;
use crate::error::ParameterError;
use serde_json::{Map, Value};

/// The design fields that are angles, in radians (degrees with `deg` in files).
pub const DESIGN_ANGLES: [&str; 2] = ["head_angle", "seat_tube_angle"];

/// A design as read from a file: the design, its name, and the fields it left to the
/// road-bike preset.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignFile {
    /// The design.
    pub design: Design,
    /// The file's `name`, if any.
    pub name: Option<String>,
    /// The fields the file does not give, taken from the road-bike preset.
    pub defaulted: Vec<String>,
}

/// The field names of [`Design`], in declaration order.
pub fn design_fields() -> Vec<String> {
    match serde_json::to_value(Design::road_bike()) {
        Ok(Value::Object(map)) => map.keys().cloned().collect(),
        _ => Vec::new(),
    }
}

/// Whether a file's top-level keys describe a design rather than benchmark parameters: it
/// has a design field that is no benchmark key (`g` is both).
pub fn is_design(keys: &[String]) -> bool {
    let fields = design_fields();
    keys.iter()
        .any(|k| fields.contains(k) && !crate::parameters::PARAMETER_KEYS.contains(&k.as_str()))
}

impl DesignFile {
    /// A design from a file's top-level map (`name`, design fields; angles may be text with
    /// a unit), the missing fields from the road-bike preset. Not validated (the design's
    /// [`parameters`](Design::parameters) check it).
    pub fn from_map(map: &Map<String, Value>) -> Result<Self, ParameterError> {
        let Value::Object(mut full) =
            serde_json::to_value(Design::road_bike()).expect("a design serializes")
        else {
            unreachable!("a design is an object");
        };
        let mut name = None;
        let mut given = Vec::new();
        for (key, value) in map {
            if key == "name" {
                name = Some(match value {
                    Value::String(s) => s.clone(),
                    other => other.to_string(),
                });
                continue;
            }
            if !full.contains_key(key) {
                return Err(ParameterError::UnknownKey {
                    key: key.clone(),
                    location: " (not a design dimension)".into(),
                });
            }
            let value = match (DESIGN_ANGLES.contains(&key.as_str()), value) {
                (true, Value::String(text)) => {
                    let radians = crate::units::parse_angle(text).map_err(|_| {
                        ParameterError::NotANumber {
                            key: key.clone(),
                            value: format!(
                                "\"{text}\" (an angle: radians, or degrees as \"73deg\")"
                            ),
                            location: String::new(),
                        }
                    })?;
                    Value::from(radians)
                }
                (_, v) => v.clone(),
            };
            given.push(key.clone());
            full.insert(key.clone(), value);
        }
        let design: Design = serde_json::from_value(Value::Object(full.clone())).map_err(|e| {
            ParameterError::Syntax {
                format: "design",
                location: String::new(),
                message: e.to_string(),
            }
        })?;
        let defaulted = full
            .keys()
            .filter(|k| !given.contains(k))
            .cloned()
            .collect();
        Ok(DesignFile {
            design,
            name,
            defaulted,
        })
    }

    /// The design as TOML for people: every field, angles also shown in degrees.
    ///
    /// ```
    /// use bike_core::geometry::files::DesignFile;
    /// let text = DesignFile::to_toml_string(&bike_core::geometry::Design::road_bike(), None);
    /// assert!(text.contains("head_angle = 1.2740903539558606 # 73°"));
    /// ```
    pub fn to_toml_string(design: &Design, name: Option<&str>) -> String {
        let mut out = String::new();
        if let Some(n) = name {
            out.push_str(&format!("name = {}\n", toml::Value::String(n.to_string())));
        }
        if let Ok(Value::Object(map)) = serde_json::to_value(design) {
            for (k, v) in map {
                let shown = match &v {
                    Value::Number(n) => {
                        toml::Value::Float(n.as_f64().unwrap_or(f64::NAN)).to_string()
                    }
                    other => other.to_string(),
                };
                if DESIGN_ANGLES.contains(&k.as_str()) {
                    let deg = crate::units::degrees(v.as_f64().unwrap_or(f64::NAN));
                    out.push_str(&format!("{k} = {shown} # {deg}°\n"));
                } else {
                    out.push_str(&format!("{k} = {shown}\n"));
                }
            }
        }
        out
    }
}
