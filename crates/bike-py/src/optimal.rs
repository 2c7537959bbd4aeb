//! `Bicycle.optimize_lane_change`: bike-core's optimal lane change as a dict of numpy arrays.

use crate::bicycle::Bicycle;
use crate::errors::to_py;
use bike_core::optimal::{SolverOptions, lane_change};
use numpy::IntoPyArray;
use numpy::ndarray::Array1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.optimize_lane_change")]
    #[pyo3(signature = (speed=5.0, shift=1.0, length=18.0, nodes=180))]
    fn optimize_lane_change<'py>(
        &self,
        py: Python<'py>,
        speed: f64,
        shift: f64,
        length: f64,
        nodes: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = self.nonlinear()?;
        let s = crate::interrupt::raising(py, |_| {
            lane_change(
                model,
                speed,
                shift,
                length,
                nodes,
                &SolverOptions::default(),
            )
        })?
        .map_err(to_py)?;
        let d = PyDict::new(py);
        d.set_item("converged", s.converged)?;
        d.set_item("iterations", s.iterations)?;
        d.set_item("objective", s.objective)?;
        d.set_item("max_constraint_violation", s.max_constraint_violation)?;
        d.set_item("stationarity", s.stationarity)?;
        d.set_item("time", s.times.last().copied())?;
        d.set_item("t", Array1::from_vec(s.times.clone()).into_pyarray(py))?;
        let names = [
            "x",
            "y",
            "yaw",
            "lean",
            "steer",
            "lean_rate",
            "steer_rate",
            "rear_wheel_rate",
        ];
        for (k, name) in names.into_iter().enumerate() {
            let column = Array1::from_iter(s.states.iter().map(|x| x[k]));
            d.set_item(name, column.into_pyarray(py))?;
        }
        let torque = Array1::from_iter(s.inputs.iter().map(|u| u[0]));
        d.set_item("steer_torque", torque.into_pyarray(py))?;
        Ok(d)
    }
}
