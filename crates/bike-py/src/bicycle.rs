//! `Bicycle`: a validated benchmark parameter set and its linear model.

use crate::args;
use crate::errors::to_py;
use bike_core::uncertainty::Uncertainty;
use bike_core::{CriticalSpeeds, EigenSweep, LinearModel, NonlinearModel, Parameters, SpeedGrid};
use numpy::ndarray::{Array1, Array2};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

/// Two Python objects returned as a tuple.
type Pair<'py, A, B> = (Bound<'py, A>, Bound<'py, B>);

#[doc = stub_doc!("Bicycle")]
#[pyclass(frozen, module = "bikedyn._bikedyn")]
pub struct Bicycle {
    parameters: Parameters,
    model: LinearModel,
    /// The nonlinear model, or why there is none (a bicycle on skates has a linear model
    /// only).
    nonlinear: Result<NonlinearModel, bike_core::ParameterError>,
    /// The dimensions it was built from, where it was (geometric sweeps need them).
    design: Option<bike_core::geometry::Design>,
    /// How sure its parameters are, where its file said (bench measurements, or stated
    /// standard deviations).
    uncertainty: Option<Uncertainty>,
    /// The file name and text it was read from, where it has an uncertainty: what a pickle
    /// of it holds, so that the uncertainty survives (the parameters alone do not carry it).
    source: Option<(String, String)>,
    /// The rider seated on it, where one is (`with_rider`): the rider, for pickling, and
    /// what the seating solved.
    seated: Option<std::sync::Arc<crate::rider::Seated>>,
}

impl Bicycle {
    /// Validate the parameters (warnings become `bikedyn.ParameterWarning`) and build both
    /// models.
    pub(crate) fn new(parameters: Parameters) -> PyResult<Self> {
        let warnings = parameters.validate_linear().map_err(to_py)?;
        let model = LinearModel::new(&parameters).map_err(to_py)?;
        Python::attach(|py| {
            warnings.iter().try_for_each(|w| {
                crate::errors::warn::<crate::errors::ParameterWarning>(py, &w.to_string())
            })
        })?;
        let nonlinear = NonlinearModel::new(&parameters);
        Ok(Bicycle {
            parameters,
            model,
            nonlinear,
            design: None,
            uncertainty: None,
            source: None,
            seated: None,
        })
    }

    /// The bicycle of a design, which it keeps for sweeps of geometric names.
    pub(crate) fn from_design(
        design: bike_core::geometry::Design,
        name: Option<String>,
    ) -> PyResult<Self> {
        let p = design.parameters(name).map_err(to_py)?;
        Ok(Bicycle {
            design: Some(design),
            ..Self::new(p)?
        })
    }

    /// The bicycle of a resolved name, keeping its design and its uncertainty where it has
    /// them (and, with an uncertainty, the file it was read from, for pickling).
    fn from_named(
        b: bike_core::bicycles::Bicycle,
        source: Option<(String, String)>,
    ) -> PyResult<Self> {
        let design = b.design;
        let source = source.filter(|_| b.uncertainty.is_some());
        Ok(Bicycle {
            design,
            uncertainty: b.uncertainty,
            source,
            ..Self::new(b.parameters)?
        })
    }

    /// Its uncertainty, or an `InputError` saying that it has none.
    pub(crate) fn uncertainty(&self) -> PyResult<&Uncertainty> {
        self.uncertainty.as_ref().ok_or_else(|| {
            let name = match &self.parameters.name {
                Some(n) => format!("bicycle {n:?}"),
                None => "this bicycle".to_string(),
            };
            crate::args::bad(format!(
                "{name} has no uncertainty: only a file that gives standard deviations has one \
                 (a BicycleParameters bench file `<Name>Measured.txt`, or parameters with \
                 `+/-`), read with Bicycle.from_file"
            ))
        })
    }

    /// The rider seated on it, if any.
    pub(crate) fn seated(&self) -> Option<&crate::rider::Seated> {
        self.seated.as_deref()
    }

