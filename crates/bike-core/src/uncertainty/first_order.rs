//! First-order propagation: exact derivatives of the canonical matrices, the eigenvalues and
//! the critical speeds with respect to the 26 parameters, and the variances and budgets they
//! give.

use super::Uncertainty;
use crate::eigen::{CriticalSpeeds, Crossing, EigenSweep};
use crate::error::NumericalError;
use crate::linear::{CanonicalMatrices, canonical_matrices, characteristic_coefficients};
use crate::parameters::Parameters;
use crate::scalar::{C64, Real};
use num_dual::Dual64;
use serde::Serialize;

/// The characteristic polynomial's coefficients `[a0 … a4]` of the Whipple bicycle with
/// canonical matrices `cm` and gravity `g` at speed `v`: `det(M s² + v C1 s + g K0 + v² K2)`.
pub(super) fn coefficients<T: Real>(cm: &CanonicalMatrices<T>, g: T, v: T) -> [T; 5] {
    let c = cm.c1 * v;
    let k = cm.k0 * g + cm.k2 * (v * v);
    characteristic_coefficients(&cm.m, &c, &k)
}

/// The function whose root is a critical speed: the Hurwitz determinant `a1 a2 a3 − a0 a3² −
/// a4 a1²` for an oscillatory crossing (a complex pair on the imaginary axis), `a0` for a
/// real one (an eigenvalue at zero).
pub(super) fn crossing_function<T: Real>(
    cm: &CanonicalMatrices<T>,
    g: T,
    v: T,
    crossing: Crossing,
) -> T {
    let [a0, a1, a2, a3, a4] = coefficients(cm, g, v);
    match crossing {
        Crossing::Oscillatory => a1 * a2 * a3 - a0 * a3 * a3 - a4 * a1 * a1,
        Crossing::Real => a0,
    }
}

/// The parameters as dual numbers seeded on parameter `k`.
fn seeded(p: &Parameters, k: usize) -> Parameters<Dual64> {
    p.map(|i, x| {
        let d = Dual64::from(x);
        if i == k { d.derivative() } else { d }
    })
}

/// Exact derivatives of the canonical matrices and of gravity with respect to each of the 26
/// parameters (dual numbers through Meijaard et al. 2007, eqs. A1–A27), as dual-valued
/// matrices: `value` parts the matrices, `eps` parts `∂/∂p_k`.
#[derive(Debug, Clone)]
pub struct CanonicalDerivatives {
    /// `[k]`: the canonical matrices with derivatives along parameter `k`.
    pub matrices: Vec<CanonicalMatrices<Dual64>>,
    /// `[k]`: gravity with its derivative along parameter `k` (one for `g`, else zero).
    pub gravity: Vec<Dual64>,
}

impl CanonicalDerivatives {
    /// For a parameter set (not validated here).
    pub fn new(p: &Parameters) -> Self {
        let (matrices, gravity) = (0..26)
            .map(|k| {
                let q = seeded(p, k);
                (canonical_matrices(&q), q.g)
            })
            .unzip();
        CanonicalDerivatives { matrices, gravity }
    }

    /// `∂a_j/∂p_k` of the characteristic polynomial at speed `v` (m/s): `[k][j]`.
    pub fn coefficient_derivatives(&self, v: f64) -> Vec<[f64; 5]> {
        let v = Dual64::from(v);
        self.matrices
            .iter()
            .zip(&self.gravity)
            .map(|(cm, &g)| coefficients(cm, g, v).map(|a| a.eps))
            .collect()
    }
}

/// The gradient `∂v*/∂p` (m/s per SI unit of each parameter, [`PARAMETER_KEYS`] order) of a
/// critical speed `speed` of kind `crossing`, by the implicit function theorem on its
/// crossing function `F` (the Hurwitz determinant or `a0`): `∂v*/∂p = −(∂F/∂p)/(∂F/∂v)`.
/// An error where `∂F/∂v` vanishes (a crossing that only touches the axis) or is not finite.
///
/// [`PARAMETER_KEYS`]: crate::parameters::PARAMETER_KEYS
pub fn critical_speed_gradient(
    p: &Parameters,
    derivatives: &CanonicalDerivatives,
    speed: f64,
    crossing: Crossing,
) -> Result<[f64; 26], NumericalError> {
    let cm = canonical_matrices(&p.map(|_, x| Dual64::from(x)));
    let dv = crossing_function(
        &cm,
        Dual64::from(p.g),
        Dual64::from(speed).derivative(),
        crossing,
    )
    .eps;
    let mut gradient = [0.0; 26];
    for k in 0..26 {
        let dp = crossing_function(
            &derivatives.matrices[k],
            derivatives.gravity[k],
            Dual64::from(speed),
            crossing,
        )
        .eps;
        gradient[k] = -dp / dv;
    }
    if dv == 0.0 || gradient.iter().any(|g| !g.is_finite()) {
        return Err(NumericalError::TangentCrossing {
            speed,
            derivative: dv,
        });
    }
    Ok(gradient)
}

