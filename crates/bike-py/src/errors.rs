//! The Python exception hierarchy and the mapping of core errors onto it.

use bike_core::BikeError;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;

create_exception!(
    bikedyn,
    ParameterError,
    PyValueError,
    "Invalid bicycle parameters or parameter file."
);
create_exception!(
    bikedyn,
    InputError,
    PyValueError,
    "A request that cannot be carried out as given (e.g. a bad speed grid)."
);
create_exception!(
    bikedyn,
    StateError,
    PyValueError,
    "A state of the nonlinear model that cannot be used (no contact, non-finite, inconsistent)."
);
create_exception!(
    bikedyn,
    NumericalError,
    PyRuntimeError,
    "A numerical method failed on valid input."
);

create_exception!(
    bikedyn,
    ParameterWarning,
    PyUserWarning,
    "Parameters no rigid body can have but the models accept: a body whose principal moments of inertia break the triangle inequality (measured bicycles do, within their measurement error). Make it an error with ``warnings.simplefilter(\"error\", bikedyn.ParameterWarning)``."
);
create_exception!(
    bikedyn,
    FileWarning,
    PyUserWarning,
    "Something a parameter file held that was set aside or converted while reading it (a speed ``v``, bodies the benchmark model does not have, a principal parameterization)."
);

/// Issue a Python warning of `category` with `message` (pointing at the caller's line).
pub fn warn<C: pyo3::PyTypeInfo>(py: Python<'_>, message: &str) -> PyResult<()> {
    let text = std::ffi::CString::new(message.replace('\0', " ")).expect("no NUL left");
    PyErr::warn(py, &py.get_type::<C>().into_any(), &text, 2)
}

/// Convert a core error into the matching Python exception, keeping the core's message.
pub fn to_py(e: impl Into<BikeError>) -> PyErr {
    let e = e.into();
    let message = e.to_string();
    match e {
        BikeError::Parameter(_) => ParameterError::new_err(message),
        BikeError::Numerical(_) => NumericalError::new_err(message),
        BikeError::State(_) => StateError::new_err(message),
        BikeError::Output(_) => pyo3::exceptions::PyOSError::new_err(message),
        _ => InputError::new_err(message),
    }
}

/// Register the exception classes on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ParameterError", py.get_type::<ParameterError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("NumericalError", py.get_type::<NumericalError>())?;
    m.add("StateError", py.get_type::<StateError>())?;
    m.add("ParameterWarning", py.get_type::<ParameterWarning>())?;
    m.add("FileWarning", py.get_type::<FileWarning>())?;
    Ok(())
}
