//! Riding support: a balance controller that keeps the bicycle up from walking pace while a
//! drive brings it to cruising speed, and what it takes.
//!
//! The study the projection-method paper ("Modeling and analysis of a bicycle on the
//! three-dimensional space using the projection method") sets as its aim, on the verified
//! nonlinear model: a ride from `start_speed` under the speed-holding drive ([`Cruise`]) with
//! the gain-scheduled steer controller ([`GainSchedule::riding_support`]), the same start
//! without the controller, the steer torque and power the ride needs, and, at each speed of
//! a grid, the largest lean-rate push the controlled bicycle recovers from
//! ([`controlled_disturbance_tolerance`]) beside the hands-free figure, whose lowest speed
//! of recovery is the lowest speed the controller can hold.

use crate::basin::{BasinOptions, Perturbation, controlled_disturbance_tolerance};
use crate::control::GainSchedule;
use crate::dynamics::{NonlinearModel, ReducedState};
use crate::error::{BikeError, InputError};
use crate::kinematics::coordinate::STEER;
use crate::simulate::{Cruise, Feedback, Inputs, RunEnd, SimOptions, SimulationEnd, Trajectory};
use std::sync::atomic::AtomicBool;

/// What to study.
#[derive(Debug, Clone, PartialEq)]
pub struct RidingSupportOptions {
    /// Forward speed at the start of the ride, m/s (walking pace).
    pub start_speed: f64,
    /// Lean at the start of the ride, rad (the rider setting off slightly out of balance).
    pub start_lean: f64,
    /// The drive that brings the bicycle to its cruising speed and holds it.
    pub cruise: Cruise,
    /// Length of the ride, s.
    pub duration: f64,
    /// Speeds of the push-recovery study, m/s.
    pub speeds: Vec<f64>,
    /// Largest lean-rate push tried, rad/s.
    pub max_push: f64,
    /// The lean-rate push (rad/s) that a held speed must survive.
    pub hold_push: f64,
    /// Options of the push-recovery runs (recovery criterion, horizon, bisections).
    pub basin: BasinOptions,
}

impl Default for RidingSupportOptions {
    /// From 1 m/s leaning 0.05 rad to 5 m/s in a 20 s ride; pushes up to 5 rad/s, to 2^-8
    /// of that, at 0.25 to 8 m/s; a held speed survives a 0.2 rad/s push.
    fn default() -> Self {
        RidingSupportOptions {
            start_speed: 1.0,
            start_lean: 0.05,
            cruise: Cruise::new(5.0),
            duration: 20.0,
            speeds: (1..=32).map(|i| 0.25 * i as f64).collect(),
            max_push: 5.0,
            hold_push: 0.2,
            basin: BasinOptions {
                bisections: 8,
                ..BasinOptions::default()
            },
        }
    }
}

/// The largest push recovered from at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushTolerance {
    /// Forward speed, m/s.
    pub speed: f64,
    /// Largest lean-rate push recovered from with the controller, rad/s (0: none tried).
    pub controlled: f64,
    /// The same hands free, rad/s.
    pub hands_free: f64,
}

/// The study's results.
#[derive(Debug, Clone, PartialEq)]
pub struct RidingSupport {
    /// The controlled ride, sampled at 100 Hz.
    pub ride: Trajectory,
    /// How the same start ended without the controller, and when (s).
    pub uncontrolled_end: RunEnd,
    /// First time (s) the ride's speed came within 1 % of the cruising speed.
    pub time_to_cruise: Option<f64>,
    /// Largest |steer torque| over the ride, N m.
    pub peak_steer_torque: f64,
    /// Root mean square of the steer torque over the ride, N m.
    pub rms_steer_torque: f64,
    /// Largest |steer torque × steer rate| over the ride, W.
    pub peak_steer_power: f64,
    /// Work `[lean, steer, drive]` of the inputs over the ride, J.
    pub work: [f64; 3],
    /// The lowest speed of the grid's fastest run of speeds at which the controlled bicycle
    /// recovers from the hold push, m/s (`None`: at none).
    pub lowest_held_speed: Option<f64>,
    /// The same hands free: the lower end of the self-stable range as the grid resolves it
    /// (the first grid speed above the weave speed), m/s.
    pub lowest_hands_free_speed: Option<f64>,
    /// Push tolerance at each speed of the grid.
    pub tolerance: Vec<PushTolerance>,
}