/// The derivatives `∂λ/∂p_k` (1/s per SI unit) of the four eigenvalues `values` at speed
/// `v`, from `∂λ = −(Σ_j ∂a_j λ^j)/P'(λ)`; not finite at a double eigenvalue.
pub fn eigenvalue_gradients(
    p: &Parameters,
    derivatives: &CanonicalDerivatives,
    v: f64,
    values: &[C64; 4],
) -> [[C64; 26]; 4] {
    let cm = canonical_matrices(p);
    let a = coefficients(&cm, p.g, v);
    let da = derivatives.coefficient_derivatives(v);
    values.map(|l| {
        let dp = a[1] + l * (2.0 * a[2] + l * (3.0 * a[3] + l * 4.0 * a[4]));
        std::array::from_fn(|k| {
            let d = &da[k];
            let num = d[0] + l * (d[1] + l * (d[2] + l * (d[3] + l * d[4])));
            -num / dp
        })
    })
}

/// `gᵀ Σ g` for a gradient over the 26 parameters.
fn quadratic_form(c: &[[f64; 26]; 26], g: &[f64; 26]) -> f64 {
    let mut s = 0.0;
    for a in 0..26 {
        if g[a] == 0.0 {
            continue;
        }
        let mut row = 0.0;
        for b in 0..26 {
            row += c[a][b] * g[b];
        }
        s += g[a] * row;
    }
    s
}

/// A critical speed with its first-order standard deviation and gradient.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedSigma {
    /// The speed, m/s.
    pub speed: f64,
    /// Its standard deviation, m/s.
    pub sigma: f64,
    /// `∂v*/∂u_i`: per input, m/s per input unit ([`Uncertainty::inputs`] order).
    #[serde(skip)]
    pub input_gradient: Vec<f64>,
}

/// The share of a critical speed's first-order variance that one input contributes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BudgetShare {
    /// The input's key (bench measurement or parameter).
    pub measurement: String,
    /// `(∂v*/∂u_i σ_i)² / σ_v²`, between 0 and 1.
    pub share: f64,
}

/// The uncertainty budget of the weave and capsize speeds: each input's share of the
/// variance, largest first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Budget {
    /// Shares of the weave speed's variance.
    pub weave_speed: Vec<BudgetShare>,
    /// Shares of the capsize speed's variance.
    pub capsize_speed: Vec<BudgetShare>,
}

/// First-order standard deviations of a set's critical speeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalSpeedSigmas {
    /// The weave speed and its σ, where there is one.
    pub weave_speed: Option<SpeedSigma>,
    /// The capsize speed and its σ, where there is one.
    pub capsize_speed: Option<SpeedSigma>,
    /// σ of every stability change, in the order of [`CriticalSpeeds::changes`], m/s (the
    /// bounds of the stable speed ranges are among them).
    pub changes: Vec<f64>,
}

impl Uncertainty {
    /// The input-space gradient and σ of one critical speed.
    fn speed_sigma(
        &self,
        p: &Parameters,
        derivatives: &CanonicalDerivatives,
        speed: f64,
        crossing: Crossing,
    ) -> Result<SpeedSigma, NumericalError> {
        let g = critical_speed_gradient(p, derivatives, speed, crossing)?;
        let input_gradient: Vec<f64> = self
            .jacobian
            .iter()
            .map(|row| row.iter().zip(&g).map(|(a, b)| a * b).sum())
            .collect();
        let variance: f64 = input_gradient
            .iter()
            .zip(&self.inputs)
            .map(|(d, u)| (d * u.sigma) * (d * u.sigma))
            .sum();
        Ok(SpeedSigma {
            speed,
            sigma: variance.sqrt(),
            input_gradient,
        })
    }

