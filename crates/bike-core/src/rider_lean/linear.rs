//! The linear leaning-rider bicycle in closed form: the equations, their derivation and the
//! state-space form are in the docs of [`super`] (the module `rider_lean`).

#![allow(non_snake_case)] // the benchmark paper's symbols

use super::parameters::{LeaningBody, MooreRiderLean2012};
use crate::error::{BikeError, NumericalError};
use crate::linear::{CanonicalMatrices, LinearModel, canonical_matrices};
use crate::parameters::Parameters;
use crate::scalar::Real;
use nalgebra::{Matrix2, Matrix3, SMatrix, Vector3};

/// Names of the 12 states of [`RiderLeanModel::state_space`], BicycleParameters' order.
pub const STATE_NAMES: [&str; 12] = [
    "q1", "q2", "q3", "q4", "q6", "q7", "q8", "q9", "u4", "u6", "u7", "u9",
];

/// Names of the 3 inputs of [`RiderLeanModel::state_space`]: roll, steer and lean torques.
pub const INPUT_NAMES: [&str; 3] = ["T4", "T7", "T9"];

/// The four 3×3 matrices of the linear leaning-rider bicycle (rows and columns: roll `phi`,
/// steer `delta`, rider lean `theta`), as [`CanonicalMatrices`] are for the Whipple model.
///
/// Units: `M` kg m², `C1` kg m (times the speed, m/s), `K0` kg m (times `g`), `K2` kg (times
/// `v²`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeanMatrices<T: nalgebra::Scalar = f64> {
    /// Mass matrix `M`, symmetric positive definite.
    pub m: Matrix3<T>,
    /// Speed-proportional damping-like matrix `C1`.
    pub c1: Matrix3<T>,
    /// Gravity-proportional stiffness matrix `K0`, symmetric.
    pub k0: Matrix3<T>,
    /// Speed-squared-proportional stiffness matrix `K2`.
    pub k2: Matrix3<T>,
}

