//! An adaptive explicit Runge–Kutta integrator of order 8: Dormand–Prince 8(5,3) with
//! error control by the combined 5th/3rd-order estimate and a 7th-order dense output
//! (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.10). Optionally (the default) the
//! interpolant's error is controlled too ([`Tolerances::dense_output_control`]).
//!
//! Written for small fixed-size states (`[f64; N]`): the bicycle's reduced state has ten
//! entries. Steps are taken between `t0` and `t_end`; after every accepted step the caller
//! sees the step's [`DenseStep`] and can sample it anywhere inside the step or stop.

use super::tableau::{A, B, C, D, E3, E5};

/// Tolerances and step limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step, s (infinite for no limit).
    pub max_step: f64,
    /// Smallest step relative to the time scale before giving up.
    pub min_step_factor: f64,
    /// Largest number of steps.
    pub max_steps: usize,
    /// Also hold the dense output's error estimate within the tolerances, rejecting a step
    /// whose interpolant is not, so that samples between steps are as accurate as the steps
    /// themselves (default). Without it DOP853 controls the steps only, and its 7th-order
    /// interpolant can be ten times less accurate than they are.
    pub dense_output_control: bool,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
            max_step: f64::INFINITY,
            min_step_factor: 1e-14,
            max_steps: 1_000_000,
            dense_output_control: true,
        }
    }
}

/// One accepted step with its interpolant.
#[derive(Debug, Clone)]
pub struct DenseStep<const N: usize> {
    /// Start of the step.
    pub t0: f64,
    /// Step size (end is `t0 + h`).
    pub h: f64,
    /// State at the start.
    pub y0: [f64; N],
    /// State at the end.
    pub y1: [f64; N],
    f: [[f64; N]; 7],
}

impl<const N: usize> DenseStep<N> {
    /// The interpolated state at `t` in `[t0, t0 + h]` (7th order).
    pub fn at(&self, t: f64) -> [f64; N] {
        let x = (t - self.t0) / self.h;
        let mut y = [0.0; N];
        for (i, f) in self.f.iter().rev().enumerate() {
            let factor = if i % 2 == 0 { x } else { 1.0 - x };
            for k in 0..N {
                y[k] += f[k];
                y[k] *= factor;
            }
        }
        for k in 0..N {
            y[k] += self.y0[k];
        }
        y
    }
}

/// How an integration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// Reached `t_end`.
    Finished,
    /// The step observer asked to stop.
    Stopped,
    /// The right-hand side failed at this time.
    RhsFailed {
        /// Time, s.
        time: f64,
    },
    /// The step size fell below the minimum at this time.
    StepTooSmall {
        /// Time, s.
        time: f64,
    },
    /// Too many steps.
    TooManySteps {
        /// Time, s.
        time: f64,
    },
}

/// Counters of an integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Statistics {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand side evaluations.
    pub evaluations: usize,
}

impl Statistics {
    /// The counters of this integration and `other` together.
    fn plus(&self, other: &Statistics) -> Statistics {
        Statistics {
            accepted: self.accepted + other.accepted,
            rejected: self.rejected + other.rejected,
            evaluations: self.evaluations + other.evaluations,
        }
    }
}

fn error_scale<const N: usize>(y0: &[f64; N], y1: &[f64; N], tol: &Tolerances) -> [f64; N] {
    std::array::from_fn(|k| tol.atol + tol.rtol * y0[k].abs().max(y1[k].abs()))
}

fn rms<const N: usize>(x: &[f64; N], scale: &[f64; N]) -> f64 {
    (x.iter()
        .zip(scale)
        .map(|(a, s)| (a / s).powi(2))
        .sum::<f64>()
        / N as f64)
        .sqrt()
}

/// `Σ_j w[j] k[j]` over the first `w.len()` stages, summed in stage order for each entry (as
/// an iterator sum would), with loops the compiler unrolls: the stage sums are the
/// integrator's own arithmetic, called some fifteen times per step.
#[inline(always)]
fn combine<const N: usize>(w: &[f64], k: &[[f64; N]; 16]) -> [f64; N] {
    let mut sum = [0.0; N];
    for (wj, kj) in w.iter().zip(k) {
        for i in 0..N {
            sum[i] += wj * kj[i];
        }
    }
    sum
}

/// `y + h Σ_j w[j] k[j]`.
#[inline(always)]
fn advance<const N: usize>(y: &[f64; N], h: f64, w: &[f64], k: &[[f64; N]; 16]) -> [f64; N] {
    let sum = combine(w, k);
    let mut out = *y;
    for i in 0..N {
        out[i] += h * sum[i];
    }
    out
}

