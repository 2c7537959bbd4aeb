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

use crate::error::ParameterError;
use crate::geometry::Design;
use crate::geometry::files::{DesignFile, is_design};
use crate::parameters::{FileFormat, FileNote, ParameterFile, Parameters};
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
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    if let Some(file) = read_design(path)? {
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
        });
    }
    let file = ParameterFile::read(path)?;
    let label = file.parameters.name.clone().unwrap_or(stem);
    Ok(Bicycle {
        parameters: file.parameters,
        design: None,
        notes: file.notes,
        label,
    })
}

/// A design file's contents, or `None` for a file that holds no design (wrong format, or
/// benchmark keys).
fn read_design(path: &Path) -> Result<Option<DesignFile>, ParameterError> {
    let format = FileFormat::from_path(path);
    if !matches!(format, Some(FileFormat::Toml | FileFormat::Json) | None) {
        return Ok(None);
    }
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(None); // the parameter reader reports the error with its cause
    };
    let map = match format {
        Some(FileFormat::Json) => serde_json::from_str::<serde_json::Value>(&text).ok(),
        _ => toml::from_str::<serde_json::Value>(&text).ok(),
    };
    let Some(serde_json::Value::Object(map)) = map else {
        return Ok(None);
    };
    let keys: Vec<String> = map.keys().cloned().collect();
    if !is_design(&keys) {
        return Ok(None);
    }
    DesignFile::from_map(&map).map(Some)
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
