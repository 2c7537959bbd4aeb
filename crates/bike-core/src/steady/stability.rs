//! Linear stability of a steady turn.
//!
//! The reduced equations keep lean, steer, their rates and one wheel rate; position, yaw and
//! the wheel angles are ignorable and pitch follows from the holonomic constraint. A steady
//! turn is an equilibrium `f(z*) = 0` of `z' = f(z)`, `z = [lean, steer, lean_rate,
//! steer_rate, wheel_rate]`, with `f` from Kane's equations ([`kane::accelerations_in`](crate::dynamics::kane::accelerations_in)). Its
//! Jacobian comes from one pass of a five-component dual number (exact). The neighbouring
//! steady turns of the same family make one eigenvalue exactly zero, with the family's
//! tangent as its eigenvector; that direction is removed by a Householder similarity, which
//! leaves the four non-trivial eigenvalues (Basu-Mandal et al. 2007, Table 3) as those of a
//! 4×4 block, however close one of them is to zero.
//!
//! The wheel whose rate is kept is the one that rolls more (the rear wheel's rate cannot be
//! independent where it pivots about its contact, nor the front wheel's where it does).

use crate::dynamics::kane::{Partition, accelerations_in};
use crate::kinematics::coordinate::*;
use crate::kinematics::{Geometry, pitch, pose};
use crate::scalar::C64;
use nalgebra::{Const, Matrix4, SMatrix, SVector, U1};
use num_dual::{Derivative, DualVec};

type D5 = DualVec<f64, Const<5>>;

/// The partition whose wheel rate is independent: the wheel with the larger rolling speed.
fn partition_for(geo: &Geometry<f64>, u: &[f64; 8]) -> Partition {
    if (u[REAR_WHEEL] * geo.rR).abs() >= (u[FRONT_WHEEL] * geo.rF).abs() {
        Partition::REAR_WHEEL
    } else {
        Partition::FRONT_WHEEL
    }
}

/// Jacobian of the reduced equations at the steady turn `(lean, steer, pitch, u)` with the
/// torques held at `torques` (N m), and the residual `f(z*)` (zero at a steady turn).
pub(crate) fn jacobian(
    geo: &Geometry<f64>,
    lean: f64,
    steer: f64,
    pitch_value: f64,
    u: &[f64; 8],
    torques: [f64; 2],
) -> Option<(SMatrix<f64, 5, 5>, [f64; 5])> {
    let partition = partition_for(geo, u);
    let wheel = partition.independent()[2];
    let seed = |x: f64, i: usize| D5::new(x, Derivative::derivative_generic(Const::<5>, U1, i));
    let gd = geo.lift(D5::from);
    let (l, s) = (seed(lean, 0), seed(steer, 1));
    let th = pitch(&gd, l, s, pitch_value).ok()?;
    let mut q = [D5::from(0.0); 8];
    q[LEAN] = l;
    q[PITCH] = th;
    q[STEER] = s;
    let x = pose(&gd, &q);
    let w = [seed(0.0, 2), seed(0.0, 3), seed(u[wheel], 4)];
    let tau = [D5::from(torques[0]), D5::from(torques[1]), D5::from(0.0)];
    let (_, udot) = accelerations_in(partition, &gd, &x, w, tau)?;
    let f = [w[0], w[1], udot[LEAN], udot[STEER], udot[wheel]];
    let mut j = SMatrix::<f64, 5, 5>::zeros();
    for (r, fr) in f.iter().enumerate() {
        let d = fr.eps.unwrap_generic(Const::<5>, U1);
        for c in 0..5 {
            j[(r, c)] = d[c];
        }
    }
    Some((j, f.map(|v| v.re)))
}

/// The four non-trivial eigenvalues of a Jacobian with one structural zero eigenvalue,
/// ordered by decreasing real part.
pub(crate) fn nontrivial_eigenvalues(j: &SMatrix<f64, 5, 5>) -> Option<[C64; 4]> {
    if !j.iter().all(|v| v.is_finite()) {
        return None;
    }
    // The null vector: right singular vector of the smallest singular value.
    let svd = j.svd(false, true);
    let vt = svd.v_t?;
    let k = (0..5)
        .min_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]))
        .unwrap_or(4);
    let t: SVector<f64, 5> = vt.row(k).transpose();
    // Householder reflection H with H e1 = ±t; H J H has a zero first column.
    let mut w = t;
    let sign = if t[0] >= 0.0 { 1.0 } else { -1.0 };
    w[0] += sign;
    let h = SMatrix::<f64, 5, 5>::identity() - w * w.transpose() * (2.0 / w.norm_squared());
    let b = h * j * h;
    let block = Matrix4::from_fn(|r, c| b[(r + 1, c + 1)]);
    let ev = block.complex_eigenvalues();
    let mut out: [C64; 4] = std::array::from_fn(|i| ev[i]);
    out.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    Some(out)
}
