//! `Rider` (a person by Yeadon's model), `Bicycle.with_rider` and `Bicycle.rider`, and
//! `RiderLeanModel` (Moore's bicycle with a leaning rider).

use crate::bicycle::{Bicycle, default_speeds, speeds_from};
use crate::errors::to_py;
use bike_core::Named;
use bike_core::human::{DensitySet, Formulas, Human, HumanOptions, JointAngle};
use bike_core::rider_lean::{INPUT_NAMES, MooreRiderLean2012, RiderLeanModel, STATE_NAMES};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// `(A, B)` as numpy arrays.
type StateSpace<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// A 3-vector as a numpy array (3,).
fn vector<'py>(
    py: Python<'py>,
    v: &bike_core::nalgebra::Vector3<f64>,
) -> Bound<'py, PyArray1<f64>> {
    Array1::from_iter(v.iter().copied()).into_pyarray(py)
}

/// A 3×3 matrix as a numpy array (3, 3).
fn matrix3<'py>(
    py: Python<'py>,
    m: &bike_core::nalgebra::Matrix3<f64>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((3, 3), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// The 21 joint angles of a person, rad, by yeadon's names.
fn joint_angles<'py>(py: Python<'py>, human: &Human) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for &angle in JointAngle::ALL {
        d.set_item(angle.name(), human.configuration()[angle])?;
    }
    Ok(d)
}

/// The file's text, or the core's message of why it cannot be read.
fn read_text(path: &std::path::Path) -> PyResult<String> {
    std::fs::read_to_string(path).map_err(|e| {
        to_py(bike_core::ParameterError::Io {
            path: path.display().to_string(),
            source: e.into(),
        })
    })
}

/// The options of the names `density` and `formulas`.
fn options(density: &str, formulas: &str) -> PyResult<HumanOptions> {
    Ok(HumanOptions {
        density: DensitySet::from_name(density).map_err(to_py)?,
        formulas: Formulas::from_name(formulas).map_err(to_py)?,
        ..HumanOptions::default()
    })
}

#[doc = stub_doc!("Rider")]
#[pyclass(frozen, module = "bikedyn._bikedyn")]
#[derive(Clone)]
pub struct Rider {
    pub(crate) rider: bike_core::rider::Rider,
    /// The measurement file's text and the configuration file's, for pickling.
    measurements: String,
    configuration: Option<String>,
}

impl Rider {
    fn build(
        label: String,
        measurements: String,
        configuration: Option<String>,
        density: &str,
        formulas: &str,
    ) -> PyResult<Self> {
        let options = options(density, formulas)?;
        let rider = bike_core::rider::Rider::from_text(
            label,
            &measurements,
            configuration.as_deref(),
            &options,
        )
        .map_err(to_py)?;
        Ok(Rider {
            rider,
            measurements,
            configuration,
        })
    }
}

#[pymethods]
impl Rider {
    #[doc = stub_doc!("Rider.from_yeadon")]
    #[staticmethod]
    #[pyo3(signature = (measurements, configuration=None, *, density="dempster", formulas="exact"))]
    fn from_yeadon(
        measurements: std::path::PathBuf,
        configuration: Option<std::path::PathBuf>,
        density: &str,
        formulas: &str,
    ) -> PyResult<Self> {
        let options = options(density, formulas)?;
        // The core's reading, for its messages naming the file and line.
        let rider = bike_core::rider::Rider::read(&measurements, configuration.as_ref(), &options)
            .map_err(to_py)?;
        let measurements = read_text(&measurements)?;
        let configuration = configuration.as_deref().map(read_text).transpose()?;
        Ok(Rider {
            rider,
            measurements,
            configuration,
        })
    }

    /// Unpickling (private): the label, the files' texts and the options' names.
    #[staticmethod]
    #[pyo3(signature = (label, measurements, configuration, density, formulas))]
    fn _from_text(
        label: String,
        measurements: String,
        configuration: Option<String>,
        density: &str,
        formulas: &str,
    ) -> PyResult<Self> {
        Self::build(label, measurements, configuration, density, formulas)
    }

    #[doc = stub_doc!("Rider.label")]
    #[getter]
    fn label(&self) -> String {
        self.rider.label.clone()
    }

    #[doc = stub_doc!("Rider.mass")]
    #[getter]
    fn mass(&self) -> f64 {
        self.rider.human.mass()
    }

