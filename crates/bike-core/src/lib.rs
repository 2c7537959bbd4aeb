//! # bike-core
//!
//! Dynamics of the Whipple–Carvallo bicycle of Meijaard, Papadopoulos, Ruina & Schwab (2007),
//! "Linearized dynamics equations for the balance and steer of a bicycle: a benchmark and
//! review", Proc. R. Soc. A 463:1955–1982 (the *benchmark paper*).
//!
//! Pipeline: [`Parameters`] (the 26 benchmark numbers, validated) → [`LinearModel`] (the
//! canonical matrices in closed form) → [`eigen`] (eigenvalues and modes against speed,
//! critical speeds, stable speed ranges).
//!
//! ## Conventions
//!
//! SI units and radians. Inertial axes x forward, y right, z down (gravity along +z). Lean
//! `phi` and steer `delta` are positive to the right. The linearized equations are
//!
//! `M q'' + v C1 q' + (g K0 + v² K2) q = f`,  `q = [phi, delta]`,  `f = [T_phi, T_delta]`,
//!
//! with `v` the forward speed of the rear contact and the state for eigenanalysis
//! `x = [phi, delta, phi_dot, delta_dot]`.
//!
//! ```
//! use bike_core::{LinearModel, Parameters, SpeedGrid};
//! let model = LinearModel::new(&Parameters::benchmark())?;
//! let speeds = "0:10:0.01".parse::<SpeedGrid>()?.speeds()?;
//! let critical = model.eigen_sweep(&speeds)?.critical_speeds()?;
//! println!("self-stable from {:?} to {:?} m/s", critical.weave_speed, critical.capsize_speed);
//! # Ok::<(), bike_core::BikeError>(())
//! ```
#![deny(missing_docs)]

pub mod bicycles;
pub mod control;
pub mod coordinates;
pub mod dynamics;
pub mod eigen;
pub mod error;
pub mod geometry;
pub mod io;
pub mod kinematics;
pub mod linalg;
pub mod linear;
pub mod parameters;
pub mod roots;
pub mod scalar;
pub mod simulate;
pub mod steady;
#[cfg(feature = "proptest-support")]
pub mod strategies;
pub mod sweep;
pub mod units;

pub use bicycles::PRESETS;
pub use dynamics::{
    Accelerations, ContactForces, Method, NonlinearModel, ReducedState, State, Torques,
};
pub use eigen::{
    C64, Coalescence, CriticalSpeeds, Crossing, Eigen, EigenSweep, Mode, SpeedGrid,
    StabilityChange, StableRange,
};
pub use error::{BikeError, InputError, NumericalError, OutputError, ParameterError, StateError};
pub use linear::{
    AssemblyQuantities, CanonicalMatrices, Gyroscopic, Handlebar, LinearModel, Linearization,
    SecondOrder, canonical_matrices,
};
/// The linear-algebra crate of the public API (matrices and complex numbers).
pub use nalgebra;
pub use parameters::{
    FileFormat, FileNote, PARAMETER_KEYS, ParameterFile, ParameterWarning, Parameters,
    PrincipalParameters,
};

/// The Rust code blocks of the guides in `docs/`, compiled and run as doc tests.
#[cfg(doctest)]
mod guides {
    #[doc = include_str!("../../../docs/getting-started.md")]
    struct GettingStarted;
    #[doc = include_str!("../../../docs/linear-analysis.md")]
    struct LinearAnalysis;
    #[doc = include_str!("../../../docs/simulation.md")]
    struct Simulation;
    #[doc = include_str!("../../../docs/steady-turns.md")]
    struct SteadyTurns;
    #[doc = include_str!("../../../docs/design-studies.md")]
    struct DesignStudies;
}
