//! The linearized benchmark bicycle: `M q'' + v C1 q' + (g K0 + v² K2) q = f`.
//!
//! `q = [phi, delta]` (lean, steer, rad), `f = [T_phi, T_delta]` (lean and steer torques,
//! N m), `v` the forward speed of the rear contact (m/s), `g` gravity (m/s²). The canonical
//! matrices come from the closed forms of Meijaard et al. (2007), appendix A
//! ([`canonical_matrices`]); [`LinearModel`] adds the state-space form and the
//! characteristic polynomial used by the eigenanalysis ([`crate::eigen`]), and the transfer
//! functions from the torques to lean and steer ([`LinearModel::transfer_functions`]).

mod canonical;
mod linearize;
mod response;

pub use canonical::*;
pub use linearize::*;
pub use response::*;

use crate::error::ParameterError;
use crate::parameters::Parameters;
use crate::scalar::Real;
use nalgebra::{Matrix2, Matrix4, Matrix4x2};

/// The four 2×2 canonical matrices of the linearized bicycle (rows and columns: lean, steer).
///
/// Units: `M` kg m², `C1` kg m (multiplied by speed, m/s), `K0` kg m (multiplied by `g`),
/// `K2` kg (multiplied by `v²`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanonicalMatrices<T: nalgebra::Scalar = f64> {
    /// Mass matrix `M`, symmetric positive definite.
    pub m: Matrix2<T>,
    /// Velocity-proportional damping-like matrix `C1`.
    pub c1: Matrix2<T>,
    /// Gravity-proportional stiffness matrix `K0`, symmetric.
    pub k0: Matrix2<T>,
    /// Velocity-squared-proportional stiffness matrix `K2`.
    pub k2: Matrix2<T>,
}

/// The linear model at any speed: canonical matrices plus gravity.
///
/// ```
/// let model = bike_core::LinearModel::new(&bike_core::Parameters::benchmark()).unwrap();
/// let (a, _b) = model.state_space(5.0);
/// assert_eq!(a[(0, 2)], 1.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearModel {
    /// Canonical matrices.
    pub matrices: CanonicalMatrices,
    /// Gravitational acceleration, m/s².
    pub g: f64,
    /// Speed-independent damping `C0` (kg m²/s), zero for the Whipple bicycle; nonzero only for
    /// gyroscopes whose spin does not follow the speed ([`Gyroscopic::ConstantAt`]).
    pub c0: Matrix2<f64>,
    /// Speed-proportional stiffness `K1` (kg m/s), likewise zero for the Whipple bicycle.
    pub k1: Matrix2<f64>,
}

/// How the wheels' spin angular momenta enter the linear model (Papadopoulos' lean and steer
/// notes): as in the Whipple bicycle, scaled, or held at the value of a fixed speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gyroscopic {
    /// The wheels' own spin (the benchmark model).
    Normal,
    /// Spin angular momenta multiplied by a factor (0 cancels them, as counter-rotating
    /// wheels would).
    Scaled(f64),
    /// Spin angular momenta those of the given speed (m/s) at every speed: extra gyros.
    ConstantAt(f64),
}

