//! Lagrange's equations with the rolling constraints adjoined by multipliers.
//!
//! The kinetic energy `T(q, u)` and potential energy `V(q)` of [`super::energy`] are the only
//! dynamics written by hand; everything else comes from automatic differentiation (num-dual):
//! one Hessian of `T` in `(yaw, lean, pitch, steer, u)` gives the mass matrix `M = ∂²T/∂u²`, the
//! gyroscopic and centripetal terms `(∂²T/∂u∂q) u - ∂T/∂q` (T does not depend on x, y or the
//! wheel angles; it does depend on yaw, because the contact speeds are inertial), a gradient gives `∂V/∂q`, and a directional derivative of the
//! constraint velocities gives `Ȧ u`. Then
//!
//! `[M Aᵀ; A 0] [udot; -λ] = [Q - h; -Ȧ u]`
//!
//! with generalized forces `Q` (`T_phi` on the lean coordinate, `T_delta` on the steer
//! coordinate) is solved for the accelerations.

use super::energy::{kinetic_energy, potential_energy};
use crate::kinematics::{
    Geometry, constraint_matrix, contact_velocities, coordinate, motion, pose,
};
use crate::linalg::solve_in_place;
use crate::parameters::Parameters;
use crate::scalar::Real;
use nalgebra::{Const, SVector};
use num_dual::{Dual, Dual2Vec, DualVec, gradient, hessian};

/// Coordinates that the energies depend on (besides the speeds).
const ACTIVE: [usize; 4] = [
    coordinate::YAW,
    coordinate::LEAN,
    coordinate::PITCH,
    coordinate::STEER,
];
/// Number of active coordinates.
const NA: usize = ACTIVE.len();
/// Number of differentiation variables of the kinetic energy: active coordinates and speeds.
const NZ: usize = NA + 8;

/// Accelerations `udot` at state `(q, u)` with torques `[T_phi, T_delta]`; `None` when the
/// constrained system is singular.
pub fn accelerations<S: Real>(
    p: &Parameters,
    q: &[S; 8],
    u: &[S; 8],
    torques: [S; 2],
) -> Option<[S; 8]> {
    // Hessian of T in z = (yaw, lean, pitch, steer, u0..u7).
    let mut z0 = SVector::<S, NZ>::zeros();
    for (i, &c) in ACTIVE.iter().enumerate() {
        z0[i] = q[c];
    }
    for k in 0..8 {
        z0[NA + k] = u[k];
    }
    type D2<S> = Dual2Vec<S, Const<NZ>>;
    let (_, grad, hess) = hessian(
        |z: SVector<D2<S>, NZ>| {
            let geo = Geometry::<D2<S>>::new(p);
            let mut qq: [D2<S>; 8] = q.map(D2::<S>::from_re);
            for (i, &c) in ACTIVE.iter().enumerate() {
                qq[c] = z[i];
            }
            let uu: [D2<S>; 8] = std::array::from_fn(|k| z[NA + k]);
            let x = pose(&geo, &qq);
            kinetic_energy(&geo, &x, &motion(&x, &uu))
        },
        &z0,
    );
    let mut q3 = SVector::<S, NA>::zeros();
    for (i, &c) in ACTIVE.iter().enumerate() {
        q3[i] = q[c];
    }
    let (_, grad_v) = gradient(
        |z: SVector<DualVec<S, Const<NA>>, NA>| {
            let geo = Geometry::<DualVec<S, Const<NA>>>::new(p);
            let mut qq: [DualVec<S, Const<NA>>; 8] = q.map(DualVec::<S, Const<NA>>::from_re);
            for (i, &c) in ACTIVE.iter().enumerate() {
                qq[c] = z[i];
            }
            potential_energy(&geo, &pose(&geo, &qq))
        },
        &q3,
    );
    // h = (∂²T/∂u∂q) u - ∂T/∂q + ∂V/∂q.
    let mut h = [S::zero(); 8];
    for k in 0..8 {
        let mut mixed = S::zero();
        for (i, &c) in ACTIVE.iter().enumerate() {
            mixed += hess[(NA + k, i)] * u[c];
        }
        h[k] = mixed;
    }
    for (i, &c) in ACTIVE.iter().enumerate() {
        h[c] += grad_v[i] - grad[i];
    }
    // Constraints: A and Ȧ u (directional derivative of A(q) u along u).
    let geo = Geometry::<S>::new(p);
    let a = constraint_matrix(&pose(&geo, q));
    let adot_u = {
        let geo = Geometry::<Dual<S>>::new(p);
        let eps = Dual::<S>::from_re(S::zero()).derivative();
        let qq: [Dual<S>; 8] =
            std::array::from_fn(|k| Dual::from_re(q[k]) + eps * Dual::from_re(u[k]));
        let uu: [Dual<S>; 8] = u.map(Dual::from_re);
        let x = pose(&geo, &qq);
        contact_velocities(&x, &motion(&x, &uu)).map(|c| c.eps)
    };
    // KKT system.
    const N: usize = 13;
    let mut lhs = vec![S::zero(); N * N];
    let mut rhs = vec![S::zero(); N];
    for i in 0..8 {
        for j in 0..8 {
            lhs[i * N + j] = hess[(NA + i, NA + j)];
        }
        for r in 0..5 {
            lhs[i * N + 8 + r] = a[r][i];
            lhs[(8 + r) * N + i] = a[r][i];
        }
        rhs[i] = -h[i];
    }
    rhs[coordinate::LEAN] += torques[0];
    rhs[coordinate::STEER] += torques[1];
    for r in 0..5 {
        rhs[8 + r] = -adot_u[r];
    }
    solve_in_place(&mut lhs, &mut rhs, N)?;
    Some(std::array::from_fn(|k| rhs[k]))
}