/// Integrate `y' = f(t, y)` from `t0` to `t_end`. `f` returns `None` where it cannot be
/// evaluated. After every accepted step `observe` receives the step and the counters so far
/// (that step included); returning `false` stops the integration.
pub fn integrate<const N: usize>(
    mut f: impl FnMut(f64, &[f64; N]) -> Option<[f64; N]>,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    tol: &Tolerances,
    mut observe: impl FnMut(&DenseStep<N>, &Statistics) -> bool,
) -> (Outcome, Statistics) {
    let mut stats = Statistics::default();
    let mut t = t0;
    let mut y = y0;
    let Some(mut fy) = f(t, &y) else {
        return (Outcome::RhsFailed { time: t }, stats);
    };
    stats.evaluations += 1;
    let span = (t_end - t0).abs().max(f64::MIN_POSITIVE);
    let mut h = match initial_step(&mut f, t, &y, &fy, tol, &mut stats) {
        Some(h) => h.min(tol.max_step).min(span),
        None => return (Outcome::RhsFailed { time: t }, stats),
    };
    let min_step = tol.min_step_factor * span.max(t.abs());
    let mut k = [[0.0; N]; 16];
    while t < t_end {
        if stats.accepted + stats.rejected >= tol.max_steps {
            return (Outcome::TooManySteps { time: t }, stats);
        }
        let last = t + h >= t_end;
        if last {
            h = t_end - t;
        }
        // Stages 1..12 (stage 12 evaluates at the new point: first same as last).
        k[0] = fy;
        let mut failed = false;
        for s in 1..12 {
            let ys = advance(&y, h, &A[s][..s], &k);
            match f(t + C[s] * h, &ys) {
                Some(v) => k[s] = v,
                None => {
                    failed = true;
                    break;
                }
            }
            stats.evaluations += 1;
        }
        let y_new: [f64; N] = if failed {
            y
        } else {
            advance(&y, h, &B[..12], &k)
        };
        let f_new = if failed { None } else { f(t + h, &y_new) };
        let Some(f_new) = f_new else {
            // Shrink and retry where the right-hand side cannot be evaluated.
            stats.rejected += 1;
            h *= 0.25;
            if h < min_step {
                return (Outcome::RhsFailed { time: t }, stats);
            }
            continue;
        };
        stats.evaluations += 1;
        k[12] = f_new;
        let scale = error_scale(&y, &y_new, tol);
        let err5 = combine(&E5[..13], &k);
        let err3 = combine(&E3[..13], &k);
        let e5 = rms(&err5, &scale).powi(2);
        let e3 = rms(&err3, &scale).powi(2);
        let denominator = e5 + 0.01 * e3;
        let error = if denominator > 0.0 {
            h.abs() * e5 / denominator.sqrt()
        } else {
            0.0
        };
        if error <= 1.0 {
            // Dense output: three extra stages.
            for s in 13..16 {
                let ys = advance(&y, h, &A[s][..s], &k);
                match f(t + C[s] * h, &ys) {
                    Some(v) => k[s] = v,
                    None => return (Outcome::RhsFailed { time: t }, stats),
                }
                stats.evaluations += 1;
            }
            let mut fd = [[0.0; N]; 7];
            for i in 0..N {
                let dy = y_new[i] - y[i];
                fd[0][i] = dy;
                fd[1][i] = h * k[0][i] - dy;
                fd[2][i] = 2.0 * dy - h * (k[12][i] + k[0][i]);
            }
            for (r, row) in D.iter().enumerate() {
                let sum = combine(row, &k);
                for i in 0..N {
                    fd[3 + r][i] = h * sum[i];
                }
            }
            // Error of the interpolant, estimated by its last (7th-order) term where that is
            // largest, x^4 (1 - x)^3 at x = 4/7, in the same norm as the step's error.
            let dense_error = if tol.dense_output_control {
                const TAIL_MAX: f64 = 6912.0 / 823_543.0;
                let tail: [f64; N] = std::array::from_fn(|i| fd[6][i] * TAIL_MAX);
                rms(&tail, &scale)
            } else {
                0.0
            };
            if dense_error > 1.0 {
                stats.rejected += 1;
                h *= (0.9 * dense_error.powf(-1.0 / 8.0)).clamp(0.2, 1.0);
                continue;
            }
            stats.accepted += 1;
            let step = DenseStep {
                t0: t,
                h,
                y0: y,
                y1: y_new,
                f: fd,
            };
            t = if last { t_end } else { t + h };
            y = y_new;
            fy = f_new;
            if !observe(&step, &stats) {
                return (Outcome::Stopped, stats);
            }
            let error = error.max(dense_error);
            let factor = if error == 0.0 {
                10.0
            } else {
                (0.9 * error.powf(-1.0 / 8.0)).clamp(0.2, 10.0)
            };
            h = (h * factor).min(tol.max_step);
        } else {
            stats.rejected += 1;
            h *= (0.9 * error.powf(-1.0 / 8.0)).clamp(0.2, 1.0);
        }
        if h < min_step && t < t_end {
            return (Outcome::StepTooSmall { time: t }, stats);
        }
    }
    (Outcome::Finished, stats)
}

