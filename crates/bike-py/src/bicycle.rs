//! `Bicycle`: a validated benchmark parameter set and its linear model.

use crate::errors::to_py;
use bike_core::{CriticalSpeeds, EigenSweep, LinearModel, NonlinearModel, Parameters, SpeedGrid};
use numpy::ndarray::{Array1, Array2};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

/// Two Python objects returned as a tuple.
type Pair<'py, A, B> = (Bound<'py, A>, Bound<'py, B>);

/// A validated benchmark parameter set and its linear model.
#[pyclass(frozen, module = "bikedyn._bikedyn")]
pub struct Bicycle {
    parameters: Parameters,
    model: LinearModel,
    /// The nonlinear model, or why there is none (a bicycle on skates has a linear model
    /// only).
    nonlinear: Result<NonlinearModel, bike_core::ParameterError>,
    /// The dimensions it was built from, where it was (geometric sweeps need them).
    design: Option<bike_core::geometry::Design>,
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

    /// The bicycle of a resolved name, keeping its design where it has one.
    fn from_named(b: bike_core::bicycles::Bicycle) -> PyResult<Self> {
        let design = b.design;
        Ok(Bicycle {
            design,
            ..Self::new(b.parameters)?
        })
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

/// Speeds from a float or any 1-D sequence of floats (list, tuple, numpy array).
fn speeds_from(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(v) = obj.extract::<f64>() {
        return Ok(vec![v]);
    }
    // A float64 array is read as it lies in memory; other sequences element by element.
    if let Ok(array) = obj.extract::<numpy::PyReadonlyArray1<'_, f64>>() {
        return Ok(array.as_array().to_vec());
    }
    obj.extract::<Vec<f64>>()
        .map_err(|_| PyTypeError::new_err("speeds must be a float or a 1-D sequence of floats"))
}

fn default_speeds() -> Vec<f64> {
    SpeedGrid {
        start: 0.0,
        stop: 10.0,
        step: 0.01,
    }
    .speeds()
    .expect("the default grid is valid")
}

fn critical_dict<'py>(py: Python<'py>, c: &CriticalSpeeds) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("weave_speed", c.weave_speed)?;
    d.set_item("capsize_speed", c.capsize_speed)?;
    let ranges: Vec<(Option<f64>, Option<f64>)> = c
        .stable_speed_ranges
        .iter()
        .map(|r| (r.from, r.to))
        .collect();
    d.set_item("stable_speed_ranges", ranges)?;
    let changes = PyList::empty(py);
    for ch in &c.changes {
        let e = PyDict::new(py);
        e.set_item("speed", ch.speed)?;
        e.set_item("mode", ch.mode.as_str())?;
        e.set_item(
            "crossing",
            match ch.crossing {
                bike_core::Crossing::Oscillatory => "oscillatory",
                bike_core::Crossing::Real => "real",
            },
        )?;
        e.set_item("becomes_stable", ch.becomes_stable)?;
        e.set_item("frequency", ch.frequency)?;
        changes.append(e)?;
    }
    d.set_item("stability_changes", changes)?;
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
    /// The benchmark bicycle of Meijaard et al. (2007), Table 1 (``lam = pi/10``).
    #[staticmethod]
    fn benchmark() -> PyResult<Self> {
        Self::new(Parameters::benchmark())
    }

    /// A preset by name (see ``bikedyn.PRESETS``).
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        let b = bike_core::bicycles::preset(name).ok_or_else(|| {
            to_py(bike_core::ParameterError::UnknownPreset {
                name: name.into(),
                presets: bike_core::PRESETS.join(", "),
            })
        })?;
        Self::from_named(b)
    }

    /// Read a parameter file: TOML, JSON, BicycleParameters text (``key = value+/-sigma``) or a
    /// BicycleParameters YAML set (``parameterization: benchmark`` or ``principal``).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let shown = path.display().to_string();
        let b = py
            .detach(|| bike_core::bicycles::read(&path))
            .map_err(to_py)?;
        for note in &b.notes {
            crate::errors::warn::<crate::errors::FileWarning>(py, &format!("{shown}: {note}"))?;
        }
        Self::from_named(b)
    }

    /// From the 26 benchmark keys (floats) and an optional ``name``.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut name = None;
        let mut entries: Vec<(String, f64)> = Vec::with_capacity(26);
        for (k, v) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err("parameter keys must be strings"))?;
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

    /// Name of the bicycle, or None.
    #[getter]
    fn name(&self) -> Option<String> {
        self.parameters.name.clone()
    }

    /// The 26 benchmark parameters (SI units, radians).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.parameters.entries() {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// TOML text of the parameters.
    fn to_toml(&self) -> String {
        self.parameters.to_toml_string()
    }

    /// JSON text of the parameters.
    fn to_json(&self) -> String {
        self.parameters.to_json_string()
    }

    /// Canonical matrices ``M, C1, K0, K2`` (2x2) from the closed forms of the benchmark paper.
    fn canonical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.model.matrices;
        let d = PyDict::new(py);
        d.set_item("M", matrix(py, &c.m))?;
        d.set_item("C1", matrix(py, &c.c1))?;
        d.set_item("K0", matrix(py, &c.k0))?;
        d.set_item("K2", matrix(py, &c.k2))?;
        Ok(d)
    }

    /// ``(A, B)`` at speed ``v`` (m/s): state ``[phi, delta, phi_dot, delta_dot]``, inputs
    /// ``[T_phi, T_delta]``.
    fn state_space<'py>(
        &self,
        py: Python<'py>,
        v: f64,
    ) -> PyResult<Pair<'py, PyArray2<f64>, PyArray2<f64>>> {
        if !v.is_finite() {
            return Err(to_py(bike_core::InputError::InvalidSpeed { speed: v }));
        }
        let (a, b) = self.model.state_space(v);
        Ok((matrix(py, &a), matrix(py, &b)))
    }

    /// Eigenvalues (4,) and unit eigenvectors (4, 4), ``vectors[:, i]`` for ``values[i]``.
    fn eigen<'py>(
        &self,
        py: Python<'py>,
        v: f64,
    ) -> PyResult<Pair<'py, PyArray1<Complex64>, PyArray2<Complex64>>> {
        let e = self.model.eigen(v).map_err(to_py)?;
        let values = Array1::from_iter(e.values.iter().copied()).into_pyarray(py);
        let vectors = Array2::from_shape_fn((4, 4), |(i, j)| e.vectors[j][i]).into_pyarray(py);
        Ok((values, vectors))
    }

    /// Eigenvalues (1/s) at each speed, shape ``(n, 4)``, columns followed continuously.
    fn eigenvalues<'py>(
        &self,
        py: Python<'py>,
        speeds: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
        let speeds = speeds_from(speeds)?;
        let sweep = self.eigen_sweep_of(py, &speeds)?;
        Ok(
            Array2::from_shape_fn((sweep.speeds.len(), 4), |(i, j)| sweep.eigenvalues[i][j])
                .into_pyarray(py),
        )
    }

    /// Mode label of each column at each speed: ``weave``, ``capsize``, ``caster``, or, where
    /// eigenvalues of two modes have merged into one complex pair, the pair's label
    /// (``capsize-caster``, ``weave-capsize``, ``weave-caster``) for both members.
    fn modes(&self, py: Python<'_>, speeds: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<&'static str>>> {
        let speeds = speeds_from(speeds)?;
        let sweep = self.eigen_sweep_of(py, &speeds)?;
        Ok(sweep
            .labels
            .iter()
            .map(|row| row.iter().map(|m| m.as_str()).collect())
            .collect())
    }

    /// Weave and capsize speeds (m/s), stable speed ranges, stability changes and double roots.
    #[pyo3(signature = (speeds=None))]
    fn critical_speeds<'py>(
        &self,
        py: Python<'py>,
        speeds: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let speeds = match speeds {
            Some(s) => speeds_from(s)?,
            None => default_speeds(),
        };
        let model = self.model;
        let critical = py
            .detach(|| model.eigen_sweep(&speeds).and_then(|s| s.critical_speeds()))
            .map_err(to_py)?;
        critical_dict(py, &critical)
    }

    fn __repr__(&self) -> String {
        format!(
            "Bicycle(name={:?})",
            self.parameters.name.as_deref().unwrap_or("")
        )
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
    fn eigen_sweep_of(&self, py: Python<'_>, speeds: &[f64]) -> PyResult<EigenSweep> {
        let model = self.model;
        py.detach(|| model.eigen_sweep(speeds)).map_err(to_py)
    }
}
