//! `Bicycle.simulate` and the `Simulation` it returns: samples as numpy arrays, the end
//! reason, MCAP export.

use crate::args;
use crate::bicycle::Bicycle;
use crate::errors::to_py;
use bike_core::{NonlinearModel, ReducedState};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

/// A torque argument: a number (N m), a signal string (``step:1:0.5``, …, ``csv:PATH``
/// for a table of ``time,value`` rows) or an array of shape (n, 2) of such rows.
fn parse_signal(
    obj: Option<&Bound<'_, PyAny>>,
    arg: &str,
) -> PyResult<bike_core::simulate::Signal> {
    use bike_core::simulate::Signal;
    let Some(o) = obj.filter(|o| !o.is_none()) else {
        return Ok(Signal::Constant(0.0));
    };
    let named = |e: bike_core::InputError| args::bad(format!("`{arg}`: {e}"));
    let signal = if let Ok(v) = o.extract::<f64>() {
        Signal::Constant(v)
    } else if let Ok(spec) = o.extract::<String>() {
        match spec.strip_prefix("csv:") {
            Some(path) => {
                let text = std::fs::read_to_string(path).map_err(|e| {
                    args::bad(format!("`{arg}`: cannot read torque table {path}: {e}"))
                })?;
                Signal::from_csv(&text).map_err(named)?
            }
            None => spec.parse::<Signal>().map_err(named)?,
        }
    } else {
        match args::rows(o, arg, 2) {
            Ok(rows) => Signal::Table(rows.rows().into_iter().map(|r| (r[0], r[1])).collect()),
            // A table of the right shape whose numbers are not all finite: say which.
            Err(e) if args::table_shaped(o, 2) => return Err(e),
            Err(_) => {
                return Err(args::bad(format!(
                    "`{arg}` must be a number (N m), a signal string such as 'step:1:0.5' or \
                     'csv:PATH', or an array of (time, value) rows, got {}",
                    args::describe(o)
                )));
            }
        }
    };
    signal.validate().map_err(named)?;
    Ok(signal)
}

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.simulate")]
    #[pyo3(signature = (speed, lean=0.0, steer=0.0, lean_rate=0.0, steer_rate=0.0, duration=10.0,
                        rate=100.0, steer_torque=None, lean_torque=None, drive_torque=None,
                        cruise_speed=None, cruise_gain=20.0, cruise_max_torque=15.0,
                        controller="none",
                        rtol=1e-10, atol=1e-12, contact_forces=true, sample_thread=false))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::real::speed)] speed: f64,
        #[pyo3(from_py_with = args::real::lean)] lean: f64,
        #[pyo3(from_py_with = args::real::steer)] steer: f64,
        #[pyo3(from_py_with = args::real::lean_rate)] lean_rate: f64,
        #[pyo3(from_py_with = args::real::steer_rate)] steer_rate: f64,
        #[pyo3(from_py_with = args::real::duration)] duration: f64,
        #[pyo3(from_py_with = args::real::rate)] rate: f64,
        steer_torque: Option<&Bound<'py, PyAny>>,
        lean_torque: Option<&Bound<'py, PyAny>>,
        drive_torque: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = args::optional_real::cruise_speed)] cruise_speed: Option<f64>,
        #[pyo3(from_py_with = args::real::cruise_gain)] cruise_gain: f64,
        #[pyo3(from_py_with = args::real::cruise_max_torque)] cruise_max_torque: f64,
        controller: &str,
        #[pyo3(from_py_with = args::real::rtol)] rtol: f64,
        #[pyo3(from_py_with = args::real::atol)] atol: f64,
        contact_forces: bool,
        sample_thread: bool,
    ) -> PyResult<Simulation> {
        use bike_core::simulate::{Controller, Inputs, RunControl, SimOptions, dop853::Tolerances};
        // Named as the caller passed it (the state's rear wheel rate is derived from it).
        if !speed.is_finite() {
            return Err(to_py(bike_core::InputError::InvalidSpeed { speed }));
        }
        let model = self.nonlinear()?.clone();
        let linear = bike_core::LinearModel::new(model.parameters()).map_err(to_py)?;
        let feedback = controller
            .parse::<Controller>()
            .map_err(|e| args::bad(format!("`controller`: {e}")))?
            .feedback(&linear, speed)
            .map_err(to_py)?;
        let inputs = Inputs {
            lean: parse_signal(lean_torque, "lean_torque")?,
            steer: parse_signal(steer_torque, "steer_torque")?,
            drive: parse_signal(drive_torque, "drive_torque")?,
            feedback,
            cruise: cruise_speed.map(|speed| bike_core::simulate::Cruise {
                speed,
                gain: cruise_gain,
                max_torque: cruise_max_torque,
            }),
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
        // A Ctrl-C ends the run where it is: the partial run is returned, its end reason
        // `interrupted`.
        let (run, _interrupt) = crate::interrupt::run(py, |cancel| {
            let control = RunControl {
                cancel: Some(cancel),
                progress: None,
                sample_thread,
                ..Default::default()
            };
            model.simulate_with(&initial, &inputs, &opts, &control)
        });
        let run = run.map_err(to_py)?;
        Ok(Simulation {
            model,
            run,
            options: format!(
                "speed={speed} lean={lean} steer={steer} lean_rate={lean_rate} steer_rate={steer_rate} duration={duration} rate={rate} controller={controller} rtol={rtol} atol={atol} contact_forces={contact_forces}"
            ),
        })
    }
}

