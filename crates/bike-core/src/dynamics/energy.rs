//! Kinetic and potential energy of the four bodies, generic over the scalar type.
//!
//! `T = Σ ½ m |v_G|² + ½ ωᵀ (R I Rᵀ) ω`, `V = -Σ m g z_G` (z down, so mass centres above
//! the ground have negative potential energy relative to the ground plane).

use crate::kinematics::{Geometry, Motion, Pose};
use crate::scalar::{Real, konst};

/// Kinetic energy, J.
#[inline(always)]
pub fn kinetic_energy<T: Real>(geo: &Geometry<T>, x: &Pose<T>, m: &Motion<T>) -> T {
    let orient = [&x.rear_frame, &x.rear_frame, &x.front_frame, &x.front_frame];
    let mut t = T::zero();
    for i in 0..4 {
        let v = &m.centres[i];
        let w = orient[i].transpose() * m.omega[i]; // body axes
        let iw = geo.inertias[i] * w;
        t += (geo.masses[i] * v.dot(v) + w.dot(&iw)) * konst::<T>(0.5);
    }
    t
}

/// Potential energy of gravity, J (zero with every mass centre on the ground).
#[inline(always)]
pub fn potential_energy<T: Real>(geo: &Geometry<T>, x: &Pose<T>) -> T {
    let z = [
        x.rear_centre.z,
        x.rear_frame_centre.z,
        x.front_frame_centre.z,
        x.front_centre.z,
    ];
    let mut v = T::zero();
    for i in 0..4 {
        v -= geo.masses[i] * geo.g * z[i];
    }
    v
}
