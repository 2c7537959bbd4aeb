//! Balance control: linear-quadratic regulators for the linear model and gain scheduling over
//! speed (the riding-support study that rides with them is [`riding_support`](crate::riding_support)).
//!
//! The continuous algebraic Riccati equation `Aᵀ P + P A - P B R⁻¹ Bᵀ P + Q = 0` is solved
//! by the matrix sign function of the Hamiltonian `H = [[A, -B R⁻¹ Bᵀ], [-Q, -Aᵀ]]`
//! (Newton's iteration with determinant scaling; Roberts 1980, Byers 1987), then
//! `[W12; W22 + I] P = -[W11 + I; W21]` in the least-squares sense with `W = sign(H)`. The gain
//! is `K = R⁻¹ Bᵀ P`, for the feedback `f = -K x`.

use crate::error::{BikeError, InputError, NumericalError};
use crate::linear::LinearModel;
use nalgebra::{DMatrix, Matrix2, Matrix2x4, Matrix4, Matrix4x2};
use serde::Serialize;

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

/// [`care`] for any number of states `n` and inputs `m`: the stabilizing solution `P`
/// (`n × n`) of `Aᵀ P + P A - P B R⁻¹ Bᵀ P + Q = 0` for `A` (`n × n`), `B` (`n × m`), `Q`
/// (`n × n`) and `R` (`m × m`), by the same sign-function iteration. Used by models with more
/// than the Whipple bicycle's four states (the leaning rider,
/// [`RiderLeanModel::lean_torque_lqr`](crate::rider_lean::RiderLeanModel::lean_torque_lqr)).
///
/// ```
/// use bike_core::control::care_general;
/// use bike_core::nalgebra::DMatrix;
/// // The double integrator x'' = f with Q = I, R = 1: P = [[√3, 1], [1, √3]].
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
/// let p = care_general(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
/// assert!((p[(0, 0)] - 3f64.sqrt()).abs() < 1e-12 && (p[(0, 1)] - 1.0).abs() < 1e-12);
/// ```
pub fn care_general(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, BikeError> {
    let n = a.nrows();
    let shapes = a.ncols() == n
        && b.nrows() == n
        && q.shape() == (n, n)
        && r.nrows() == b.ncols()
        && r.ncols() == b.ncols();
    if !shapes {
        return Err(InputError::InvalidOption {
            reason: "the Riccati equation needs A n×n, B n×m, Q n×n and R m×m".into(),
        }
        .into());
    }
    let singular = NumericalError::Singular {
        system: "Riccati equation (sign-function iteration)",
    };
    let r_inv = r.clone().try_inverse().ok_or(InputError::InvalidOption {
        reason: "the input weight R must be invertible".into(),
    })?;
    let g = b * r_inv * b.transpose();
    let mut z = DMatrix::<f64>::zeros(2 * n, 2 * n);
    z.view_mut((0, 0), (n, n)).copy_from(a);
    z.view_mut((0, n), (n, n)).copy_from(&(-g));
    z.view_mut((n, 0), (n, n)).copy_from(&(-q));
    z.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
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
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(z.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(z.view((0, 0), (n, n)) + &eye)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-z.view((n, 0), (n, n))));
    let p = lhs
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|_| singular.clone())?;
    let p = DMatrix::from_fn(n, n, |i, j| 0.5 * (p[(i, j)] + p[(j, i)]));
    if p.iter().any(|x| !x.is_finite()) {
        return Err(singular.into());
    }
    Ok(p)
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

/// Which torques a controller may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Actuators {
    /// The steer torque alone (a rider's hands, or a steer motor): the lean row of the gain
    /// is zero.
    #[default]
    Steer,
    /// Steer torque and a lean torque (standing in for a cart-mass actuator: a mass moved
    /// sideways on the rear frame, whose reaction acts on the rear frame about the lean
    /// axis).
    LeanAndSteer,
}

/// LQR gains of the linear model on a grid of forward speeds, interpolated linearly in speed
/// and held at the grid's ends: a gain-scheduled balance controller
/// `[T_phi, T_delta] = -K(v) [lean, steer, lean_rate, steer_rate]` for rides whose speed
/// changes: riding support from walking pace, the aim of "Modeling and analysis of a bicycle
/// on the three-dimensional space using the projection method" (whose introduction cites
/// steer control and a cart-mass system on the rear frame).
///
/// ```
/// use bike_core::{LinearModel, Parameters};
/// use bike_core::control::GainSchedule;
/// let model = LinearModel::new(&Parameters::benchmark()).unwrap();
/// let schedule = GainSchedule::riding_support(&model).unwrap();
/// // Between grid speeds the gain is the linear interpolation of its neighbours.
/// let (a, b) = (schedule.gain(2.0), schedule.gain(2.25));
/// assert!((schedule.gain(2.125) - (a + b) * 0.5).norm() < 1e-12);
/// // Steer only: no lean torque.
/// assert_eq!(schedule.gain(3.0).row(0).norm(), 0.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GainSchedule {
    speeds: Vec<f64>,
    gains: Vec<Matrix2x4<f64>>,
    actuators: Actuators,
}

