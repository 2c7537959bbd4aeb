//! Parameter files: TOML, JSON and BicycleParameters text.
//!
//! TOML and JSON files hold the 26 benchmark keys (and an optional `name`) at top level;
//! unknown and missing keys are errors. BicycleParameters' text files hold one
//! `key = value+/-sigma` per line; the uncertainty is ignored.

use super::{PARAMETER_KEYS, Parameters};
use crate::error::ParameterError;

/// A parameter file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// TOML (`.toml`).
    Toml,
    /// JSON (`.json`).
    Json,
    /// BicycleParameters text (`.txt`): `key = value+/-sigma` per line.
    BicycleParametersText,
}

impl FileFormat {
    /// The format implied by a file name's extension, if any.
    pub fn from_path(path: &std::path::Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "toml" => Some(Self::Toml),
            "json" => Some(Self::Json),
            "txt" => Some(Self::BicycleParametersText),
            _ => None,
        }
    }
}

impl Parameters {
    /// Read a parameter file; the format follows the extension (`.toml`, `.json`, `.txt`),
    /// and a file without a known extension is tried as TOML, then JSON. Not validated.
    pub fn from_path(path: impl AsRef<std::path::Path>) -> Result<Self, ParameterError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ParameterError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        match FileFormat::from_path(path) {
            Some(FileFormat::Toml) => Self::from_toml_str(&text),
            Some(FileFormat::Json) => Self::from_json_str(&text),
            Some(FileFormat::BicycleParametersText) => Self::from_bicycleparameters_str(&text),
            None => Self::from_toml_str(&text).or_else(|e| {
                if text.trim_start().starts_with('{') {
                    Self::from_json_str(&text)
                } else {
                    Err(e)
                }
            }),
        }
    }

    /// Parse TOML with the benchmark keys at top level. Not validated.
    ///
    /// ```
    /// let p = bike_core::Parameters::benchmark();
    /// let q = bike_core::Parameters::from_toml_str(&p.to_toml_string()).unwrap();
    /// assert_eq!(p, q);
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Self, ParameterError> {
        let table: toml::Table =
            text.parse()
                .map_err(|e: toml::de::Error| ParameterError::Syntax {
                    format: "TOML",
                    message: e.message().to_string(),
                })?;
        let mut name = None;
        let mut entries = Vec::with_capacity(26);
        for (key, value) in &table {
            if key == "name" {
                name = Some(match value {
                    toml::Value::String(s) => s.clone(),
                    other => other.to_string(),
                });
                continue;
            }
            check_known(key, "")?;
            let number = match value {
                toml::Value::Float(x) => *x,
                toml::Value::Integer(i) => *i as f64,
                other => {
                    return Err(ParameterError::NotANumber {
                        key: key.clone(),
                        value: other.to_string(),
                        location: String::new(),
                    });
                }
            };
            entries.push((key.as_str(), number));
        }
        Parameters::from_entries(entries, name)
    }

    /// Parse a JSON object with the benchmark keys. Not validated.
    pub fn from_json_str(text: &str) -> Result<Self, ParameterError> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| ParameterError::Syntax {
                format: "JSON",
                message: e.to_string(),
            })?;
        let object = value.as_object().ok_or_else(|| ParameterError::Syntax {
            format: "JSON",
            message: "the top level must be an object".to_string(),
        })?;
        let mut name = None;
        let mut entries = Vec::with_capacity(26);
        for (key, value) in object {
            if key == "name" {
                name = Some(match value {
                    serde_json::Value::String(s) => s.clone(),
                    other => other.to_string(),
                });
                continue;
            }
            check_known(key, "")?;
            let number = value.as_f64().ok_or_else(|| ParameterError::NotANumber {
                key: key.clone(),
                value: value.to_string(),
                location: String::new(),
            })?;
            entries.push((key.as_str(), number));
        }
        Parameters::from_entries(entries, name)
    }

    /// Parse a BicycleParameters text file (`key = value+/-sigma` or `key = value` per line;
    /// blank lines and lines starting with `#` are skipped; uncertainties are ignored).
    /// Not validated.
    ///
    /// ```
    /// let text = bike_core::Parameters::benchmark()
    ///     .entries()
    ///     .iter()
    ///     .map(|(k, v)| format!("{k} = {v}+/-0.0\n"))
    ///     .collect::<String>();
    /// let p = bike_core::Parameters::from_bicycleparameters_str(&text).unwrap();
    /// assert_eq!(p.IBxz, 2.4);
    /// ```
    pub fn from_bicycleparameters_str(text: &str) -> Result<Self, ParameterError> {
        let mut entries = Vec::with_capacity(26);
        for (i, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let location = format!(" (line {})", i + 1);
            let (key, value) = line.split_once('=').ok_or_else(|| ParameterError::Syntax {
                format: "BicycleParameters text",
                message: format!("line {}: expected `key = value`, got `{line}`", i + 1),
            })?;
            let key = key.trim();
            check_known(key, &location)?;
            let nominal = value.split("+/-").next().unwrap_or("").trim();
            let number = nominal
                .parse::<f64>()
                .map_err(|_| ParameterError::NotANumber {
                    key: key.to_string(),
                    value: value.trim().to_string(),
                    location: location.clone(),
                })?;
            entries.push((key, number));
        }
        Parameters::from_entries(entries, None)
    }

    /// TOML text with the `name` (if any) and the 26 keys in [`PARAMETER_KEYS`] order. Floats
    /// are written in shortest round-trip form, so reading it back gives identical values.
    pub fn to_toml_string(&self) -> String {
        let mut out = String::new();
        if let Some(name) = &self.name {
            out.push_str(&format!("name = {}\n", toml::Value::String(name.clone())));
        }
        for (k, v) in self.entries() {
            out.push_str(&format!("{k} = {}\n", toml::Value::Float(v)));
        }
        out
    }

    /// A JSON object with the `name` (if any) and the 26 keys in [`PARAMETER_KEYS`] order.
    pub fn to_json_value(&self) -> serde_json::Value {
        let mut map = serde_json::Map::new();
        if let Some(name) = &self.name {
            map.insert("name".into(), serde_json::Value::String(name.clone()));
        }
        for (k, v) in self.entries() {
            map.insert(
                k.into(),
                serde_json::Number::from_f64(v)
                    .map(serde_json::Value::Number)
                    .unwrap_or(serde_json::Value::Null),
            );
        }
        serde_json::Value::Object(map)
    }

    /// Pretty-printed JSON of [`to_json_value`](Self::to_json_value).
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(&self.to_json_value()).expect("a JSON value serializes")
    }
}

fn check_known(key: &str, location: &str) -> Result<(), ParameterError> {
    if PARAMETER_KEYS.contains(&key) {
        Ok(())
    } else {
        Err(ParameterError::UnknownKey {
            key: key.to_string(),
            location: location.to_string(),
        })
    }
}
