//! Linear-quadratic regulators for the linear model.
//!
//! The continuous algebraic Riccati equation `Aᵀ P + P A - P B R⁻¹ Bᵀ P + Q = 0` is solved
//! by the matrix sign function of the Hamiltonian `H = [[A, -B R⁻¹ Bᵀ], [-Q, -Aᵀ]]`
//! (Newton's iteration with determinant scaling; Roberts 1980, Byers 1987), then
//! `[W12; W22 + I] P = -[W11 + I; W21]` in the least-squares sense with `W = sign(H)`. The gain
//! is `K = R⁻¹ Bᵀ P`, for the feedback `f = -K x`.

use crate::error::{BikeError, InputError, NumericalError};
use crate::linear::LinearModel;
use nalgebra::{DMatrix, Matrix2, Matrix2x4, Matrix4, Matrix4x2};

/// Stabilizing solution `P` of the continuous algebraic Riccati equation.
pub fn care(
    a: &Matrix4<f64>,
    b: &Matrix4x2<f64>,
    q: &Matrix4<f64>,
    r: &Matrix2<f64>,
) -> Result<Matrix4<f64>, BikeError> {
    let singular = NumericalError::Singular {
        system: "Riccati equation (sign-function iteration)",
    };
    let r_inv = r.try_inverse().ok_or(InputError::InvalidOption {
        reason: "the input weight R must be invertible".into(),
    })?;
    let g = b * r_inv * b.transpose();
    let n = 4;
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let mut z = h;
    let mut converged = false;
    for _ in 0..100 {
        let det = z.determinant();
        if !det.is_finite() || det == 0.0 {
            return Err(singular.into());
        }
        let c = det.abs().powf(-1.0 / (2 * n) as f64);
        let zi = (z.clone() * c).try_inverse().ok_or(singular.clone())?;
        let next = (z.clone() * c + zi) * 0.5;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if change < 1e-14 {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(singular.into());
    }
    let w11 = z.view((0, 0), (n, n)).into_owned();
    let w12 = z.view((0, n), (n, n)).into_owned();
    let w21 = z.view((n, 0), (n, n)).into_owned();
    let w22 = z.view((n, n), (n, n)).into_owned();
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n)).copy_from(&(w22 + &eye));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(w11 + &eye)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w21));
    let p = lhs
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|_| singular.clone())?;
    let p = Matrix4::from_fn(|i, j| 0.5 * (p[(i, j)] + p[(j, i)]));
    if p.iter().any(|x| !x.is_finite()) {
        return Err(singular.into());
    }
    Ok(p)
}

/// Residual `Aᵀ P + P A - P B R⁻¹ Bᵀ P + Q` of the Riccati equation.
pub fn care_residual(
    a: &Matrix4<f64>,
    b: &Matrix4x2<f64>,
    q: &Matrix4<f64>,
    r: &Matrix2<f64>,
    p: &Matrix4<f64>,
) -> Matrix4<f64> {
    let r_inv = r.try_inverse().unwrap_or_else(Matrix2::zeros);
    a.transpose() * p + p * a - p * b * r_inv * b.transpose() * p + q
}

impl LinearModel {
    /// LQR gain `K` (2×4) at speed `v` (m/s) for state weight `q` and input weight `r`:
    /// `[T_phi, T_delta] = -K [lean, steer, lean_rate, steer_rate]` minimizes
    /// `∫ xᵀ Q x + fᵀ R f dt` for the linear model.
    pub fn lqr(
        &self,
        v: f64,
        q: &Matrix4<f64>,
        r: &Matrix2<f64>,
    ) -> Result<Matrix2x4<f64>, BikeError> {
        let (a, b) = self.state_space(v);
        let p = care(&a, &b, q, r)?;
        let r_inv = r.try_inverse().ok_or(InputError::InvalidOption {
            reason: "the input weight R must be invertible".into(),
        })?;
        Ok(r_inv * b.transpose() * p)
    }
}