/// The items of a run, in the order of the attributes.
const KEYS: [&str; 15] = [
    "time",
    "q",
    "u",
    "energy",
    "speed",
    "inputs",
    "work",
    "contact_forces",
    "end_reason",
    "end_time",
    "steps",
    "rejected_steps",
    "evaluations",
    "energy_drift",
    "max_constraint_residual",
];

/// The channels of the state by name: each coordinate (`lean`, …, the names of
/// [`bike_core::kinematics::coordinate::NAMES`], the columns of `q`) and its rate
/// (`lean_rate`, …, the columns of `u`).
fn channel(name: &str) -> Option<(bool, usize)> {
    use bike_core::kinematics::coordinate::NAMES;
    if let Some(i) = NAMES.iter().position(|n| *n == name) {
        return Some((false, i));
    }
    let base = name.strip_suffix("_rate")?;
    NAMES.iter().position(|n| *n == base).map(|i| (true, i))
}

/// Every key of a run: its attributes, then the sixteen channels.
fn all_keys() -> Vec<String> {
    use bike_core::kinematics::coordinate::NAMES;
    KEYS.iter()
        .map(|k| k.to_string())
        .chain(NAMES.iter().map(|n| n.to_string()))
        .chain(NAMES.iter().map(|n| format!("{n}_rate")))
        .collect()
}

#[doc = stub_doc!("Simulation")]
#[pyclass(frozen, module = "bikedyn._bikedyn")]
pub struct Simulation {
    model: NonlinearModel,
    run: bike_core::simulate::Trajectory,
    options: String,
}

impl Simulation {
    /// A run of `model` made with `options` (as the repr and pickles record them).
    pub(crate) fn new(
        model: NonlinearModel,
        run: bike_core::simulate::Trajectory,
        options: String,
    ) -> Self {
        Simulation {
            model,
            run,
            options,
        }
    }

    /// The run as the core returned it.
    pub(crate) fn trajectory(&self) -> &bike_core::simulate::Trajectory {
        &self.run
    }
}

