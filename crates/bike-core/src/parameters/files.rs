//! Parameter files: TOML, JSON, YAML and BicycleParameters text.
//!
//! TOML and JSON files hold the 26 benchmark keys (and an optional `name`) at top level.
//! BicycleParameters' text files hold one `key = value+/-sigma` per line (the standard
//! deviations are kept in [`ParameterFile::sigma`]); its YAML parameter sets hold a `values:` map under a `parameterization:` of
//! `benchmark` or `principal` (Moore & Hubbard 2019, converted by
//! [`PrincipalParameters::to_benchmark`]), or the map alone at top level.
//!
//! Every format is read as BicycleParameters writes it, whole ([`ParameterFile`] says what
//! was set aside):
//! - a forward speed `v` is ignored (analyses take their speeds from their own arguments);
//! - keys of bodies the benchmark model does not have (BicycleParameters' `G` and `S`:
//!   `IGxx, mG, xG, …`) are ignored;
//! - redundant keys are accepted when they equal what the model assumes and refused when
//!   they do not: `IRzz = IRxx` and `IFzz = IFxx` (axisymmetric wheels), `yB = yH = 0` and
//!   the products `IBxy, IByz, IHxy, IHyz = 0` (a bicycle symmetric about its x-z plane).
//!   Equal means within `1e-9` of the assumed value's magnitude, or `1e-12` (SI units) of
//!   zero, which absorbs the rounding of printed numbers and nothing physical.
//!
//! Other keys, missing benchmark keys and keys given twice are errors.

use super::entries::{Entry, ParameterFile, benchmark_set};
use super::{PARAMETER_KEYS, Parameters, PrincipalParameters};
use crate::error::ParameterError;
use std::path::Path;

/// A parameter file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// TOML (`.toml`).
    Toml,
    /// JSON (`.json`).
    Json,
    /// YAML (`.yml`, `.yaml`): BicycleParameters' parameter sets.
    Yaml,
    /// BicycleParameters text (`.txt`): `key = value+/-sigma` per line.
    BicycleParametersText,
}

impl FileFormat {
    /// The format implied by a file name's extension, if any.
    pub fn from_path(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "toml" => Some(Self::Toml),
            "json" => Some(Self::Json),
            "yml" | "yaml" => Some(Self::Yaml),
            "txt" => Some(Self::BicycleParametersText),
            _ => None,
        }
    }

    /// Its name in messages.
    pub fn as_str(self) -> &'static str {
        match self {
            FileFormat::Toml => "TOML",
            FileFormat::Json => "JSON",
            FileFormat::Yaml => "YAML",
            FileFormat::BicycleParametersText => "BicycleParameters text",
        }
    }
}

