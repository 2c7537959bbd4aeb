//! `Bicycle.periodic_orbits`: bike-core's `hopf` and `periodic` modules as dicts of numpy
//! arrays, with the names of `bike orbits --format json`.

use crate::args;
use crate::bicycle::Bicycle;
use crate::errors::to_py;
use crate::simulation::Simulation;
use bike_core::periodic::{
    BranchOptions, CollocationOptions, Continuation, EnergyDirection, OrbitBranch, PeriodicOrbit,
};
use numpy::ndarray::{Array1, Array2};
use numpy::{Complex64, IntoPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyDict, PyList};

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.periodic_orbits")]
    #[pyo3(signature = (handlebar="forward", max_orbits=20, step=0.02, intervals=40, continuation="energy", start=None, direction="down", adaptive_mesh=false))]
    #[allow(clippy::too_many_arguments)]
    fn periodic_orbits<'py>(
        &self,
        py: Python<'py>,
        handlebar: &str,
        max_orbits: i64,
        #[pyo3(from_py_with = args::real::step)] step: f64,
        intervals: i64,
        continuation: &str,
        start: Option<&Bound<'py, PyAny>>,
        direction: &str,
        adaptive_mesh: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let arclength =
            args::named::<Continuation>("continuation", continuation)? == Continuation::Arclength;
        let direction = args::named::<EnergyDirection>("direction", direction)?;
        let h = crate::nonlinear::handlebar(handlebar)?;
        let opts = CollocationOptions {
            intervals: args::count("intervals", intervals)?,
            adaptive_mesh,
            ..CollocationOptions::default()
        };
        let max_orbits = args::count("max_orbits", max_orbits)?;
        let step = args::finite_float("step", step)?;
        let start = start.map(start_orbit).transpose()?;
        let model = self.nonlinear()?;
        let branch_options = BranchOptions::new(max_orbits, step, opts);
        let (hopf, orbits, branch) = py
            .detach(|| {
                let hopf = model.weave_hopf(h)?;
                let mut branch = match &start {
                    Some((times, states, period)) => model.orbit_branch_from(
                        times,
                        states,
                        *period,
                        h,
                        direction,
                        &branch_options,
                    )?,
                    None if arclength => model.orbit_branch(&hopf, &branch_options)?,
                    None => model.weave_orbit_levels(&hopf, max_orbits, step, &opts)?,
                };
                let orbits = std::mem::take(&mut branch.orbits);
                Ok::<_, bike_core::BikeError>((hopf, orbits, branch))
            })
            .map_err(to_py)?;
        let d = PyDict::new(py);
        let hd = PyDict::new(py);
        hd.set_item("handlebar", hopf.handlebar.as_str())?;
        hd.set_item("speed", hopf.speed)?;
        hd.set_item("frequency", hopf.frequency)?;
        hd.set_item("period", hopf.period)?;
        hd.set_item("energy", hopf.energy)?;
        hd.set_item(
            "first_lyapunov_coefficient",
            hopf.first_lyapunov_coefficient,
        )?;
        hd.set_item("criticality", hopf.criticality.as_str())?;
        d.set_item("hopf", hd)?;
        let list = PyList::empty(py);
        for o in &orbits {
            list.append(orbit_dict(py, o)?)?;
        }
        d.set_item("orbits", list)?;
        set_branch(py, &d, &branch)?;
        Ok(d)
    }

    #[doc = stub_doc!("Bicycle.periodic_orbit_from")]
    #[pyo3(signature = (run, handlebar="forward", intervals=40))]
    fn periodic_orbit_from<'py>(
        &self,
        py: Python<'py>,
        run: PyRef<'py, Simulation>,
        handlebar: &str,
        intervals: i64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let h = crate::nonlinear::handlebar(handlebar)?;
        let opts = CollocationOptions {
            intervals: args::count("intervals", intervals)?,
            ..CollocationOptions::default()
        };
        let t = run.trajectory();
        let states = t.hands_free_states();
        let model = self.nonlinear()?;
        let orbit = py
            .detach(|| model.orbit_from_samples(&t.time, &states, h, &opts))
            .map_err(to_py)?;
        orbit_dict(py, &orbit)
    }
}

/// The `time`, `states` and `period` of an orbit dict (`start` of `periodic_orbits`).
fn start_orbit(start: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, Vec<[f64; 5]>, f64)> {
    let item = |key: &str| {
        start.get_item(key).map_err(|_| {
            args::bad(format!(
                "`start` must be an orbit (a dict with `time`, `states` and `period`, as \
                 `periodic_orbit_from` returns), got {} without `{key}`",
                args::describe(start)
            ))
        })
    };
    let times = args::numbers(&item("time")?, "start['time']")?;
    let states = args::rows(&item("states")?, "start['states']", 5)?;
    let period: f64 = item("period")?
        .extract()
        .map_err(|_| args::bad("`start['period']` must be a number"))?;
    let states = states
        .rows()
        .into_iter()
        .map(|r| std::array::from_fn(|k| r[k]))
        .collect();
    Ok((times, states, period))
}

/// `points` and `end` of a pseudo-arclength branch, as `bike orbits --continuation arclength`.
fn set_branch(py: Python<'_>, d: &Bound<'_, PyDict>, b: &OrbitBranch) -> PyResult<()> {
    let points = PyList::empty(py);
    for p in &b.points {
        let pd = PyDict::new(py);
        pd.set_item("kind", p.kind.as_str())?;
        pd.set_item("index", p.index)?;
        pd.set_item("mean_speed", p.mean_speed)?;
        pd.set_item("energy", p.energy)?;
        pd.set_item("period", p.period)?;
        pd.set_item("lean_amplitude", p.lean_amplitude)?;
        match p.multiplier {
            Some(m) => pd.set_item("multiplier", PyComplex::from_doubles(py, m.re, m.im))?,
            None => pd.set_item("multiplier", py.None())?,
        }
        pd.set_item("stable_after", p.stable_after)?;
        pd.set_item("located", p.located)?;
        points.append(pd)?;
    }
    d.set_item("points", points)?;
    d.set_item("end", b.end.as_str())
}

/// One orbit as a dict (the keys of an element of `orbits` in `bike orbits --format json`).
fn orbit_dict<'py>(py: Python<'py>, o: &PeriodicOrbit) -> PyResult<Bound<'py, PyDict>> {
    let od = PyDict::new(py);
    od.set_item("period", o.period)?;
    od.set_item("energy", o.energy)?;
    od.set_item("mean_speed", o.mean_speed)?;
    od.set_item("lean_amplitude", o.lean_amplitude)?;
    od.set_item("steer_amplitude", o.steer_amplitude)?;
    od.set_item("unfolding", o.unfolding)?;
    od.set_item("stable", o.stable)?;
    let mu: Vec<Complex64> = o
        .floquet_multipliers
        .iter()
        .map(|m| Complex64::new(m.re, m.im))
        .collect();
    od.set_item("floquet_multipliers", Array1::from_vec(mu).into_pyarray(py))?;
    let s = PyDict::new(py);
    for (k, v) in [
        "lean",
        "steer",
        "lean_rate",
        "steer_rate",
        "rear_wheel_rate",
    ]
    .iter()
    .zip(o.state)
    {
        s.set_item(k, v)?;
    }
    s.set_item("speed", o.speed)?;
    od.set_item("state", s)?;
    od.set_item("time", Array1::from_vec(o.times.clone()).into_pyarray(py))?;
    let n = o.states.len();
    od.set_item(
        "states",
        Array2::from_shape_fn((n, 5), |(i, k)| o.states[i][k]).into_pyarray(py),
    )?;
    Ok(od)
}
