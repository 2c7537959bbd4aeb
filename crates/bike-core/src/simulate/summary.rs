//! What a run comes to, in a few numbers: how it ended, the integrator's counts, its energy
//! balance, the work of its inputs and its final state (the `bike sim --format json`
//! summary, and the explorer's).

use super::{SimulationEnd, Trajectory};
use crate::kinematics::coordinate::*;
use serde::Serialize;

/// The work each input has done over a run, J.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct InputWork {
    /// Of the lean torque.
    pub lean: f64,
    /// Of the steer torque.
    pub steer: f64,
    /// Of the drive torque.
    pub drive: f64,
}

/// The state a run ends in (rad, m, rad/s, m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct FinalState {
    /// Lean, rad.
    pub lean: f64,
    /// Steer, rad.
    pub steer: f64,
    /// Pitch, rad.
    pub pitch: f64,
    /// Yaw, rad.
    pub yaw: f64,
    /// Rear contact x, m.
    pub x: f64,
    /// Rear contact y, m.
    pub y: f64,
    /// Lean rate, rad/s.
    pub lean_rate: f64,
    /// Steer rate, rad/s.
    pub steer_rate: f64,
    /// Rear wheel rate, rad/s.
    pub rear_wheel_rate: f64,
    /// Forward speed of the rear contact, m/s.
    pub speed: f64,
}

/// A run in a few numbers ([`Trajectory::summary`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunSummary {
    /// Why the run ended.
    pub end_reason: SimulationEnd,
    /// When, s.
    pub end_time: f64,
    /// Accepted integrator steps.
    pub steps: usize,
    /// Rejected integrator steps.
    pub rejected_steps: usize,
    /// Evaluations of the right-hand side.
    pub evaluations: usize,
    /// The largest `|E(t) − E(0) − W(t)| / |E(0)|` over the samples.
    pub energy_drift: f64,
    /// The work of the inputs over the run.
    pub work: InputWork,
    /// The largest constraint residual over the samples, m/s.
    pub max_constraint_residual: f64,
    /// Number of samples.
    pub samples: usize,
    /// The last sample's state.
    #[serde(rename = "final")]
    pub final_state: FinalState,
}

impl Trajectory {
    /// The run in a few numbers: its end, counts, energy balance, the inputs' work and the
    /// last sample's state (zeros for a run without samples).
    pub fn summary(&self) -> RunSummary {
        let w = self.work.last().copied().unwrap_or([0.0; 3]);
        let q = self.q.last().copied().unwrap_or([0.0; 8]);
        let u = self.u.last().copied().unwrap_or([0.0; 8]);
        RunSummary {
            end_reason: self.end_reason,
            end_time: self.end_time,
            steps: self.steps,
            rejected_steps: self.rejected_steps,
            evaluations: self.evaluations,
            energy_drift: self.energy_drift,
            work: InputWork {
                lean: w[0],
                steer: w[1],
                drive: w[2],
            },
            max_constraint_residual: self.max_constraint_residual,
            samples: self.time.len(),
            final_state: FinalState {
                lean: q[LEAN],
                steer: q[STEER],
                pitch: q[PITCH],
                yaw: q[YAW],
                x: q[X],
                y: q[Y],
                lean_rate: u[LEAN],
                steer_rate: u[STEER],
                rear_wheel_rate: u[REAR_WHEEL],
                speed: self.speed.last().copied().unwrap_or(0.0),
            },
        }
    }
}
