#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]
#![deny(missing_docs)]

pub mod basin;
pub mod bicycles;
pub mod bodies;
pub mod control;
pub mod coordinates;
pub mod dynamics;
pub mod eigen;
pub mod error;
pub mod geometry;
pub mod hopf;
pub mod io;
pub mod kinematics;
pub mod linear;
pub mod names;
mod numerics;
pub mod optimal;
pub mod parameters;
pub mod periodic;
pub mod riding_support;
pub mod scalar;
pub mod simulate;
pub mod steady;
pub mod sweep;
pub mod units;

pub use bicycles::Bicycle;
pub use bicycles::PRESETS;
pub use bodies::RigidBody;
pub use dynamics::{
    Accelerations, ContactForces, Formulation, FullState, NonlinearModel, ReducedState, Torques,
};
pub use eigen::{
    Coalescence, CriticalSpeeds, Crossing, Eigen, EigenSweep, Mode, SpeedGrid, StabilityChange,
    StableRange,
};
pub use error::{BikeError, InputError, NumericalError, OutputError, ParameterError, StateError};
pub use geometry::{DESIGN_KEYS, Design};
/// The indices of the coordinates and speeds in `q` and `u` (`coordinate::LEAN`, …).
pub use kinematics::{Handlebar, coordinate};
pub use linear::{
    AssemblyQuantities, CanonicalMatrices, Gyroscopic, LinearModel, Linearization, SecondOrder,
    canonical_matrices,
};
/// The linear-algebra crate of the public API (matrices and complex numbers).
pub use nalgebra;
pub use names::Named;
pub use parameters::{
    FileFormat, FileNote, PARAMETER_KEYS, ParameterFile, ParameterWarning, Parameters,
    PrincipalParameters,
};
pub use scalar::C64;
pub use simulate::dop853::Tolerances;
pub use simulate::{
    Controller, Inputs, LinearTrajectory, Signal, SimOptions, SimulationEnd, Trajectory,
};
pub use steady::{FamilyEnd, FamilyOptions, SteadyTurn, SteadyTurns, TorqueMap, TurnFamily};
pub use sweep::{Sweep, SweepAxis, SweepPoint, sweep, sweep_design};
