//! `Bicycle.riding_support`: bike-core's riding-support study as a dict, its ride a
//! `Simulation`.

use crate::args;
use crate::bicycle::Bicycle;
use crate::errors::to_py;
use crate::simulation::Simulation;
use bike_core::control::GainSchedule;
use bike_core::riding_support::{RidingSupportOptions, riding_support};
use bike_core::simulate::Cruise;
use numpy::IntoPyArray;
use numpy::ndarray::Array1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.riding_support")]
    #[pyo3(signature = (start_speed=1.0, start_lean=0.05, cruise_speed=5.0, max_drive_torque=15.0,
                        duration=20.0, speeds=None, hold_push=0.2))]
    #[allow(clippy::too_many_arguments)]
    fn riding_support<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::real::start_speed)] start_speed: f64,
        #[pyo3(from_py_with = args::real::start_lean)] start_lean: f64,
        #[pyo3(from_py_with = args::real::cruise_speed)] cruise_speed: f64,
        #[pyo3(from_py_with = args::real::max_drive_torque)] max_drive_torque: f64,
        #[pyo3(from_py_with = args::real::duration)] duration: f64,
        speeds: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = args::real::hold_push)] hold_push: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = self.nonlinear()?.clone();
        let linear = bike_core::LinearModel::new(model.parameters()).map_err(to_py)?;
        let schedule = GainSchedule::riding_support(&linear).map_err(to_py)?;
        let defaults = RidingSupportOptions::default();
        let speeds = match speeds.filter(|s| !s.is_none()) {
            Some(s) => args::numbers(s, "speeds")?,
            None => defaults.speeds.clone(),
        };
        let opts = RidingSupportOptions {
            start_speed: args::finite_float("start_speed", start_speed)?,
            start_lean: args::finite_float("start_lean", start_lean)?,
            cruise: Cruise {
                max_torque: max_drive_torque,
                ..Cruise::new(args::finite_float("cruise_speed", cruise_speed)?)
            },
            duration,
            speeds,
            hold_push,
            ..defaults
        };
        let study =
            crate::interrupt::raising(py, |c| riding_support(&model, &schedule, &opts, Some(c)))?
                .map_err(to_py)?;
        let d = PyDict::new(py);
        let ride = &study.ride;
        d.set_item("end_reason", ride.end_reason.as_str())?;
        d.set_item("final_speed", ride.speed.last().copied())?;
        d.set_item("time_to_cruise", study.time_to_cruise)?;
        d.set_item("peak_steer_torque", study.peak_steer_torque)?;
        d.set_item("rms_steer_torque", study.rms_steer_torque)?;
        d.set_item("peak_steer_power", study.peak_steer_power)?;
        let work = PyDict::new(py);
        for (k, name) in ["lean", "steer", "drive"].into_iter().enumerate() {
            work.set_item(name, study.work[k])?;
        }
        d.set_item("work", work)?;
        d.set_item(
            "uncontrolled_end_reason",
            study.uncontrolled_end.reason.as_str(),
        )?;
        d.set_item("uncontrolled_end_time", study.uncontrolled_end.time)?;
        d.set_item("lowest_held_speed", study.lowest_held_speed)?;
        d.set_item("lowest_hands_free_speed", study.lowest_hands_free_speed)?;
        let column = |f: fn(&bike_core::riding_support::PushTolerance) -> f64| {
            Array1::from_iter(study.tolerance.iter().map(f))
        };
        d.set_item("speeds", column(|t| t.speed).into_pyarray(py))?;
        d.set_item("controlled", column(|t| t.controlled).into_pyarray(py))?;
        d.set_item("hands_free", column(|t| t.hands_free).into_pyarray(py))?;
        let options = format!(
            "riding support from {start_speed} m/s to {cruise_speed} m/s, controller=scheduled"
        );
        d.set_item("ride", Simulation::new(model, study.ride, options))?;
        Ok(d)
    }
}