/// [`integrate`] over consecutive pieces `[(t0, t1), (t1, t2), ...]`, restarting at each
/// joint from where the last piece ended (for right-hand sides that jump there, such as
/// input torques). `f` receives the current piece with each evaluation. Stops at the first
/// piece that does not finish; the counters are summed over the pieces (those `observe`
/// receives too).
pub fn integrate_pieces<const N: usize>(
    mut f: impl FnMut((f64, f64), f64, &[f64; N]) -> Option<[f64; N]>,
    pieces: &[(f64, f64)],
    y0: [f64; N],
    tol: &Tolerances,
    mut observe: impl FnMut(&DenseStep<N>, &Statistics) -> bool,
) -> (Outcome, Statistics) {
    let mut stats = Statistics::default();
    let mut y = y0;
    for &piece in pieces {
        let mut y_end = y;
        let (outcome, s) = integrate(
            |t, x: &[f64; N]| f(piece, t, x),
            piece.0,
            y,
            piece.1,
            tol,
            |step, s| {
                y_end = step.y1;
                observe(step, &stats.plus(s))
            },
        );
        stats = stats.plus(&s);
        if outcome != Outcome::Finished {
            return (outcome, stats);
        }
        y = y_end;
    }
    (Outcome::Finished, stats)
}

/// Starting step (Hairer, Nørsett & Wanner, §II.4).
fn initial_step<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> Option<[f64; N]>,
    t: f64,
    y: &[f64; N],
    fy: &[f64; N],
    tol: &Tolerances,
    stats: &mut Statistics,
) -> Option<f64> {
    let scale = error_scale(y, y, tol);
    let d0 = rms(y, &scale);
    let d1 = rms(fy, &scale);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    let y1: [f64; N] = std::array::from_fn(|i| y[i] + h0 * fy[i]);
    let f1 = f(t + h0, &y1)?;
    stats.evaluations += 1;
    let diff: [f64; N] = std::array::from_fn(|i| f1[i] - fy[i]);
    let d2 = rms(&diff, &scale) / h0;
    let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / 8.0)
    };
    Some((100.0 * h0).min(h1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tableau_is_consistent() {
        for i in 1..16 {
            let s: f64 = A[i].iter().sum();
            assert!((s - C[i]).abs() < 1e-14, "row {i}: {s} vs {}", C[i]);
        }
        assert!((B.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(E5.iter().sum::<f64>().abs() < 1e-14);
        assert!(E3.iter().sum::<f64>().abs() < 1e-14);
        // Order conditions of the 8th-order weights: sum b c^k = 1/(k+1) for k < 8.
        for p in 1..8 {
            let s: f64 = (0..12).map(|j| B[j] * C[j].powi(p)).sum();
            assert!((s - 1.0 / (p + 1) as f64).abs() < 1e-13, "c^{p}: {s}");
        }
    }

    #[test]
    fn harmonic_oscillator_steps_and_dense_output() {
        // y'' = -y, y(0) = (1, 0): y = (cos t, -sin t).
        let tol = Tolerances {
            rtol: 1e-12,
            atol: 1e-14,
            ..Default::default()
        };
        let mut worst_step: f64 = 0.0;
        let mut worst_dense: f64 = 0.0;
        let (outcome, stats) = integrate(
            |_, y: &[f64; 2]| Some([y[1], -y[0]]),
            0.0,
            [1.0, 0.0],
            20.0,
            &tol,
            |s, _| {
                let t1 = s.t0 + s.h;
                worst_step = worst_step.max((s.y1[0] - t1.cos()).abs());
                for i in 1..10 {
                    let t = s.t0 + s.h * i as f64 / 10.0;
                    let y = s.at(t);
                    worst_dense = worst_dense
                        .max((y[0] - t.cos()).abs())
                        .max((y[1] + t.sin()).abs());
                }
                true
            },
        );
        assert_eq!(outcome, Outcome::Finished);
        assert!(worst_step < 1e-10, "{worst_step:e}");
        // The interpolant is as accurate as the steps, not thousands of times worse.
        assert!(worst_dense < 1e-10, "{worst_dense:e}");
        assert!(stats.accepted > 10 && stats.accepted < 1000, "{stats:?}");
    }

    #[test]
    fn eighth_order_convergence_on_fixed_steps() {
        // With loose tolerances bounded by max_step, halving the step divides the error by
        // about 2^8 on y' = y cos t (y = exp(sin t)).
        let run = |h: f64| {
            let tol = Tolerances {
                rtol: 1.0,
                atol: 1.0,
                max_step: h,
                ..Default::default()
            };
            let mut end = 0.0;
            integrate(
                |t, y: &[f64; 1]| Some([y[0] * t.cos()]),
                0.0,
                [1.0],
                4.0,
                &tol,
                |s, _| {
                    end = s.y1[0];
                    true
                },
            );
            (end - 4f64.sin().exp()).abs()
        };
        let (e1, e2) = (run(0.4), run(0.2));
        let order = (e1 / e2).log2();
        assert!(
            order > 7.0 && order < 9.5,
            "observed order {order} ({e1:e}, {e2:e})"
        );
    }
}