impl std::fmt::Display for FileFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl ParameterFile {
    /// Read a parameter file; the format follows the extension (`.toml`, `.json`, `.yml`,
    /// `.yaml`, `.txt`), and a file without a known extension is tried as TOML, then JSON.
    /// A BicycleParameters file (text or YAML) without a name is named after the file
    /// (`BrowserBenchmark.txt` is `Browser`, `benchmark-pista.yml` is `benchmark-pista`).
    /// Not validated.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, ParameterError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ParameterError::Io {
            path: path.display().to_string(),
            source: e.into(),
        })?;
        Self::from_text(path, &text)
    }

    /// A file's contents `text`, read as the file at `path` would be ([`read`](Self::read))
    /// without touching the file system.
    pub fn from_text(path: impl AsRef<Path>, text: &str) -> Result<Self, ParameterError> {
        let path = path.as_ref();
        let at_path = |e: ParameterError| match e {
            ParameterError::Syntax {
                format,
                location,
                message,
            } => ParameterError::Syntax {
                format,
                location: format!(" {}{location}", path.display()),
                message,
            },
            other => other,
        };
        let mut file = match FileFormat::from_path(path) {
            Some(format) => Self::parse(text, format).map_err(at_path)?,
            None => Self::parse(text, FileFormat::Toml)
                .or_else(|e| {
                    if text.trim_start().starts_with('{') {
                        Self::parse(text, FileFormat::Json)
                    } else {
                        Err(e)
                    }
                })
                .map_err(at_path)?,
        };
        // BicycleParameters' files name the bicycle in the file name only.
        if file.parameters.name.is_none()
            && matches!(
                FileFormat::from_path(path),
                Some(FileFormat::BicycleParametersText | FileFormat::Yaml)
            )
        {
            file.parameters.name = path.file_stem().map(|s| {
                let stem = s.to_string_lossy();
                let bicycle = stem.strip_suffix("Benchmark").unwrap_or(&stem);
                if bicycle.is_empty() { &stem } else { bicycle }.to_string()
            });
        }
        Ok(file)
    }

    /// Parse text of the given format. Not validated.
    ///
    /// ```
    /// use bike_core::parameters::{FileFormat, ParameterFile};
    /// let mut text = bike_core::Parameters::benchmark().to_toml_string();
    /// text.push_str("v = 5.0\nIRzz = 0.0603\n");
    /// let file = ParameterFile::parse(&text, FileFormat::Toml).unwrap();
    /// assert_eq!(file.parameters, bike_core::Parameters::benchmark());
    /// assert_eq!(file.notes.len(), 1); // v is ignored; IRzz equals IRxx
    /// ```
    pub fn parse(text: &str, format: FileFormat) -> Result<Self, ParameterError> {
        match format {
            FileFormat::Toml => parse_toml(text),
            FileFormat::Json => parse_json(text),
            FileFormat::Yaml => parse_yaml(text),
            FileFormat::BicycleParametersText => parse_text(text),
        }
    }
}

impl Parameters {
    /// Read a parameter file ([`ParameterFile::read`]), dropping its notes. Not validated.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self, ParameterError> {
        ParameterFile::read(path).map(|f| f.parameters)
    }

    /// Parse TOML with the benchmark keys at top level. Not validated.
    ///
    /// ```
    /// let p = bike_core::Parameters::benchmark();
    /// let q = bike_core::Parameters::from_toml_str(&p.to_toml_string()).unwrap();
    /// assert_eq!(p, q);
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Self, ParameterError> {
        parse_toml(text).map(|f| f.parameters)
    }

    /// Parse a JSON object with the benchmark keys. Not validated.
    pub fn from_json_str(text: &str) -> Result<Self, ParameterError> {
        parse_json(text).map(|f| f.parameters)
    }

    /// Parse a BicycleParameters YAML parameter set (benchmark or principal
    /// parameterization). Not validated.
    ///
    /// ```
    /// let text = "parameterization: benchmark\nvalues:\n".to_string()
    ///     + &bike_core::Parameters::benchmark()
    ///         .entries()
    ///         .iter()
    ///         .map(|(k, v)| format!("  {k}: {v}\n"))
    ///         .collect::<String>();
    /// let p = bike_core::Parameters::from_yaml_str(&text).unwrap();
    /// assert_eq!(p.IBxz, 2.4);
    /// ```
    pub fn from_yaml_str(text: &str) -> Result<Self, ParameterError> {
        parse_yaml(text).map(|f| f.parameters)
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
        parse_text(text).map(|f| f.parameters)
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

    /// BicycleParameters' text format: one `key = value+/-sigma` per line, the 26 keys sorted
    /// as BicycleParameters writes them, `sigma` the standard deviation in
    /// [`PARAMETER_KEYS`] order (`+/-0.0` where none is given). Read back by
    /// [`ParameterFile::parse`] and by BicycleParameters' `Bicycle`.
    ///
    /// ```
    /// use bike_core::parameters::{FileFormat, ParameterFile};
    /// let p = bike_core::Parameters::benchmark();
    /// let mut sigma = [0.0; 26];
    /// sigma[0] = 0.002;
    /// let text = p.to_bicycleparameters_text(Some(&sigma));
    /// assert!(text.contains("w = 1.02+/-0.002\n"));
    /// let back = ParameterFile::parse(&text, FileFormat::BicycleParametersText).unwrap();
    /// assert_eq!((back.parameters.w, back.sigma.unwrap()[0]), (1.02, 0.002));
    /// ```
    pub fn to_bicycleparameters_text(&self, sigma: Option<&[f64; 26]>) -> String {
        let mut lines: Vec<(usize, &str)> = PARAMETER_KEYS.iter().copied().enumerate().collect();
        lines.sort_by_key(|(_, k)| *k);
        let values = self.values();
        lines
            .iter()
            .map(|&(i, k)| {
                let s = sigma.map_or(0.0, |s| s[i]);
                format!("{k} = {:?}+/-{s:?}\n", values[i])
            })
            .collect()
    }

    /// Pretty-printed JSON of [`to_json_value`](Self::to_json_value).
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(&self.to_json_value()).expect("a JSON value serializes")
    }
}

