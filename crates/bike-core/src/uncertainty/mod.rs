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

use crate::error::ParameterError;
use crate::parameters::{PARAMETER_KEYS, Parameters};
use serde::Serialize;

/// One independent uncertain input: a bench measurement or a parameter with a stated
/// standard deviation.
#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    /// Its key: the measurement's (`TcB1`, `alphaH2`, `dF`, …) or the parameter's (`IBxx`).
    pub name: String,
    /// Nominal value, in the file's units (SI; degrees for the bench angles `alpha…`,
    /// `gamma`).
    pub value: f64,
    /// Standard deviation, same units.
    pub sigma: f64,
}

/// Where the uncertain inputs of a parameter set come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// The parameters' own standard deviations as a file states them (BicycleParameters'
    /// `*Benchmark.txt`), taken as independent: the correlations that the measurements would
    /// carry are not known.
    Stated,
    /// Bench measurements, carried through every step of the computation of the parameters.
    Bench(Box<crate::bench::BenchMeasurements>),
}

/// The uncertain inputs of a parameter set and the exact Jacobian of the 26 parameters with
/// respect to them.
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertainty {
    /// The independent inputs with a standard deviation above zero.
    pub inputs: Vec<Input>,
    /// `jacobian[i][k] = ∂p_k/∂u_i`, parameters in [`PARAMETER_KEYS`] order (SI units per
    /// the input's units).
    pub jacobian: Vec<[f64; 26]>,
    /// Where the inputs come from.
    pub source: Source,
}

impl Uncertainty {
    /// Independent standard deviations of the parameters themselves (`sigma` in
    /// [`PARAMETER_KEYS`] order, SI units; zero for an exact parameter). Refuses a negative
    /// or non-finite standard deviation, naming the key.
    ///
    /// ```
    /// use bike_core::{Parameters, uncertainty::Uncertainty};
    /// let mut sigma = [0.0; 26];
    /// sigma[0] = 0.002; // w ± 2 mm
    /// let u = Uncertainty::stated(&Parameters::benchmark(), &sigma)?;
    /// assert_eq!(u.sigma()[0], 0.002);
    /// # Ok::<(), bike_core::ParameterError>(())
    /// ```
    pub fn stated(p: &Parameters, sigma: &[f64; 26]) -> Result<Self, ParameterError> {
        let values = p.values();
        let mut inputs = Vec::new();
        let mut jacobian = Vec::new();
        for (k, (&key, &s)) in PARAMETER_KEYS.iter().zip(sigma).enumerate() {
            if !s.is_finite() {
                return Err(ParameterError::NonFinite {
                    field: key,
                    value: s,
                });
            }
            if s < 0.0 {
                return Err(ParameterError::OutOfRange {
                    field: key,
                    value: s,
                    requirement: "a standard deviation must not be negative",
                });
            }
            if s > 0.0 {
                inputs.push(Input {
                    name: key.to_string(),
                    value: values[k],
                    sigma: s,
                });
                let mut row = [0.0; 26];
                row[k] = 1.0;
                jacobian.push(row);
            }
        }
        Ok(Uncertainty {
            inputs,
            jacobian,
            source: Source::Stated,
        })
    }

    /// From bench measurements: every measurement with a standard deviation above zero is an
    /// input, and the Jacobian comes from one dual-number pass of
    /// [`BenchMeasurements::benchmark`](crate::bench::BenchMeasurements::benchmark) per input.
    pub fn from_bench(bench: &crate::bench::BenchMeasurements) -> Result<Self, ParameterError> {
        use num_dual::Dual64;
        let all = &bench.measurements;
        let uncertain = bench.uncertain();
        let mut jacobian = Vec::with_capacity(uncertain.len());
        for &i in &uncertain {
            let x: Vec<Dual64> = all
                .iter()
                .enumerate()
                .map(|(j, m)| {
                    let d = Dual64::from(m.value);
                    if j == i { d.derivative() } else { d }
                })
                .collect();
            let p = bench.benchmark(&x)?;
            jacobian.push(p.map(|d| d.eps));
        }
        let inputs = uncertain
            .iter()
            .map(|&i| Input {
                name: all[i].key.clone(),
                value: all[i].value,
                sigma: all[i].sigma,
            })
            .collect();
        Ok(Uncertainty {
            inputs,
            jacobian,
            source: Source::Bench(Box::new(bench.clone())),
        })
    }

    /// Standard deviations of the 26 parameters, [`PARAMETER_KEYS`] order, SI units.
    pub fn sigma(&self) -> [f64; 26] {
        let c = self.covariance();
        std::array::from_fn(|k| c[k][k].sqrt())
    }

    /// Covariance `Σ_p = J diag(σ_u²) Jᵀ` of the 26 parameters, [`PARAMETER_KEYS`] order.
    pub fn covariance(&self) -> [[f64; 26]; 26] {
        let mut c = [[0.0; 26]; 26];
        for (input, row) in self.inputs.iter().zip(&self.jacobian) {
            let s2 = input.sigma * input.sigma;
            for a in 0..26 {
                if row[a] == 0.0 {
                    continue;
                }
                for b in 0..26 {
                    c[a][b] += row[a] * row[b] * s2;
                }
            }
        }
        c
    }

    /// The parameters when the inputs take the values `u` (in [`inputs`](Self::inputs)
    /// order): recomputed from the bench measurements, or the nominal set `nominal` with the
    /// stated parameters replaced. Not validated.
    pub fn parameters_at(
        &self,
        nominal: &Parameters,
        u: &[f64],
    ) -> Result<Parameters, ParameterError> {
        match &self.source {
            Source::Stated => {
                let mut values = nominal.values();
                for (row, &x) in self.jacobian.iter().zip(u) {
                    let k = row.iter().position(|&d| d == 1.0).expect("a unit row");
                    values[k] = x;
                }
                Ok(Parameters::from_values(values, nominal.name.clone()))
            }
            Source::Bench(bench) => {
                let mut x: Vec<f64> = bench.measurements.iter().map(|m| m.value).collect();
                for (&i, &value) in bench.uncertain().iter().zip(u) {
                    x[i] = value;
                }
                let p = bench.benchmark(&x)?;
                Ok(Parameters::from_values(p, nominal.name.clone()))
            }
        }
    }

    /// A short phrase for output: what the standard deviations rest on.
    pub fn describe(&self) -> &'static str {
        match self.source {
            Source::Stated => {
                "the parameters' standard deviations as the file states them, taken as independent"
            }
            Source::Bench(_) => "the bench measurements' standard deviations, carried exactly",
        }
    }
}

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
