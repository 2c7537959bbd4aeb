//! Plain Python dicts of floats to and from bike-core's serde types (parameter sets,
//! designs): the lowest layer of the bindings, used by the classes' modules.

use crate::errors::InputError;
use bike_core::geometry::Design;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::Value;

/// A flat serde value (numbers and lists of numbers) as a Python dict.
pub(crate) fn to_dict<'py>(py: Python<'py>, v: Value) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    if let Value::Object(map) = v {
        for (k, x) in map {
            match x {
                Value::Array(items) => {
                    let list: Vec<f64> = items.iter().filter_map(Value::as_f64).collect();
                    d.set_item(k, list)?;
                }
                other => d.set_item(k, other.as_f64().unwrap_or(f64::NAN))?,
            }
        }
    }
    Ok(d)
}

/// A dict of floats (and float lists) as a serde value; unknown or missing keys are reported
/// by the deserializer with their names.
pub(crate) fn from_dict<T: serde::de::DeserializeOwned>(
    d: &Bound<'_, PyDict>,
    what: &str,
) -> PyResult<T> {
    let mut map = serde_json::Map::new();
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        let value = if let Ok(x) = v.extract::<f64>() {
            serde_json::Number::from_f64(x)
                .map(Value::Number)
                .ok_or_else(|| {
                    InputError::new_err(format!("{what}: `{key}` must be finite, got {x}"))
                })?
        } else if let Ok(xs) = v.extract::<Vec<f64>>() {
            Value::Array(
                xs.iter()
                    .map(|x| {
                        serde_json::Number::from_f64(*x)
                            .map(Value::Number)
                            .ok_or_else(|| {
                                InputError::new_err(format!("{what}: `{key}` must be finite"))
                            })
                    })
                    .collect::<PyResult<_>>()?,
            )
        } else {
            return Err(InputError::new_err(format!(
                "{what}: `{key}` must be a float or a list of floats"
            )));
        };
        map.insert(key, value);
    }
    serde_json::from_value(Value::Object(map))
        .map_err(|e| InputError::new_err(format!("{what}: {e}")))
}

/// A core design from a dict of its fields (floats; `handlebar`, `rim_mass` and `hub_mass`
/// are pairs); unknown or missing names raise `InputError`.
pub fn design_from_dict(d: &Bound<'_, PyDict>) -> PyResult<Design> {
    from_dict(d, "design")
}

/// A core design's fields as a dict.
pub fn design_to_dict<'py>(py: Python<'py>, design: &Design) -> PyResult<Bound<'py, PyDict>> {
    to_dict(py, serde_json::to_value(design).expect("plain numbers"))
}