fn syntax(format: FileFormat, location: String, message: impl Into<String>) -> ParameterError {
    ParameterError::Syntax {
        format: format.as_str(),
        location,
        message: message.into(),
    }
}

/// `" (line N)"` of a byte offset in `text`.
fn line_of(text: &str, offset: usize) -> String {
    let line = text[..offset.min(text.len())].matches('\n').count() + 1;
    format!(" (line {line})")
}

fn parse_toml(text: &str) -> Result<ParameterFile, ParameterError> {
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let location = e.span().map(|s| line_of(text, s.start)).unwrap_or_default();
        syntax(FileFormat::Toml, location, e.message())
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
        let value = match value {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            other => return Err(not_a_number(key, other.to_string())),
        };
        entries.push(Entry {
            key: key.clone(),
            value,
            location: String::new(),
        });
    }
    benchmark_set(entries, name)
}

fn not_a_number(key: &str, value: String) -> ParameterError {
    ParameterError::NotANumber {
        key: key.to_string(),
        value,
        location: String::new(),
    }
}

fn parse_json(text: &str) -> Result<ParameterFile, ParameterError> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        syntax(
            FileFormat::Json,
            format!(" (line {})", e.line()),
            e.to_string(),
        )
    })?;
    let object = value.as_object().ok_or_else(|| {
        syntax(
            FileFormat::Json,
            String::new(),
            "the top level must be an object",
        )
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
        let number = value
            .as_f64()
            .ok_or_else(|| not_a_number(key, value.to_string()))?;
        entries.push(Entry {
            key: key.clone(),
            value: number,
            location: String::new(),
        });
    }
    benchmark_set(entries, name)
}

fn parse_text(text: &str) -> Result<ParameterFile, ParameterError> {
    let mut entries = Vec::with_capacity(40);
    let mut sigma = [0.0; 26];
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let location = format!(" (line {})", i + 1);
        let (key, value) = line.split_once('=').ok_or_else(|| {
            syntax(
                FileFormat::BicycleParametersText,
                location.clone(),
                format!("expected `key = value`, got `{line}`"),
            )
        })?;
        let key = key.trim();
        let mut parts = value.split("+/-");
        let nominal = parts.next().unwrap_or("").trim();
        let not_a_number = || ParameterError::NotANumber {
            key: key.to_string(),
            value: value.trim().to_string(),
            location: location.clone(),
        };
        let number = nominal.parse::<f64>().map_err(|_| not_a_number())?;
        if let Some(s) = parts.next() {
            let s = s.trim().parse::<f64>().map_err(|_| not_a_number())?;
            if let Some(k) = PARAMETER_KEYS.iter().position(|k| *k == key) {
                sigma[k] = s;
            }
        }
        entries.push(Entry {
            key: key.to_string(),
            value: number,
            location,
        });
    }
    let mut file = benchmark_set(entries, None)?;
    if sigma.iter().any(|s| *s != 0.0) {
        file.sigma = Some(sigma);
    }
    Ok(file)
}