/// Run the study on `model` with the steer controller `schedule`.
///
/// ```no_run
/// use bike_core::control::GainSchedule;
/// use bike_core::riding_support::{RidingSupportOptions, riding_support};
/// use bike_core::{LinearModel, NonlinearModel, Parameters};
/// let p = Parameters::benchmark();
/// let schedule = GainSchedule::riding_support(&LinearModel::new(&p).unwrap()).unwrap();
/// let study = riding_support(&NonlinearModel::new(&p).unwrap(), &schedule,
///                            &RidingSupportOptions::default(), None).unwrap();
/// assert_eq!(study.ride.end_reason.as_str(), "end_time");
/// ```
pub fn riding_support(
    model: &NonlinearModel,
    schedule: &GainSchedule,
    opts: &RidingSupportOptions,
    cancel: Option<&AtomicBool>,
) -> Result<RidingSupport, BikeError> {
    let bad = |reason: String| InputError::InvalidOption { reason };
    if !(opts.start_speed.is_finite() && opts.start_speed > 0.0) {
        return Err(InputError::InvalidSpeed {
            speed: opts.start_speed,
        }
        .into());
    }
    if !(opts.hold_push.is_finite() && opts.hold_push > 0.0 && opts.hold_push <= opts.max_push) {
        return Err(bad(format!(
            "the hold push must be positive and at most the largest push {} rad/s, got {}",
            opts.max_push, opts.hold_push
        ))
        .into());
    }
    let feedback = Feedback::Scheduled(schedule.clone());
    let start = ReducedState {
        lean: opts.start_lean,
        ..ReducedState::rolling(opts.start_speed, model.parameters().rR)
    };
    let sim = SimOptions {
        duration: opts.duration,
        ..SimOptions::default()
    };
    let controlled = Inputs {
        feedback: Some(feedback.clone()),
        cruise: Some(opts.cruise),
        ..Default::default()
    };
    let control = crate::simulate::RunControl {
        cancel,
        ..Default::default()
    };
    let ride = model.simulate_with(&start, &controlled, &sim, &control)?;
    if ride.end_reason == SimulationEnd::Interrupted {
        return Err(BikeError::Interrupted);
    }
    let free = Inputs {
        cruise: Some(opts.cruise),
        ..Default::default()
    };
    let fallen = model.simulate_with(&start, &free, &sim, &control)?;
    if fallen.end_reason == SimulationEnd::Interrupted {
        return Err(BikeError::Interrupted);
    }
    let target = opts.cruise.speed;
    let time_to_cruise = ride
        .speed
        .iter()
        .position(|v| (v - target).abs() <= 0.01 * target.abs())
        .map(|i| ride.time[i]);
    let steer: Vec<f64> = ride.inputs.iter().map(|t| t[1]).collect();
    let peak_steer_torque = steer.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    let rms_steer_torque =
        (steer.iter().map(|t| t * t).sum::<f64>() / steer.len().max(1) as f64).sqrt();
    let peak_steer_power = steer
        .iter()
        .zip(&ride.u)
        .fold(0.0f64, |m, (t, u)| m.max((t * u[STEER]).abs()));
    let work = ride.work.last().copied().unwrap_or([0.0; 3]);

    let push = |f: Option<&Feedback>| {
        controlled_disturbance_tolerance(
            model,
            &opts.speeds,
            Perturbation::LeanRate,
            opts.max_push,
            &opts.basin,
            f,
            cancel,
        )
    };
    let with = push(Some(&feedback))?;
    let without = push(None)?;
    let tolerance: Vec<PushTolerance> = opts
        .speeds
        .iter()
        .zip(with.iter().zip(&without))
        .map(|(&speed, (c, h))| PushTolerance {
            speed,
            controlled: c.0,
            hands_free: h.0,
        })
        .collect();
    // Down from the fastest grid speed that holds, while they hold.
    let lowest = |holds: &dyn Fn(&PushTolerance) -> bool| {
        let mut lowest = None;
        for t in tolerance.iter().rev() {
            if holds(t) {
                lowest = Some(t.speed);
            } else if lowest.is_some() {
                break;
            }
        }
        lowest
    };
    let lowest_held_speed = lowest(&|t| t.controlled >= opts.hold_push);
    let lowest_hands_free_speed = lowest(&|t| t.hands_free >= opts.hold_push);
    Ok(RidingSupport {
        uncontrolled_end: RunEnd {
            reason: fallen.end_reason,
            time: fallen.end_time,
        },
        ride,
        time_to_cruise,
        peak_steer_torque,
        rms_steer_torque,
        peak_steer_power,
        work,
        lowest_held_speed,
        lowest_hands_free_speed,
        tolerance,
    })
}
