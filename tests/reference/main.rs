//! Integration tests against published reference data (`tests/data/`) and identities,
//! mirroring bike-core's modules.

mod eigen;
mod linear;
mod parameters;
