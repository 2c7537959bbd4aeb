//! Conversions to and from the coordinates of published models (`docs/conventions.md`).
//!
//! - Moore (2012), used by SymPy/PyDy/SymBRiM Whipple models: `q1..q8` with `q5 = pitch + lam`.
//! - Basu-Mandal, Chatterjee & Papadopoulos (2007): rear wheel centre `x, y, z` (Z up), 3-1-3
//!   Euler angles `theta, psi, phi` from a reference configuration lying flat, steer `psi_f`
//!   (left positive) and wheel angles `beta_r, beta_f` (positive rolling forward).
//!
//! Rates and accelerations are converted exactly by pushing a second-order dual number in time
//! (`q + u t + a t²/2`) through the coordinate map.

use crate::kinematics::coordinate::*;
use crate::scalar::{Real, konst};
use num_dual::Dual2_64;

/// Moore's coordinates `[q1..q8]` from ours (`lam` the steer axis tilt, rad).
pub fn to_moore<T: Real>(q: &[T; 8], lam: f64) -> [T; 8] {
    [
        q[X],
        q[Y],
        q[YAW],
        q[LEAN],
        q[PITCH] + konst::<T>(lam),
        q[REAR_WHEEL],
        q[STEER],
        q[FRONT_WHEEL],
    ]
}

/// Our coordinates from Moore's `[q1..q8]`.
pub fn from_moore<T: Real>(m: &[T; 8], lam: f64) -> [T; 8] {
    let mut q = [T::zero(); 8];
    q[X] = m[0];
    q[Y] = m[1];
    q[YAW] = m[2];
    q[LEAN] = m[3];
    q[PITCH] = m[4] - konst::<T>(lam);
    q[REAR_WHEEL] = m[5];
    q[STEER] = m[6];
    q[FRONT_WHEEL] = m[7];
    q
}

/// Basu-Mandal coordinates `[x, y, z, theta, psi, phi, psi_f, beta_r, beta_f]` from ours.
pub fn to_basu_mandal<T: Real>(q: &[T; 8], lam: f64, r_r: f64) -> [T; 9] {
    let m = to_moore(q, lam);
    let rr = konst::<T>(r_r);
    let half_pi = konst::<T>(std::f64::consts::FRAC_PI_2);
    let pi = konst::<T>(std::f64::consts::PI);
    [
        rr * m[2].sin() * m[3].sin() - m[0],
        rr * m[2].cos() * m[3].sin() + m[1],
        rr * m[3].cos(),
        -m[2],
        half_pi - m[3],
        pi + konst::<T>(lam) - m[4],
        -m[6],
        -m[5],
        -m[7],
    ]
}

/// Our coordinates from Basu-Mandal's `[x, y, z, theta, psi, phi, psi_f, beta_r, beta_f]`
/// (`z` is implied by the lean and not used).
pub fn from_basu_mandal<T: Real>(b: &[T; 9], lam: f64, r_r: f64) -> [T; 8] {
    let rr = konst::<T>(r_r);
    let half_pi = konst::<T>(std::f64::consts::FRAC_PI_2);
    let pi = konst::<T>(std::f64::consts::PI);
    let (x, y, theta, psi, phi) = (b[0], b[1], b[3], b[4], b[5]);
    let m = [
        -rr * theta.sin() * psi.cos() - x,
        y - rr * theta.cos() * psi.cos(),
        -theta,
        half_pi - psi,
        pi - phi + konst::<T>(lam),
        -b[7],
        -b[6],
        -b[8],
    ];
    from_moore(&m, lam)
}

/// Push a trajectory point `(q, qdot, qddot)` through a coordinate map `f`, returning the
/// mapped coordinates, rates and accelerations.
pub fn map_motion<const N: usize, const M: usize>(
    f: impl Fn(&[Dual2_64; N]) -> [Dual2_64; M],
    q: &[f64; N],
    qdot: &[f64; N],
    qddot: &[f64; N],
) -> ([f64; M], [f64; M], [f64; M]) {
    let x: [Dual2_64; N] = std::array::from_fn(|k| Dual2_64::new(q[k], qdot[k], qddot[k]));
    let y = f(&x);
    (y.map(|d| d.re), y.map(|d| d.v1), y.map(|d| d.v2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        let q: [f64; 8] = [0.3, -0.2, 0.7, 0.4, 0.02, -0.5, 1.3, -2.1];
        let (lam, rr) = (0.314, 0.3);
        let back = from_moore(&to_moore(&q, lam), lam);
        let bm = from_basu_mandal(&to_basu_mandal(&q, lam, rr), lam, rr);
        for k in 0..8 {
            assert!((back[k] - q[k]).abs() < 1e-15);
            assert!((bm[k] - q[k]).abs() < 1e-14, "{k}: {} vs {}", bm[k], q[k]);
        }
    }
}
