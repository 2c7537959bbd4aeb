//! Bicycles from their geometry: rigid bodies built from simple solids (Moore 2006 builds
//! the benchmark parameters of measured bicycles this way).
//!
//! [`solids`] has the solids (point, thin-walled tube, cylinder, torus, box, sphere) with
//! closed-form inertias, checked against numerical quadrature, and their combination into
//! bodies by the parallel-axis theorem. [`design`] builds a bicycle and rider from a frame
//! builder's dimensions ([`Design`]) and reduces it to the benchmark parameters; [`files`]
//! reads designs from TOML or JSON (angles in radians or degrees); [`side_view`] draws any
//! bicycle to scale.

pub mod design;
pub mod files;
pub mod side_view;
pub mod solids;

pub use design::{DESIGN_KEYS, Design};