impl<T: nalgebra::Scalar + Copy> LeanMatrices<T> {
    /// The roll and steer blocks: the canonical matrices of the bicycle with the lean locked.
    pub fn locked(&self) -> CanonicalMatrices<T> {
        let block = |m: &Matrix3<T>| Matrix2::new(m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
        CanonicalMatrices {
            m: block(&self.m),
            c1: block(&self.c1),
            k0: block(&self.k0),
            k2: block(&self.k2),
        }
    }
}

/// `M, C1, K0, K2` of a bicycle with a body hinged to its rear frame, in closed form (module
/// docs): Meijaard et al.'s (2007) matrices of `bicycle` (whose rear frame does not include
/// `rider`) bordered by the rider's part. Not validated; generic over the scalar, so that dual
/// numbers differentiate the matrices with respect to the parameters.
///
/// ```
/// use bike_core::rider_lean::{MooreRiderLean2012, lean_matrices};
/// let p = MooreRiderLean2012::browser_jason();
/// let m = lean_matrices(&p.bicycle().unwrap(), &p.rider());
/// // M_θθ: the upper body's moment of inertia about the hinge.
/// assert!((m.m[(2, 2)] - (p.mg * p.l6 * p.l6 + p.ig11)).abs() < 1e-12);
/// ```
pub fn lean_matrices<T: Real>(bicycle: &Parameters<T>, rider: &LeaningBody<T>) -> LeanMatrices<T> {
    let whipple = canonical_matrices(bicycle);
    let (s, cos_lam) = bicycle.lam.sin_cos();
    let k = cos_lam / bicycle.w;
    let mu = bicycle.c * k;
    let (o, l) = (T::zero(), T::one());
    let (e_x, e_y, e_z) = (
        Vector3::new(l, o, o),
        Vector3::new(o, l, o),
        Vector3::new(o, o, l),
    );
    let m = rider.body.mass;
    let r = rider.body.centre;
    let inertia = rider.body.inertia;
    let a = rider.axis;
    let d = r - rider.hinge;
    // Partial angular velocities and partial velocities of the mass centre.
    let omega = [e_x, e_z * mu, a];
    let vel = [e_x.cross(&r), e_z.cross(&r) * mu, a.cross(&d)];
    // The coefficients of v delta' in the accelerations, and of v² delta.
    let c_acc = e_y * mu + e_z.cross(&r) * k;
    let c_alpha = e_z * k;
    let k_acc = e_y * k;
    let mut out = LeanMatrices {
        m: Matrix3::zeros(),
        c1: Matrix3::zeros(),
        k0: Matrix3::zeros(),
        k2: Matrix3::zeros(),
    };
    for i in 0..2 {
        for j in 0..2 {
            out.m[(i, j)] = whipple.m[(i, j)];
            out.c1[(i, j)] = whipple.c1[(i, j)];
            out.k0[(i, j)] = whipple.k0[(i, j)];
            out.k2[(i, j)] = whipple.k2[(i, j)];
        }
    }
    for i in 0..3 {
        for j in 0..3 {
            out.m[(i, j)] += vel[i].dot(&vel[j]) * m + omega[i].dot(&(inertia * omega[j]));
        }
        out.c1[(i, 1)] += vel[i].dot(&c_acc) * m + omega[i].dot(&(inertia * c_alpha));
        out.k2[(i, 1)] += vel[i].dot(&k_acc) * m;
    }
    let lean_roll = (a.x * d.z - a.z * d.x) * m;
    out.k0[(0, 0)] += m * r.z;
    out.k0[(0, 1)] -= mu * m * r.x;
    out.k0[(1, 0)] -= mu * m * r.x;
    out.k0[(1, 1)] -= mu * m * r.x * s;
    out.k0[(0, 2)] += lean_roll;
    out.k0[(2, 0)] += lean_roll;
    out.k0[(2, 2)] += (d.z - a.z * a.dot(&d)) * m;
    out
}

/// The linear leaning-rider bicycle at any speed (module docs): the matrices, gravity, the
/// hinge's stiffness and damping, and the geometry of the kinematic rows.
///
/// ```
/// use bike_core::rider_lean::{MooreRiderLean2012, RiderLeanModel};
/// let model = RiderLeanModel::new(&MooreRiderLean2012::browser_jason()).unwrap();
/// let (a, b) = model.state_space(4.0);
/// assert_eq!(a[(1, 2)], 4.0); // q2' = v q3
/// assert!((b[(11, 2)] - 0.48717313).abs() < 1e-8); // (M⁻¹)_θθ, BicycleParameters' B
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiderLeanModel {
    /// The matrices `M, C1, K0, K2`.
    pub matrices: LeanMatrices,
    /// Gravity, m/s².
    pub g: f64,
    /// Lean stiffness of the hinge, N m/rad.
    pub k9: f64,
    /// Lean damping of the hinge, N m s/rad.
    pub c9: f64,
    /// Rear wheel radius, m.
    pub rr: f64,
    /// Front wheel radius, m.
    pub rf: f64,
    /// Wheelbase, m.
    pub w: f64,
    /// Trail, m.
    pub c: f64,
    /// Steer axis tilt, rad.
    pub lam: f64,
}

impl RiderLeanModel {
    /// Validate Moore's set ([`MooreRiderLean2012::validate`]) and build the model.
    pub fn new(p: &MooreRiderLean2012) -> Result<Self, BikeError> {
        p.validate()?;
        Self::from_parts(&p.bicycle()?, &p.rider())
    }

    /// The model of a benchmark bicycle (validated) whose rear frame carries a hinged body
    /// (`rider`, not part of `bicycle`'s rear frame). The mass matrix must be positive
    /// definite.
    pub fn from_parts(bicycle: &Parameters, rider: &LeaningBody) -> Result<Self, BikeError> {
        bicycle.validate()?;
        let matrices = lean_matrices(bicycle, rider);
        if matrices.m.cholesky().is_none() {
            return Err(NumericalError::Singular {
                system: "mass matrix of the leaning-rider model (not positive definite)",
            }
            .into());
        }
        Ok(RiderLeanModel {
            matrices,
            g: bicycle.g,
            k9: rider.stiffness,
            c9: rider.damping,
            rr: bicycle.rR,
            rf: bicycle.rF,
            w: bicycle.w,
            c: bicycle.c,
            lam: bicycle.lam,
        })
    }

    /// Damping matrix `v C1 + C9` at speed `v` (m/s), kg m²/s.
    pub fn damping(&self, v: f64) -> Matrix3<f64> {
        let mut c = self.matrices.c1 * v;
        c[(2, 2)] += self.c9;
        c
    }

    /// Stiffness matrix `g K0 + v² K2 + K9` at speed `v` (m/s), kg m²/s².
    pub fn stiffness(&self, v: f64) -> Matrix3<f64> {
        let mut k = self.matrices.k0 * self.g + self.matrices.k2 * (v * v);
        k[(2, 2)] += self.k9;
        k
    }

    /// `M⁻¹`, kg⁻¹ m⁻².
    pub fn inverse_mass(&self) -> Matrix3<f64> {
        self.matrices
            .m
            .try_inverse()
            .expect("a positive definite mass matrix")
    }

