//! The uncertainty of a measured bicycle: the parameters' standard deviations and
//! covariance, the budget of the critical speeds, and the arguments with which
//! `eigenvalues` and `critical_speeds` report σ. All numbers come from
//! `bike_core::uncertainty`; this module parses and formats.

use crate::args;
use crate::bicycle::{Bicycle, default_speeds, speeds_from};
use crate::errors::to_py;
use bike_core::parameters::PARAMETER_KEYS;
use bike_core::uncertainty::{
    CHUNK, Method, MonteCarlo, MonteCarloOptions, MonteCarloParts, Uncertainty,
};
use bike_core::{CriticalSpeeds, EigenSweep};
use numpy::IntoPyArray;
use numpy::PyArray3;
use numpy::ndarray::{Array2, Array3};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyTuple};

/// Samples of a Monte Carlo run when `samples` is not given (as `bike`'s default).
const DEFAULT_SAMPLES: usize = 10_000;

/// The method of the `uncertainty` argument (`None`, `"first-order"`, `"monte-carlo"`) with
/// its `samples` and `seed`, which only Monte Carlo takes.
pub(crate) fn method(
    uncertainty: Option<&Bound<'_, PyAny>>,
    samples: Option<&Bound<'_, PyAny>>,
    seed: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<Method>> {
    let name = match uncertainty {
        None => None,
        Some(u) => Some(u.extract::<String>().map_err(|_| {
            args::bad(format!(
                "`uncertainty` must be None, 'first-order' or 'monte-carlo', got {}",
                args::describe(u)
            ))
        })?),
    };
    let monte_carlo = match name.as_deref().map(|n| n.replace('_', "-")).as_deref() {
        None => None,
        Some("first-order") => Some(false),
        Some("monte-carlo") => Some(true),
        Some(_) => {
            return Err(args::bad(format!(
                "`uncertainty` must be None, 'first-order' or 'monte-carlo', got {:?}",
                name.unwrap_or_default()
            )));
        }
    };
    if monte_carlo != Some(true) && (samples.is_some() || seed.is_some()) {
        return Err(args::bad(
            "`samples` and `seed` are settings of uncertainty='monte-carlo'",
        ));
    }
    let integer = |obj: Option<&Bound<'_, PyAny>>, arg: &str| -> PyResult<Option<u64>> {
        obj.map(|o| {
            o.extract::<u64>().map_err(|_| {
                args::bad(format!(
                    "`{arg}` must be an integer that is not negative, got {}",
                    o.repr().map(|r| r.to_string()).unwrap_or_default()
                ))
            })
        })
        .transpose()
    };
    let samples = integer(samples, "samples")?;
    let seed = integer(seed, "seed")?;
    Ok(monte_carlo.map(|mc| {
        if mc {
            Method::MonteCarlo(MonteCarloOptions {
                samples: samples.map_or(DEFAULT_SAMPLES, |n| n as usize),
                seed: seed.unwrap_or(0),
            })
        } else {
            Method::FirstOrder
        }
    }))
}

/// Rows of `[σ(Re), σ(Im)]` per column as an (n, 4, 2) array, NaN where not finite.
fn sigma_array(rows: &[[[f64; 2]; 4]]) -> Array3<f64> {
    Array3::from_shape_fn((rows.len(), 4, 2), |(i, k, j)| {
        let x = rows[i][k][j];
        if x.is_finite() { x } else { f64::NAN }
    })
}

/// σ of the real and imaginary parts of the eigenvalues of `sweep` (1/s), shape (n, 4, 2),
/// NaN where not finite (a double eigenvalue in first order).
pub(crate) fn eigenvalue_sigmas<'py>(
    py: Python<'py>,
    bicycle: &Bicycle,
    sweep: &EigenSweep,
    method: &Method,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let u = bicycle.uncertainty()?;
    let p = bicycle.parameters_ref();
    let rows: Vec<[[f64; 2]; 4]> = match method {
        Method::FirstOrder => py.detach(|| u.eigenvalue_sigmas(p, sweep)),
        Method::MonteCarlo(_) => {
            let critical = sweep.critical_speeds().map_err(to_py)?;
            let s = py
                .detach(|| u.sweep_uncertainty(p, sweep, &critical, method))
                .map_err(to_py)?;
            s.eigenvalue_sigmas
                .iter()
                .map(|r| r.map(|c| c.map(|x| x.unwrap_or(f64::NAN))))
                .collect()
        }
    };
    Ok(sigma_array(&rows).into_pyarray(py))
}

