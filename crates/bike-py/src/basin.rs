//! `Bicycle.basin` and `Bicycle.disturbance_tolerance`: bike-core's `basin` module as dicts
//! of numpy arrays.

use crate::args;
use crate::bicycle::Bicycle;
use crate::errors::to_py;
use bike_core::basin::{BasinOptions, Perturbation, Recovery};
use numpy::IntoPyArray;
use numpy::ndarray::{Array1, Array2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn perturbation(name: &str, arg: &str) -> PyResult<Perturbation> {
    name.parse::<Perturbation>()
        .map_err(|e| args::bad(format!("`{arg}`: {e}")))
}

fn options(
    duration: f64,
    tolerance: f64,
    settle_time: f64,
    rays: i64,
    bisections: i64,
) -> PyResult<BasinOptions> {
    Ok(BasinOptions {
        duration: args::finite_float("duration", duration)?,
        recovery: Recovery {
            tolerance: args::finite_float("tolerance", tolerance)?,
            settle_time: args::finite_float("settle_time", settle_time)?,
        },
        rays: args::count("rays", rays)?,
        bisections: args::count("bisections", bisections)?,
        ..BasinOptions::default()
    })
}

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.basin")]
    #[pyo3(signature = (speed, vary, duration=20.0, tolerance=1e-2, settle_time=1.0, rays=32,
                        bisections=12))]
    #[allow(clippy::too_many_arguments)]
    fn basin<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::real::speed)] speed: f64,
        vary: &Bound<'py, PyDict>,
        #[pyo3(from_py_with = args::real::duration)] duration: f64,
        #[pyo3(from_py_with = args::real::tolerance)] tolerance: f64,
        #[pyo3(from_py_with = args::real::settle_time)] settle_time: f64,
        rays: i64,
        bisections: i64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = self.nonlinear()?;
        let opts = options(duration, tolerance, settle_time, rays, bisections)?;
        let mut axes = Vec::new();
        for (k, v) in vary.iter() {
            let name: String = k.extract().map_err(|_| {
                args::bad(format!(
                    "the keys of `vary` must be perturbation names, got {}",
                    args::describe(&k)
                ))
            })?;
            let p = perturbation(&name, "vary")?;
            axes.push((p, args::numbers(&v, &format!("vary[{name:?}]"))?));
        }
        let b = crate::interrupt::raising(py, |c| {
            bike_core::basin::basin(model, speed, &axes, &opts, Some(c), None)
        })?
        .map_err(to_py)?;
        let k = b.vary.len();
        let n = b.points.len();
        let d = PyDict::new(py);
        d.set_item("speed", b.speed)?;
        let names: Vec<&str> = b.vary.iter().map(|p| p.as_str()).collect();
        d.set_item("vary", names)?;
        d.set_item(
            "values",
            Array2::from_shape_fn((n, k), |(i, j)| b.points[i].values[j]).into_pyarray(py),
        )?;
        d.set_item(
            "recovered",
            Array1::from_iter(b.points.iter().map(|p| p.outcome.recovered)).into_pyarray(py),
        )?;
        let ends: Vec<&str> = b
            .points
            .iter()
            .map(|p| p.outcome.end_reason.as_str())
            .collect();
        d.set_item("end_reason", ends)?;
        d.set_item(
            "end_time",
            Array1::from_iter(b.points.iter().map(|p| p.outcome.end_time)).into_pyarray(py),
        )?;
        let details: Vec<Option<&str>> = b
            .points
            .iter()
            .map(|p| p.outcome.detail.as_deref())
            .collect();
        d.set_item("detail", details)?;
        let m = b.boundary.len();
        for (key, pick) in [
            ("boundary", 0usize),
            ("boundary_inside", 1),
            ("boundary_outside", 2),
        ] {
            let a = Array2::from_shape_fn((m, k), |(i, j)| {
                let e = &b.boundary[i];
                [&e.values, &e.inside, &e.outside][pick][j]
            });
            d.set_item(key, a.into_pyarray(py))?;
        }
        Ok(d)
    }

    #[doc = stub_doc!("Bicycle.disturbance_tolerance")]
    #[pyo3(signature = (speeds, perturbation="lean_rate", max_value=3.0, duration=20.0,
                        tolerance=1e-2, settle_time=1.0, bisections=12))]
    #[allow(clippy::too_many_arguments)]
    fn disturbance_tolerance<'py>(
        &self,
        py: Python<'py>,
        speeds: &Bound<'py, PyAny>,
        perturbation: &str,
        #[pyo3(from_py_with = args::real::max_value)] max_value: f64,
        #[pyo3(from_py_with = args::real::duration)] duration: f64,
        #[pyo3(from_py_with = args::real::tolerance)] tolerance: f64,
        #[pyo3(from_py_with = args::real::settle_time)] settle_time: f64,
        bisections: i64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = self.nonlinear()?;
        let p = self::perturbation(perturbation, "perturbation")?;
        let opts = options(duration, tolerance, settle_time, 0, bisections)?;
        let speeds = args::numbers(speeds, "speeds")?;
        let max = args::finite_float("max_value", max_value)?;
        let t = crate::interrupt::raising(py, |c| {
            bike_core::basin::disturbance_tolerance(model, &speeds, p, max, &opts, Some(c))
        })?
        .map_err(to_py)?;
        let d = PyDict::new(py);
        d.set_item("perturbation", p.as_str())?;
        d.set_item("speeds", Array1::from_vec(speeds.clone()).into_pyarray(py))?;
        d.set_item(
            "tolerance",
            Array1::from_iter(t.iter().map(|(lo, _)| *lo)).into_pyarray(py),
        )?;
        d.set_item(
            "fails_at",
            Array1::from_iter(t.iter().map(|(_, hi)| hi.unwrap_or(f64::NAN))).into_pyarray(py),
        )?;
        Ok(d)
    }
}
