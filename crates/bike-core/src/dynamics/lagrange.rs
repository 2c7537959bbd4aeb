//! Lagrange's equations with the rolling constraints adjoined by multipliers.
//!
//! The kinetic energy `T(q, u)` and potential energy `V(q)` of [`super::energy`] are the only
//! dynamics written by hand; everything else comes from automatic differentiation (num-dual):
//!
//! - a Hessian of `T` in the speeds `u` gives the mass matrix `M = ∂²T/∂u²`;
//! - a gradient in `u` of the directional derivative of `T` along `q' = u` gives the
//!   gyroscopic and centripetal terms `(∂²T/∂u∂q) u`;
//! - gradients in `q` give `∂T/∂q` and `∂V/∂q` (only yaw, lean, pitch and steer enter: the
//!   energies do not depend on x, y or the wheel angles; `T` depends on yaw because the
//!   contact speeds are inertial);
//! - a directional derivative of the constraint velocities `A(q) u` along `q' = u` gives
//!   `Ȧ u`.
//!
//! Then `[M Aᵀ; A 0] [udot; -λ] = [Q - h; -Ȧ u]`, with `h = (∂²T/∂u∂q) u - ∂T/∂q + ∂V/∂q` and
//! generalized forces `Q` (`T_phi` on the lean coordinate, `T_delta` on the steer coordinate),
//! is solved for the accelerations. Poses are computed once per differentiation in the
//! smallest scalar type that carries the needed derivatives, then lifted.

use super::energy::{kinetic_energy, potential_energy};
use crate::kinematics::{
    Geometry, constraint_matrix, contact_velocities, coordinate, motion, pose,
};
use crate::numerics::linalg::solve_in_place;
use crate::parameters::Parameters;
use crate::scalar::Real;
use nalgebra::{Const, SVector};
use num_dual::{Dual, Dual2Vec, DualVec, gradient, hessian};

/// Coordinates that the energies depend on.
const ACTIVE: [usize; 4] = [
    coordinate::YAW,
    coordinate::LEAN,
    coordinate::PITCH,
    coordinate::STEER,
];
/// Number of active coordinates.
const NA: usize = ACTIVE.len();

/// Accelerations `udot` at state `(q, u)` with torques `[T_phi, T_delta, T_d]` (lean, steer,
/// drive; see [`Torques`](super::Torques)); `None` when the constrained system is singular.
/// The drive torque acts between the rear frame and the rear wheel, whose angle is relative
/// to the frame, so its generalized force is `-T_d` on the rear wheel angle alone.
pub fn accelerations<S: Real>(
    p: &Parameters,
    q: &[S; 8],
    u: &[S; 8],
    torques: [S; 3],
) -> Option<[S; 8]> {
    let geo = Geometry::<S>::new(p);
    let x = pose(&geo, q);
    let u0 = SVector::<S, 8>::from_fn(|k, _| u[k]);

    // M = ∂²T/∂u² (the pose does not depend on u).
    type D2<S> = Dual2Vec<S, Const<8>>;
    let (_, _, mass) = hessian(
        |uu: SVector<D2<S>, 8>| {
            let g = geo.lift(D2::<S>::from_re);
            let xx = x.lift(D2::<S>::from_re);
            let uu: [D2<S>; 8] = std::array::from_fn(|k| uu[k]);
            kinetic_energy(&g, &xx, &motion(&xx, &uu))
        },
        &u0,
    );

    // (∂²T/∂u∂q) u = ∂/∂u [ d/dε T(q + ε u, u) ].
    let geo_e = Geometry::<Dual<S>>::new(p);
    let eps = Dual::<S>::from_re(S::zero()).derivative();
    let q_e: [Dual<S>; 8] =
        std::array::from_fn(|k| Dual::from_re(q[k]) + eps * Dual::from_re(u[k]));
    let x_e = pose(&geo_e, &q_e);
    type DV<S> = DualVec<Dual<S>, Const<8>>;
    let u_e = SVector::<Dual<S>, 8>::from_fn(|k, _| Dual::from_re(u[k]));
    let (_, mixed) = gradient(
        |uu: SVector<DV<S>, 8>| {
            let g = geo_e.lift(DV::<S>::from_re);
            let xx = x_e.lift(DV::<S>::from_re);
            let uu: [DV<S>; 8] = std::array::from_fn(|k| uu[k]);
            kinetic_energy(&g, &xx, &motion(&xx, &uu))
        },
        &u_e,
    );

    // ∂(T - V)/∂q over the active coordinates.
    let q_active = SVector::<S, NA>::from_fn(|i, _| q[ACTIVE[i]]);
    type DA<S> = DualVec<S, Const<NA>>;
    let (_, dl_dq) = gradient(
        |z: SVector<DA<S>, NA>| {
            let g = Geometry::<DA<S>>::new(p);
            let mut qq: [DA<S>; 8] = q.map(DA::<S>::from_re);
            for (i, &c) in ACTIVE.iter().enumerate() {
                qq[c] = z[i];
            }
            let uu: [DA<S>; 8] = u.map(DA::<S>::from_re);
            let xx = pose(&g, &qq);
            kinetic_energy(&g, &xx, &motion(&xx, &uu)) - potential_energy(&g, &xx)
        },
        &q_active,
    );

    let mut h: [S; 8] = std::array::from_fn(|k| mixed[k].eps);
    for (i, &c) in ACTIVE.iter().enumerate() {
        h[c] -= dl_dq[i];
    }

    // Constraints: A and Ȧ u (directional derivative of A(q) u along q' = u).
    let a = constraint_matrix(&x);
    let u_d: [Dual<S>; 8] = u.map(Dual::from_re);
    let adot_u = contact_velocities(&x_e, &motion(&x_e, &u_d)).map(|c| c.eps);

    // KKT system.
    const N: usize = 13;
    let mut lhs = vec![S::zero(); N * N];
    let mut rhs = vec![S::zero(); N];
    for i in 0..8 {
        for j in 0..8 {
            lhs[i * N + j] = mass[(i, j)];
        }
        for r in 0..5 {
            lhs[i * N + 8 + r] = a[r][i];
            lhs[(8 + r) * N + i] = a[r][i];
        }
        rhs[i] = -h[i];
    }
    rhs[coordinate::LEAN] += torques[0];
    rhs[coordinate::STEER] += torques[1];
    rhs[coordinate::REAR_WHEEL] -= torques[2];
    for r in 0..5 {
        rhs[8 + r] = -adot_u[r];
    }
    solve_in_place(&mut lhs, &mut rhs, N)?;
    Some(std::array::from_fn(|k| rhs[k]))
}