/// Top-level keys of a BicycleParameters YAML set that describe it rather than hold values.
const YAML_METADATA: [&str; 4] = ["parameterization", "parameters", "rider", "description"];

fn parse_yaml(text: &str) -> Result<ParameterFile, ParameterError> {
    use serde_norway::Value;
    let bad = |message: String| syntax(FileFormat::Yaml, String::new(), message);
    let doc: Value = serde_norway::from_str(text).map_err(|e| {
        let location = e
            .location()
            .map(|l| format!(" (line {})", l.line()))
            .unwrap_or_default();
        syntax(FileFormat::Yaml, location, e.to_string())
    })?;
    let top = doc
        .as_mapping()
        .ok_or_else(|| bad("the top level must be a mapping".into()))?;
    let text_of = |key: &str| top.get(key).and_then(Value::as_str).map(str::to_string);
    let (values, name) = match top.get("values") {
        Some(v) => (
            v.as_mapping().ok_or_else(|| {
                bad("`values` must be a mapping of parameter names to numbers".into())
            })?,
            text_of("parameters"),
        ),
        None => (top, None),
    };
    let mut entries = Vec::with_capacity(values.len());
    for (key, value) in values {
        let key = key
            .as_str()
            .ok_or_else(|| bad(format!("parameter names must be text, got {key:?}")))?;
        if top.get("values").is_none() && YAML_METADATA.contains(&key) {
            continue;
        }
        let number = value
            .as_f64()
            .ok_or_else(|| not_a_number(key, format!("{value:?}")))?;
        entries.push(Entry {
            key: key.to_string(),
            value: number,
            location: String::new(),
        });
    }
    let principal = match text_of("parameterization").as_deref() {
        Some("benchmark") => false,
        Some("principal") => true,
        Some(other) => {
            return Err(bad(format!(
                "parameterization `{other}` is not supported (benchmark, principal)"
            )));
        }
        // A bare map: principal sets have the rear frame `D` and rider `P` in place of `B`.
        None => entries.iter().any(|e| e.key == "mD"),
    };
    if principal {
        PrincipalParameters::from_file_entries(entries, name)
    } else {
        benchmark_set(entries, name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn redundant_keys_must_agree() {
        let text = Parameters::benchmark().to_toml_string();
        let ok = ParameterFile::parse(
            &format!("{text}IRzz = 0.0603\nyB = 0.0\nIFzz = 0.14050000000001\n"),
            FileFormat::Toml,
        )
        .unwrap();
        assert!(ok.notes.is_empty(), "{:?}", ok.notes);
        let err =
            ParameterFile::parse(&format!("{text}IRzz = 0.07\n"), FileFormat::Toml).unwrap_err();
        assert_eq!(
            err.to_string(),
            "parameter `IRzz` = 0.07 must equal IRxx = 0.0603: the benchmark model's wheels are axisymmetric"
        );
        let err =
            ParameterFile::parse(&format!("{text}yH = 0.01\n"), FileFormat::Toml).unwrap_err();
        assert!(
            err.to_string().contains("`yH` = 0.01 must equal 0"),
            "{err}"
        );
    }

    #[test]
    fn repeated_keys_are_refused_with_their_line() {
        let err = parse_text("w = 1.0\nc = 0.08\nw = 1.1\n").unwrap_err();
        assert_eq!(err.to_string(), "parameter `w` is given twice (line 3)");
    }

    #[test]
    fn syntax_errors_name_the_line() {
        let err = Parameters::from_toml_str("w = 1.0\nc = = 1\n").unwrap_err();
        assert!(err.to_string().contains("(line 2)"), "{err}");
        let err = Parameters::from_json_str("{\n\"w\": 1.0,\n}").unwrap_err();
        assert!(err.to_string().contains("(line 3)"), "{err}");
        let err = Parameters::from_yaml_str("w: 1.0\nc: [\n").unwrap_err();
        assert!(err.to_string().contains("line"), "{err}");
    }
}