/// The σ of the weave and capsize speeds (m/s; NaN where there is none) added to the dict of
/// `critical_speeds`, with the Monte Carlo intervals and sample counts.
pub(crate) fn add_critical_sigmas(
    py: Python<'_>,
    bicycle: &Bicycle,
    sweep: &EigenSweep,
    critical: &CriticalSpeeds,
    method: &Method,
    d: &Bound<'_, PyDict>,
) -> PyResult<()> {
    let u = bicycle.uncertainty()?;
    let p = bicycle.parameters_ref();
    let s = py
        .detach(|| u.sweep_uncertainty(p, sweep, critical, method))
        .map_err(to_py)?;
    let nan = f64::NAN;
    d.set_item("weave_speed_sigma", s.weave_speed_sigma.unwrap_or(nan))?;
    d.set_item("capsize_speed_sigma", s.capsize_speed_sigma.unwrap_or(nan))?;
    if let Method::MonteCarlo(_) = method {
        let interval = |x: Option<[f64; 2]>| x.map_or((nan, nan), |[a, b]| (a, b));
        d.set_item("weave_speed_interval", interval(s.weave_speed_interval))?;
        d.set_item("capsize_speed_interval", interval(s.capsize_speed_interval))?;
        d.set_item("samples", s.samples)?;
        d.set_item("invalid_samples", s.invalid_samples)?;
    }
    Ok(())
}

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.uncertainty_basis")]
    #[getter]
    fn uncertainty_basis(&self) -> Option<&'static str> {
        self.uncertainty_if_any().map(|u| u.describe())
    }

    #[doc = stub_doc!("Bicycle.sigma")]
    fn sigma<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sigma = self.uncertainty()?.sigma();
        let d = PyDict::new(py);
        for (k, s) in PARAMETER_KEYS.iter().zip(sigma) {
            d.set_item(k, s)?;
        }
        Ok(d)
    }

    #[doc = stub_doc!("Bicycle.covariance")]
    fn covariance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.uncertainty()?.covariance();
        let d = PyDict::new(py);
        d.set_item("keys", PARAMETER_KEYS.to_vec())?;
        d.set_item(
            "matrix",
            Array2::from_shape_fn((26, 26), |(i, j)| c[i][j]).into_pyarray(py),
        )?;
        Ok(d)
    }

    #[doc = stub_doc!("Bicycle.budget")]
    #[pyo3(signature = (speeds=None))]
    fn budget<'py>(
        &self,
        py: Python<'py>,
        speeds: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let u = self.uncertainty()?;
        let speeds = match speeds {
            Some(s) => speeds_from(s)?,
            None => default_speeds(),
        };
        let critical = self
            .eigen_sweep_of(py, &speeds)?
            .critical_speeds()
            .map_err(to_py)?;
        let p = self.parameters_ref();
        let budget = py
            .detach(|| u.critical_speed_sigmas(p, &critical).map(|s| u.budget(&s)))
            .map_err(to_py)?;
        let d = PyDict::new(py);
        for (key, shares) in [
            ("weave_speed", &budget.weave_speed),
            ("capsize_speed", &budget.capsize_speed),
        ] {
            let list = PyList::empty(py);
            for s in shares {
                list.append((s.measurement.as_str(), s.share))?;
            }
            d.set_item(key, list)?;
        }
        Ok(d)
    }
}

#[doc = stub_doc!("MonteCarloPart")]
#[pyclass(module = "bikedyn", frozen)]
pub struct MonteCarloPart {
    parts: MonteCarloParts,
    speeds: usize,
}

/// Little-endian bytes of numbers, and back: the exact transport of a part.
fn to_bytes<T: Copy, const N: usize>(xs: &[T], f: impl Fn(T) -> [u8; N]) -> Vec<u8> {
    xs.iter().flat_map(|x| f(*x)).collect()
}

#[pymethods]
impl MonteCarloPart {
    #[doc = stub_doc!("MonteCarloPart.chunks")]
    #[getter]
    fn chunks(&self) -> Vec<usize> {
        self.parts.chunks.iter().map(|c| c.first / CHUNK).collect()
    }

    /// Unpickling (private): the part from its flat arrays' bytes.
    #[staticmethod]
    fn _from_bytes(integers: &[u8], floats: &[u8], speeds: usize) -> PyResult<Self> {
        let ints: Vec<u64> = integers
            .chunks_exact(8)
            .map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect();
        let nums: Vec<f64> = floats
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect();
        let parts = MonteCarloParts::from_flat(&ints, &nums, speeds).map_err(to_py)?;
        Ok(MonteCarloPart { parts, speeds })
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let me = slf.get();
        let (ints, nums) = me.parts.to_flat();
        let ints = PyBytes::new(py, &to_bytes(&ints, u64::to_le_bytes));
        let nums = PyBytes::new(py, &to_bytes(&nums, f64::to_le_bytes));
        let from = py.get_type::<MonteCarloPart>().getattr("_from_bytes")?;
        let args = PyTuple::new(
            py,
            [
                ints.into_any(),
                nums.into_any(),
                me.speeds.into_pyobject(py)?.into_any(),
            ],
        )?;
        Ok((from, args))
    }

    fn __repr__(&self) -> String {
        format!("MonteCarloPart(chunks={:?})", self.chunks())
    }
}

