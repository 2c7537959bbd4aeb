//! Transfer functions of the linear model from the torques to lean and steer.
//!
//! Laplace-transforming `M q'' + v C1 q' + (g K0 + v² K2) q = f` from rest gives
//! `Q(s) q(s) = f(s)` with `Q(s) = M s² + v C1 s + g K0 + v² K2`, so the transfer matrix is
//! `G(s) = Q(s)⁻¹ = adj Q(s) / det Q(s)`: rows lean and steer, columns lean torque `T_phi`
//! and steer torque `T_delta`. Its denominator is the characteristic polynomial (the
//! eigenvalues are its poles); each numerator is an entry of the adjugate, a quadratic in
//! `s`. The frequency response is `G(i ω)`.

use super::LinearModel;
use crate::scalar::C64;
use nalgebra::Matrix2;

/// The transfer functions `G(s) = N(s) / d(s)` at one speed: `numerators[i][j]` from input
/// `j` (lean torque, steer torque) to output `i` (lean, steer), coefficients in ascending
/// powers of `s` (rad/(N m) times the units of `d`), and the common denominator `d` (the
/// characteristic polynomial `[a0, …, a4]`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TransferFunctions {
    /// Forward speed, m/s.
    pub speed: f64,
    /// Numerator coefficients `[b0, b1, b2]` of each entry, ascending powers.
    pub numerators: [[[f64; 3]; 2]; 2],
    /// Denominator coefficients `[a0, a1, a2, a3, a4]`, ascending powers.
    pub denominator: [f64; 5],
}

/// One frequency of a frequency response: `G(i ω)` from the steer torque to lean and steer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteerResponse {
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// Lean per steer torque `G_phi,delta(i ω)`, rad/(N m).
    pub lean: C64,
    /// Steer per steer torque `G_delta,delta(i ω)`, rad/(N m).
    pub steer: C64,
}

fn eval(coefficients: &[f64], s: C64) -> C64 {
    coefficients
        .iter()
        .rev()
        .fold(C64::new(0.0, 0.0), |acc, c| acc * s + *c)
}

impl TransferFunctions {
    /// `G(s)` at a complex `s`, rows lean and steer, columns lean and steer torque.
    pub fn at(&self, s: C64) -> Matrix2<C64> {
        let d = eval(&self.denominator, s);
        Matrix2::from_fn(|i, j| eval(&self.numerators[i][j], s) / d)
    }
}

impl LinearModel {
    /// The transfer functions at speed `v` (m/s): the adjugate of `Q(s)` over its
    /// determinant.
    ///
    /// ```
    /// use bike_core::{C64, LinearModel, Parameters};
    /// let model = LinearModel::new(&Parameters::benchmark()).unwrap();
    /// let g = model.transfer_functions(5.0);
    /// // At s = 0 the response is the static one, K(v)⁻¹.
    /// let k = model.stiffness(5.0).try_inverse().unwrap();
    /// let g0 = g.at(C64::new(0.0, 0.0));
    /// assert!((g0[(0, 1)].re - k[(0, 1)]).abs() < 1e-12 * k[(0, 1)].abs());
    /// ```
    pub fn transfer_functions(&self, v: f64) -> TransferFunctions {
        let (m, c, k) = (self.matrices.m, self.damping(v), self.stiffness(v));
        // Q(s)_ij = k_ij + c_ij s + m_ij s²; adj Q = [[Q22, -Q12], [-Q21, Q11]].
        let entry =
            |i: usize, j: usize, sign: f64| [sign * k[(i, j)], sign * c[(i, j)], sign * m[(i, j)]];
        TransferFunctions {
            speed: v,
            numerators: [
                [entry(1, 1, 1.0), entry(0, 1, -1.0)],
                [entry(1, 0, -1.0), entry(0, 0, 1.0)],
            ],
            denominator: self.characteristic_polynomial(v),
        }
    }

    /// The frequency response from the steer torque to lean and steer at speed `v` (m/s),
    /// at angular frequencies `omegas` (rad/s).
    pub fn steer_response(&self, v: f64, omegas: &[f64]) -> Vec<SteerResponse> {
        let g = self.transfer_functions(v);
        omegas
            .iter()
            .map(|&omega| {
                let at = g.at(C64::new(0.0, omega));
                SteerResponse {
                    omega,
                    lean: at[(0, 1)],
                    steer: at[(1, 1)],
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Parameters;
    use nalgebra::{Matrix4, Matrix4x2};

    /// `C (s I - A)⁻¹ B` of the state-space model, by a complex LU solve.
    fn state_space_response(model: &LinearModel, v: f64, s: C64) -> Matrix2<C64> {
        let (a, b): (Matrix4<f64>, Matrix4x2<f64>) = model.state_space(v);
        let lhs = Matrix4::<C64>::identity() * s - a.map(|x| C64::new(x, 0.0));
        let x = lhs.lu().solve(&b.map(|x| C64::new(x, 0.0))).unwrap();
        x.fixed_view::<2, 2>(0, 0).into_owned()
    }

    /// The transfer functions equal the state-space model's response at frequencies across
    /// the band and at complex points off the axis, to round-off.
    #[test]
    fn transfer_functions_equal_the_state_space_response() {
        let model = LinearModel::new(&Parameters::benchmark()).unwrap();
        for v in [0.0, 2.0, 4.6, 7.0] {
            let g = model.transfer_functions(v);
            for s in [
                C64::new(0.0, 0.1),
                C64::new(0.0, 3.5),
                C64::new(0.0, 40.0),
                C64::new(-0.7, 2.0),
                C64::new(1.3, -0.4),
            ] {
                let ours = g.at(s);
                let theirs = state_space_response(&model, v, s);
                let scale = theirs.iter().map(|x| x.norm()).fold(0.0, f64::max);
                assert!((ours - theirs).norm() < 1e-12 * scale, "v {v}, s {s}");
            }
        }
    }

    /// At high frequency the steer responds like the front assembly alone, `G → (M⁻¹)
    /// / (i ω)²`; and the poles are the eigenvalues.
    #[test]
    fn limits_and_poles() {
        let model = LinearModel::new(&Parameters::benchmark()).unwrap();
        let m_inv = super::super::inverse2(&model.matrices.m);
        let w = 1e4;
        let r = model.steer_response(5.0, &[w])[0];
        let expect = -m_inv[(1, 1)] / (w * w);
        assert!((r.steer.re - expect).abs() < 1e-3 * expect.abs(), "{r:?}");
        let g = model.transfer_functions(5.0);
        for l in model.eigenvalues(5.0).unwrap() {
            assert!(eval(&g.denominator, l).norm() < 1e-9 * eval(&g.denominator, l + 1.0).norm());
        }
    }
}
