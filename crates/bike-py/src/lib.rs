//! Python bindings of bike-core: the compiled module `bikedyn._bikedyn`.
//!
//! A thin shell: it converts Python values and numpy arrays to and from bike-core types and
//! maps errors onto exceptions; all physics lives in bike-core. The public Python API, with
//! its docstrings, is the `bikedyn` package in `python/bikedyn`; the compiled objects carry
//! the docstrings of its type stubs (`stub_doc!`).

// The Python docstrings included from the stubs are numpy-style text, not Markdown.
#![allow(clippy::doc_lazy_continuation, clippy::doc_overindented_list_items)]

/// The docstring the type stubs give `name` (`"Bicycle.simulate"`), written by `build.rs`:
/// `help()` shows the stubs' text, and a name they do not document fails the build.
macro_rules! stub_doc {
    ($name:literal) => {
        include_str!(concat!(env!("OUT_DIR"), "/stub_docs/", $name, ".txt"))
    };
}

mod args;
mod basin;
mod bicycle;
mod conversions;
mod dicts;
mod errors;
mod geometry;
mod interrupt;
mod nonlinear;
mod optimal;
mod periodic;
mod rider;
mod simulation;
mod steady;
mod support;
mod sweep;
mod uncertainty;

use pyo3::prelude::*;

/// The compiled extension module.
#[pymodule]
fn _bikedyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // numpy's C API is looked up on first use; doing it here keeps that lookup out of the
    // first array-returning call, where a pending Ctrl-C would make it fail.
    let _ = numpy::PyArray1::<f64>::zeros(m.py(), 0, false);
    m.add_class::<bicycle::Bicycle>()?;
    m.add_class::<uncertainty::MonteCarloPart>()?;
    m.add_class::<simulation::Simulation>()?;
    m.add_class::<geometry::Design>()?;
    m.add_class::<rider::Rider>()?;
    m.add_class::<rider::PyRiderLeanModel>()?;
    m.add("DESIGN_KEYS", bike_core::geometry::DESIGN_KEYS.to_vec())?;
    m.add_function(wrap_pyfunction!(nonlinear::from_basu_mandal_motion, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear::to_basu_mandal_motion, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear::from_moore_motion, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear::to_moore_motion, m)?)?;
    errors::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("PRESETS", bike_core::PRESETS.to_vec())?;
    Ok(())
}
