//! Bicycles from their geometry: rigid bodies built from simple solids (Moore 2006 builds
//! the benchmark parameters of measured bicycles this way).
//!
//! [`solids`] has the solids (point, thin-walled tube, cylinder, torus, box, sphere) with
//! closed-form inertias, checked against numerical quadrature, and their combination into
//! bodies by the parallel-axis theorem. The frame-and-rider model that turns a
//! manufacturer's dimensions into a parameter set is not built yet.

pub mod solids;
