//! `Bicycle.simulate` and the `Simulation` it returns: samples as numpy arrays, the end
//! reason, MCAP export.

use crate::bicycle::Bicycle;
use crate::errors::to_py;
use bike_core::{NonlinearModel, ReducedState};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

fn parse_signal(
    obj: Option<&Bound<'_, PyAny>>,
    what: &str,
) -> PyResult<bike_core::simulate::Signal> {
    use bike_core::simulate::Signal;
    match obj {
        None => Ok(Signal::Constant(0.0)),
        Some(o) => {
            if let Ok(v) = o.extract::<f64>() {
                return Ok(Signal::Constant(v));
            }
            let spec: String = o.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "{what} must be a float or a signal string such as 'step:1:0.5'"
                ))
            })?;
            spec.parse::<Signal>().map_err(to_py)
        }
    }
}

#[pymethods]
impl Bicycle {
    /// Simulate the nonlinear bicycle from upright-ish initial conditions.
    #[pyo3(signature = (speed, lean=0.0, steer=0.0, lean_rate=0.0, steer_rate=0.0, duration=10.0,
                        rate=100.0, steer_torque=None, lean_torque=None, controller="none",
                        rtol=1e-10, atol=1e-12, contact_forces=true))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        speed: f64,
        lean: f64,
        steer: f64,
        lean_rate: f64,
        steer_rate: f64,
        duration: f64,
        rate: f64,
        steer_torque: Option<&Bound<'py, PyAny>>,
        lean_torque: Option<&Bound<'py, PyAny>>,
        controller: &str,
        rtol: f64,
        atol: f64,
        contact_forces: bool,
    ) -> PyResult<Simulation> {
        use bike_core::simulate::{Controller, Inputs, SimOptions, dop853::Tolerances};
        // Named as the caller passed it (the state's rear wheel rate is derived from it).
        if !speed.is_finite() {
            return Err(to_py(bike_core::InputError::InvalidSpeed { speed }));
        }
        let model = self.nonlinear()?.clone();
        let linear = bike_core::LinearModel::new(model.parameters()).map_err(to_py)?;
        let feedback = controller
            .parse::<Controller>()
            .map_err(to_py)?
            .feedback(&linear, speed)
            .map_err(to_py)?;
        let inputs = Inputs {
            lean: parse_signal(lean_torque, "lean_torque")?,
            steer: parse_signal(steer_torque, "steer_torque")?,
            feedback,
        };
        let opts = SimOptions {
            duration,
            rate,
            tolerances: Tolerances {
                rtol,
                atol,
                ..Default::default()
            },
            contact_forces,
            ..Default::default()
        };
        let initial = ReducedState {
            lean,
            steer,
            lean_rate,
            steer_rate,
            ..ReducedState::rolling(speed, model.parameters().rR)
        };
        let run = py
            .detach(|| model.simulate(&initial, &inputs, &opts))
            .map_err(to_py)?;
        Ok(Simulation {
            model,
            run,
            options: format!(
                "speed={speed} lean={lean} steer={steer} lean_rate={lean_rate} steer_rate={steer_rate} duration={duration} rate={rate} controller={controller} rtol={rtol} atol={atol} contact_forces={contact_forces}"
            ),
        })
    }
}

/// A simulated run: samples as numpy arrays, the end reason, and MCAP export.
#[pyclass(frozen, module = "bikedyn._bikedyn")]
pub struct Simulation {
    model: NonlinearModel,
    run: bike_core::simulate::Trajectory,
    options: String,
}

#[pymethods]
impl Simulation {
    /// Sample times, s, shape (n,).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from_vec(self.run.time.clone()).into_pyarray(py)
    }
    /// Coordinates ``[x, y, yaw, lean, pitch, steer, rear_wheel, front_wheel]``, shape (n, 8).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let r = &self.run.q;
        Array2::from_shape_fn((r.len(), 8), |(i, j)| r[i][j]).into_pyarray(py)
    }
    /// Rates of the coordinates, shape (n, 8).
    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let r = &self.run.u;
        Array2::from_shape_fn((r.len(), 8), |(i, j)| r[i][j]).into_pyarray(py)
    }
    /// Total energy, J, shape (n,).
    #[getter]
    fn energy<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from_vec(self.run.energy.clone()).into_pyarray(py)
    }
    /// Forward speed of the rear contact, m/s, shape (n,).
    #[getter]
    fn speed<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from_vec(self.run.speed.clone()).into_pyarray(py)
    }
    /// Input torques ``[T_phi, T_delta]``, N m, shape (n, 2).
    #[getter]
    fn inputs<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let r = &self.run.inputs;
        Array2::from_shape_fn((r.len(), 2), |(i, j)| r[i][j]).into_pyarray(py)
    }
    /// Ground forces on the wheels, N, shape (n, 2, 3) (rear, front; x forward, y right, z
    /// down); shape (0, 2, 3) when the run was made with ``contact_forces=False``.
    #[getter]
    fn contact_forces<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray3<f64>> {
        let r = &self.run.contact_forces;
        numpy::ndarray::Array3::from_shape_fn((r.len(), 2, 3), |(i, w, k)| {
            if w == 0 { r[i].rear[k] } else { r[i].front[k] }
        })
        .into_pyarray(py)
    }
    /// ``end_time``, ``fell``, ``wheel_lift``, ``invalid_state``, ``interrupted``, ...
    #[getter]
    fn end_reason(&self) -> &'static str {
        self.run.end_reason.as_str()
    }
    /// When the run ended, s.
    #[getter]
    fn end_time(&self) -> f64 {
        self.run.end_time
    }
    /// Accepted integrator steps.
    #[getter]
    fn steps(&self) -> usize {
        self.run.steps
    }
    /// Rejected integrator steps.
    #[getter]
    fn rejected_steps(&self) -> usize {
        self.run.rejected_steps
    }
    /// Right-hand side evaluations of the integrator.
    #[getter]
    fn evaluations(&self) -> usize {
        self.run.evaluations
    }
    /// Largest relative change of ``T + V`` over the samples.
    #[getter]
    fn energy_drift(&self) -> f64 {
        self.run.energy_drift
    }
    /// Largest constraint residual over the samples.
    #[getter]
    fn max_constraint_residual(&self) -> f64 {
        self.run.max_constraint_residual
    }
    /// Item access by attribute name, e.g. ``run["q"]``.
    fn __getitem__<'py>(slf: &Bound<'py, Self>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        slf.getattr(key)
            .map_err(|_| pyo3::exceptions::PyKeyError::new_err(key.to_string()))
    }
    /// Write the run as an MCAP file that opens in Foxglove (written to a temporary name, then
    /// renamed).
    fn to_mcap(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let mut meta = std::collections::BTreeMap::new();
        meta.insert("options".to_string(), self.options.clone());
        meta.insert("source".to_string(), "bikedyn".to_string());
        let (model, run) = (&self.model, &self.run);
        py.detach(|| bike_core::io::mcap::write_simulation(&path, model, run, meta))
            .map_err(to_py)
    }
    fn __repr__(&self) -> String {
        format!(
            "Simulation(end_reason={:?}, end_time={}, samples={})",
            self.run.end_reason.as_str(),
            self.run.end_time,
            self.run.time.len()
        )
    }
}
