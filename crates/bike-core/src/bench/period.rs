//! The period of a pendulum swing from a rate-gyro record.
//!
//! A body hung as a compound or torsional pendulum swings with a slowly decaying oscillation;
//! the rate gyro's output `x(t)` (any unit: volts, rad/s) is fitted, as BicycleParameters'
//! `bicycleparameters/period.py` (`get_period`) does and as described in Moore (2012),
//! *Human Control of a Bicycle*, PhD dissertation, University of California, Davis, by the
//! damped oscillation
//!
//! ```text
//! x(t) = A + exp(−ζ ω_n τ) (B sin(ω_d τ) + C cos(ω_d τ)),   τ = t − t₀,
//! ω_d = ω_n √(1 − ζ²),   T = 2π / ω_d,
//! ```
//!
//! with the five parameters `A, B, C, ζ, ω_n` found by nonlinear least squares
//! (Levenberg–Marquardt). The time origin `t₀` is the first sample's time (BicycleParameters
//! uses `t` itself; its records start at `t = 0`, where the two agree); it keeps `exp(−ζ ω_n τ)`
//! of order one for records with absolute time stamps and changes neither the fitted
//! period nor its standard deviation.
//!
//! The standard deviation of the period is period.py's: the covariance of the parameters
//! is `s² (JᵀJ)⁻¹` with `J` the Jacobian of the model at the optimum and
//! `s² = SSR / (n − 5)` the residual variance (as `scipy.optimize.leastsq`'s `cov_x` times
//! the residual variance), and `T(ω_n, ζ)` carries the standard deviations of `ω_n` and `ζ`
//! to first order as two independent variables (period.py builds two independent
//! `uncertainties.ufloat`s from the diagonal of the covariance):
//!
//! ```text
//! σ_T² = (∂T/∂ω_n)² σ_ω² + (∂T/∂ζ)² σ_ζ²,   ∂T/∂ω_n = −T/ω_n,   ∂T/∂ζ = T ζ/(1 − ζ²).
//! ```
//!
//! Omitting the covariance of `ω_n` and `ζ` changes `σ_T` by a relative amount of order
//! `ζ²` (2·10⁻⁴ on BicycleParameters' sample record, ζ = 0.009).
//!
//! The fit starts from the record itself: `A` the mean, the period from the times at which
//! the rate crosses its mean beyond the noise, refined with `ζ` on a small grid on which
//! `A, B, C` are linear least squares.

use nalgebra::{Matrix3, Matrix5, Vector3, Vector5};

use crate::error::ParameterError;

/// The fewest samples [`fit_period`] accepts.
pub const MIN_RECORD_SAMPLES: usize = 20;

/// Number of fitted parameters (`A, B, C, ζ, ω_n`).
const PARAMETERS: usize = 5;
/// The indices of the parameters in the fit's vector.
const A: usize = 0;
const B: usize = 1;
const C: usize = 2;
const ZETA: usize = 3;
const OMEGA: usize = 4;
/// Largest |ζ| a step may reach (ω_d = ω_n √(1 − ζ²) vanishes at 1).
const MAX_DAMPING: f64 = 0.999;
/// Most Levenberg–Marquardt iterations (accepted or rejected steps).
const MAX_ITERATIONS: usize = 500;
/// At most this many samples (evenly strided) in the grid search for the starting point.
const GRID_SAMPLES: usize = 4000;
/// The smallest ratio of the fitted oscillation's energy `Σ (x − A)²` to the residual
/// variance `s²` for a record to count as an oscillation (an amplitude ten times the
/// matched-filter noise; pure noise reaches about `2 ln n`).
const MIN_SIGNAL_TO_NOISE: f64 = 100.0;

/// A fitted damped oscillation.
///
/// `x(t) = A + exp(−ζ ω_n τ) (B sin(ω_d τ) + C cos(ω_d τ))`, `τ = t − t₀`,
/// `ω_d = ω_n √(1 − ζ²)`, period `T = 2π / ω_d` (BicycleParameters' `period.py`; Moore 2012).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodFit {
    /// The damped period `T = 2π / ω_d` in the record's time unit (s).
    pub period: f64,
    /// Standard deviation of the period, as BicycleParameters computes it (see
    /// [`fit_period`]), in the record's time unit (s).
    pub period_sigma: f64,
    /// The undamped natural frequency `ω_n` (rad/s).
    pub natural_frequency: f64,
    /// The damping ratio `ζ` (dimensionless).
    pub damping_ratio: f64,
    /// The offset `A` (the rate's unit).
    pub offset: f64,
    /// The sine amplitude `B` at `t₀` (the rate's unit).
    pub sin_amplitude: f64,
    /// The cosine amplitude `C` at `t₀` (the rate's unit).
    pub cos_amplitude: f64,
    /// The time origin `t₀` of the amplitudes: the first sample's time (s).
    pub start_time: f64,
    /// Root mean square of the residuals, `√(SSR / n)` (the rate's unit).
    pub residual_rms: f64,
    /// Number of samples fitted.
    pub samples: usize,
}