#[pymethods]
impl Simulation {
    #[doc = stub_doc!("Simulation.time")]
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from_vec(self.run.time.clone()).into_pyarray(py)
    }
    #[doc = stub_doc!("Simulation.q")]
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let r = &self.run.q;
        Array2::from_shape_fn((r.len(), 8), |(i, j)| r[i][j]).into_pyarray(py)
    }
    #[doc = stub_doc!("Simulation.u")]
    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let r = &self.run.u;
        Array2::from_shape_fn((r.len(), 8), |(i, j)| r[i][j]).into_pyarray(py)
    }
    #[doc = stub_doc!("Simulation.energy")]
    #[getter]
    fn energy<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from_vec(self.run.energy.clone()).into_pyarray(py)
    }
    #[doc = stub_doc!("Simulation.speed")]
    #[getter]
    fn speed<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from_vec(self.run.speed.clone()).into_pyarray(py)
    }
    #[doc = stub_doc!("Simulation.inputs")]
    #[getter]
    fn inputs<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let r = &self.run.inputs;
        Array2::from_shape_fn((r.len(), 3), |(i, j)| r[i][j]).into_pyarray(py)
    }
    #[doc = stub_doc!("Simulation.work")]
    #[getter]
    fn work<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let r = &self.run.work;
        Array2::from_shape_fn((r.len(), 3), |(i, j)| r[i][j]).into_pyarray(py)
    }
    #[doc = stub_doc!("Simulation.contact_forces")]
    #[getter]
    fn contact_forces<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray3<f64>> {
        let r = &self.run.contact_forces;
        numpy::ndarray::Array3::from_shape_fn((r.len(), 2, 3), |(i, w, k)| {
            if w == 0 { r[i].rear[k] } else { r[i].front[k] }
        })
        .into_pyarray(py)
    }
    #[doc = stub_doc!("Simulation.end_reason")]
    #[getter]
    fn end_reason(&self) -> &'static str {
        self.run.end_reason.as_str()
    }
    #[doc = stub_doc!("Simulation.end_time")]
    #[getter]
    fn end_time(&self) -> f64 {
        self.run.end_time
    }
    #[doc = stub_doc!("Simulation.steps")]
    #[getter]
    fn steps(&self) -> usize {
        self.run.steps
    }
    #[doc = stub_doc!("Simulation.rejected_steps")]
    #[getter]
    fn rejected_steps(&self) -> usize {
        self.run.rejected_steps
    }
    #[doc = stub_doc!("Simulation.evaluations")]
    #[getter]
    fn evaluations(&self) -> usize {
        self.run.evaluations
    }
    #[doc = stub_doc!("Simulation.energy_drift")]
    #[getter]
    fn energy_drift(&self) -> f64 {
        self.run.energy_drift
    }
    #[doc = stub_doc!("Simulation.max_constraint_residual")]
    #[getter]
    fn max_constraint_residual(&self) -> f64 {
        self.run.max_constraint_residual
    }
    /// Item access by name, e.g. ``run["q"]`` (the same values as the attributes) or
    /// ``run["lean"]`` (a column of ``q`` or ``u``).
    fn __getitem__<'py>(
        slf: &Bound<'py, Self>,
        key: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let name = key.extract::<String>().ok();
        match name.as_deref().map(|n| (n, channel(n))) {
            Some((n, _)) if KEYS.contains(&n) => slf.getattr(n),
            Some((_, Some((rate, i)))) => {
                let run = &slf.get().run;
                let rows = if rate { &run.u } else { &run.q };
                let column = Array1::from_iter(rows.iter().map(|r| r[i]));
                Ok(column.into_pyarray(slf.py()).into_any())
            }
            _ => Err(pyo3::exceptions::PyKeyError::new_err(key.clone().unbind())),
        }
    }
    fn __contains__(&self, key: &Bound<'_, PyAny>) -> bool {
        key.extract::<String>()
            .is_ok_and(|k| KEYS.contains(&k.as_str()) || channel(&k).is_some())
    }
    fn __len__(&self) -> usize {
        all_keys().len()
    }
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        PyList::new(py, all_keys())?
            .into_any()
            .try_iter()
            .map(Bound::into_any)
    }
    #[doc = stub_doc!("Simulation.keys")]
    fn keys(&self) -> Vec<String> {
        all_keys()
    }
    #[doc = stub_doc!("Simulation.values")]
    fn values<'py>(slf: &Bound<'py, Self>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let py = slf.py();
        all_keys()
            .iter()
            .map(|k| Self::__getitem__(slf, &pyo3::types::PyString::new(py, k).into_any()))
            .collect()
    }
    #[doc = stub_doc!("Simulation.items")]
    fn items<'py>(slf: &Bound<'py, Self>) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
        let py = slf.py();
        all_keys()
            .into_iter()
            .map(|k| {
                let v = Self::__getitem__(slf, &pyo3::types::PyString::new(py, &k).into_any())?;
                Ok((k, v))
            })
            .collect()
    }
    #[doc = stub_doc!("Simulation.get")]
    #[pyo3(signature = (key, default=None))]
    fn get<'py>(
        slf: &Bound<'py, Self>,
        key: &Bound<'py, PyAny>,
        default: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if slf.get().__contains__(key) {
            Self::__getitem__(slf, key)
        } else {
            Ok(default.unwrap_or_else(|| slf.py().None().into_bound(slf.py())))
        }
    }
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Simulation>().is_ok_and(|o| {
            let o = o.get();
            o.run == self.run
                && o.options == self.options
                && o.model.parameters() == self.model.parameters()
        })
    }
    /// A run is immutable: its copies are itself.
    fn __copy__(slf: Bound<'_, Self>) -> Bound<'_, Self> {
        slf
    }
    fn __deepcopy__<'py>(slf: Bound<'py, Self>, _memo: &Bound<'py, PyAny>) -> Bound<'py, Self> {
        slf
    }
    /// Pickle support: the bicycle, the run as JSON text (floats exactly) and its options.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let bicycle = Bicycle::new(this.model.parameters().clone())?;
        let run = serde_json::to_string(&this.run)
            .map_err(|e| args::bad(format!("this run cannot be pickled: {e}")))?;
        let ctor = py.get_type::<Simulation>().getattr("_restore")?;
        let args = (bicycle, run, this.options.clone()).into_pyobject(py)?;
        PyTuple::new(py, [ctor.into_any(), args.into_any()])
    }
    /// Unpickling (private).
    #[staticmethod]
    fn _restore(bicycle: &Bound<'_, Bicycle>, run: &str, options: String) -> PyResult<Self> {
        let run =
            serde_json::from_str(run).map_err(|e| args::bad(format!("not a pickled run: {e}")))?;
        Ok(Simulation {
            model: bicycle.get().nonlinear()?.clone(),
            run,
            options,
        })
    }
    #[doc = stub_doc!("Simulation.to_mcap")]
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
