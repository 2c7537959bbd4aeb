//! The scalar types: [`Real`], of everything that is differentiated, and [`C64`], of
//! eigenvalues, multipliers and frequency responses.
//!
//! Kinematics, energies, constraints and the equations of motion are written once, generic
//! over [`Real`]: `f64` and the dual numbers of `num-dual` (including nested ones such as
//! `Dual2Vec<Dual64, _>`), so that Jacobians and linearizations are exact. Only arithmetic
//! and the elementary functions of [`num_dual::DualNum`] are used, and dense systems are solved
//! by the crate's own Gaussian elimination, so no `nalgebra::RealField` bound is needed.

use num_dual::DualNum;

/// A complex number: eigenvalues and eigenvectors, Floquet multipliers, frequency responses.
/// Serialized as `[re, im]`.
pub type C64 = nalgebra::Complex<f64>;

/// A real scalar: `f64` or a (possibly nested) dual number over `f64`.
pub trait Real: DualNum<Primitive = f64> + Copy + nalgebra::Scalar {}

impl<T: DualNum<Primitive = f64> + Copy + nalgebra::Scalar> Real for T {}

/// The constant `x` as a [`Real`].
#[inline]
pub(crate) fn konst<T: Real>(x: f64) -> T {
    T::from(x)
}

/// The real (`f64`) part of a scalar.
#[inline]
pub(crate) fn re<T: Real>(x: T) -> f64 {
    x.re()
}
