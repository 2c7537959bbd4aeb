//! The bicycles a user names: presets, parameter files and design files.
//!
//! [`resolve`] takes what a `--bicycle` argument or a script gives: a preset name
//! ([`PRESETS`]), a parameter file ([`ParameterFile::read`]: TOML, JSON, YAML or
//! BicycleParameters text) or a design file (a bicycle by its dimensions,
//! [`geometry::files`](crate::geometry::files)). A bicycle built from its geometry keeps its
//! [`Design`], so sweeps can vary its dimensions.
//!
//! ```
//! let b = bike_core::bicycles::resolve("road-bike")?;
//! assert!(b.design.is_some() && b.label == "road-bike");
//! let b = bike_core::bicycles::resolve("benchmark")?;
//! assert_eq!(b.parameters, bike_core::Parameters::benchmark());
//! # Ok::<(), bike_core::ParameterError>(())
//! ```

use crate::bench::{BenchMeasurements, Source, Uncertainty};
use crate::error::ParameterError;
use crate::geometry::Design;
use crate::geometry::files::{DesignFile, is_design};
use crate::parameters::{FileFormat, FileNote, ParameterFile, Parameters};
use crate::rider::{Rider, SeatedRider};
use std::path::Path;

/// Names accepted by [`preset`] and [`resolve`].
pub const PRESETS: [&str; 4] = [
    "benchmark",
    "road-bike",
    "two-mass-skate",
    "projection-method",
];

/// A named bicycle: its parameters (not validated), the design it was built from where it
/// was, what its file set aside, and a label for titles.
#[derive(Debug, Clone, PartialEq)]
pub struct Bicycle {
    /// The benchmark parameters.
    pub parameters: Parameters,
    /// The dimensions it was built from (the road-bike preset, design files).
    pub design: Option<Design>,
    /// What its file set aside or converted.
    pub notes: Vec<FileNote>,
    /// Its name for people: the parameters' `name`, else the preset or file name.
    pub label: String,
    /// What its parameters' uncertainty rests on, where its file gives one: bench
    /// measurements with their standard deviations, or the parameters' own.
    pub uncertainty: Option<Uncertainty>,
}

impl Bicycle {
    /// This bicycle with `rider` seated on it and added to its rear frame
    /// ([`Rider::seat_on_parameters`]), and the seating. Only a bicycle from bench
    /// measurements (BicycleParameters' `<Name>Measured.txt`) has the seat, handlebar and
    /// bottom bracket measurements a rider is seated with; its uncertainty is carried
    /// through the composite, the rider exact. The label becomes `"<bicycle> with <rider>"`.
    pub fn with_rider(&self, rider: &Rider) -> Result<(Bicycle, SeatedRider), ParameterError> {
        let bench = match self.uncertainty.as_ref().map(|u| &u.source) {
            Some(Source::Bench(bench)) => bench,
            _ => {
                return Err(ParameterError::Seating {
                    reason: format!(
                        "the bicycle `{}` has no bench measurements: only a BicycleParameters \
                         bench file (`<Name>Measured.txt`) gives the seat, handlebar and \
                         bottom bracket measurements (`lcs`, `hbb`, `lsp`, `lst`, `lamst`, \
                         `whb`, `LhbR`, `LhbF`) a rider is seated with",
                        self.label
                    ),
                });
            }
        };
        let seated = rider.seat_on_parameters(bench, &self.parameters)?;
        let uncertainty = self
            .uncertainty
            .as_ref()
            .map(|u| u.with_rear_frame_addition(&self.parameters, &seated.body));
        let bicycle = Bicycle {
            parameters: seated.parameters.clone(),
            design: None,
            notes: self.notes.clone(),
            label: format!("{} with {}", self.label, rider.label),
            uncertainty,
        };
        Ok((bicycle, seated))
    }
}