    /// This bicycle with `rider` seated on it and added to its rear frame, the uncertainty
    /// carried; an `InputError` without bench measurements, with a rider already seated,
    /// or where the rider cannot reach.
    pub(crate) fn seat(&self, rider: crate::rider::Rider) -> PyResult<Self> {
        let bench = match self.uncertainty.as_ref().map(|u| &u.source) {
            Some(bike_core::bench::Source::Bench(bench)) => bench,
            _ => {
                let name = match &self.parameters.name {
                    Some(n) => format!("bicycle {n:?}"),
                    None => "this bicycle".to_string(),
                };
                return Err(crate::args::bad(format!(
                    "{name} has no bench measurements: only a bicycle read from a \
                     BicycleParameters bench file `<Name>Measured.txt` (Bicycle.from_file) \
                     can seat a rider"
                )));
            }
        };
        if self.seated.is_some() {
            return Err(crate::args::bad(
                "this bicycle already has a rider: seat the rider on the bicycle without one",
            ));
        }
        let seated = rider
            .rider
            .seat_on_parameters(bench, &self.parameters)
            .map_err(|e| crate::errors::InputError::new_err(e.to_string()))?;
        let uncertainty = self
            .uncertainty
            .as_ref()
            .map(|u| u.with_rear_frame_addition(&self.parameters, &seated.body));
        Ok(Bicycle {
            uncertainty,
            source: self.source.clone(),
            seated: Some(std::sync::Arc::new(crate::rider::Seated {
                rider,
                seated: seated.clone(),
            })),
            design: None,
            ..Self::new(seated.parameters)?
        })
    }

    /// Its uncertainty, where it has one.
    pub(crate) fn uncertainty_if_any(&self) -> Option<&Uncertainty> {
        self.uncertainty.as_ref()
    }

    /// The design it was built from, if any.
    pub fn design(&self) -> Option<&bike_core::geometry::Design> {
        self.design.as_ref()
    }

    /// The nonlinear model of this bicycle; a `ParameterError` where the parameters define a
    /// linear model only.
    pub fn nonlinear(&self) -> PyResult<&NonlinearModel> {
        self.nonlinear.as_ref().map_err(|e| to_py(e.clone()))
    }

    /// The parameters.
    pub fn parameters_ref(&self) -> &Parameters {
        &self.parameters
    }
}

fn matrix<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &bike_core::nalgebra::SMatrix<f64, R, C>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((R, C), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// Speeds (m/s) from a float or any 1-D array-like of numbers.
pub(crate) fn speeds_from(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    crate::args::numbers(obj, "speeds")
}

/// Sweeps up to this many speeds run in place; longer ones where Ctrl-C can stop them.
const INLINE_SPEEDS: usize = 100_000;

/// The speed argument, m/s, given as ``speed`` or by its old name ``v`` (which warns).
pub(crate) fn speed_arg(py: Python<'_>, speed: Option<f64>, v: Option<f64>) -> PyResult<f64> {
    let speed = match (speed, v) {
        (Some(_), Some(_)) => {
            return Err(crate::args::bad(
                "give the speed once: `speed` (`v` is its old name)",
            ));
        }
        (Some(s), None) => s,
        (None, Some(v)) => {
            PyErr::warn(
                py,
                &py.get_type::<pyo3::exceptions::PyDeprecationWarning>()
                    .into_any(),
                c"the argument `v` is now called `speed`; `v` will be removed in a later release",
                // The caller's line (the innermost Python frame; this call has none).
                1,
            )?;
            v
        }
        (None, None) => return Err(crate::args::bad("missing the argument `speed` (m/s)")),
    };
    if speed.is_finite() {
        Ok(speed)
    } else {
        Err(to_py(bike_core::InputError::InvalidSpeed { speed }))
    }
}

pub(crate) fn default_speeds() -> Vec<f64> {
    SpeedGrid {
        start: 0.0,
        stop: 10.0,
        step: 0.01,
    }
    .speeds()
    .expect("the default grid is valid")
}

/// One stability change of a critical-speeds dict: speed (m/s), mode, crossing, whether
/// the mode becomes stable, frequency (rad/s).
pub(crate) type Change<'a> = (f64, &'a str, bike_core::Crossing, bool, f64);

