//! `Design`: a bicycle and rider by their dimensions (bike-core `geometry::Design`).

use crate::bicycle::Bicycle;
use crate::errors::to_py;
use bike_core::geometry::Design as CoreDesign;
use pyo3::prelude::*;
use pyo3::types::PyDict;

#[doc = stub_doc!("Design")]
#[pyclass(frozen, module = "bikedyn._bikedyn")]
#[derive(Clone)]
pub struct Design {
    inner: CoreDesign,
}

impl From<CoreDesign> for Design {
    fn from(inner: CoreDesign) -> Self {
        Design { inner }
    }
}

impl Design {
    /// The fields as a dict.
    pub fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        crate::dicts::design_to_dict(py, &self.inner)
    }
}

#[pymethods]
impl Design {
    #[doc = stub_doc!("Design.road_bike")]
    #[staticmethod]
    fn road_bike() -> Self {
        CoreDesign::road_bike().into()
    }

    #[doc = stub_doc!("Design.preset")]
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        CoreDesign::preset(name).map(Into::into).ok_or_else(|| {
            to_py(bike_core::InputError::InvalidOption {
                reason: format!("no design preset `{name}` (there is `road-bike`)"),
            })
        })
    }

    #[doc = stub_doc!("Design.from_dict")]
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        Ok(crate::dicts::design_from_dict(d)?.into())
    }

    #[doc = stub_doc!("Design.to_dict")]
    #[pyo3(name = "to_dict")]
    fn to_dict_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.to_dict(py)
    }

    #[doc = stub_doc!("Design.set")]
    fn set(&self, key: &str, value: &Bound<'_, PyAny>) -> PyResult<Self> {
        let value = match value.extract::<f64>() {
            Ok(v) => v,
            Err(_) => match value.extract::<String>() {
                Ok(text) if key == "head_angle" => {
                    bike_core::units::parse_angle(&text).map_err(to_py)?
                }
                _ => {
                    return Err(crate::args::bad(format!(
                        "the value of `{key}` must be a float{}",
                        if key == "head_angle" {
                            " (radians) or a string such as \"73deg\""
                        } else {
                            ""
                        }
                    )));
                }
            },
        };
        self.inner.set(key, value).map(Into::into).map_err(to_py)
    }

    #[doc = stub_doc!("Design.trail")]
    #[getter]
    fn trail(&self) -> f64 {
        self.inner.trail()
    }

    #[doc = stub_doc!("Design.steer_axis_tilt")]
    #[getter]
    fn steer_axis_tilt(&self) -> f64 {
        self.inner.steer_axis_tilt()
    }

    #[doc = stub_doc!("Design.parameters")]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = self.inner.parameters(None).map_err(to_py)?;
        let d = PyDict::new(py);
        for (k, v) in p.entries() {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    #[doc = stub_doc!("Design.bicycle")]
    #[pyo3(signature = (name=None))]
    fn bicycle(&self, name: Option<String>) -> PyResult<Bicycle> {
        Bicycle::from_design(self.inner, name)
    }

    fn __repr__(&self) -> String {
        format!(
            "Design(wheelbase={} m, head_angle={}deg, trail={} m)",
            self.inner.wheelbase,
            bike_core::units::degrees(self.inner.head_angle),
            self.inner.trail()
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Design>()
            .map(|o| o.get().inner == self.inner)
            .unwrap_or(false)
    }

    /// Pickle support: rebuilt from its dict.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let py = slf.py();
        let d = slf.get().to_dict(py)?;
        let ctor = py.get_type::<Design>().getattr("from_dict")?;
        pyo3::types::PyTuple::new(
            py,
            [
                ctor.into_any(),
                pyo3::types::PyTuple::new(py, [d])?.into_any(),
            ],
        )
    }
}