    #[doc = stub_doc!("Rider.center_of_mass")]
    #[getter]
    fn center_of_mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.rider.human.body().centre)
    }

    #[doc = stub_doc!("Rider.inertia")]
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix3(py, &self.rider.human.body().inertia)
    }

    #[doc = stub_doc!("Rider.joint_angles")]
    #[getter]
    fn joint_angles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        joint_angles(py, &self.rider.human)
    }

    fn __repr__(&self) -> String {
        format!("Rider(label={:?})", self.rider.label)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let r = slf.get();
        let options = r.rider.human.options();
        let ctor = py.get_type::<Rider>().getattr("_from_text")?;
        let args = (
            r.rider.label.clone(),
            r.measurements.clone(),
            r.configuration.clone(),
            options.density.name(),
            options.formulas.name(),
        )
            .into_pyobject(py)?;
        PyTuple::new(py, [ctor.into_any(), args.into_any()])
    }
}

/// A rider seated on a bicycle: the rider as given (for pickling) and what the seating
/// solved.
pub(crate) struct Seated {
    pub(crate) rider: Rider,
    pub(crate) seated: bike_core::rider::SeatedRider,
}

impl Seated {
    /// `Bicycle.rider`'s dict.
    pub(crate) fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.seated;
        let d = PyDict::new(py);
        d.set_item("label", self.rider.rider.label.clone())?;
        d.set_item("mass", s.body.mass)?;
        d.set_item("center_of_mass", vector(py, &s.body.centre))?;
        d.set_item("inertia", matrix3(py, &s.body.inertia))?;
        d.set_item("joint_angles", joint_angles(py, &s.human)?)?;
        d.set_item("residual", s.seating.residual)?;
        d.set_item("newton_steps", s.seating.newton_steps)?;
        Ok(d)
    }
}

#[doc = stub_doc!("RiderLeanModel")]
#[pyclass(frozen, name = "RiderLeanModel", module = "bikedyn._bikedyn")]
pub struct PyRiderLeanModel {
    model: RiderLeanModel,
    /// The YAML text it was read from, for pickling.
    text: String,
}

impl PyRiderLeanModel {
    fn from_yaml(text: String) -> PyResult<Self> {
        let p = MooreRiderLean2012::from_yaml_str(&text).map_err(to_py)?;
        let model = RiderLeanModel::new(&p).map_err(to_py)?;
        Ok(PyRiderLeanModel { model, text })
    }
}

#[pymethods]
impl PyRiderLeanModel {
    #[doc = stub_doc!("RiderLeanModel.from_file")]
    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<Self> {
        let text = read_text(&path)?;
        Self::from_yaml(text)
    }

    /// Unpickling (private): the YAML text.
    #[staticmethod]
    fn _from_text(text: String) -> PyResult<Self> {
        Self::from_yaml(text)
    }

    #[doc = stub_doc!("RiderLeanModel.state_names")]
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        STATE_NAMES.to_vec()
    }

    #[doc = stub_doc!("RiderLeanModel.input_names")]
    #[getter]
    fn input_names(&self) -> Vec<&'static str> {
        INPUT_NAMES.to_vec()
    }

    #[doc = stub_doc!("RiderLeanModel.state_space")]
    fn state_space<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::args::real::speed)] speed: f64,
    ) -> PyResult<StateSpace<'py>> {
        if !speed.is_finite() {
            return Err(to_py(bike_core::InputError::InvalidSpeed { speed }));
        }
        let (a, b) = self.model.state_space(speed);
        let a = Array2::from_shape_fn((12, 12), |(i, j)| a[(i, j)]).into_pyarray(py);
        let b = Array2::from_shape_fn((12, 3), |(i, j)| b[(i, j)]).into_pyarray(py);
        Ok((a, b))
    }

    #[doc = stub_doc!("RiderLeanModel.eigenvalues")]
    fn eigenvalues<'py>(
        &self,
        py: Python<'py>,
        speeds: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let speeds = speeds_from(speeds)?;
        let model = self.model;
        let sweep = py.detach(|| model.eigen_sweep(&speeds)).map_err(to_py)?;
        let rows = sweep.speeds.len();
        Ok(sweep
            .eigenvalues
            .into_flattened()
            .into_pyarray(py)
            .reshape([rows, 6])?
            .into_any())
    }

    #[doc = stub_doc!("RiderLeanModel.critical_speeds")]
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
        let c = py
            .detach(|| model.eigen_sweep(&speeds)?.critical_speeds())
            .map_err(to_py)?;
        crate::bicycle::critical_speeds_dict(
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
        )
    }

    fn __repr__(&self) -> String {
        "RiderLeanModel()".into()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let ctor = py.get_type::<PyRiderLeanModel>().getattr("_from_text")?;
        let args = (slf.get().text.clone(),).into_pyobject(py)?;
        PyTuple::new(py, [ctor.into_any(), args.into_any()])
    }
}

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.with_rider")]
    fn with_rider(&self, rider: &Bound<'_, Rider>) -> PyResult<Bicycle> {
        self.seat(rider.get().clone())
    }

    #[doc = stub_doc!("Bicycle.rider")]
    #[getter]
    fn rider<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.seated().map(|s| s.to_dict(py)).transpose()
    }
}
