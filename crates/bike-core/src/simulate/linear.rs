//! The linear companion of a simulation: `x' = A(v) x + B f(t, x)` from the same initial
//! perturbation, for comparison with the nonlinear run.

use super::dop853::{Outcome, integrate_pieces};
use super::{Inputs, SimOptions, segment_time};
use crate::error::{BikeError, NumericalError};
use crate::linear::LinearModel;
use nalgebra::{Vector2, Vector4};
use serde::Serialize;

/// A run of the linear model sampled at a fixed rate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearTrajectory {
    /// Sample times, s.
    pub time: Vec<f64>,
    /// States `[lean, steer, lean_rate, steer_rate]` (rad, rad/s) at each sample.
    pub state: Vec<[f64; 4]>,
}

impl LinearModel {
    /// Simulate the linear model at speed `v` (m/s) from `x0 = [lean, steer, lean_rate,
    /// steer_rate]` with the same inputs (signals and feedback) as a nonlinear run, sampled
    /// at `opts.rate` for `opts.duration`. The speed is fixed: the drive torque has no effect
    /// here, and a scheduled gain is the one at `v`.
    pub fn simulate(
        &self,
        v: f64,
        x0: [f64; 4],
        inputs: &Inputs,
        opts: &SimOptions,
    ) -> Result<LinearTrajectory, BikeError> {
        opts.validate()?;
        inputs.validate()?;
        if !v.is_finite() {
            return Err(crate::error::InputError::InvalidSpeed { speed: v }.into());
        }
        for (field, value) in ["lean", "steer", "lean_rate", "steer_rate"]
            .into_iter()
            .zip(x0)
        {
            if !value.is_finite() {
                return Err(crate::error::StateError::NonFinite { field, value }.into());
            }
        }
        let (a, b) = self.state_space(v);
        let torques = |t: f64, x: &[f64; 4]| {
            let mut q = [0.0; 8];
            let mut u = [0.0; 8];
            use crate::kinematics::coordinate::*;
            q[LEAN] = x[0];
            q[STEER] = x[1] + inputs.feedback.as_ref().map_or(0.0, |f| f.steer0());
            u[LEAN] = x[2];
            u[STEER] = x[3];
            inputs.torques(t, &q, &u, v)
        };
        // Sample times k / rate, as people write them (10.7 s, not 1070 × 0.01 s).
        let at_sample = |k: usize| k as f64 / opts.rate;
        let mut out = LinearTrajectory {
            time: vec![0.0],
            state: vec![x0],
        };
        let mut next = 1usize;
        // As for the nonlinear run: one integration per smooth stretch of the signals.
        let (outcome, _) = integrate_pieces(
            |segment, t, x: &[f64; 4]| {
                let f = torques(segment_time(t, segment), x);
                let d = a * Vector4::from_column_slice(x) + b * Vector2::new(f[0], f[1]);
                Some([d[0], d[1], d[2], d[3]])
            },
            &inputs.segments(opts.duration),
            x0,
            &opts.tolerances,
            |s, _| {
                let t1 = s.t0 + s.h;
                while at_sample(next) <= t1 + 1e-12 * t1.max(1.0) {
                    let ts = at_sample(next).min(opts.duration);
                    out.time.push(ts);
                    out.state.push(s.at(ts.min(t1)));
                    next += 1;
                }
                true
            },
        );
        match outcome {
            Outcome::Finished => Ok(out),
            _ => Err(NumericalError::Singular {
                system: "linear simulation (integrator failed)",
            }
            .into()),
        }
    }
}