impl PeriodFit {
    /// The fitted curve at times t:
    /// `A + exp(−ζ ω_n (t − t₀)) (B sin(ω_d (t − t₀)) + C cos(ω_d (t − t₀)))`.
    pub fn evaluate(&self, t: f64) -> f64 {
        let p = Vector5::new(
            self.offset,
            self.sin_amplitude,
            self.cos_amplitude,
            self.damping_ratio,
            self.natural_frequency,
        );
        model(&p, t - self.start_time)
    }
}

/// A record error without a location.
fn record_error(reason: String) -> ParameterError {
    ParameterError::Record {
        location: String::new(),
        reason,
    }
}

/// The model at `tau = t − t₀`.
fn model(p: &Vector5<f64>, tau: f64) -> f64 {
    let wd = p[OMEGA] * (1.0 - p[ZETA] * p[ZETA]).sqrt();
    let (s, c) = (wd * tau).sin_cos();
    p[A] + (-p[ZETA] * p[OMEGA] * tau).exp() * (p[B] * s + p[C] * c)
}

/// The model's derivatives with respect to `A, B, C, ζ, ω_n` at `tau`, and its value.
fn gradient(p: &Vector5<f64>, tau: f64) -> (Vector5<f64>, f64) {
    let (zeta, wn) = (p[ZETA], p[OMEGA]);
    let q = (1.0 - zeta * zeta).sqrt();
    let (s, c) = (wn * q * tau).sin_cos();
    let e = (-zeta * wn * tau).exp();
    let g = p[B] * s + p[C] * c;
    // d g / d(ω_d τ)
    let dg = p[B] * c - p[C] * s;
    let d_zeta = -wn * tau * e * g - e * dg * wn * tau * zeta / q;
    let d_omega = -zeta * tau * e * g + e * dg * q * tau;
    (
        Vector5::new(1.0, e * s, e * c, d_zeta, d_omega),
        p[A] + e * g,
    )
}

/// The sum of squared residuals at `p`.
fn sum_of_squares(p: &Vector5<f64>, tau: &[f64], rate: &[f64]) -> f64 {
    tau.iter()
        .zip(rate)
        .map(|(&t, &y)| {
            let r = model(p, t) - y;
            r * r
        })
        .sum()
}

/// `JᵀJ`, `Jᵀr` and `Σ r²` at `p` (residual `r = model − rate`).
fn normal_equations(
    p: &Vector5<f64>,
    tau: &[f64],
    rate: &[f64],
) -> (Matrix5<f64>, Vector5<f64>, f64) {
    let mut jtj = Matrix5::zeros();
    let mut jtr = Vector5::zeros();
    let mut ssr = 0.0;
    for (&t, &y) in tau.iter().zip(rate) {
        let (g, f) = gradient(p, t);
        let r = f - y;
        ssr += r * r;
        jtr += g * r;
        // Lower triangle of the rank-one update; mirrored below.
        for j in 0..PARAMETERS {
            for i in j..PARAMETERS {
                jtj[(i, j)] += g[i] * g[j];
            }
        }
    }
    for j in 0..PARAMETERS {
        for i in 0..j {
            jtj[(i, j)] = jtj[(j, i)];
        }
    }
    (jtj, jtr, ssr)
}

/// The square roots of the diagonal of `JᵀJ`, if all are positive and finite.
fn scales(jtj: &Matrix5<f64>) -> Option<Vector5<f64>> {
    let d = Vector5::from_fn(|i, _| jtj[(i, i)].sqrt());
    d.iter().all(|v| v.is_finite() && *v > 0.0).then_some(d)
}

/// Solve `(M + λ diag M) δ = −Jᵀr` for `M = JᵀJ`, scaled to a unit diagonal first (Jacobi)
/// so that the parameters' different units do not spoil the factorization.
fn damped_step(jtj: &Matrix5<f64>, jtr: &Vector5<f64>, lambda: f64) -> Option<Vector5<f64>> {
    let d = scales(jtj)?;
    let mut m = Matrix5::from_fn(|i, j| jtj[(i, j)] / (d[i] * d[j]));
    for i in 0..PARAMETERS {
        m[(i, i)] += lambda;
    }
    let rhs = Vector5::from_fn(|i, _| -jtr[i] / d[i]);
    let x = m.cholesky()?.solve(&rhs);
    let step = Vector5::from_fn(|i, _| x[i] / d[i]);
    step.iter().all(|v| v.is_finite()).then_some(step)
}