/// The keys that the Whipple and the leaning-rider critical speeds share: `weave_speed`,
/// `capsize_speed` (NaN where there is none, as in `sweep`'s arrays), `stable_speed_ranges`
/// and `stability_changes`.
pub(crate) fn critical_speeds_dict<'py, 'a>(
    py: Python<'py>,
    weave: Option<f64>,
    capsize: Option<f64>,
    ranges: &[bike_core::StableRange],
    changes: impl Iterator<Item = Change<'a>>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("weave_speed", weave.unwrap_or(f64::NAN))?;
    d.set_item("capsize_speed", capsize.unwrap_or(f64::NAN))?;
    let ranges: Vec<(Option<f64>, Option<f64>)> = ranges.iter().map(|r| (r.from, r.to)).collect();
    d.set_item("stable_speed_ranges", ranges)?;
    let list = PyList::empty(py);
    for (speed, mode, crossing, becomes_stable, frequency) in changes {
        let e = PyDict::new(py);
        e.set_item("speed", speed)?;
        e.set_item("mode", mode)?;
        e.set_item(
            "crossing",
            match crossing {
                bike_core::Crossing::Oscillatory => "oscillatory",
                bike_core::Crossing::Real => "real",
            },
        )?;
        e.set_item("becomes_stable", becomes_stable)?;
        e.set_item("frequency", frequency)?;
        list.append(e)?;
    }
    d.set_item("stability_changes", list)?;
    Ok(d)
}

