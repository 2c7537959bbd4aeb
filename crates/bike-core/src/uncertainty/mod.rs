//! How sure the numbers of a measured bicycle are: its parameters' uncertainty carried to
//! the canonical matrices, the eigenvalues and the critical speeds.
//!
//! An [`Uncertainty`] holds the independent uncertain inputs `u` of a parameter set (the bench
//! measurements of [`crate::bench`], or, for a file that states only the parameters' own
//! standard deviations, the parameters themselves) with their standard deviations `σ_u`, and
//! the exact Jacobian `J = ∂p/∂u` of the 26 benchmark parameters (from dual numbers). The
//! parameters' covariance is `Σ_p = J diag(σ_u²) Jᵀ`, correlations included.
//!
//! First order: a critical speed `v*` is a root of `F(v, p) = 0` (the
//! Hurwitz determinant for the weave speed, the constant coefficient `a0` of the
//! characteristic polynomial for the capsize speed), so by the implicit function theorem
//! `∂v*/∂p = −(∂F/∂p)/(∂F/∂v)`, both partial derivatives exact (dual numbers through the
//! closed-form canonical matrices of Meijaard et al. 2007, appendix A). A simple eigenvalue `λ`
//! of the characteristic polynomial `P(s) = Σ a_j s^j` moves by `∂λ/∂p = −(Σ_j ∂a_j/∂p λ^j) /
//! P'(λ)`. Variances are `σ² = gᵀ Σ_p g`, and the [`Budget`] splits a critical speed's variance
//! into the shares of the independent inputs, `(g·J_i σ_i)² / σ²`, which sum to one.
//!
//! Monte Carlo ([`Uncertainty::monte_carlo`]) draws the inputs from their normal distributions, recomputes
//! the parameters, eigenvalues and critical speeds of each sample, and gives the same
//! quantities from the samples: the check of first order, and the answer where first order is
//! not enough. Samples are drawn by index from a counter-based generator, so a run split
//! into parts gives the same numbers bit for bit as one run.

mod first_order;
mod monte_carlo;

pub use first_order::*;
pub use monte_carlo::*;

pub use crate::bench::{Input, Source, Uncertainty};

use crate::parameters::Parameters;
use serde::Serialize;

/// How the uncertainty of an analysis is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// First order: exact derivatives ([`Uncertainty::critical_speed_sigmas`],
    /// [`Uncertainty::eigenvalue_sigmas`]).
    FirstOrder,
    /// Monte Carlo with these settings ([`Uncertainty::monte_carlo`]).
    MonteCarlo(MonteCarloOptions),
}

/// The uncertainty of an eigenvalue sweep and its critical speeds, as the shells report it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepUncertainty {
    /// `first-order` or `monte-carlo`.
    pub method: &'static str,
    /// What the standard deviations rest on ([`Uncertainty::describe`]).
    pub basis: &'static str,
    /// Standard deviation of the weave speed, m/s.
    pub weave_speed_sigma: Option<f64>,
    /// Standard deviation of the capsize speed, m/s.
    pub capsize_speed_sigma: Option<f64>,
    /// The 2.5 % and 97.5 % quantiles of the weave speed over the samples, m/s (Monte Carlo).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub weave_speed_interval: Option<[f64; 2]>,
    /// The 2.5 % and 97.5 % quantiles of the capsize speed over the samples, m/s (Monte
    /// Carlo).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub capsize_speed_interval: Option<[f64; 2]>,
    /// Standard deviation of every stability change, in order, m/s (first order; `None`
    /// for a tangent crossing).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stability_change_sigmas: Option<Vec<Option<f64>>>,
    /// `[σ(Re λ), σ(Im λ)]` per speed and column, 1/s (`None` where not finite: a double
    /// eigenvalue in first order).
    pub eigenvalue_sigmas: Vec<[[Option<f64>; 2]; 4]>,
    /// Samples drawn (Monte Carlo).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
    /// Samples whose parameters were not a valid bicycle (Monte Carlo).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub invalid_samples: Option<usize>,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

impl Uncertainty {
    /// The uncertainty of a sweep of the nominal set `p` and its critical speeds, by `method`.
    pub fn sweep_uncertainty(
        &self,
        p: &Parameters,
        sweep: &crate::eigen::EigenSweep,
        critical: &crate::eigen::CriticalSpeeds,
        method: &Method,
    ) -> Result<SweepUncertainty, crate::error::BikeError> {
        let cells =
            |rows: Vec<[[f64; 2]; 4]>| rows.into_iter().map(|r| r.map(|c| c.map(finite))).collect();
        Ok(match method {
            Method::FirstOrder => {
                let s = self.critical_speed_sigmas(p, critical)?;
                SweepUncertainty {
                    method: "first-order",
                    basis: self.describe(),
                    weave_speed_sigma: s.weave_speed.as_ref().map(|x| x.sigma),
                    capsize_speed_sigma: s.capsize_speed.as_ref().map(|x| x.sigma),
                    weave_speed_interval: None,
                    capsize_speed_interval: None,
                    stability_change_sigmas: Some(s.changes.iter().map(|x| finite(*x)).collect()),
                    eigenvalue_sigmas: cells(self.eigenvalue_sigmas(p, sweep)),
                    samples: None,
                    invalid_samples: None,
                }
            }
            Method::MonteCarlo(options) => {
                let mc = self.monte_carlo(p, sweep, critical, options)?;
                SweepUncertainty {
                    method: "monte-carlo",
                    basis: self.describe(),
                    weave_speed_sigma: mc.weave_speed.as_ref().map(|x| x.sigma),
                    capsize_speed_sigma: mc.capsize_speed.as_ref().map(|x| x.sigma),
                    weave_speed_interval: mc.weave_speed.as_ref().map(|x| x.interval),
                    capsize_speed_interval: mc.capsize_speed.as_ref().map(|x| x.interval),
                    stability_change_sigmas: None,
                    eigenvalue_sigmas: cells(mc.eigenvalue_sigmas),
                    samples: Some(mc.samples),
                    invalid_samples: Some(mc.invalid),
                }
            }
        })
    }
}
