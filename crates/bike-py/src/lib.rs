//! Python bindings of bike-core: the compiled module `bikedyn._bikedyn`.
//!
//! A thin shell: it converts Python values and numpy arrays to and from bike-core types and
//! maps errors onto exceptions; all physics lives in bike-core. The public Python API, with
//! its docstrings, is the `bikedyn` package in `python/bikedyn`.

mod bicycle;
mod conversions;
mod dicts;
mod errors;
mod geometry;
mod nonlinear;
mod simulation;
mod steady;
mod sweep;

use pyo3::prelude::*;

/// The compiled extension module.
#[pymodule]
fn _bikedyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<bicycle::Bicycle>()?;
    m.add_class::<simulation::Simulation>()?;
    m.add_class::<geometry::Design>()?;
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
