//! `Bicycle.optimize_lane_change` and `Bicycle.optimize_path`: bike-core's optimal
//! manoeuvres as dicts of numpy arrays.

use crate::args;
use crate::args::{bad, named, rows};
use crate::bicycle::Bicycle;
use crate::errors::to_py;
use bike_core::optimal::{
    Collocation, Manoeuvre, ManoeuvreObjective, ManoeuvreSettings, Path, STATE_NAMES, Solution,
    SolverOptions, lane_change_with, path_following,
};
use numpy::IntoPyArray;
use numpy::ndarray::Array1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The weights and bounds a caller may override, and the manoeuvre they make.
#[allow(clippy::too_many_arguments)]
fn manoeuvre(
    objective: &str,
    collocation: &str,
    speed: f64,
    nodes: usize,
    following: bool,
    settings: ManoeuvreSettings,
) -> PyResult<Manoeuvre> {
    let kind = named::<ManoeuvreObjective>("objective", objective)?;
    let settings = ManoeuvreSettings {
        collocation: named::<Collocation>("collocation", collocation)?,
        ..settings
    };
    Ok(Manoeuvre::configured(
        kind, speed, nodes, following, &settings,
    ))
}

/// The solution as the dict of `bike optimize --format json`, with arrays at the nodes.
fn dict_of<'py>(py: Python<'py>, s: &Solution, drive: bool) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("converged", s.converged())?;
    d.set_item("iterations", s.iterations)?;
    d.set_item("objective", s.objective)?;
    d.set_item("max_constraint_violation", s.max_constraint_violation)?;
    d.set_item("stationarity", s.stationarity)?;
    d.set_item("complementarity", s.complementarity)?;
    d.set_item("duration", s.times.last().copied())?;
    d.set_item("time", Array1::from_vec(s.times.clone()).into_pyarray(py))?;
    for (k, name) in STATE_NAMES.into_iter().enumerate() {
        let column = Array1::from_iter(s.states.iter().map(|x| x[k]));
        d.set_item(name, column.into_pyarray(py))?;
    }
    let torque = Array1::from_iter(s.inputs.iter().map(|u| u[0]));
    d.set_item("steer_torque", torque.into_pyarray(py))?;
    if drive {
        let torque = Array1::from_iter(s.inputs.iter().map(|u| u[1]));
        d.set_item("drive_torque", torque.into_pyarray(py))?;
    }
    Ok(d)
}

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.optimize_lane_change")]
    #[pyo3(signature = (speed=5.0, shift=1.0, length=18.0, nodes=180, objective="effort",
        effort_weight=None, tracking_weight=None, time_weight=None, drive=false,
        max_steer_torque=None, max_drive_torque=None, max_lean=None,
        collocation="trapezoidal"))]
    #[allow(clippy::too_many_arguments)]
    fn optimize_lane_change<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::real::speed)] speed: f64,
        #[pyo3(from_py_with = args::real::shift)] shift: f64,
        #[pyo3(from_py_with = args::real::length)] length: f64,
        nodes: usize,
        objective: &str,
        #[pyo3(from_py_with = args::optional_real::effort_weight)] effort_weight: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::tracking_weight)] tracking_weight: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::time_weight)] time_weight: Option<f64>,
        drive: bool,
        #[pyo3(from_py_with = args::optional_real::max_steer_torque)] max_steer_torque: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::max_drive_torque)] max_drive_torque: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::max_lean)] max_lean: Option<f64>,
        collocation: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = self.nonlinear()?;
        let settings = ManoeuvreSettings {
            effort_weight,
            tracking_weight,
            time_weight,
            drive,
            max_steer_torque,
            max_drive_torque,
            max_lean,
            ..Default::default()
        };
        let m = manoeuvre(objective, collocation, speed, nodes, false, settings)?;
        let s = crate::interrupt::raising(py, |_| {
            lane_change_with(model, shift, length, &m, &SolverOptions::default())
        })?
        .map_err(to_py)?;
        dict_of(py, &s, m.drive)
    }

    #[doc = stub_doc!("Bicycle.optimize_path")]
    #[pyo3(signature = (path, speed=5.0, nodes=180, objective="tracking",
        effort_weight=None, tracking_weight=None, time_weight=None, drive=false,
        max_steer_torque=None, max_drive_torque=None, max_lean=None))]
    #[allow(clippy::too_many_arguments)]
    fn optimize_path<'py>(
        &self,
        py: Python<'py>,
        path: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = args::real::speed)] speed: f64,
        nodes: usize,
        objective: &str,
        #[pyo3(from_py_with = args::optional_real::effort_weight)] effort_weight: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::tracking_weight)] tracking_weight: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::time_weight)] time_weight: Option<f64>,
        drive: bool,
        #[pyo3(from_py_with = args::optional_real::max_steer_torque)] max_steer_torque: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::max_drive_torque)] max_drive_torque: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::max_lean)] max_lean: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = self.nonlinear()?;
        let points = rows(path, "path", 2)?;
        let points: Vec<(f64, f64)> = points.rows().into_iter().map(|r| (r[0], r[1])).collect();
        let path = Path::new(&points).map_err(|e| bad(format!("`path`: {e}")))?;
        let settings = ManoeuvreSettings {
            effort_weight,
            tracking_weight,
            time_weight,
            drive,
            max_steer_torque,
            max_drive_torque,
            max_lean,
            ..Default::default()
        };
        let m = manoeuvre(objective, "trapezoidal", speed, nodes, true, settings)?;
        let s = crate::interrupt::raising(py, |_| {
            path_following(model, &path, &m, &SolverOptions::default())
        })?
        .map_err(to_py)?;
        dict_of(py, &s, m.drive)
    }
}
