//! Eigenvalues, eigenvectors and modes of the linear model against speed, and the critical
//! speeds where the stability of straight running changes.
//!
//! At one speed, [`LinearModel::eigen`] returns the four eigenvalues of `A(v)` with their
//! eigenvectors (state order `[phi, delta, phi_dot, delta_dot]`). Over a sweep,
//! [`LinearModel::eigen_sweep`] follows the four eigenvalue branches continuously: the
//! characteristic quartic is factored into two real quadratics by Newton's method started
//! from the factors at the previous speeds (a Bairstow-type iteration), so each complex pair
//! stays exactly conjugate and each real root exactly real; where that factorization is
//! ambiguous (two roots of different factors meet) the step falls back to a Schur
//! decomposition of `A(v)` matched to the predicted branch values. Branches are labelled
//! ([`Mode`]) after the sweep from their whole history, not by sorting at each speed.
//!
//! [`EigenSweep::critical_speeds`] brackets every sign change of a branch's real part
//! between samples and refines it with Brent's method on a smooth scalar function: the
//! constant coefficient `det(g K0 + v² K2)` of the characteristic polynomial for a real
//! eigenvalue crossing zero (capsize type), the Hurwitz determinant
//! `a1 a2 a3 - a0 a3² - a4 a1²` for a complex pair crossing the imaginary axis (weave type),
//! and the discriminant of the tracked quadratic factor for two real eigenvalues meeting
//! and leaving as a complex pair. So that no stretch between two such events hides between
//! two samples of a coarse grid, the three functions are also formed as polynomials in the
//! speed (degrees 4, 6 and 12), their real roots found from companion matrices, and a sample
//! added between each two roots that share an interval; a grid step coarser than 0.25 m/s is
//! followed in steps of at most that. The critical speeds do not depend on the grid.

mod critical;
mod grid;
mod tracking;

pub use critical::*;
pub use grid::*;
pub use tracking::*;
pub(crate) use tracking::{Factors, match_to, newton_factors, pair_factors, quadratic_roots};

use crate::error::{BikeError, InputError, NumericalError};
use crate::linear::LinearModel;
use nalgebra::{Matrix4, Schur, Vector4};
use serde::Serialize;

pub use crate::scalar::C64;

/// The classic modes of the benchmark bicycle (Meijaard et al. 2007, §5), and the pairs
/// they form where two of them merge.
///
/// *Weave*: the oscillatory pair (lean and steer out of phase), which at very low speeds is
/// the two unstable real eigenvalues that later coalesce into it. *Capsize*: the real
/// eigenvalue closest to zero at speed, a slow fall dominated by lean. *Caster*: the fast,
/// strongly negative real eigenvalue dominated by steer.
///
/// Where the real eigenvalues of two different modes meet and continue as a complex pair
/// (measured bicycles such as BicycleParameters' Fisher or Pista do this with capsize and
/// caster at low speed), the pair is neither mode: both members carry the merged label
/// ([`Mode::CapsizeCaster`], and likewise for weave).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// Weave mode.
    Weave,
    /// Capsize mode.
    Capsize,
    /// Caster (castor) mode.
    Caster,
    /// A complex pair formed by the capsize and caster eigenvalues.
    CapsizeCaster,
    /// A complex pair formed by one weave eigenvalue and the capsize eigenvalue.
    WeaveCapsize,
    /// A complex pair formed by one weave eigenvalue and the caster eigenvalue.
    WeaveCaster,
}

