//! `Bicycle.moore_parameters`, `Bicycle.whole_bicycle` and their inverses: other parameter
//! sets of bike-core's `parameters` module as flat dicts of floats (and float lists).

use crate::bicycle::Bicycle;
use crate::dicts::{from_dict, to_dict};
use crate::errors::to_py;
use bike_core::parameters::{MooreParameters, WholeBicycle};
use pyo3::prelude::*;
use pyo3::types::PyDict;

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.moore_parameters")]
    fn moore_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = MooreParameters::from_benchmark(self.parameters_ref());
        to_dict(py, serde_json::to_value(m).expect("plain numbers"))
    }

    #[doc = stub_doc!("Bicycle.from_moore_parameters")]
    #[staticmethod]
    #[pyo3(signature = (d, name=None))]
    fn from_moore_parameters(d: &Bound<'_, PyDict>, name: Option<String>) -> PyResult<Self> {
        let m: MooreParameters = from_dict(d, "Moore parameters")?;
        Self::new(m.to_benchmark(name).map_err(to_py)?)
    }

    #[doc = stub_doc!("Bicycle.whole_bicycle")]
    fn whole_bicycle<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let w = WholeBicycle::from_benchmark(self.parameters_ref());
        to_dict(py, serde_json::to_value(w).expect("plain numbers"))
    }

    #[doc = stub_doc!("Bicycle.from_whole_bicycle")]
    #[staticmethod]
    #[pyo3(signature = (d, name=None))]
    fn from_whole_bicycle(d: &Bound<'_, PyDict>, name: Option<String>) -> PyResult<Self> {
        let w: WholeBicycle = from_dict(d, "whole-bicycle quantities")?;
        Self::new(w.to_benchmark(name).map_err(to_py)?)
    }
}