/// A count or seed that must not be negative.
fn count(x: i64, arg: &str) -> PyResult<usize> {
    usize::try_from(x).map_err(|_| {
        args::bad(format!(
            "`{arg}` must be an integer that is not negative, got {x}"
        ))
    })
}

/// The dict of a Monte Carlo run: the σ and intervals of the critical speeds, the sample
/// counts and the eigenvalues' σ (n, 4, 2).
fn monte_carlo_dict<'py>(py: Python<'py>, mc: &MonteCarlo) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let nan = f64::NAN;
    let sigma =
        |s: &Option<bike_core::uncertainty::SpeedSamples>| s.as_ref().map_or(nan, |s| s.sigma);
    let interval = |s: &Option<bike_core::uncertainty::SpeedSamples>| {
        s.as_ref()
            .map_or((nan, nan), |s| (s.interval[0], s.interval[1]))
    };
    d.set_item("weave_speed_sigma", sigma(&mc.weave_speed))?;
    d.set_item("capsize_speed_sigma", sigma(&mc.capsize_speed))?;
    d.set_item("weave_speed_interval", interval(&mc.weave_speed))?;
    d.set_item("capsize_speed_interval", interval(&mc.capsize_speed))?;
    d.set_item("samples", mc.samples)?;
    d.set_item("invalid_samples", mc.invalid)?;
    d.set_item(
        "eigenvalue_sigmas",
        sigma_array(&mc.eigenvalue_sigmas).into_pyarray(py),
    )?;
    Ok(d)
}

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.monte_carlo_chunks")]
    #[staticmethod]
    fn monte_carlo_chunks(samples: i64) -> PyResult<usize> {
        Ok(Uncertainty::monte_carlo_chunks(count(samples, "samples")?))
    }

    #[doc = stub_doc!("Bicycle.monte_carlo_part")]
    #[pyo3(signature = (speeds, *, samples, seed=0, chunks))]
    fn monte_carlo_part(
        &self,
        py: Python<'_>,
        speeds: &Bound<'_, PyAny>,
        samples: i64,
        seed: i64,
        chunks: (i64, i64),
    ) -> PyResult<MonteCarloPart> {
        let u = self.uncertainty()?;
        let (samples, seed) = (count(samples, "samples")?, count(seed, "seed")? as u64);
        let chunks = (count(chunks.0, "chunks")?, count(chunks.1, "chunks")?);
        let speeds = speeds_from(speeds)?;
        let sweep = self.eigen_sweep_of(py, &speeds)?;
        let critical = sweep.critical_speeds().map_err(to_py)?;
        let p = self.parameters_ref();
        let options = MonteCarloOptions { samples, seed };
        let parts = py
            .detach(|| u.monte_carlo_parts(p, &sweep, &critical, &options, chunks.0..chunks.1))
            .map_err(to_py)?;
        Ok(MonteCarloPart {
            parts,
            speeds: speeds.len(),
        })
    }

    #[doc = stub_doc!("Bicycle.monte_carlo_merge")]
    fn monte_carlo_merge<'py>(
        &self,
        py: Python<'py>,
        speeds: &Bound<'py, PyAny>,
        parts: Vec<PyRef<'py, MonteCarloPart>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        self.uncertainty()?;
        let speeds = speeds_from(speeds)?;
        if let Some(p) = parts.iter().find(|p| p.speeds != speeds.len()) {
            return Err(args::bad(format!(
                "a Monte Carlo part of a sweep over {} speeds, merged over {}",
                p.speeds,
                speeds.len()
            )));
        }
        let critical = self
            .eigen_sweep_of(py, &speeds)?
            .critical_speeds()
            .map_err(to_py)?;
        let all = MonteCarloParts::concat(parts.iter().map(|p| p.parts.clone()).collect())
            .map_err(to_py)?;
        monte_carlo_dict(py, &all.merge(&critical))
    }

    #[doc = stub_doc!("Bicycle.monte_carlo")]
    #[pyo3(signature = (speeds=None, *, samples=10_000, seed=0))]
    fn monte_carlo<'py>(
        &self,
        py: Python<'py>,
        speeds: Option<&Bound<'py, PyAny>>,
        samples: i64,
        seed: i64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let u = self.uncertainty()?;
        let (samples, seed) = (count(samples, "samples")?, count(seed, "seed")? as u64);
        let speeds = match speeds {
            Some(s) => speeds_from(s)?,
            None => default_speeds(),
        };
        let sweep = self.eigen_sweep_of(py, &speeds)?;
        let critical = sweep.critical_speeds().map_err(to_py)?;
        let p = self.parameters_ref();
        let options = MonteCarloOptions { samples, seed };
        let mc = py
            .detach(|| u.monte_carlo(p, &sweep, &critical, &options))
            .map_err(to_py)?;
        monte_carlo_dict(py, &mc)
    }
}