/// A preset by name: the parameter sets [`Parameters::benchmark`],
/// [`Parameters::two_mass_skate`] and [`Parameters::projection_method`], and the
/// `road-bike` built by the geometric model ([`Design::road_bike`]).
pub fn preset(name: &str) -> Option<Bicycle> {
    let (parameters, design) = match name {
        "road-bike" => {
            let d = Design::preset(name)?;
            // Valid by construction (tested).
            (d.parameters(Some(name.to_string())).ok()?, Some(d))
        }
        _ => (Parameters::preset(name)?, None),
    };
    Some(Bicycle {
        parameters,
        design,
        notes: Vec::new(),
        label: name.to_string(),
        uncertainty: None,
    })
}

/// A preset name or the path of a parameter or design file; not validated (a design is
/// checked as it is built). An unknown name that is no file is an error listing the presets.
pub fn resolve(name: &str) -> Result<Bicycle, ParameterError> {
    if let Some(b) = preset(name) {
        return Ok(b);
    }
    let path = Path::new(name);
    if !path.exists() {
        return Err(ParameterError::UnknownBicycle {
            name: name.to_string(),
            presets: PRESETS.join(", "),
        });
    }
    read(path)
}

/// A parameter or design file (never a preset name); not validated.
pub fn read(path: impl AsRef<Path>) -> Result<Bicycle, ParameterError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| ParameterError::Io {
        path: path.display().to_string(),
        source: e.into(),
    })?;
    from_text(path, &text)
}

/// A parameter or design file's contents, `text`, read as the file `name` would be (its
/// extension gives the format; its stem names the bicycle if the file does not), in memory.
pub fn from_text(name: impl AsRef<Path>, text: &str) -> Result<Bicycle, ParameterError> {
    let path = name.as_ref();
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    if let Some(file) = design_of(path, text)? {
        let label = file.name.clone().unwrap_or(stem);
        let parameters = file.design.parameters(Some(label.clone()))?;
        let mut notes = vec![FileNote::Converted {
            from: "geometric design",
        }];
        if !file.defaulted.is_empty() {
            notes.push(FileNote::Defaulted {
                keys: file.defaulted,
                from: "road-bike",
            });
        }
        return Ok(Bicycle {
            parameters,
            design: Some(file.design),
            notes,
            label,
            uncertainty: None,
        });
    }
    if matches!(
        FileFormat::from_path(path),
        Some(FileFormat::BicycleParametersText) | None
    ) && BenchMeasurements::looks_measured(text)
    {
        return from_bench(&stem, text);
    }
    let file = ParameterFile::from_text(path, text)?;
    let label = file.parameters.name.clone().unwrap_or(stem);
    let uncertainty = file
        .sigma
        .map(|s| Uncertainty::stated(&file.parameters, &s))
        .transpose()?;
    Ok(Bicycle {
        parameters: file.parameters,
        design: None,
        notes: file.notes,
        label,
        uncertainty,
    })
}

/// A bicycle from a bench measurement file (BicycleParameters' `<Name>Measured.txt`), named
/// after the file without its `Measured` suffix, with the measurements' uncertainty.
fn from_bench(stem: &str, text: &str) -> Result<Bicycle, ParameterError> {
    let bench = BenchMeasurements::parse(text)?;
    let label = match stem.strip_suffix("Measured") {
        Some(s) if !s.is_empty() => s.to_string(),
        _ => stem.to_string(),
    };
    let parameters = Parameters::from_values(bench.nominal()?, Some(label.clone()));
    let uncertainty = Uncertainty::from_bench(&bench)?;
    Ok(Bicycle {
        parameters,
        design: None,
        notes: vec![FileNote::Measured {
            measurements: bench.measurements.len(),
            uncertain: uncertainty.inputs.len(),
        }],
        label,
        uncertainty: Some(uncertainty),
    })
}

/// A design file's contents, or `None` for a file that holds no design (wrong format, or
/// benchmark keys).
fn design_of(path: &Path, text: &str) -> Result<Option<DesignFile>, ParameterError> {
    let format = FileFormat::from_path(path);
    if !matches!(format, Some(FileFormat::Toml | FileFormat::Json) | None) {
        return Ok(None);
    }
    let map = match format {
        Some(FileFormat::Json) => serde_json::from_str::<serde_json::Value>(text).ok(),
        _ => toml::from_str::<serde_json::Value>(text)
            .ok()
            .or_else(|| serde_json::from_str::<serde_json::Value>(text).ok()),
    };
    match map {
        Some(serde_json::Value::Object(map)) => design_map(&map),
        _ => Ok(None),
    }
}

