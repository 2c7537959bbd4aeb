//! The measuring bench.
//!
//! - Benchmark parameters from bench measurements: BicycleParameters' `<Name>Measured.txt`
//!   files (rolling distances, pendulum angles and distances, masses, compound and torsional
//!   pendulum periods) turned into the 26 parameters of Meijaard et al. (2007) by the method
//!   of Moore (2012, "Physical Parameters") as implemented in BicycleParameters, generic over
//!   [`Real`](crate::scalar::Real) so that the derivatives with respect to every measurement,
//!   and hence the standard deviations, are exact. See [`BenchMeasurements`] and
//!   `docs/measured-parameters.md`; the uncertainty is carried on by
//!   [`crate::uncertainty`].
//! - Pendulum periods from rate-gyro records: a damped sine fitted by least squares
//!   ([`fit_period`]).

mod inputs;
mod measurements;
mod period;

pub use inputs::*;
pub use measurements::*;
pub use period::*;