impl Mode {
    /// Label: `"weave"`, `"capsize"`, `"caster"`, `"capsize-caster"`, `"weave-capsize"` or
    /// `"weave-caster"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::Weave => "weave",
            Mode::Capsize => "capsize",
            Mode::Caster => "caster",
            Mode::CapsizeCaster => "capsize-caster",
            Mode::WeaveCapsize => "weave-capsize",
            Mode::WeaveCaster => "weave-caster",
        }
    }

    /// The label of a complex pair whose members belong to modes `a` and `b`: the mode itself
    /// when they agree, the merged pair otherwise.
    ///
    /// ```
    /// use bike_core::Mode;
    /// assert_eq!(Mode::merged(Mode::Caster, Mode::Capsize), Mode::CapsizeCaster);
    /// assert_eq!(Mode::merged(Mode::Weave, Mode::Weave), Mode::Weave);
    /// ```
    pub fn merged(a: Mode, b: Mode) -> Mode {
        use Mode::*;
        match (a, b) {
            _ if a == b => a,
            (Capsize, Caster) | (Caster, Capsize) => CapsizeCaster,
            (Weave, Capsize) | (Capsize, Weave) => WeaveCapsize,
            (Weave, Caster) | (Caster, Weave) => WeaveCaster,
            // Merged labels only arise from the three modes; keep the first.
            _ => a,
        }
    }
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Eigenvalues (1/s) and unit eigenvectors of `A(v)` at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigen {
    /// Forward speed, m/s.
    pub speed: f64,
    /// Eigenvalues, sorted by descending real part, then descending imaginary part.
    pub values: [C64; 4],
    /// Eigenvectors in state order `[phi, delta, phi_dot, delta_dot]`, unit 2-norm, scaled so
    /// that the largest component is real and positive; `vectors[i]` belongs to `values[i]`.
    pub vectors: [Vector4<C64>; 4],
}

impl LinearModel {
    /// Eigenvalues of `A(v)` (1/s), sorted by descending real part, then imaginary part.
    ///
    /// ```
    /// let model = bike_core::LinearModel::new(&bike_core::Parameters::benchmark()).unwrap();
    /// let ev = model.eigenvalues(5.0).unwrap();
    /// assert!(ev.iter().all(|l| l.re < 0.0)); // 5 m/s is in the stable speed range
    /// ```
    pub fn eigenvalues(&self, v: f64) -> Result<[C64; 4], BikeError> {
        check_speed(v)?;
        let mut values = tracking::factored_eigenvalues(self, v)?;
        values.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
        Ok(values)
    }

    /// Eigenvalues and eigenvectors of `A(v)` at speed `v` (m/s).
    pub fn eigen(&self, v: f64) -> Result<Eigen, BikeError> {
        let values = self.eigenvalues(v)?;
        let vectors = values.map(|l| self.eigenvector(v, l));
        Ok(Eigen {
            speed: v,
            values,
            vectors,
        })
    }

    /// The mode of each eigenvalue of [`LinearModel::eigen`] at speed `v` (m/s), in the same
    /// order, as `bike eig` labels it ([`EigenSweep::labels`]): the branches are followed from
    /// standstill to 10 m/s (to `v` where it is faster; backwards for a negative `v`) on a
    /// grid of 0.01 m/s with `v` among its speeds, since a branch's mode is decided by the
    /// whole range (the weave is the pair that turns oscillatory), and each eigenvalue at `v`
    /// takes the label of the nearest one there.
    ///
    /// ```
    /// use bike_core::{LinearModel, Mode, Parameters};
    /// let model = LinearModel::new(&Parameters::benchmark()).unwrap();
    /// // At 5 m/s: capsize (the real eigenvalue nearest zero), the weave pair, caster.
    /// let modes = model.eigen_modes(5.0).unwrap();
    /// assert_eq!(modes, [Mode::Capsize, Mode::Weave, Mode::Weave, Mode::Caster]);
    /// ```
    pub fn eigen_modes(&self, v: f64) -> Result<[Mode; 4], BikeError> {
        check_speed(v)?;
        let end = v
            .abs()
            .clamp(10.0, 100.0)
            .copysign(if v < 0.0 { -1.0 } else { 1.0 });
        let steps = (end.abs() / 0.01).round() as usize;
        let mut speeds: Vec<f64> = (0..=steps).map(|i| end * i as f64 / steps as f64).collect();
        let at = speeds.partition_point(|s| s.abs() < v.abs());
        if speeds.get(at) != Some(&v) {
            speeds.insert(at, v);
        }
        let sweep = self.eigen_sweep(&speeds)?;
        let (ends, labels) = (sweep.eigenvalues[at], sweep.labels[at]);
        Ok(self.eigenvalues(v)?.map(|lambda| {
            let nearest = (0..4)
                .min_by(|&a, &b| {
                    (ends[a] - lambda)
                        .norm()
                        .total_cmp(&(ends[b] - lambda).norm())
                })
                .expect("four eigenvalues");
            labels[nearest]
        }))
    }