/// `(JᵀJ)⁻¹`, through the same Jacobi scaling.
fn inverse(jtj: &Matrix5<f64>) -> Option<Matrix5<f64>> {
    let d = scales(jtj)?;
    let m = Matrix5::from_fn(|i, j| jtj[(i, j)] / (d[i] * d[j]));
    let inv = m.cholesky()?.inverse();
    let out = Matrix5::from_fn(|i, j| inv[(i, j)] / (d[i] * d[j]));
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// Whether a parameter vector is inside the model's domain.
fn admissible(p: &Vector5<f64>) -> bool {
    p.iter().all(|v| v.is_finite()) && p[OMEGA] > 0.0 && p[ZETA].abs() < MAX_DAMPING
}

/// The change in the fitted curve a step makes, `‖J δ‖ = √(δᵀ JᵀJ δ)`.
fn fit_change(jtj: &Matrix5<f64>, step: &Vector5<f64>) -> f64 {
    step.dot(&(jtj * step)).max(0.0).sqrt()
}

/// `T = 2π / (ω_n √(1 − ζ²))`.
fn period_of(p: &Vector5<f64>) -> f64 {
    std::f64::consts::TAU / (p[OMEGA] * (1.0 - p[ZETA] * p[ZETA]).sqrt())
}

/// Levenberg–Marquardt from `p`; the optimum with its `JᵀJ` and `Σ r²`.
///
/// Converged when an accepted step changes the fitted curve by less than
/// `10⁻⁹ √SSR + 10⁻¹² ‖x − x̄‖` (a billionth of the residual, or rounding level for a
/// noise-free record), or when no step reduces SSR any more (rounding) while the
/// Gauss–Newton step would change the curve by less than a thousand times that.
fn levenberg_marquardt(
    mut p: Vector5<f64>,
    tau: &[f64],
    rate: &[f64],
    signal_norm: f64,
    scale: Scales,
) -> Result<(Vector5<f64>, Matrix5<f64>, f64), ParameterError> {
    let (mut jtj, mut jtr, mut ssr) = normal_equations(&p, tau, rate);
    let mut lambda = 1e-3;
    let tolerance = |ssr: f64| 1e-9 * ssr.sqrt() + 1e-12 * signal_norm;
    for _ in 0..MAX_ITERATIONS {
        let accepted = damped_step(&jtj, &jtr, lambda).and_then(|step| {
            let next = p + step;
            (admissible(&next) && sum_of_squares(&next, tau, rate) < ssr).then_some((step, next))
        });
        match accepted {
            Some((step, next)) => {
                let change = fit_change(&jtj, &step);
                p = next;
                (jtj, jtr, ssr) = normal_equations(&p, tau, rate);
                if change <= tolerance(ssr) {
                    return Ok((p, jtj, ssr));
                }
                lambda = (lambda / 10.0).max(1e-15);
            }
            None => {
                lambda *= 10.0;
                if lambda > 1e12 {
                    // No step reduces SSR: at the optimum to rounding, or stuck.
                    return match damped_step(&jtj, &jtr, 0.0) {
                        Some(step) if fit_change(&jtj, &step) <= 1e3 * tolerance(ssr) => {
                            Ok((p, jtj, ssr))
                        }
                        _ => Err(record_error(format!(
                            "fit not converged: no step reduces the sum of squares away \
                             from its minimum (period {:.6} s, damping ratio {:.4})",
                            period_of(&p) * scale.time,
                            p[ZETA]
                        ))),
                    };
                }
            }
        }
    }
    Err(record_error(format!(
        "fit not converged after {MAX_ITERATIONS} iterations (period {:.6} s, damping \
         ratio {:.4})",
        period_of(&p) * scale.time,
        p[ZETA]
    )))
}

/// The times (relative to the first sample) at which the mean-removed rate `d` changes
/// sides of zero beyond a hysteresis band `±h`: one per half period.
fn mean_crossings(tau: &[f64], d: &[f64], h: f64) -> Vec<f64> {
    let mut crossings = Vec::new();
    // +1 above the band, −1 below, 0 not yet outside it.
    let mut side = 0;
    let mut last_zero = None;
    for i in 0..d.len() {
        if i > 0 && (d[i - 1] < 0.0) != (d[i] < 0.0) {
            let f = d[i - 1] / (d[i - 1] - d[i]);
            last_zero = Some(tau[i - 1] + f * (tau[i] - tau[i - 1]));
        }
        let now = if d[i] > h {
            1
        } else if d[i] < -h {
            -1
        } else {
            0
        };
        if now != 0 && now != side {
            if side != 0 {
                if let Some(t) = last_zero {
                    crossings.push(t);
                }
            }
            side = now;
        }
    }
    crossings
}

/// The linear least-squares `A, B, C` and SSR for a given `ζ`, `ω_n` on `(tau, rate)`.
fn linear_fit(zeta: f64, wn: f64, tau: &[f64], rate: &[f64]) -> Option<(Vector3<f64>, f64)> {
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let mut m = Matrix3::zeros();
    let mut v = Vector3::zeros();
    for (&t, &y) in tau.iter().zip(rate) {
        let e = (-zeta * wn * t).exp();
        let (s, c) = (wd * t).sin_cos();
        let g = Vector3::new(1.0, e * s, e * c);
        m += g * g.transpose();
        v += g * y;
    }
    let x = m.cholesky()?.solve(&v);
    let p = Vector5::new(x[0], x[1], x[2], zeta, wn);
    let ssr = sum_of_squares(&p, tau, rate);
    ssr.is_finite().then_some((x, ssr))
}

/// The starting point of the fit: `A` the mean, the damped frequency from the mean
/// crossings, then the best of a grid in `ω_d` (±8 % in 0.4 % steps) and `ζ` with `A, B, C`
/// by linear least squares on at most [`GRID_SAMPLES`] evenly strided samples.
fn starting_point(
    tau: &[f64],
    rate: &[f64],
    scale: Scales,
) -> Result<Vector5<f64>, ParameterError> {
    let n = rate.len();
    let mean = rate.iter().sum::<f64>() / n as f64;
    let d: Vec<f64> = rate.iter().map(|y| y - mean).collect();
    let peak = d.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    // The noise from the sample-to-sample differences (median absolute deviation of a
    // difference of two independent samples), an overestimate for coarse sampling.
    let mut diffs: Vec<f64> = d.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    diffs.sort_by(f64::total_cmp);
    let noise = diffs[diffs.len() / 2] / 0.6745 / std::f64::consts::SQRT_2;
    let band = (3.0 * noise).max(0.02 * peak).min(0.3 * peak);
    let crossings = mean_crossings(tau, &d, band);
    if crossings.len() < 3 {
        let times = ["never", "once", "only twice"][crossings.len()];
        return Err(record_error(format!(
            "no oscillation found: the rate crosses its mean beyond the noise (±{:.3e}) \
             {times}, at least 3 times are needed (one period)",
            band * scale.rate
        )));
    }
    // Half periods: the least-squares slope of the crossing times against their index.
    let k = crossings.len() as f64;
    let mean_i = (k - 1.0) / 2.0;
    let mean_t = crossings.iter().sum::<f64>() / k;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, t) in crossings.iter().enumerate() {
        let x = i as f64 - mean_i;
        sxy += x * (t - mean_t);
        sxx += x * x;
    }
    let half_period = sxy / sxx;
    if !(half_period.is_finite() && half_period > 0.0) {
        return Err(record_error(
            "no oscillation found: the mean crossings give no period".to_string(),
        ));
    }
    let wd0 = std::f64::consts::PI / half_period;

    let stride = n.div_ceil(GRID_SAMPLES);
    let sub_tau: Vec<f64> = tau.iter().step_by(stride).copied().collect();
    let sub_rate: Vec<f64> = rate.iter().step_by(stride).copied().collect();
    let mut best: Option<(Vector5<f64>, f64)> = None;
    for zeta in [0.0_f64, 0.001, 0.003, 0.01, 0.03, 0.1, 0.3] {
        for j in -20..=20 {
            let wn = wd0 * (1.0 + 0.004 * f64::from(j)) / (1.0 - zeta * zeta).sqrt();
            if let Some((x, ssr)) = linear_fit(zeta, wn, &sub_tau, &sub_rate) {
                if best.is_none_or(|(_, s)| ssr < s) {
                    best = Some((Vector5::new(x[0], x[1], x[2], zeta, wn), ssr));
                }
            }
        }
    }
    best.map(|(p, _)| p).ok_or_else(|| {
        record_error("no oscillation found: no damped sine fits the record".to_string())
    })
}

