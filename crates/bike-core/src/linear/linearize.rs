//! Exact linearization of the nonlinear model about upright straight running.
//!
//! The reduced accelerations `(lean_acc, steer_acc)` as functions of
//! `(lean, steer, lean_rate, steer_rate, T_phi, T_delta)` — pitch from the holonomic
//! constraint and dependent speeds from the rolling constraints included — are
//! differentiated with dual numbers (num-dual) through either formulation of
//! [`crate::dynamics`]. At speed `v` (rear wheel rate `-v/rR`) this gives `A(v)` and `B`;
//! the canonical matrices follow from the structure `M q'' + v C1 q' + (g K0 + v² K2) q = f`:
//! `M = B_lower⁻¹`, `K0 = K(0)/g`, `K2 = K(1) - g K0`, `C1 = C(1)`, where `K(v)` and `C(v)`
//! are `-M` times the position and rate blocks of the Jacobian at speed `v`.

use super::{CanonicalMatrices, LinearModel};
use crate::dynamics::{Formulation, NonlinearModel, reduced_accelerations};
use crate::error::{BikeError, InputError, NumericalError};
use crate::kinematics::{Geometry, Handlebar, coordinate};
use crate::scalar::Real;
use nalgebra::{Const, Matrix2, Matrix4, Matrix4x2, U1};
use num_dual::{Derivative, Dual64, DualVec};

/// The linearized equations about upright straight running at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linearization {
    /// Forward speed of the rear contact, m/s.
    pub speed: f64,
    /// The equilibrium.
    pub handlebar: Handlebar,
    /// Pitch of the equilibrium, rad (zero with the handlebar forward).
    pub pitch: f64,
    /// Canonical matrices (perturbations `[lean, steer - steer0]`).
    pub matrices: CanonicalMatrices,
    /// `A(v)` for the state `[lean, steer - steer0, lean_rate, steer_rate]`.
    pub a: Matrix4<f64>,
    /// `B` for the inputs `[T_phi, T_delta]`.
    pub b: Matrix4x2<f64>,
}

impl Linearization {
    /// The linear model with these canonical matrices.
    pub fn model(&self, g: f64) -> LinearModel {
        LinearModel::from_matrices(self.matrices, g)
    }
}

type D6 = DualVec<f64, Const<6>>;

impl NonlinearModel {
    /// Jacobian of `(lean_acc, steer_acc)` with respect to
    /// `(lean, steer, lean_rate, steer_rate, T_phi, T_delta)` at upright straight running.
    fn straight_running_jacobian(
        &self,
        v: f64,
        handlebar: Handlebar,
        method: Formulation,
        pitch_guess: f64,
    ) -> Result<[[f64; 6]; 2], BikeError> {
        match method {
            // One pass with a 6-component dual number.
            Formulation::NewtonEuler | Formulation::Kane => {
                let seed = |x: f64, i: usize| {
                    D6::new(x, Derivative::derivative_generic(Const::<6>, U1, i))
                };
                let udot = self.seeded_accelerations(v, handlebar, method, pitch_guess, seed)?;
                let row = |k: usize| {
                    let d = udot[k].eps.unwrap_generic(Const::<6>, U1);
                    std::array::from_fn(|i| d[i])
                };
                Ok([row(coordinate::LEAN), row(coordinate::STEER)])
            }
            // The Lagrange formulation already differentiates twice inside; nesting a
            // 6-component dual there would make every scalar ~9 kB. Six passes with a
            // one-component dual, on a thread with room for the nested numbers, instead.
            Formulation::Lagrange => std::thread::scope(|scope| {
                std::thread::Builder::new()
                    .stack_size(256 << 20)
                    .spawn_scoped(scope, || {
                        let mut j = [[0.0; 6]; 2];
                        for i in 0..6 {
                            let seed = |x: f64, k: usize| {
                                if k == i {
                                    Dual64::new(x, 1.0)
                                } else {
                                    Dual64::from(x)
                                }
                            };
                            let udot =
                                self.seeded_accelerations(v, handlebar, method, pitch_guess, seed)?;
                            j[0][i] = udot[coordinate::LEAN].eps;
                            j[1][i] = udot[coordinate::STEER].eps;
                        }
                        Ok(j)
                    })
                    .map_err(|_| NumericalError::Singular {
                        system: "linearization thread (could not start)",
                    })?
                    .join()
                    .unwrap_or_else(|e| std::panic::resume_unwind(e))
            }),
        }
    }

    /// Reduced accelerations with the six linearization variables
    /// `(lean, steer, lean_rate, steer_rate, T_phi, T_delta)` built by `seed(value, index)`.
    fn seeded_accelerations<T: Real>(
        &self,
        v: f64,
        handlebar: Handlebar,
        method: Formulation,
        pitch_guess: f64,
        seed: impl Fn(f64, usize) -> T,
    ) -> Result<[T; 8], BikeError> {
        let p = self.parameters();
        let geo = Geometry::<T>::new(p);
        let c = |x: f64| T::from(x);
        let coords = [
            c(0.0),
            c(0.0),
            c(0.0),
            seed(0.0, 0),
            seed(handlebar.steer(), 1),
            c(0.0),
            c(0.0),
        ];
        let rates = [seed(0.0, 2), seed(0.0, 3), c(-v / p.rR)];
        let torques = [seed(0.0, 4), seed(0.0, 5), c(0.0)];
        let s = reduced_accelerations(p, &geo, method, coords, rates, torques, pitch_guess)?;
        Ok(s.udot)
    }

    /// Exact linearization about upright straight running at forward speed `v` (m/s).
    ///
    /// ```
    /// use bike_core::{Handlebar, Formulation, NonlinearModel, Parameters, canonical_matrices};
    /// let p = Parameters::benchmark();
    /// let lin = NonlinearModel::new(&p).unwrap()
    ///     .linearize(5.0, Handlebar::Forward, Formulation::NewtonEuler).unwrap();
    /// let closed = canonical_matrices(&p);
    /// assert!((lin.matrices.k2 - closed.k2).norm() < 1e-10);
    /// ```
    pub fn linearize(
        &self,
        v: f64,
        handlebar: Handlebar,
        method: Formulation,
    ) -> Result<Linearization, BikeError> {
        if !v.is_finite() {
            return Err(InputError::InvalidSpeed { speed: v }.into());
        }
        let pitch = crate::kinematics::pitch(self.geometry(), 0.0, handlebar.steer(), 0.0)?;
        let j_at = |speed: f64| self.straight_running_jacobian(speed, handlebar, method, pitch);
        let split = |j: &[[f64; 6]; 2]| {
            let block = |c0: usize| Matrix2::new(j[0][c0], j[0][c0 + 1], j[1][c0], j[1][c0 + 1]);
            (block(0), block(2), block(4))
        };
        let jv = j_at(v)?;
        let (dq, dqd, dtau) = split(&jv);
        let m = dtau.try_inverse().ok_or(NumericalError::Singular {
            system: "linearized mass matrix",
        })?;
        let (k_zero, _, _) = split(&j_at(0.0)?);
        let (k_one, c_one, _) = split(&j_at(1.0)?);
        let g = self.parameters().g;
        let k0 = -(m * k_zero) / g;
        let k2 = -(m * k_one) - k0 * g;
        let c1 = -(m * c_one);
        let (a, b) = super::first_order_form(&dq, &dqd, &dtau);
        Ok(Linearization {
            speed: v,
            handlebar,
            pitch,
            matrices: CanonicalMatrices { m, c1, k0, k2 },
            a,
            b,
        })
    }
}
