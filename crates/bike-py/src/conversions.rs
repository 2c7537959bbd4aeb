//! `Bicycle.moore_parameters`, `Bicycle.whole_bicycle` and their inverses: other parameter
//! sets of bike-core's `parameters` module as flat dicts of floats (and float lists).

use crate::bicycle::Bicycle;
use crate::errors::{InputError, to_py};
use bike_core::parameters::{MooreParameters, WholeBicycle};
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

#[pymethods]
impl Bicycle {
    /// Moore's (2012) parameter set of this bicycle (SymPy/PyDy names); see the stub.
    fn moore_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = MooreParameters::from_benchmark(self.parameters_ref());
        to_dict(py, serde_json::to_value(m).expect("plain numbers"))
    }

    /// The bicycle of a Moore parameter set.
    #[staticmethod]
    #[pyo3(signature = (d, name=None))]
    fn from_moore_parameters(d: &Bound<'_, PyDict>, name: Option<String>) -> PyResult<Self> {
        let m: MooreParameters = from_dict(d, "Moore parameters")?;
        Self::new(m.to_benchmark(name).map_err(to_py)?)
    }

    /// The lean and steer equations notes' quantities (whole bicycle, front assembly,
    /// wheels); see the stub.
    fn whole_bicycle<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let w = WholeBicycle::from_benchmark(self.parameters_ref());
        to_dict(py, serde_json::to_value(w).expect("plain numbers"))
    }

    /// The bicycle of the notes' quantities.
    #[staticmethod]
    #[pyo3(signature = (d, name=None))]
    fn from_whole_bicycle(d: &Bound<'_, PyDict>, name: Option<String>) -> PyResult<Self> {
        let w: WholeBicycle = from_dict(d, "whole-bicycle quantities")?;
        Self::new(w.to_benchmark(name).map_err(to_py)?)
    }
}
