#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]
#![deny(missing_docs)]

pub mod basin;
pub mod bench;
pub mod bicycles;
pub mod bodies;
pub mod control;
pub mod coordinates;
pub mod dynamics;
pub mod eigen;
pub mod error;
pub mod geometry;
pub mod hopf;
pub mod human;
pub mod io;
pub mod kinematics;
pub mod linear;
mod names;
mod numerics;
pub mod optimal;
pub mod parameters;
pub mod periodic;
pub mod rider;
pub mod rider_lean;
pub mod riding_support;
pub mod scalar;
pub mod simulate;
pub mod steady;
pub mod sweep;
pub mod uncertainty;
pub mod units;

pub use basin::{Basin, BasinOptions, Perturbation};
pub use bicycles::Bicycle;
pub use bicycles::PRESETS;
pub use bodies::RigidBody;
pub use control::GainSchedule;
pub use dynamics::{
    Accelerations, ContactForces, Formulation, FullState, NonlinearModel, ReducedState, Torques,
};
pub use eigen::{
    Coalescence, CriticalSpeeds, Crossing, Eigen, EigenSweep, Mode, SpeedGrid, StabilityChange,
    StableRange,
};
pub use error::{BikeError, InputError, NumericalError, OutputError, ParameterError, StateError};
pub use geometry::{DESIGN_KEYS, Design};
pub use hopf::{Criticality, HopfPoint};
/// The indices of the coordinates and speeds in `q` and `u` (`coordinate::LEAN`, …).
pub use kinematics::{Handlebar, coordinate};
pub use linear::{
    AssemblyQuantities, CanonicalMatrices, Gyroscopic, LinearModel, Linearization, SecondOrder,
    canonical_matrices,
};
/// The linear-algebra crate of the public API (matrices and complex numbers).
pub use nalgebra;
pub use names::Named;
pub use optimal::{Manoeuvre, ManoeuvreObjective, ManoeuvreSettings};
pub use parameters::{
    FileFormat, FileNote, MooreParameters, PARAMETER_KEYS, ParameterFile, ParameterWarning,
    Parameters, PrincipalParameters, WholeBicycle,
};
pub use periodic::{BranchOptions, CollocationOptions, OrbitBranch, PeriodicOrbit};
pub use riding_support::{RidingSupport, RidingSupportOptions};
pub use scalar::C64;
pub use simulate::dop853::Tolerances;
pub use simulate::{
    Controller, Inputs, LinearTrajectory, Signal, SimOptions, SimulationEnd, Trajectory,
};
pub use steady::{FamilyEnd, FamilyOptions, SteadyTurn, SteadyTurns, TorqueMap, TurnFamily};
pub use sweep::{Sweep, SweepAxis, SweepPoint, sweep, sweep_design};

/// What most programs use: `use bike_core::prelude::*;` brings the parameters and the
/// bicycles a user names, both models, their states and torques, the simulation's options
/// and inputs, the steady turns, speed grids, the choices by name and the error type.
pub mod prelude {
    pub use crate::bicycles;
    pub use crate::{
        BikeError, C64, Formulation, Handlebar, Inputs, LinearModel, Named, NonlinearModel,
        Parameters, ReducedState, Signal, SimOptions, SimulationEnd, SpeedGrid, SteadyTurns,
        Torques,
    };
}
