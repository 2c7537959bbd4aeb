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
    /// Moore's (2012) parameter set of this bicycle, as used by SymPy and PyDy: ``rf, rr, d1,
    /// d2, d3, l1..l4, mc, md, me, mf, id11, id22, if11, if22, ic11, ic22, ic33, ic31, ie11,
    /// ie22, ie33, ie31, g`` (m, kg, kg m², m/s²; frame inertias in axes turned by the steer
    /// axis tilt). ``d3`` is the fork offset.
    fn moore_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = MooreParameters::from_benchmark(self.parameters_ref());
        to_dict(py, serde_json::to_value(m).expect("plain numbers"))
    }

    /// The bicycle of a Moore parameter set (the steer axis tilt follows from ``d1, d2, d3, rr,
    /// rf``); the inverse of :meth:`moore_parameters`.
    #[staticmethod]
    #[pyo3(signature = (d, name=None))]
    fn from_moore_parameters(d: &Bound<'_, PyDict>, name: Option<String>) -> PyResult<Self> {
        let m: MooreParameters = from_dict(d, "Moore parameters")?;
        Self::new(m.to_benchmark(name).map_err(to_py)?)
    }

    /// The lean and steer equations notes' quantities: ``w, c, lam, g``; the whole bicycle
    /// ``mT, xT, zT`` and ``IT`` (``[xx, yy, zz, xz]`` about its mass centre); the front
    /// assembly ``mA, xA, zA, IA``, its offset ahead of the steer axis ``uA`` and inertia about
    /// that axis ``IAll``; the wheels ``rR, rF``, ``wheel_mass``, ``wheel_diametral_inertia``,
    /// ``wheel_polar_inertia`` and ``angular_momentum_per_speed`` (``[IRyy/rR, IFyy/rF]``, kg
    /// m) — each ``[rear, front]``.
    fn whole_bicycle<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let w = WholeBicycle::from_benchmark(self.parameters_ref());
        to_dict(py, serde_json::to_value(w).expect("plain numbers"))
    }

    /// The bicycle of the notes' quantities (``uA``, ``IAll`` and the angular momenta are
    /// derived and not read); the inverse of :meth:`whole_bicycle`.
    #[staticmethod]
    #[pyo3(signature = (d, name=None))]
    fn from_whole_bicycle(d: &Bound<'_, PyDict>, name: Option<String>) -> PyResult<Self> {
        let w: WholeBicycle = from_dict(d, "whole-bicycle quantities")?;
        Self::new(w.to_benchmark(name).map_err(to_py)?)
    }
}
