//! `Bicycle.sweep`: critical speeds over a grid of one or two parameters.

use crate::args;
use crate::bicycle::Bicycle;
use crate::errors::to_py;
use numpy::IntoPyArray;
use numpy::ndarray::{Array1, Array2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.sweep")]
    #[pyo3(signature = (vary, speeds=None))]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        vary: &Bound<'py, PyDict>,
        speeds: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        use bike_core::sweep::{SweepAxis, sweep};
        let mut axes = Vec::new();
        for (k, v) in vary.iter() {
            let key: String = k.extract().map_err(|_| {
                args::bad(format!(
                    "the keys of `vary` must be parameter names, got {}",
                    args::describe(&k)
                ))
            })?;
            let values = args::numbers(&v, &format!("vary[{key:?}]"))?;
            axes.push(SweepAxis::new(&key, values).map_err(to_py)?);
        }
        let speeds: Vec<f64> = match speeds {
            Some(s) if !s.is_none() => args::numbers(s, "speeds")?,
            _ => (0..=100).map(|i| i as f64 * 0.1).collect(),
        };
        let base = self.parameters_ref().clone();
        let design = self.design().copied();
        let s = crate::interrupt::raising(py, |cancel| match design {
            Some(d) => bike_core::sweep::sweep_design(&d, &axes, &speeds, Some(cancel), None),
            None => sweep(&base, &axes, &speeds, Some(cancel), None),
        })?
        .map_err(to_py)?;
        let n = s.points.len();
        let m = speeds.len();
        let d = PyDict::new(py);
        d.set_item("keys", s.keys.clone())?;
        let nk = s.keys.len();
        d.set_item(
            "values",
            Array2::from_shape_fn((n, nk), |(i, j)| s.points[i].values[j]).into_pyarray(py),
        )?;
        let ev = numpy::ndarray::Array3::from_shape_fn((n, m, 4), |(i, j, k)| {
            match &s.points[i].result {
                Ok((sw, _)) => sw.eigenvalues[j][k],
                Err(_) => numpy::Complex64::new(f64::NAN, f64::NAN),
            }
        });
        d.set_item("eigenvalues", ev.into_pyarray(py))?;
        let crit = |f: fn(&bike_core::CriticalSpeeds) -> Option<f64>| {
            Array1::from_iter(s.points.iter().map(|p| match &p.result {
                Ok((_, c)) => f(c).unwrap_or(f64::NAN),
                Err(_) => f64::NAN,
            }))
        };
        d.set_item("weave_speed", crit(|c| c.weave_speed).into_pyarray(py))?;
        d.set_item("capsize_speed", crit(|c| c.capsize_speed).into_pyarray(py))?;
        let errors: Vec<Option<String>> = s
            .points
            .iter()
            .map(|p| p.result.as_ref().err().map(|e| e.to_string()))
            .collect();
        d.set_item("errors", errors)?;
        Ok(d)
    }
}