    /// Unit eigenvector of `A(v)` for the eigenvalue `lambda`, from the null vector `x` of
    /// the 2×2 matrix `M λ² + v C1 λ + g K0 + v² K2` (the state eigenvector is `[x, λ x]`).
    pub fn eigenvector(&self, v: f64, lambda: C64) -> Vector4<C64> {
        let to_c = |m: nalgebra::Matrix2<f64>| m.map(|x| C64::new(x, 0.0));
        let q = to_c(self.matrices.m) * (lambda * lambda)
            + to_c(self.damping(v)) * lambda
            + to_c(self.stiffness(v));
        // Null vector from the row of larger norm: row (a, b) is orthogonal to (-b, a).
        let row0 = q[(0, 0)].norm_sqr() + q[(0, 1)].norm_sqr();
        let row1 = q[(1, 0)].norm_sqr() + q[(1, 1)].norm_sqr();
        let (x0, x1) = if row0 >= row1 {
            (-q[(0, 1)], q[(0, 0)])
        } else {
            (-q[(1, 1)], q[(1, 0)])
        };
        let (x0, x1) = if x0.norm_sqr() + x1.norm_sqr() == 0.0 {
            (C64::new(1.0, 0.0), C64::new(0.0, 0.0))
        } else {
            (x0, x1)
        };
        let mut u = Vector4::new(x0, x1, lambda * x0, lambda * x1);
        let big = u
            .iter()
            .copied()
            .max_by(|a, b| a.norm_sqr().total_cmp(&b.norm_sqr()))
            .expect("four components");
        let phase = big.conj() / big.norm();
        u *= phase / u.norm();
        u
    }
}

/// Eigenvalues of a real 4×4 matrix by a real Schur decomposition (nalgebra), as an
/// independent route used for cross-checks and as the tracker's fallback.
///
/// The shifted QR iteration fails to converge on rare matrices (about one random bicycle
/// in 10,000 at some speed); the transpose and the Parlett–Reinsch balanced matrix have the
/// same eigenvalues and take other iterations, so each is tried in turn before giving up.
pub fn schur_eigenvalues(a: &Matrix4<f64>, speed: f64) -> Result<[C64; 4], NumericalError> {
    if a.iter().any(|x| !x.is_finite()) {
        // Overflowed entries (absurd speeds): no iteration can give their eigenvalues.
        return Err(NumericalError::EigenNoConvergence { speed });
    }
    let schur = |m: Matrix4<f64>| -> Option<[C64; 4]> {
        let ev = Schur::try_new(m, f64::EPSILON, 10_000)?.complex_eigenvalues();
        let out = [ev[0], ev[1], ev[2], ev[3]];
        out.iter()
            .all(|l| l.re.is_finite() && l.im.is_finite())
            .then_some(out)
    };
    schur(*a)
        .or_else(|| schur(a.transpose()))
        .or_else(|| {
            // Balancing squares the entries and loops on infinite norms: only where the
            // squares are finite.
            if a.iter().all(|x| x.abs() < 1e150) {
                let mut balanced = *a;
                nalgebra::linalg::balancing::balance_parlett_reinsch(&mut balanced);
                schur(balanced)
            } else {
                None
            }
        })
        .ok_or(NumericalError::EigenNoConvergence { speed })
}

fn check_speed(v: f64) -> Result<(), InputError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(InputError::InvalidSpeed { speed: v })
    }
}
