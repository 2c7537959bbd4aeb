//! Balance by the rider's lean torque alone: an LQR on the leaning-rider bicycle (described
//! in the docs of [`super`], the module `rider_lean`).

use super::linear::RiderLeanModel;
use crate::control::care_general;
use crate::error::{BikeError, InputError};
use nalgebra::{DMatrix, SMatrix};

impl RiderLeanModel {
    /// LQR gain `K` (1×6) at speed `v` (m/s) for the lean torque alone: `T9 = -K x`, `x =
    /// [phi, delta, theta, phi', delta', theta']` (rad, rad/s), minimizes
    /// `∫ xᵀ Q x + R T9² dt` for the linear model with the roll and steer torques zero
    /// (hands free). `Q` is 6×6 (positive semidefinite), `R > 0`.
    ///
    /// ```
    /// use bike_core::nalgebra::SMatrix;
    /// use bike_core::rider_lean::{MooreRiderLean2012, RiderLeanModel};
    /// let model = RiderLeanModel::new(&MooreRiderLean2012::browser_jason()).unwrap();
    /// let k = model.lean_torque_lqr(5.0, &SMatrix::identity(), 1.0).unwrap();
    /// // The closed loop is stable.
    /// let (a, b) = model.reduced_state_space(5.0);
    /// let closed = a - b.column(2) * k;
    /// assert!(closed.complex_eigenvalues().iter().all(|l| l.re < 0.0));
    /// ```
    pub fn lean_torque_lqr(
        &self,
        v: f64,
        q: &SMatrix<f64, 6, 6>,
        r: f64,
    ) -> Result<SMatrix<f64, 1, 6>, BikeError> {
        if !v.is_finite() {
            return Err(InputError::InvalidSpeed { speed: v }.into());
        }
        if !(r > 0.0 && r.is_finite()) {
            return Err(InputError::InvalidOption {
                reason: format!("the lean torque's weight R must be positive, got {r}"),
            }
            .into());
        }
        let (a, b) = self.reduced_state_space(v);
        let lean = b.column(2).into_owned();
        let p = care_general(
            &DMatrix::from_column_slice(6, 6, a.as_slice()),
            &DMatrix::from_column_slice(6, 1, lean.as_slice()),
            &DMatrix::from_column_slice(6, 6, q.as_slice()),
            &DMatrix::from_element(1, 1, r),
        )?;
        let p = SMatrix::<f64, 6, 6>::from_fn(|i, j| p[(i, j)]);
        Ok(lean.transpose() * p / r)
    }
}