    /// First-order standard deviations of the critical speeds found in a sweep of the
    /// nominal set `p` (m/s).
    ///
    /// ```
    /// use bike_core::{LinearModel, Parameters, uncertainty::Uncertainty};
    /// let p = Parameters::benchmark();
    /// let mut sigma = [0.0; 26];
    /// sigma[1] = 0.001; // the trail c ± 1 mm
    /// let u = Uncertainty::stated(&p, &sigma)?;
    /// let speeds: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.01).collect();
    /// let critical = LinearModel::new(&p)?.eigen_sweep(&speeds)?.critical_speeds()?;
    /// let s = u.critical_speed_sigmas(&p, &critical)?;
    /// let weave = s.weave_speed.unwrap();
    /// assert!(weave.sigma > 0.0 && weave.sigma < 0.05);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn critical_speed_sigmas(
        &self,
        p: &Parameters,
        critical: &CriticalSpeeds,
    ) -> Result<CriticalSpeedSigmas, NumericalError> {
        let derivatives = CanonicalDerivatives::new(p);
        let change_of = |v: Option<f64>| {
            v.and_then(|v| critical.changes.iter().find(|c| c.speed == v))
                .map(|c| (c.speed, c.crossing))
        };
        let weave = change_of(critical.weave_speed)
            .map(|(v, c)| self.speed_sigma(p, &derivatives, v, c))
            .transpose()?;
        let capsize = change_of(critical.capsize_speed)
            .map(|(v, c)| self.speed_sigma(p, &derivatives, v, c))
            .transpose()?;
        let changes = critical
            .changes
            .iter()
            .map(|c| {
                self.speed_sigma(p, &derivatives, c.speed, c.crossing)
                    .map(|s| s.sigma)
                    .unwrap_or(f64::INFINITY)
            })
            .collect();
        Ok(CriticalSpeedSigmas {
            weave_speed: weave,
            capsize_speed: capsize,
            changes,
        })
    }

    /// The uncertainty budget of the critical speeds: each input's share of the first-order
    /// variance, largest first (inputs of no share are left out).
    pub fn budget(&self, sigmas: &CriticalSpeedSigmas) -> Budget {
        let shares = |s: &Option<SpeedSigma>| -> Vec<BudgetShare> {
            let Some(s) = s else { return Vec::new() };
            let variance = s.sigma * s.sigma;
            let mut out: Vec<BudgetShare> = self
                .inputs
                .iter()
                .zip(&s.input_gradient)
                .map(|(u, d)| BudgetShare {
                    measurement: u.name.clone(),
                    share: if variance > 0.0 {
                        (d * u.sigma) * (d * u.sigma) / variance
                    } else {
                        0.0
                    },
                })
                .filter(|b| b.share > 0.0)
                .collect();
            out.sort_by(|a, b| b.share.total_cmp(&a.share));
            out
        };
        Budget {
            weave_speed: shares(&sigmas.weave_speed),
            capsize_speed: shares(&sigmas.capsize_speed),
        }
    }

    /// First-order standard deviations `[σ(Re λ), σ(Im λ)]` (1/s) of every eigenvalue of a
    /// sweep of the nominal set `p`, per speed and column; infinite at a double eigenvalue,
    /// where the eigenvalues are not differentiable.
    pub fn eigenvalue_sigmas(&self, p: &Parameters, sweep: &EigenSweep) -> Vec<[[f64; 2]; 4]> {
        let derivatives = CanonicalDerivatives::new(p);
        let c = self.covariance();
        sweep
            .speeds
            .iter()
            .zip(&sweep.eigenvalues)
            .map(|(&v, values)| {
                let g = eigenvalue_gradients(p, &derivatives, v, values);
                g.map(|gl| {
                    let re = gl.map(|z| z.re);
                    let im = gl.map(|z| z.im);
                    let s = |x: &[f64; 26]| {
                        if x.iter().all(|d| d.is_finite()) {
                            quadratic_form(&c, x).max(0.0).sqrt()
                        } else {
                            f64::INFINITY
                        }
                    };
                    [s(&re), s(&im)]
                })
            })
            .collect()
    }
}