/// Fit a damped sine to (t, rate).
///
/// Fits `x(t) = A + exp(−ζ ω_n τ) (B sin(ω_d τ) + C cos(ω_d τ))`, `τ = t − t₀`,
/// `ω_d = ω_n √(1 − ζ²)`, to the samples by Levenberg–Marquardt and returns the period
/// `T = 2π / ω_d` with its standard deviation as BicycleParameters' `period.py`
/// (`get_period`) computes it (Moore 2012, *Human Control of a Bicycle*, PhD dissertation,
/// University of California, Davis).
///
/// The covariance of the parameters is `s² (JᵀJ)⁻¹` at the optimum, `s² = SSR / (n − 5)`
/// (as `scipy.optimize.leastsq`'s `cov_x` times the residual variance), and, as period.py
/// does with two independent `uncertainties.ufloat`s,
/// `σ_T² = (∂T/∂ω_n)² σ_ω² + (∂T/∂ζ)² σ_ζ²` with `∂T/∂ω_n = −T/ω_n` and
/// `∂T/∂ζ = T ζ / (1 − ζ²)` (the omitted covariance of `ω_n` and `ζ` is an effect of order
/// `ζ²`). The fit starts from the mean, the period of the mean crossings and a small grid
/// in `ω_d` and `ζ`; it converges to the least-squares optimum to rounding (a step
/// changes the curve by less than 10⁻⁹ of the residual).
///
/// `time` in seconds (any unit: the period comes out in it), strictly increasing, not
/// necessarily evenly spaced; `rate` in any unit. The record is fitted whole (trim
/// transients before calling).
///
/// # Errors
///
/// [`ParameterError::Record`] (with an empty location) for columns of different lengths,
/// fewer than [`MIN_RECORD_SAMPLES`] samples, a value that is NaN or infinite (its row,
/// counted from 1), times that do not strictly increase (the row), a record with no
/// oscillation (constant, less than one period, or indistinguishable from noise), and a fit
/// that does not converge.
pub fn fit_period(time: &[f64], rate: &[f64]) -> Result<PeriodFit, ParameterError> {
    if time.len() != rate.len() {
        return Err(record_error(format!(
            "{} times but {} rates; the columns must have the same length",
            time.len(),
            rate.len()
        )));
    }
    let n = time.len();
    if n < MIN_RECORD_SAMPLES {
        return Err(record_error(format!(
            "{n} samples, at least {MIN_RECORD_SAMPLES} are needed"
        )));
    }
    for (i, (&t, &y)) in time.iter().zip(rate).enumerate() {
        if !t.is_finite() {
            return Err(record_error(format!("time is {t} at row {}", i + 1)));
        }
        if !y.is_finite() {
            return Err(record_error(format!("rate is {y} at row {}", i + 1)));
        }
    }
    for i in 1..n {
        if time[i] <= time[i - 1] {
            return Err(record_error(format!(
                "time does not increase at row {}: {} s after {} s",
                i + 1,
                time[i],
                time[i - 1]
            )));
        }
    }
    if rate.iter().all(|&y| y == rate[0]) {
        return Err(record_error(format!(
            "no oscillation found: the rate is constant ({})",
            rate[0]
        )));
    }
    // Fit in scaled units, τ' = (t − t₀) / T_s ∈ [0, 1] and x' = (x − x̄) / X_s ∈ [−1, 1]
    // with powers of two T_s, X_s (exact), so that no record overflows or underflows.
    let t0 = time[0];
    let t_max = power_of_two(t0.abs().max(time[n - 1].abs()));
    let shifted: Vec<f64> = time.iter().map(|t| t / t_max - t0 / t_max).collect();
    let t_span = power_of_two(shifted[n - 1]);
    let tau: Vec<f64> = shifted.iter().map(|u| u / t_span).collect();
    let x_max = power_of_two(rate.iter().fold(0.0_f64, |m, y| m.max(y.abs())));
    let mean = rate.iter().map(|y| y / x_max).sum::<f64>() / n as f64;
    let centred: Vec<f64> = rate.iter().map(|y| y / x_max - mean).collect();
    let x_span = power_of_two(centred.iter().fold(0.0_f64, |m, d| m.max(d.abs())));
    let y: Vec<f64> = centred.iter().map(|d| d / x_span).collect();
    let scale = Scales {
        time: t_max * t_span,
        rate: x_max * x_span,
    };
    let signal_norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();

    let start = starting_point(&tau, &y, scale)?;
    let (p, jtj, ssr) = levenberg_marquardt(start, &tau, &y, signal_norm, scale)?;

    let variance = ssr / (n - PARAMETERS) as f64;
    let oscillation: f64 = tau
        .iter()
        .map(|&t| {
            let x = model(&p, t) - p[A];
            x * x
        })
        .sum();
    let period = period_of(&p) * scale.time;
    // False for NaN too.
    let significant = oscillation > MIN_SIGNAL_TO_NOISE * variance;
    if !significant {
        return Err(record_error(format!(
            "no oscillation found: the fitted oscillation (period {period:.6} s) is not \
             distinguishable from the noise (its energy is {:.1} times the residual variance, \
             at least {MIN_SIGNAL_TO_NOISE} is needed)",
            oscillation / variance
        )));
    }
    let cov = inverse(&jtj).map(|m| m * variance).ok_or_else(|| {
        record_error(format!(
            "fit not converged: the parameters are not determined at the optimum (period \
             {period:.6} s; singular normal matrix)"
        ))
    })?;
    // σ_T² = (∂T/∂ω_n)² σ_ω² + (∂T/∂ζ)² σ_ζ² (period.py: independent ufloats).
    let zeta = p[ZETA];
    let scaled_period = period_of(&p);
    let dt_dw = -scaled_period / p[OMEGA];
    let dt_dz = scaled_period * zeta / (1.0 - zeta * zeta);
    let period_sigma = (dt_dw * dt_dw * cov[(OMEGA, OMEGA)] + dt_dz * dt_dz * cov[(ZETA, ZETA)])
        .max(0.0)
        .sqrt()
        * scale.time;
    let fit = PeriodFit {
        period,
        period_sigma,
        natural_frequency: p[OMEGA] / scale.time,
        damping_ratio: zeta,
        offset: x_max * (mean + x_span * p[A]),
        sin_amplitude: scale.rate * p[B],
        cos_amplitude: scale.rate * p[C],
        start_time: t0,
        residual_rms: (ssr / n as f64).sqrt() * scale.rate,
        samples: n,
    };
    let values = [
        fit.period,
        fit.period_sigma,
        fit.natural_frequency,
        fit.offset,
        fit.sin_amplitude,
        fit.cos_amplitude,
        fit.residual_rms,
    ];
    if values.iter().all(|v| v.is_finite()) && fit.period > 0.0 {
        Ok(fit)
    } else {
        Err(record_error(format!(
            "fit not converged: the fitted values overflow (period {} s, offset {})",
            fit.period, fit.offset
        )))
    }
}

