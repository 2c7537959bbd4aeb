//! Integration tests against published reference data (`tests/data/`) and identities,
//! mirroring bike-core's modules.

mod basin;
mod bench;
mod control;
mod dynamics;
mod eigen;
mod geometry;
mod hopf;
mod human;
mod linear;
mod linearize;
mod measured;
mod optimal;
mod parameters;
mod peer_trajectory;
mod periodic;
mod propulsion;
mod rider_lean;
mod riders;
mod robustness;
mod simulate;
mod special;
mod steady;
mod sweep;
mod uncertainty;