/// A design from a map of design fields, or `None` when the map holds none.
fn design_map(
    map: &serde_json::Map<String, serde_json::Value>,
) -> Result<Option<DesignFile>, ParameterError> {
    let keys: Vec<String> = map.keys().cloned().collect();
    if !is_design(&keys) {
        return Ok(None);
    }
    DesignFile::from_map(map).map(Some)
}

/// A bicycle named in JSON, as the explorer's API takes it: a preset name
/// (`"benchmark"`; never a path), the benchmark keys (`{"w": 1.02, …}`), a design over a
/// preset (`{"base": "road-bike", "design": {"head_angle": "71deg", …}, "set": {"trail":
/// 0.05}}`: the design file's fields, then the geometric names of
/// [`DESIGN_KEYS`](crate::DESIGN_KEYS) set as sweeps set them), or a file's contents
/// (`{"file": {"name": "mine.txt", "text": "…"}}`). Not validated.
///
/// ```
/// use serde_json::json;
/// let b = bike_core::bicycles::from_spec(&json!("road-bike"))?;
/// let d = bike_core::bicycles::from_spec(&json!({"base": "road-bike", "design": {"head_angle": "72deg"}}))?;
/// assert!(d.design.unwrap().head_angle < b.design.unwrap().head_angle);
/// assert!(bike_core::bicycles::from_spec(&json!("/etc/passwd")).is_err());
/// # Ok::<(), bike_core::ParameterError>(())
/// ```
pub fn from_spec(spec: &serde_json::Value) -> Result<Bicycle, ParameterError> {
    use serde_json::Value;
    let unknown = |name: &str| ParameterError::UnknownPreset {
        name: name.to_string(),
        presets: PRESETS.join(", "),
    };
    match spec {
        Value::String(name) => preset(name).ok_or_else(|| unknown(name)),
        Value::Object(map) if map.contains_key("file") => {
            let file = map["file"].as_object();
            let name = file.and_then(|f| f.get("name")).and_then(Value::as_str);
            let text = file.and_then(|f| f.get("text")).and_then(Value::as_str);
            match (name, text) {
                (Some(name), Some(text)) => {
                    // Only the file name counts: it gives the format, never a path to read.
                    let name = Path::new(name)
                        .file_name()
                        .map_or("file".into(), |n| n.to_owned());
                    from_text(Path::new(&name), text)
                }
                _ => Err(ParameterError::Syntax {
                    format: "bicycle",
                    location: String::new(),
                    message: "`file` needs a `name` and a `text`".into(),
                }),
            }
        }
        Value::Object(map)
            if map.contains_key("design")
                || map.contains_key("base")
                || map.contains_key("set") =>
        {
            let base = map
                .get("base")
                .and_then(Value::as_str)
                .unwrap_or("road-bike");
            if Design::preset(base).is_none() {
                return Err(ParameterError::UnknownPreset {
                    name: base.to_string(),
                    presets: "road-bike".into(),
                });
            }
            let fields = match map.get("design") {
                Some(Value::Object(fields)) => fields.clone(),
                None => serde_json::Map::new(),
                Some(other) => {
                    return Err(ParameterError::NotANumber {
                        key: "design".into(),
                        value: other.to_string(),
                        location: " (a map of design dimensions)".into(),
                    });
                }
            };
            let mut fields = fields;
            if let Some(name) = map.get("name") {
                fields.insert("name".into(), name.clone());
            }
            // An empty design is the base itself.
            let file = DesignFile::from_map(&fields)?;
            let mut design = file.design;
            // Then the geometric names, as sweeps set them (`trail` through the fork offset,
            // `head_angle` keeping the trail, …), in order.
            if let Some(set) = map.get("set") {
                let set = set.as_object().ok_or_else(|| ParameterError::NotANumber {
                    key: "set".into(),
                    value: set.to_string(),
                    location: " (a map of geometric names to values)".into(),
                })?;
                for (key, value) in set {
                    let number = match value {
                        Value::String(text) if key == "head_angle" => {
                            crate::units::parse_angle(text).ok()
                        }
                        other => other.as_f64(),
                    }
                    .ok_or_else(|| ParameterError::NotANumber {
                        key: key.clone(),
                        value: value.to_string(),
                        location: String::new(),
                    })?;
                    design = design
                        .set(key, number)
                        .map_err(|e| ParameterError::Syntax {
                            format: "design",
                            location: String::new(),
                            message: e.to_string(),
                        })?;
                }
            }
            let label = file.name.clone().unwrap_or_else(|| base.to_string());
            let parameters = design.parameters(Some(label.clone()))?;
            Ok(Bicycle {
                parameters,
                design: Some(design),
                notes: Vec::new(),
                label,
                uncertainty: None,
            })
        }
        Value::Object(_) => {
            let file = ParameterFile::parse(&spec.to_string(), FileFormat::Json)?;
            let label = file
                .parameters
                .name
                .clone()
                .unwrap_or_else(|| "bicycle".into());
            let uncertainty = file
                .sigma
                .map(|s| Uncertainty::stated(&file.parameters, &s))
                .transpose()?;
            Ok(Bicycle {
                parameters: file.parameters,
                design: None,
                notes: file.notes,
                label,
                uncertainty,
            })
        }
        other => Err(ParameterError::Syntax {
            format: "bicycle",
            location: String::new(),
            message: format!(
                "expected a preset name, the benchmark keys, a design or a file, got {other}"
            ),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_resolves() {
        for name in PRESETS {
            let b = resolve(name).unwrap();
            assert_eq!(b.label, name);
            b.parameters.validate_linear().unwrap();
            assert_eq!(b.design.is_some(), name == "road-bike");
        }
        let e = resolve("penny-farthing").unwrap_err().to_string();
        assert!(
            e.contains("penny-farthing") && e.contains("road-bike"),
            "{e}"
        );
    }

    #[test]
    fn design_files_take_degrees_and_default_to_the_road_bike() {
        let dir = std::env::temp_dir().join(format!("bike-design-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("touring.toml");
        std::fs::write(&path, "wheelbase = 1.06\nhead_angle = \"71deg\"\n").unwrap();
        let b = resolve(path.to_str().unwrap()).unwrap();
        let d = b.design.unwrap();
        assert_eq!(d.head_angle, 71f64.to_radians());
        assert_eq!(d.wheelbase, 1.06);
        assert_eq!(d.fork_offset, Design::road_bike().fork_offset);
        assert_eq!(b.label, "touring");
        assert_eq!(b.parameters, d.parameters(Some("touring".into())).unwrap());
        assert!(b.notes.iter().any(|n| matches!(n, FileNote::Defaulted { keys, .. } if keys.contains(&"fork_offset".to_string()))));
        // The same design in radians gives the same bicycle.
        let radians = dir.join("radians.json");
        std::fs::write(
            &radians,
            format!(
                "{{\"name\": \"touring\", \"wheelbase\": 1.06, \"head_angle\": {}}}",
                71f64.to_radians()
            ),
        )
        .unwrap();
        assert_eq!(
            resolve(radians.to_str().unwrap()).unwrap().parameters,
            b.parameters
        );
        std::fs::write(&path, "wheelbase = 1.06\nhead_tilt = 0.3\n").unwrap();
        let e = resolve(path.to_str().unwrap()).unwrap_err().to_string();
        assert!(e.contains("head_tilt"), "{e}");
        std::fs::write(&path, "wheelbase = 1.06\nhead_angle = \"71 degrees\"\n").unwrap();
        let e = resolve(path.to_str().unwrap()).unwrap_err().to_string();
        assert!(e.contains("head_angle") && e.contains("73deg"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