fn critical_dict<'py>(py: Python<'py>, c: &CriticalSpeeds) -> PyResult<Bound<'py, PyDict>> {
    let d = critical_speeds_dict(
        py,
        c.weave_speed,
        c.capsize_speed,
        &c.stable_speed_ranges,
        c.changes.iter().map(|ch| {
            (
                ch.speed,
                ch.mode.as_str(),
                ch.crossing,
                ch.becomes_stable,
                ch.frequency,
            )
        }),
    )?;
    let coalescences = PyList::empty(py);
    for co in &c.coalescences {
        let e = PyDict::new(py);
        e.set_item("speed", co.speed)?;
        e.set_item("value", co.value)?;
        e.set_item("mode", co.mode.as_str())?;
        e.set_item("real_to_complex", co.real_to_complex)?;
        coalescences.append(e)?;
    }
    d.set_item("coalescences", coalescences)?;
    Ok(d)
}

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.benchmark")]
    #[staticmethod]
    fn benchmark() -> PyResult<Self> {
        Self::new(Parameters::benchmark())
    }

    #[doc = stub_doc!("Bicycle.preset")]
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        let b = bike_core::bicycles::preset(name).ok_or_else(|| {
            let unknown = bike_core::ParameterError::UnknownPreset {
                name: name.into(),
                presets: bike_core::PRESETS.join(", "),
            };
            if name.contains(['.', '/', '\\']) {
                crate::errors::ParameterError::new_err(format!(
                    "{unknown}; a parameter file is read with Bicycle.from_file"
                ))
            } else {
                to_py(unknown)
            }
        })?;
        Self::from_named(b, None)
    }

    #[doc = stub_doc!("Bicycle.from_file")]
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let shown = path.display().to_string();
        let (b, text) = py
            .detach(|| match std::fs::read_to_string(&path) {
                Ok(text) => bike_core::bicycles::from_text(&path, &text).map(|b| (b, text)),
                // Read again for the core's message of the failure.
                Err(_) => bike_core::bicycles::read(&path).map(|b| (b, String::new())),
            })
            .map_err(to_py)?;
        for note in &b.notes {
            crate::errors::warn::<crate::errors::FileWarning>(py, &format!("{shown}: {note}"))?;
        }
        Self::from_named(b, Some((shown, text)))
    }

    /// Unpickling of a bicycle read from a file with an uncertainty (private): the file's
    /// name (its extension gives the format) and text, read again without its notes.
    #[staticmethod]
    fn _from_text(name: String, text: String) -> PyResult<Self> {
        let b = bike_core::bicycles::from_text(&name, &text).map_err(to_py)?;
        Self::from_named(b, Some((name, text)))
    }

    /// Unpickling of a bicycle with a rider (private): the bench file's name and text, and
    /// the rider.
    #[staticmethod]
    fn _from_text_with_rider(
        name: String,
        text: String,
        rider: &Bound<'_, crate::rider::Rider>,
    ) -> PyResult<Self> {
        Self::_from_text(name, text)?.seat(rider.get().clone())
    }

    #[doc = stub_doc!("Bicycle.from_dict")]
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut name = None;
        let mut entries: Vec<(String, f64)> = Vec::with_capacity(26);
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                crate::args::bad(format!(
                    "parameter keys must be strings, got {}",
                    crate::args::describe(&k)
                ))
            })?;
            if key == "name" {
                name = Some(v.str()?.to_string());
                continue;
            }
            let value: f64 = v.extract().map_err(|_| {
                to_py(bike_core::ParameterError::NotANumber {
                    key: key.clone(),
                    value: v.repr().map(|r| r.to_string()).unwrap_or_default(),
                    location: String::new(),
                })
            })?;
            entries.push((key, value));
        }
        let p = Parameters::from_entries(entries.iter().map(|(k, v)| (k.as_str(), *v)), name)
            .map_err(to_py)?;
        Self::new(p)
    }

    #[doc = stub_doc!("Bicycle.name")]
    #[getter]
    fn name(&self) -> Option<String> {
        self.parameters.name.clone()
    }

    #[doc = stub_doc!("Bicycle.parameters")]
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.parameters.entries() {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    #[doc = stub_doc!("Bicycle.to_toml")]
    fn to_toml(&self) -> String {
        self.parameters.to_toml_string()
    }

    #[doc = stub_doc!("Bicycle.to_json")]
    fn to_json(&self) -> String {
        self.parameters.to_json_string()
    }

    #[doc = stub_doc!("Bicycle.canonical")]
    fn canonical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.model.matrices;
        let d = PyDict::new(py);
        d.set_item("M", matrix(py, &c.m))?;
        d.set_item("C1", matrix(py, &c.c1))?;
        d.set_item("K0", matrix(py, &c.k0))?;
        d.set_item("K2", matrix(py, &c.k2))?;
        Ok(d)
    }

    #[doc = stub_doc!("Bicycle.state_space")]
    #[pyo3(signature = (speed=None, *, v=None))]
    fn state_space<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::optional_real::speed)] speed: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::v)] v: Option<f64>,
    ) -> PyResult<Pair<'py, PyArray2<f64>, PyArray2<f64>>> {
        let (a, b) = self.model.state_space(speed_arg(py, speed, v)?);
        Ok((matrix(py, &a), matrix(py, &b)))
    }

    #[doc = stub_doc!("Bicycle.eigen")]
    #[pyo3(signature = (speed=None, *, v=None))]
    fn eigen<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::optional_real::speed)] speed: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::v)] v: Option<f64>,
    ) -> PyResult<Pair<'py, PyArray1<Complex64>, PyArray2<Complex64>>> {
        let e = self.model.eigen(speed_arg(py, speed, v)?).map_err(to_py)?;
        let values = Array1::from_iter(e.values.iter().copied()).into_pyarray(py);
        let vectors = Array2::from_shape_fn((4, 4), |(i, j)| e.vectors[j][i]).into_pyarray(py);
        Ok((values, vectors))
    }

    #[doc = stub_doc!("Bicycle.eigenvalues")]
    #[pyo3(signature = (speeds, *, uncertainty=None, samples=None, seed=None))]
    fn eigenvalues<'py>(
        &self,
        py: Python<'py>,
        speeds: &Bound<'py, PyAny>,
        uncertainty: Option<&Bound<'py, PyAny>>,
        samples: Option<&Bound<'py, PyAny>>,
        seed: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let method = crate::uncertainty::method(uncertainty, samples, seed)?;
        if method.is_some() {
            self.uncertainty()?;
        }
        let speeds = speeds_from(speeds)?;
        let sweep = self.eigen_sweep_of(py, &speeds)?;
        let sigma = match &method {
            Some(m) => Some(crate::uncertainty::eigenvalue_sigmas(py, self, &sweep, m)?),
            None => None,
        };
        // The sweep's own buffer, handed to numpy without a copy: a second buffer of 16
        // bytes per eigenvalue doubled the memory the call touches, and the allocator gave
        // both back to the system after every call, to be faulted in again (a third of the
        // call's time at 10,001 speeds).
        let rows = sweep.speeds.len();
        let values = sweep
            .eigenvalues
            .into_flattened()
            .into_pyarray(py)
            .reshape([rows, 4])?
            .into_any();
        match sigma {
            None => Ok(values),
            Some(sigma) => Ok(PyTuple::new(py, [values, sigma.into_any()])?.into_any()),
        }
    }

    #[doc = stub_doc!("Bicycle.modes")]
    fn modes(&self, py: Python<'_>, speeds: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<&'static str>>> {
        let speeds = speeds_from(speeds)?;
        let sweep = self.eigen_sweep_of(py, &speeds)?;
        Ok(sweep
            .labels
            .iter()
            .map(|row| row.iter().map(|m| m.as_str()).collect())
            .collect())
    }

    #[doc = stub_doc!("Bicycle.critical_speeds")]
    #[pyo3(signature = (speeds=None, *, uncertainty=None, samples=None, seed=None))]
    fn critical_speeds<'py>(
        &self,
        py: Python<'py>,
        speeds: Option<&Bound<'py, PyAny>>,
        uncertainty: Option<&Bound<'py, PyAny>>,
        samples: Option<&Bound<'py, PyAny>>,
        seed: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let method = crate::uncertainty::method(uncertainty, samples, seed)?;
        if method.is_some() {
            self.uncertainty()?;
        }
        let speeds = match speeds {
            Some(s) => speeds_from(s)?,
            None => default_speeds(),
        };
        let sweep = self.eigen_sweep_of(py, &speeds)?;
        let critical = sweep.critical_speeds().map_err(to_py)?;
        let d = critical_dict(py, &critical)?;
        if let Some(m) = &method {
            crate::uncertainty::add_critical_sigmas(py, self, &sweep, &critical, m, &d)?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        match &self.parameters.name {
            Some(name) => format!("Bicycle(name={name:?})"),
            None => "Bicycle(name=None)".into(),
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Bicycle>()
            .map(|o| o.get().parameters == self.parameters)
            .unwrap_or(false)
    }

    /// Pickle support: rebuilt from its parameter dict, or from its design where it has one.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        if let Some((name, text)) = &slf.get().source {
            if let Some(s) = slf.get().seated() {
                let ctor = py.get_type::<Bicycle>().getattr("_from_text_with_rider")?;
                let rider = Bound::new(py, s.rider.clone())?;
                let args = (name, text, rider).into_pyobject(py)?;
                return PyTuple::new(py, [ctor.into_any(), args.into_any()]);
            }
            let ctor = py.get_type::<Bicycle>().getattr("_from_text")?;
            let args = (name, text).into_pyobject(py)?;
            return PyTuple::new(py, [ctor.into_any(), args.into_any()]);
        }
        if let Some(design) = slf.get().design {
            let d = crate::dicts::design_to_dict(py, &design)?;
            let name = slf.get().parameters.name.clone();
            let ctor = py.get_type::<Bicycle>().getattr("_from_design")?;
            let args = PyTuple::new(py, [d.into_any(), name.into_pyobject(py)?.into_any()])?;
            return PyTuple::new(py, [ctor.into_any(), args.into_any()]);
        }
        let d = slf.get().parameters(py)?;
        if let Some(n) = &slf.get().parameters.name {
            d.set_item("name", n)?;
        }
        let ctor = py.get_type::<Bicycle>().getattr("from_dict")?;
        PyTuple::new(py, [ctor.into_any(), PyTuple::new(py, [d])?.into_any()])
    }

    /// Unpickling of a bicycle built from a design (private).
    #[staticmethod]
    #[pyo3(signature = (design, name=None))]
    fn _from_design(design: &Bound<'_, PyDict>, name: Option<String>) -> PyResult<Self> {
        Self::from_design(crate::dicts::design_from_dict(design)?, name)
    }
}

impl Bicycle {
    /// The eigen sweep over `speeds`, stopped by Ctrl-C when it is long.
    pub(crate) fn eigen_sweep_of(&self, py: Python<'_>, speeds: &[f64]) -> PyResult<EigenSweep> {
        let model = self.model;
        if speeds.len() <= INLINE_SPEEDS {
            return py.detach(|| model.eigen_sweep(speeds)).map_err(to_py);
        }
        crate::interrupt::raising(py, |c| model.eigen_sweep_with(speeds, Some(c)))?.map_err(to_py)
    }
}