impl LinearModel {
    /// Validate the parameters for the linear model ([`Parameters::validate_linear`], which
    /// admits skates and point masses) and build the closed-form linear model; its mass
    /// matrix `M` must be positive definite, or the lean and steer accelerations are not
    /// determined.
    pub fn new(p: &Parameters) -> Result<Self, ParameterError> {
        p.validate_linear()?;
        let matrices = canonical_matrices(p);
        let m = matrices.m;
        if !(m[(0, 0)] > 0.0 && m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)] > 0.0) {
            return Err(ParameterError::MassMatrixNotPositiveDefinite {
                m11: m[(0, 0)],
                m12: m[(0, 1)],
                m22: m[(1, 1)],
            });
        }
        Ok(Self::from_matrices(matrices, p.g))
    }

    /// A linear model from given canonical matrices (for instance from the exact
    /// linearization of a nonlinear model).
    pub fn from_matrices(matrices: CanonicalMatrices, g: f64) -> Self {
        LinearModel {
            matrices,
            g,
            c0: Matrix2::zeros(),
            k1: Matrix2::zeros(),
        }
    }

    /// Validate the parameters and build the linear model with the wheels' gyroscopic
    /// terms modified as `gyro` says.
    ///
    /// ```
    /// use bike_core::{Gyroscopic, LinearModel, Parameters};
    /// let p = Parameters::benchmark();
    /// let normal = LinearModel::new(&p).unwrap();
    /// let same = LinearModel::with_gyroscopic(&p, Gyroscopic::Scaled(1.0)).unwrap();
    /// assert!((normal.matrices.c1 - same.matrices.c1).norm() < 1e-14);
    /// ```
    pub fn with_gyroscopic(p: &Parameters, gyro: Gyroscopic) -> Result<Self, ParameterError> {
        let mut model = Self::new(p)?;
        let (c1g, k2g) = gyroscopic_parts(p);
        match gyro {
            Gyroscopic::Normal => {}
            Gyroscopic::Scaled(f) => {
                model.matrices.c1 -= c1g * (1.0 - f);
                model.matrices.k2 -= k2g * (1.0 - f);
            }
            Gyroscopic::ConstantAt(v0) => {
                model.matrices.c1 -= c1g;
                model.matrices.k2 -= k2g;
                model.c0 = c1g * v0;
                model.k1 = k2g * v0;
            }
        }
        Ok(model)
    }

    /// Damping matrix `v C1 + C0` at speed `v` (m/s).
    pub fn damping(&self, v: f64) -> Matrix2<f64> {
        self.matrices.c1 * v + self.c0
    }

    /// Stiffness matrix `g K0 + v K1 + v² K2` at speed `v` (m/s).
    pub fn stiffness(&self, v: f64) -> Matrix2<f64> {
        self.matrices.k0 * self.g + self.k1 * v + self.matrices.k2 * (v * v)
    }

    /// State-space matrices `(A, B)` for `x' = A x + B f`, state
    /// `x = [phi, delta, phi_dot, delta_dot]`, input `f = [T_phi, T_delta]`.
    pub fn state_space(&self, v: f64) -> (Matrix4<f64>, Matrix4x2<f64>) {
        let m_inv = inverse2(&self.matrices.m);
        first_order_form(
            &(-(m_inv * self.stiffness(v))),
            &(-(m_inv * self.damping(v))),
            &m_inv,
        )
    }

    /// Coefficients `[a0, a1, a2, a3, a4]` (ascending powers) of
    /// `det(M s² + v C1 s + g K0 + v² K2)`, whose roots are the eigenvalues of `A(v)`.
    pub fn characteristic_polynomial(&self, v: f64) -> [f64; 5] {
        characteristic_coefficients(&self.matrices.m, &self.damping(v), &self.stiffness(v))
    }
}

/// Coefficients `[a0, a1, a2, a3, a4]` (ascending powers of `s`) of `det(M s² + C s + K)`
/// for 2×2 matrices `M`, `C`, `K`: `a4 = det M`, `a3 = M ∧ C`, `a2 = M ∧ K + det C`,
/// `a1 = C ∧ K`, `a0 = det K`, where `X ∧ Y = x11 y22 + y11 x22 − x12 y21 − y12 x21` is the
/// mixed term of `det(X + Y)`. Generic over the scalar, so that derivatives of the
/// coefficients with respect to parameters come exactly from dual numbers.
pub fn characteristic_coefficients<T: Real>(
    m: &Matrix2<T>,
    c: &Matrix2<T>,
    k: &Matrix2<T>,
) -> [T; 5] {
    let det = |x: &Matrix2<T>, y: &Matrix2<T>| {
        // Mixed term of det(x + y) - det(x) - det(y).
        x[(0, 0)] * y[(1, 1)] + y[(0, 0)] * x[(1, 1)]
            - x[(0, 1)] * y[(1, 0)]
            - y[(0, 1)] * x[(1, 0)]
    };
    let a4 = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    let a3 = det(m, c);
    let a2 = det(m, k) + (c[(0, 0)] * c[(1, 1)] - c[(0, 1)] * c[(1, 0)]);
    let a1 = det(c, k);
    let a0 = k[(0, 0)] * k[(1, 1)] - k[(0, 1)] * k[(1, 0)];
    [a0, a1, a2, a3, a4]
}