/// The units of the scaled fit: seconds and rate units per scaled unit.
#[derive(Debug, Clone, Copy)]
struct Scales {
    time: f64,
    rate: f64,
}

/// The power of two nearest to `x > 0` (in 2^±1000), 1 for zero.
fn power_of_two(x: f64) -> f64 {
    let k = if x > 0.0 && x.is_finite() {
        x.log2().round().clamp(-1000.0, 1000.0) as i64
    } else {
        0
    };
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// Read a CSV record: two columns time (s) and rate (any unit), optional header line, comma
/// or whitespace separated.
///
/// Blank lines and lines starting with `#` are skipped; the first other line is a header
/// if one of its fields is not a number. The result is ready for [`fit_period`].
///
/// # Errors
///
/// [`ParameterError::Record`] with the location `" {path} (line {n})"` for a line that has
/// not two fields, a field that is not a number, a value that is NaN or infinite, and a
/// time that does not increase; with `" {path}"` for a record without samples.
pub fn read_record(text: &str, path: &str) -> Result<(Vec<f64>, Vec<f64>), ParameterError> {
    let at = |line: usize, reason: String| ParameterError::Record {
        location: format!(" {path} (line {line})"),
        reason,
    };
    let mut time = Vec::new();
    let mut rate = Vec::new();
    let mut first = true;
    for (index, raw) in text.lines().enumerate() {
        let line_number = index + 1;
        let line = raw.trim_start_matches('\u{feff}').trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = if line.contains(',') {
            line.split(',').map(str::trim).collect()
        } else {
            line.split_whitespace().collect()
        };
        let values: Vec<Result<f64, _>> = fields.iter().map(|f| f.parse::<f64>()).collect();
        let header = first && values.iter().any(Result::is_err);
        first = false;
        if header {
            continue;
        }
        if fields.len() != 2 {
            return Err(at(
                line_number,
                format!(
                    "expected 2 columns (time, rate), found {}: `{line}`",
                    fields.len()
                ),
            ));
        }
        let mut pair = [0.0; 2];
        for (k, (field, value)) in fields.iter().zip(&values).enumerate() {
            let name = ["time", "rate"][k];
            match value {
                Ok(v) if v.is_finite() => pair[k] = *v,
                Ok(v) => return Err(at(line_number, format!("{name} is {v}"))),
                Err(_) => {
                    return Err(at(line_number, format!("{name} `{field}` is not a number")));
                }
            }
        }
        if let Some(&previous) = time.last() {
            if pair[0] <= previous {
                return Err(at(
                    line_number,
                    format!(
                        "time {} s does not increase (the previous sample is at {previous} s)",
                        pair[0]
                    ),
                ));
            }
        }
        time.push(pair[0]);
        rate.push(pair[1]);
    }
    if time.is_empty() {
        return Err(ParameterError::Record {
            location: format!(" {path}"),
            reason: "no samples (expected lines of time and rate)".to_string(),
        });
    }
    Ok((time, rate))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// xorshift64* with Box–Muller normal deviates.
    struct Rng(u64);

    impl Rng {
        /// Uniform in (0, 1].
        fn uniform(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
            ((x >> 11) as f64 + 1.0) / (1u64 << 53) as f64
        }

        fn normal(&mut self) -> f64 {
            let (u, v) = (self.uniform(), self.uniform());
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        }
    }

    const TRUE_PERIOD: f64 = 1.7;

    /// 1000 samples over 10 periods of `T = 1.7 s` starting at `t0`, with noise `sigma`.
    fn synthetic(zeta: f64, t0: f64, sigma: f64, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
        let wd = std::f64::consts::TAU / TRUE_PERIOD;
        let wn = wd / (1.0 - zeta * zeta).sqrt();
        let p = Vector5::new(0.3, 0.4, -1.1, zeta, wn);
        let n = 1000;
        let dt = 10.0 * TRUE_PERIOD / n as f64;
        let time: Vec<f64> = (0..n).map(|i| t0 + i as f64 * dt).collect();
        let rate = time
            .iter()
            .map(|t| model(&p, t - t0) + sigma * rng.normal())
            .collect();
        (time, rate)
    }

    fn reason(e: ParameterError) -> String {
        match e {
            ParameterError::Record { reason, .. } => reason,
            other => panic!("not a record error: {other}"),
        }
    }

    #[test]
    fn noise_free_records_give_the_period_to_rounding() {
        let mut rng = Rng(1);
        for (zeta, t0) in [(0.01, 0.0), (0.05, 0.0), (0.01, 1000.0), (0.05, -3.5)] {
            let (time, rate) = synthetic(zeta, t0, 0.0, &mut rng);
            let fit = fit_period(&time, &rate).unwrap();
            let error = (fit.period - TRUE_PERIOD).abs() / TRUE_PERIOD;
            eprintln!("noise-free ζ {zeta}, t0 {t0}: relative period error {error:.2e}");
            assert!(error < 1e-9, "ζ {zeta}, t0 {t0}: relative error {error:e}");
            assert!((fit.damping_ratio - zeta).abs() < 1e-9, "{fit:?}");
            assert!((fit.offset - 0.3).abs() < 1e-9, "{fit:?}");
            assert!((fit.sin_amplitude - 0.4).abs() < 1e-9, "{fit:?}");
            assert!((fit.cos_amplitude + 1.1).abs() < 1e-9, "{fit:?}");
            assert_eq!(fit.samples, 1000);
            assert_eq!(fit.start_time, t0);
            for (t, y) in time.iter().zip(&rate).step_by(97) {
                assert!((fit.evaluate(*t) - y).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn noisy_records_give_the_period_within_its_sigma_and_sigma_matches_the_spread() {
        for zeta in [0.01, 0.05] {
            let mut rng = Rng(0x5eed_0000 + (zeta * 1000.0) as u64);
            let sigma_noise = 0.05;
            let (time, rate) = synthetic(zeta, 0.0, sigma_noise, &mut rng);
            let fit = fit_period(&time, &rate).unwrap();
            let z = (fit.period - TRUE_PERIOD) / fit.period_sigma;
            eprintln!("ζ {zeta}: one record {z:.2} σ from the truth ({fit:?})");
            assert!(z.abs() < 4.0, "ζ {zeta}: {z:.2} σ off ({fit:?})");
            assert!(
                (fit.residual_rms / sigma_noise - 1.0).abs() < 0.1,
                "{fit:?}"
            );

            let records = 200;
            let mut periods = Vec::with_capacity(records);
            let mut sigma_sum = 0.0;
            for _ in 0..records {
                let (time, rate) = synthetic(zeta, 0.0, sigma_noise, &mut rng);
                let fit = fit_period(&time, &rate).unwrap();
                periods.push(fit.period);
                sigma_sum += fit.period_sigma;
            }
            let m = records as f64;
            let mean = periods.iter().sum::<f64>() / m;
            let spread =
                (periods.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / (m - 1.0)).sqrt();
            let sigma = sigma_sum / m;
            let ratio = spread / sigma;
            let bias = (mean - TRUE_PERIOD) / (spread / m.sqrt());
            eprintln!(
                "ζ {zeta}: {records} records, mean period {mean:.9} s (truth {TRUE_PERIOD} s, \
                 {bias:.2} standard errors), spread {spread:.4e} s, mean σ {sigma:.4e} s, \
                 spread / σ {ratio:.4}"
            );
            assert!((ratio - 1.0).abs() < 0.2, "ζ {zeta}: spread / σ = {ratio}");
            assert!(bias.abs() < 4.0, "ζ {zeta}: bias {bias} standard errors");
        }
    }

    /// BicycleParameters' sample record (`tests/sample_data/BrowserForkCompoundFirst1.mat`,
    /// cut as its pipeline cuts it) and BicycleParameters' own fit to it
    /// (`tests/data/bicycleparameters/period/make_reference.py`).
    #[test]
    fn bicycleparameters_sample_record() {
        let csv = include_str!(
            "../../../../tests/data/bicycleparameters/period/BrowserForkCompoundFirst1.csv"
        );
        let reference: serde_json::Value = serde_json::from_str(include_str!(
            "../../../../tests/data/bicycleparameters/period/reference.json"
        ))
        .unwrap();
        let (time, rate) = read_record(csv, "BrowserForkCompoundFirst1.csv").unwrap();
        assert_eq!(
            time.len() as u64,
            reference["record"]["samples"].as_u64().unwrap()
        );
        let fit = fit_period(&time, &rate).unwrap();
        let number = |a: &str, b: &str| reference[a][b].as_f64().unwrap();
        let bp_period = number("bicycleparameters", "period");
        let bp_sigma = number("bicycleparameters", "period_sigma");
        let tight_period = number("tight_optimum", "period");
        let tight_sigma = number("tight_optimum", "period_sigma");
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        eprintln!(
            "period {:.12} s ± {:.6e} s; BicycleParameters {bp_period:.12} ± {bp_sigma:.6e} \
             (relative {:.2e}, σ {:.2e}); tight leastsq {tight_period:.12} ± {tight_sigma:.6e} \
             (relative {:.2e}, σ {:.2e}); rms {:.6e}; {fit:?}",
            fit.period,
            fit.period_sigma,
            rel(fit.period, bp_period),
            rel(fit.period_sigma, bp_sigma),
            rel(fit.period, tight_period),
            rel(fit.period_sigma, tight_sigma),
            fit.residual_rms,
        );
        // BicycleParameters' leastsq stops at its default tolerances (1.49e-8) with a
        // forward-difference Jacobian, 3.4e-9 (relative) from the optimum; refitted with
        // tight tolerances and period.py's analytic Jacobian, leastsq lands on the optimum
        // (Gauss-Newton step 1e-15 there), where ours converges too (8e-15 apart). The
        // period's sigma depends on the parameters only to first order: 4e-8 apart from
        // BicycleParameters' and 1e-11 from the tight optimum's.
        assert!(rel(fit.period, bp_period) < 1e-8);
        assert!(rel(fit.period, tight_period) < 1e-12);
        assert!(rel(fit.period_sigma, bp_sigma) < 1e-6);
        assert!(rel(fit.period_sigma, tight_sigma) < 1e-9);
        let tight = &reference["tight_optimum"]["parameters"];
        let ours = [
            fit.offset,
            fit.sin_amplitude,
            fit.cos_amplitude,
            fit.damping_ratio,
            fit.natural_frequency,
        ];
        for (k, value) in ours.iter().enumerate() {
            let theirs = tight[k].as_f64().unwrap();
            assert!(
                (value - theirs).abs() < 1e-8 * (1.0 + theirs.abs()),
                "parameter {k}: {value} vs {theirs}"
            );
        }
        assert!(rel(fit.residual_rms, number("tight_optimum", "residual_rms")) < 1e-9);
    }

    #[test]
    fn bad_records_are_refused_with_a_clear_reason() {
        let mut rng = Rng(7);
        let (time, rate) = synthetic(0.01, 0.0, 0.0, &mut rng);

        let e = reason(fit_period(&time[..12], &rate[..12]).unwrap_err());
        assert_eq!(e, "12 samples, at least 20 are needed");

        let e = reason(fit_period(&time, &rate[..999]).unwrap_err());
        assert!(e.contains("1000 times but 999 rates"), "{e}");

        let mut nan = rate.clone();
        nan[16] = f64::NAN;
        let e = reason(fit_period(&time, &nan).unwrap_err());
        assert_eq!(e, "rate is NaN at row 17");
        let mut inf = time.clone();
        inf[3] = f64::INFINITY;
        let e = reason(fit_period(&inf, &rate).unwrap_err());
        assert_eq!(e, "time is inf at row 4");

        let mut back = time.clone();
        back[500] = back[498];
        let e = reason(fit_period(&back, &rate).unwrap_err());
        assert!(e.starts_with("time does not increase at row 501"), "{e}");

        let flat = vec![2.5; time.len()];
        let e = reason(fit_period(&time, &flat).unwrap_err());
        assert_eq!(e, "no oscillation found: the rate is constant (2.5)");

        // A ramp, pure noise and less than one period: no oscillation.
        let ramp: Vec<f64> = time.iter().map(|t| 0.1 * t).collect();
        let e = reason(fit_period(&time, &ramp).unwrap_err());
        assert!(e.starts_with("no oscillation found"), "{e}");
        let noise: Vec<f64> = (0..time.len()).map(|_| rng.normal()).collect();
        let e = reason(fit_period(&time, &noise).unwrap_err());
        assert!(e.starts_with("no oscillation found"), "{e}");
        let e = reason(fit_period(&time[..80], &rate[..80]).unwrap_err());
        assert!(e.starts_with("no oscillation found"), "{e}");

        // Extreme scales, a step, a square wave and coarse sampling: an answer, never a panic.
        let w = std::f64::consts::TAU / TRUE_PERIOD;
        let square: Vec<f64> = time.iter().map(|t| (w * t).sin().signum()).collect();
        let step: Vec<f64> = time.iter().map(|&t| f64::from(u8::from(t > 5.0))).collect();
        let cases: [(&str, Vec<f64>, Vec<f64>); 6] = [
            (
                "huge rate",
                time.clone(),
                rate.iter().map(|y| y * 1e300).collect(),
            ),
            (
                "tiny rate",
                time.clone(),
                rate.iter().map(|y| y * 1e-300).collect(),
            ),
            (
                "nanoseconds",
                time.iter().map(|t| t * 1e-9).collect(),
                rate.clone(),
            ),
            ("square wave", time.clone(), square),
            ("step", time.clone(), step),
            (
                "3 samples a period",
                time.iter().step_by(33).copied().collect(),
                rate.iter().step_by(33).copied().collect(),
            ),
        ];
        for (name, t, y) in cases {
            let scale = if name == "nanoseconds" { 1e-9 } else { 1.0 };
            match (name, fit_period(&t, &y)) {
                ("square wave", Ok(fit)) => assert!((fit.period / TRUE_PERIOD - 1.0).abs() < 0.01),
                ("step", Err(e)) => assert!(reason(e).starts_with("no oscillation found")),
                (_, Ok(fit)) => {
                    let error = (fit.period / (scale * TRUE_PERIOD) - 1.0).abs();
                    assert!(error < 1e-9, "{name}: {fit:?}");
                }
                (_, Err(e)) => panic!("{name}: {e}"),
            }
        }

        // Errors display with their location.
        let err = ParameterError::Record {
            location: " swing.csv (line 4)".to_string(),
            reason: "rate is NaN".to_string(),
        };
        assert_eq!(
            err.to_string(),
            "pendulum record swing.csv (line 4): rate is NaN"
        );
    }

    #[test]
    fn records_are_read_with_or_without_header_and_with_commas_or_whitespace() {
        let (t, r) =
            read_record("time_s,rate_V\n0.0,1.5\n0.1, 2.5\r\n\n0.2,-1e-3\n", "a.csv").unwrap();
        assert_eq!(t, [0.0, 0.1, 0.2]);
        assert_eq!(r, [1.5, 2.5, -1e-3]);
        let (t, r) = read_record("# swing\n0 1\n0.5\t2\n  1.0   3  \n", "b.txt").unwrap();
        assert_eq!(t, [0.0, 0.5, 1.0]);
        assert_eq!(r, [1.0, 2.0, 3.0]);

        let message = |text: &str| read_record(text, "c.csv").unwrap_err().to_string();
        assert_eq!(
            message("t,x\n0,1\n0.1,abc\n"),
            "pendulum record c.csv (line 3): rate `abc` is not a number"
        );
        assert_eq!(
            message("0,1\n0.1,2,3\n"),
            "pendulum record c.csv (line 2): expected 2 columns (time, rate), found 3: `0.1,2,3`"
        );
        assert_eq!(
            message("0,1\n0.1,NaN\n"),
            "pendulum record c.csv (line 2): rate is NaN"
        );
        assert_eq!(
            message("0,1\n0.1,2\n0.1,3\n"),
            "pendulum record c.csv (line 3): time 0.1 s does not increase (the previous \
             sample is at 0.1 s)"
        );
        assert_eq!(
            message("time,rate\n"),
            "pendulum record c.csv: no samples (expected lines of time and rate)"
        );
        assert_eq!(
            message("time rate\nsecond header\n"),
            "pendulum record c.csv (line 2): time `second` is not a number"
        );
    }
}
