//! The Python exception hierarchy and the mapping of core errors onto it.

use bike_core::BikeError;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;

create_exception!(
    bikedyn,
    ParameterError,
    PyValueError,
    stub_doc!("ParameterError")
);
create_exception!(bikedyn, InputError, PyValueError, stub_doc!("InputError"));
create_exception!(bikedyn, StateError, PyValueError, stub_doc!("StateError"));
create_exception!(
    bikedyn,
    NumericalError,
    PyRuntimeError,
    stub_doc!("NumericalError")
);

create_exception!(
    bikedyn,
    ParameterWarning,
    PyUserWarning,
    stub_doc!("ParameterWarning")
);
create_exception!(
    bikedyn,
    FileWarning,
    PyUserWarning,
    stub_doc!("FileWarning")
);

/// Issue a Python warning of `category` with `message` (pointing at the caller's line).
pub fn warn<C: pyo3::PyTypeInfo>(py: Python<'_>, message: &str) -> PyResult<()> {
    let text = std::ffi::CString::new(message.replace('\0', " ")).expect("no NUL left");
    // Level 1 is the innermost Python frame: the caller's (this function has none).
    PyErr::warn(py, &py.get_type::<C>().into_any(), &text, 1)
}

/// Convert a core error into the matching Python exception, keeping the core's message.
pub fn to_py(e: impl Into<BikeError>) -> PyErr {
    let e = e.into();
    let message = e.to_string();
    match e {
        // Bench measurements or pendulum records that are missing, out of range or determine
        // nothing: bad input to the bench computation, not a bad parameter set.
        BikeError::Parameter(
            bike_core::ParameterError::Measurement { .. }
            | bike_core::ParameterError::Record { .. },
        ) => InputError::new_err(message),
        BikeError::Parameter(_) => ParameterError::new_err(message),
        BikeError::Numerical(_) => NumericalError::new_err(message),
        BikeError::State(_) => StateError::new_err(message),
        BikeError::Output(_) => pyo3::exceptions::PyOSError::new_err(message),
        BikeError::Interrupted => pyo3::exceptions::PyKeyboardInterrupt::new_err(message),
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