/// `(A, B)` of `x' = A x + B f` for `q'' = P q + R q' + S f`, state `x = [q, q']`.
pub fn first_order_form(
    p: &Matrix2<f64>,
    r: &Matrix2<f64>,
    s: &Matrix2<f64>,
) -> (Matrix4<f64>, Matrix4x2<f64>) {
    let mut a = Matrix4::zeros();
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    a.fixed_view_mut::<2, 2>(2, 0).copy_from(p);
    a.fixed_view_mut::<2, 2>(2, 2).copy_from(r);
    let mut b = Matrix4x2::zeros();
    b.fixed_view_mut::<2, 2>(2, 0).copy_from(s);
    (a, b)
}

/// Inverse of a 2×2 matrix by the adjugate (the mass matrix is positive definite).
pub(crate) fn inverse2(m: &Matrix2<f64>) -> Matrix2<f64> {
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    Matrix2::new(m[(1, 1)], -m[(0, 1)], -m[(1, 0)], m[(0, 0)]) / det
}

impl LinearModel {
    /// Routh–Hurwitz verdict for straight running at speed `v` (m/s): `true` when every root of
    /// the characteristic quartic `a4 s⁴ + a3 s³ + a2 s² + a1 s + a0` has a negative real part,
    /// that is (with `a4 > 0`) all `a_i > 0`, `a3 a2 - a4 a1 > 0` and
    /// `a3 a2 a1 - a4 a1² - a0 a3² > 0`.
    pub fn routh_hurwitz_stable(&self, v: f64) -> bool {
        let [a0, a1, a2, a3, a4] = self.characteristic_polynomial(v);
        // Normalize the sign so that a4 > 0 (det M > 0 for a valid bicycle anyway).
        let s = a4.signum();
        let [a0, a1, a2, a3, a4] = [a0 * s, a1 * s, a2 * s, a3 * s, a4 * s];
        a0 > 0.0
            && a1 > 0.0
            && a2 > 0.0
            && a3 > 0.0
            && a4 > 0.0
            && a3 * a2 - a4 * a1 > 0.0
            && a3 * a2 * a1 - a4 * a1 * a1 - a0 * a3 * a3 > 0.0
    }
}

/// A one-degree-of-freedom linear equation `m x'' + c x' + k x = 0` (coefficients in SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondOrder {
    /// Inertia coefficient.
    pub m: f64,
    /// Damping coefficient.
    pub c: f64,
    /// Stiffness coefficient.
    pub k: f64,
}

impl SecondOrder {
    /// Asymptotically stable: all three coefficients nonzero and of one sign.
    pub fn is_stable(&self) -> bool {
        (self.m > 0.0 && self.c > 0.0 && self.k > 0.0)
            || (self.m < 0.0 && self.c < 0.0 && self.k < 0.0)
    }

    /// The two roots of `m s² + c s + k`, 1/s.
    pub fn roots(&self) -> [crate::scalar::C64; 2] {
        let disc = crate::scalar::C64::new(self.c * self.c - 4.0 * self.m * self.k, 0.0).sqrt();
        let two_m = 2.0 * self.m;
        [(-self.c + disc) / two_m, (-self.c - disc) / two_m]
    }
}

impl LinearModel {
    /// The lean equation alone when the steer is prescribed as `delta = -gain * lean`
    /// (a skateboard-like linkage): `(M11 - gain M12) phi'' + v (C11 - gain C12) phi' +
    /// (K11 - gain K12) phi = 0`, at speed `v` (m/s).
    pub fn prescribed_steer(&self, gain: f64, v: f64) -> SecondOrder {
        let (m, c, k) = (self.matrices.m, self.damping(v), self.stiffness(v));
        SecondOrder {
            m: m[(0, 0)] - gain * m[(0, 1)],
            c: c[(0, 0)] - gain * c[(0, 1)],
            k: k[(0, 0)] - gain * k[(0, 1)],
        }
    }

    /// The steer equation alone with the lean held at zero (a tricycle), hands free:
    /// `M22 delta'' + v C22 delta' + K22 delta = 0`, at speed `v` (m/s).
    pub fn lean_held(&self, v: f64) -> SecondOrder {
        let (m, c, k) = (self.matrices.m, self.damping(v), self.stiffness(v));
        SecondOrder {
            m: m[(1, 1)],
            c: c[(1, 1)],
            k: k[(1, 1)],
        }
    }
}