    /// `(A, B)` of `x' = A x + B f` for the six states `x = [phi, delta, theta, phi',
    /// delta', theta']` and the inputs `f = [T4, T7, T9]`, at speed `v` (m/s).
    pub fn reduced_state_space(&self, v: f64) -> (SMatrix<f64, 6, 6>, SMatrix<f64, 6, 3>) {
        let m_inv = self.inverse_mass();
        let p = -(m_inv * self.stiffness(v));
        let r = -(m_inv * self.damping(v));
        let mut a = SMatrix::<f64, 6, 6>::zeros();
        let mut b = SMatrix::<f64, 6, 3>::zeros();
        for i in 0..3 {
            a[(i, 3 + i)] = 1.0;
            for j in 0..3 {
                a[(3 + i, j)] = p[(i, j)];
                a[(3 + i, 3 + j)] = r[(i, j)];
                b[(3 + i, j)] = m_inv[(i, j)];
            }
        }
        (a, b)
    }

    /// `(A, B)` of `x' = A x + B f` in BicycleParameters' order ([`STATE_NAMES`],
    /// [`INPUT_NAMES`]) at speed `v` (m/s): the kinematic rows of the module docs and the
    /// dynamic rows of the reduced model.
    pub fn state_space(&self, v: f64) -> (SMatrix<f64, 12, 12>, SMatrix<f64, 12, 3>) {
        const Q3: usize = 2;
        const Q7: usize = 5;
        const U4: usize = 8;
        const U6: usize = 9;
        const U7: usize = 10;
        const U9: usize = 11;
        // Positions of [phi, delta, theta] and of their rates among the 12 states.
        const Q: [usize; 3] = [3, 5, 7];
        const U: [usize; 3] = [U4, U7, U9];
        let (ra, rb) = self.reduced_state_space(v);
        let mut a = SMatrix::<f64, 12, 12>::zeros();
        let mut b = SMatrix::<f64, 12, 3>::zeros();
        let k = self.lam.cos() / self.w;
        a[(0, U6)] = -self.rr;
        a[(1, Q3)] = v;
        a[(2, Q7)] = v * k;
        a[(2, U7)] = self.c * k;
        a[(3, U4)] = 1.0;
        a[(4, U6)] = 1.0;
        a[(5, U7)] = 1.0;
        a[(6, U6)] = self.rr / self.rf;
        a[(7, U9)] = 1.0;
        for i in 0..3 {
            for j in 0..3 {
                a[(U[i], Q[j])] = ra[(3 + i, j)];
                a[(U[i], U[j])] = ra[(3 + i, 3 + j)];
                b[(U[i], j)] = rb[(3 + i, j)];
            }
        }
        (a, b)
    }

    /// Coefficients `[a0, …, a6]` (ascending powers of `s`) of `det(M s² + C(v) s + K(v))`
    /// at speed `v` (m/s), whose roots are the six eigenvalues of the reduced `A(v)` (the
    /// other six of the 12-state `A` are zero: the ignorable coordinates and the wheel rate).
    pub fn characteristic_polynomial(&self, v: f64) -> [f64; 7] {
        let (m, c, k) = (self.matrices.m, self.damping(v), self.stiffness(v));
        // Entry (i, j) as the quadratic [k, c, m] in s.
        let e = |i: usize, j: usize| [k[(i, j)], c[(i, j)], m[(i, j)]];
        let mut p = [0.0; 7];
        // Leibniz: the six permutations of (0, 1, 2) with their signs.
        for (perm, sign) in [
            ([0, 1, 2], 1.0),
            ([1, 2, 0], 1.0),
            ([2, 0, 1], 1.0),
            ([0, 2, 1], -1.0),
            ([2, 1, 0], -1.0),
            ([1, 0, 2], -1.0),
        ] {
            let (x, y, z) = (e(0, perm[0]), e(1, perm[1]), e(2, perm[2]));
            let mut xy = [0.0; 5];
            for i in 0..3 {
                for j in 0..3 {
                    xy[i + j] += x[i] * y[j];
                }
            }
            for i in 0..5 {
                for j in 0..3 {
                    p[i + j] += sign * xy[i] * z[j];
                }
            }
        }
        p
    }

    /// The Whipple model of the bicycle with the lean locked (`theta = 0`): the roll and
    /// steer blocks of the matrices ([`LeanMatrices::locked`]). It equals
    /// `LinearModel::new(&p.locked()?)` of Moore's set `p` to round-off.
    pub fn locked(&self) -> LinearModel {
        LinearModel::from_matrices(self.matrices.locked(), self.g)
    }
}
