//! Canonical matrices of the linearized benchmark bicycle in closed form.
//!
//! Meijaard, Papadopoulos, Ruina & Schwab (2007), appendix A (eqs. A1–A27): whole-bicycle
//! quantities (`T`), the front assembly (`A = H + F`) and the gyrostatic coefficients
//! (`SR, SF, ST, SA`), assembled into `M`, `C1`, `K0`, `K2`.

#![allow(non_snake_case)] // the benchmark paper's symbols (mT, ITxx, IAlz, …)

use super::CanonicalMatrices;
use crate::parameters::Parameters;
use crate::scalar::{Real, konst, re};
use nalgebra::{Matrix2, Vector3};

/// Whole-bicycle and front-assembly quantities of the benchmark appendix (eqs. A1–A22),
/// SI units. Named as in the paper.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AssemblyQuantities<T: Real = f64> {
    /// Total mass, kg (A1).
    pub mT: T,
    /// Total mass centre, x, m (A2).
    pub xT: T,
    /// Total mass centre, z, m (A3).
    pub zT: T,
    /// Total inertia about the rear contact, x, kg m² (A4).
    pub ITxx: T,
    /// Total product of inertia about the rear contact, xz, kg m² (A5).
    pub ITxz: T,
    /// Total inertia about the rear contact, z, kg m² (A6).
    pub ITzz: T,
    /// Front assembly mass, kg (A9).
    pub mA: T,
    /// Front assembly mass centre, x, m (A10).
    pub xA: T,
    /// Front assembly mass centre, z, m (A10).
    pub zA: T,
    /// Perpendicular distance of the front assembly's mass centre ahead of the steer axis, m (A12).
    pub uA: T,
    /// Front assembly inertia about the steer axis, kg m² (A13).
    pub IAll: T,
    /// Front assembly product of inertia, steer axis and x through the rear contact, kg m² (A14).
    pub IAlx: T,
    /// Front assembly product of inertia, steer axis and z through the rear contact, kg m² (A15).
    pub IAlz: T,
    /// Ratio of trail to wheelbase times the cosine of the tilt, `c cos(lam) / w` (A16).
    pub mu: T,
    /// Rear wheel gyrostatic coefficient `IRyy / rR`, kg m (A17).
    pub SR: T,
    /// Front wheel gyrostatic coefficient `IFyy / rF`, kg m (A17).
    pub SF: T,
    /// `SR + SF`, kg m (A17).
    pub ST: T,
    /// Static moment of the front assembly about the steer axis `mA uA + mu mT xT`, kg m (A18).
    pub SA: T,
}

impl<T: Real> AssemblyQuantities<T> {
    /// Compute from a parameter set (not validated here).
    pub fn new(p: &Parameters<T>) -> Self {
        let (s, k) = p.lam.sin_cos();
        // The whole bicycle about the rear contact (A1–A6) and the front assembly about its
        // mass centre (A9–A11), as rigid bodies.
        let total = p.whole_bicycle();
        let it = total.inertia_about(&Vector3::zeros());
        let (mT, xT, zT) = (total.mass, total.centre.x, total.centre.z);
        let (ITxx, ITxz, ITzz) = (it[(0, 0)], it[(0, 2)], it[(2, 2)]);
        let front = p.front_assembly();
        let (mA, xA, zA) = (front.mass, front.centre.x, front.centre.z);
        let [IAxx, _, IAzz, IAxz] = front.planar_inertia();
        // Its offset from the steer axis and moment about it (A12, A13), and its products of
        // inertia about the steer axis with x and z (A14, A15).
        let (uA, IAll) = (p.front_assembly_offset(), p.front_assembly_steer_inertia());
        let IAlx = -mA * uA * zA + IAxx * s + IAxz * k;
        let IAlz = mA * uA * xA + IAxz * s + IAzz * k;
        let mu = p.c / p.w * k;
        // A wheel of zero radius is a skate: it does not spin (its polar moment is zero too,
        // see `Parameters::validate_linear`), so it has no gyrostatic coefficient.
        let gyrostatic = |iyy: T, r: T| if re(r) == 0.0 { T::zero() } else { iyy / r };
        let SR = gyrostatic(p.IRyy, p.rR);
        let SF = gyrostatic(p.IFyy, p.rF);
        let ST = SR + SF;
        let SA = mA * uA + mu * mT * xT;
        AssemblyQuantities {
            mT,
            xT,
            zT,
            ITxx,
            ITxz,
            ITzz,
            mA,
            xA,
            zA,
            uA,
            IAll,
            IAlx,
            IAlz,
            mu,
            SR,
            SF,
            ST,
            SA,
        }
    }
}

/// `M, C1, K0, K2` from the closed forms of the benchmark appendix (eqs. A23–A27).
#[allow(non_snake_case)]
///
/// Generic over the scalar: with dual-number parameters ([`Parameters::map`]) it gives the
/// matrices' exact derivatives with respect to them.
pub fn canonical_matrices<T: Real>(p: &Parameters<T>) -> CanonicalMatrices<T> {
    let q = AssemblyQuantities::new(p);
    let (s, k) = p.lam.sin_cos();
    let AssemblyQuantities {
        mT,
        zT,
        ITxz,
        ITzz,
        IAll,
        IAlx,
        IAlz,
        mu,
        SF,
        ST,
        SA,
        ..
    } = q;
    let m12 = IAlx + mu * ITxz;
    let m = Matrix2::new(q.ITxx, m12, m12, IAll + mu * IAlz * 2.0 + mu * mu * ITzz);
    let k0 = Matrix2::new(mT * zT, -SA, -SA, -SA * s);
    let zero = konst::<T>(0.0);
    let k2 = Matrix2::new(
        zero,
        (ST - mT * zT) * k / p.w,
        zero,
        (SA + SF * s) * k / p.w,
    );
    let c1 = Matrix2::new(
        zero,
        mu * ST + SF * k + ITxz * k / p.w - mu * mT * zT,
        -(mu * ST + SF * k),
        IAlz * k / p.w + mu * (SA + ITzz * k / p.w),
    );
    CanonicalMatrices { m, c1, k0, k2 }
}

/// The parts of `C1` and `K2` that come from the wheels' spin angular momenta (the terms in
/// `SR`, `SF`, `ST` of eqs. A24–A27): `C1g = [[0, mu ST + SF cos(lam)], [-(mu ST + SF
/// cos(lam)), 0]]`, `K2g = [[0, ST cos(lam)/w], [0, SF sin(lam) cos(lam)/w]]`.
pub fn gyroscopic_parts(p: &Parameters) -> (Matrix2<f64>, Matrix2<f64>) {
    let q = AssemblyQuantities::new(p);
    let (s, k) = p.lam.sin_cos();
    let c = q.mu * q.ST + q.SF * k;
    (
        Matrix2::new(0.0, c, -c, 0.0),
        Matrix2::new(0.0, q.ST * k / p.w, 0.0, q.SF * s * k / p.w),
    )
}