impl GainSchedule {
    /// Speeds (m/s) of [`riding_support`](Self::riding_support)'s grid: 0.5 to 10 m/s in
    /// steps of 0.25 m/s.
    pub fn riding_support_speeds() -> Vec<f64> {
        (0..=38).map(|i| 0.5 + 0.25 * i as f64).collect()
    }

    /// LQR gains at each of `speeds` (m/s, strictly increasing, at least one) for state weight
    /// `q` and input weight `r` (`r[(0, 0)]` unused with [`Actuators::Steer`]).
    pub fn lqr(
        model: &LinearModel,
        speeds: &[f64],
        q: &Matrix4<f64>,
        r: &Matrix2<f64>,
        actuators: Actuators,
    ) -> Result<Self, BikeError> {
        let bad = |reason: String| InputError::InvalidOption { reason };
        if speeds.is_empty() {
            return Err(bad("a gain schedule needs at least one speed".into()).into());
        }
        if let Some(v) = speeds.iter().find(|v| !v.is_finite()) {
            return Err(bad(format!("schedule speeds must be finite, got {v}")).into());
        }
        if let Some(w) = speeds.windows(2).find(|w| w[1] <= w[0]) {
            return Err(bad(format!(
                "schedule speeds must increase, got {} after {}",
                w[1], w[0]
            ))
            .into());
        }
        let gains = speeds
            .iter()
            .map(|&v| {
                let (a, mut b) = model.state_space(v);
                let mut r = *r;
                if actuators == Actuators::Steer {
                    // No lean torque: its column of B is zero and its weight is irrelevant
                    // (kept invertible).
                    b.column_mut(0).fill(0.0);
                    r[(0, 1)] = 0.0;
                    r[(1, 0)] = 0.0;
                    r[(0, 0)] = 1.0;
                }
                let p = care(&a, &b, q, &r)?;
                let r_inv = r.try_inverse().ok_or(InputError::InvalidOption {
                    reason: "the input weight R must be invertible".into(),
                })?;
                Ok(r_inv * b.transpose() * p)
            })
            .collect::<Result<Vec<_>, BikeError>>()?;
        Ok(GainSchedule {
            speeds: speeds.to_vec(),
            gains,
            actuators,
        })
    }

    /// The riding-support controller: steer-torque LQR with `Q = I`, `R = I` on the grid of
    /// [`riding_support_speeds`](Self::riding_support_speeds).
    pub fn riding_support(model: &LinearModel) -> Result<Self, BikeError> {
        Self::lqr(
            model,
            &Self::riding_support_speeds(),
            &Matrix4::identity(),
            &Matrix2::identity(),
            Actuators::Steer,
        )
    }

    /// The grid's speeds, m/s.
    pub fn speeds(&self) -> &[f64] {
        &self.speeds
    }

    /// The gains at the grid's speeds.
    pub fn gains(&self) -> &[Matrix2x4<f64>] {
        &self.gains
    }

    /// Which torques the gains use.
    pub fn actuators(&self) -> Actuators {
        self.actuators
    }

    /// The gain at forward speed `v` (m/s): linear interpolation between the neighbouring
    /// grid speeds, the end gains outside the grid.
    pub fn gain(&self, v: f64) -> Matrix2x4<f64> {
        let n = self.speeds.len();
        let i = self.speeds.partition_point(|&s| s <= v);
        if i == 0 || n == 1 || v.is_nan() {
            return self.gains[0];
        }
        if i == n {
            return self.gains[n - 1];
        }
        let (v0, v1) = (self.speeds[i - 1], self.speeds[i]);
        let s = (v - v0) / (v1 - v0);
        self.gains[i - 1] * (1.0 - s) + self.gains[i] * s
    }

    /// Check a schedule built by hand: as many gains as speeds, increasing finite speeds,
    /// finite gains.
    pub fn validate(&self) -> Result<(), InputError> {
        let bad = |reason: String| Err(InputError::InvalidOption { reason });
        if self.speeds.is_empty() || self.speeds.len() != self.gains.len() {
            return bad(format!(
                "a gain schedule needs one gain per speed, got {} speeds and {} gains",
                self.speeds.len(),
                self.gains.len()
            ));
        }
        if self.speeds.iter().any(|v| !v.is_finite())
            || self.speeds.windows(2).any(|w| w[1] <= w[0])
        {
            return bad("schedule speeds must be finite and increasing".into());
        }
        if self
            .gains
            .iter()
            .flat_map(|k| k.iter())
            .any(|x| !x.is_finite())
        {
            return bad("feedback gains must be finite".into());
        }
        Ok(())
    }
}
