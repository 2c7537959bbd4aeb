//! Simulation of the nonlinear bicycle.
//!
//! The integrated state is the reduced one: coordinates without pitch and the three
//! independent speeds, `y = [x, y, yaw, lean, steer, rear_wheel, front_wheel, lean_rate,
//! steer_rate, rear_wheel_rate]`. At every evaluation the pitch is recovered from the
//! holonomic constraint (Newton from the last value) and the dependent speeds from the rolling
//! constraints, so the constraints hold to round-off at every sample; the accelerations come
//! from the fast path ([`NonlinearModel::fast_accelerations`]). The integrator is
//! Dormand–Prince 8(5,3) with dense output ([`dop853`]); samples at a fixed rate come from the
//! interpolant.

pub mod dop853;
mod evaluation;
mod feedback;
mod inputs;
mod linear;
mod recording;
mod signal;
mod summary;
mod tableau;

pub use feedback::*;
pub use inputs::*;
pub use linear::*;
pub use signal::*;
pub use summary::{FinalState, InputWork, RunSummary};

use crate::dynamics::{ContactForces, NonlinearModel, ReducedState};
use crate::error::{BikeError, InputError};
use crate::kinematics::{PitchGuess, coordinate::*};
use crate::numerics::isa::Isa;
use crate::numerics::roots::brent;
use dop853::{Outcome, Statistics, Tolerances, integrate_pieces};
use evaluation::{RhsFailure, normal_forces, rates};
use recording::{Recorder, Sampler, expected_samples};
use serde::{Deserialize, Serialize};
use std::cell::Cell;
use std::sync::atomic::AtomicBool;

/// Most output samples one run records (`duration × rate + 1`): ten million samples of
/// every series take a few gigabytes.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Options of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Duration, s.
    pub duration: f64,
    /// Output sample rate, Hz.
    pub rate: f64,
    /// Integrator tolerances.
    pub tolerances: Tolerances,
    /// Lean angle beyond which the bicycle has fallen, rad (default 60°).
    pub fall_angle: f64,
    /// Record the contact forces at every sample (from Kane's accelerations in closed form,
    /// [`kane::accelerations_and_contact_forces`](crate::dynamics::kane::accelerations_and_contact_forces)).
    pub contact_forces: bool,
}

impl SimOptions {
    /// Check the options: a finite positive duration and rate, at most [`MAX_SAMPLES`]
    /// samples, positive tolerances.
    ///
    /// ```
    /// use bike_core::simulate::SimOptions;
    /// assert!(SimOptions::default().validate().is_ok());
    /// let e = SimOptions { rate: 1e9, duration: 100.0, ..Default::default() }.validate();
    /// assert!(e.unwrap_err().to_string().contains("more than the limit"));
    /// ```
    pub fn validate(&self) -> Result<(), InputError> {
        let bad = |reason: String| InputError::InvalidOption { reason };
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(bad(format!(
                "duration must be positive, got {}",
                self.duration
            )));
        }
        if !(self.rate.is_finite() && self.rate > 0.0) {
            return Err(bad(format!(
                "sample rate must be positive, got {}",
                self.rate
            )));
        }
        let samples = (self.duration * self.rate).floor() + 1.0;
        if samples > MAX_SAMPLES as f64 {
            return Err(bad(format!(
                "duration {} s at {} Hz gives {samples} samples, more than the limit of \
                 {MAX_SAMPLES}",
                self.duration, self.rate
            )));
        }
        let t = &self.tolerances;
        if !(t.rtol > 0.0 && t.atol > 0.0) {
            return Err(bad(format!(
                "rtol and atol must be positive, got {} and {}",
                t.rtol, t.atol
            )));
        }
        Ok(())
    }
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            duration: 10.0,
            rate: 100.0,
            tolerances: Tolerances::default(),
            fall_angle: 60f64.to_radians(),
            contact_forces: true,
        }
    }
}

/// Outside control of a running simulation.
#[derive(Default)]
pub struct RunControl<'a> {
    /// Set to stop the run after the current step.
    pub cancel: Option<&'a std::sync::atomic::AtomicBool>,
    /// Called after every step with the fraction of the duration done.
    pub progress: Option<&'a dyn Fn(f64)>,
    /// A settling test that ends the run with [`SimulationEnd::Settled`] (a basin's
    /// "recovered").
    pub settle: Option<Settling<'a>>,
    /// Record the samples on a second thread while this one integrates, a pipeline
    /// (`recording`): the same trajectory to the bit, in about the time of the integration
    /// alone. Worth it for one long run on a machine with a core to spare (`bike sim` sets
    /// it); not for runs inside parallel sweeps, whose threads keep every core busy already.
    /// Ignored for runs of fewer than [`SAMPLE_THREAD_MIN`] samples, where starting the
    /// thread costs more than it saves.
    pub sample_thread: bool,
}

/// The end of a run that has settled near upright: `|lean|`, `|steer|` (rad), `|lean rate|`
/// and `|steer rate|` (rad/s) all below `tolerance` for `time` s on end, where `accept`
/// holds of the forward speed (m/s) at that moment.
///
/// A threshold located like the events: on each step the test is made at the step's end and
/// at its samples, and the last entry into the band, between a point outside and the next
/// inside, is found by Brent's method on the interpolant; the run settles exactly `time` s
/// after it.
#[derive(Clone, Copy)]
pub struct Settling<'a> {
    /// Bound on the four, rad and rad/s.
    pub tolerance: f64,
    /// How long they must stay below it, s.
    pub time: f64,
    /// A condition on the forward speed at the settling time (for a basin: that straight
    /// running is asymptotically stable there).
    pub accept: &'a dyn Fn(f64) -> bool,
}

impl Settling<'_> {
    /// How far inside the band the integrated state `y` is (negative outside): `y[3]`,
    /// `y[4]` are lean and steer, `y[7]`, `y[8]` their rates (the layout of
    /// `evaluation::configuration`).
    fn margin<const N: usize>(&self, y: &[f64; N]) -> f64 {
        self.tolerance - y[3].abs().max(y[4].abs()).max(y[7].abs()).max(y[8].abs())
    }
}

/// The fewest samples a run records on a second thread ([`RunControl::sample_thread`]):
/// a thread takes some 100 µs from its start to its first work on a 2-core virtual machine,
/// the time of about 50 samples with contact forces.
pub const SAMPLE_THREAD_MIN: usize = 100;

/// How a run ended, and when.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunEnd {
    /// Why it ended.
    pub reason: SimulationEnd,
    /// When, s.
    pub time: f64,
}

/// Why a simulation ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SimulationEnd {
    /// The end time was reached.
    EndTime,
    /// `|lean|` reached the fall angle.
    Fell,
    /// A wheel's normal contact force reached zero (beyond it the ground would have to
    /// pull): the wheel lifts off. Located on every step, whether or not the contact forces
    /// are recorded.
    WheelLift,
    /// Stopped from outside (a cancellation flag, e.g. Ctrl-C).
    Interrupted,
    /// Settled near upright ([`RunControl::settle`]).
    Settled,
    /// The state left the configurations with both wheels on the ground: no pitch puts the
    /// front wheel in contact at its lean and steer (the steps shrink onto that boundary).
    NoContact,
    /// A numerical failure: the speed partition of the equations (the rear wheel rate
    /// independent) or the reduced mass matrix became singular: typically as the steer
    /// swings through a right angle, where the front wheel stands across the frame, the
    /// rolling constraints leave no forward motion and the contact forces grow without
    /// bound.
    SingularPartition,
    /// A numerical failure: the integrator's step size became too small.
    StepTooSmall,
    /// A numerical failure: the integrator hit its step limit.
    TooManySteps,
}

impl SimulationEnd {
    /// Its name in JSON and files: `end_time`, `fell`, `wheel_lift`, `interrupted`,
    /// `settled`, `no_contact`, `singular_partition`, `step_too_small`, `too_many_steps`.
    pub fn as_str(self) -> &'static str {
        match self {
            SimulationEnd::EndTime => "end_time",
            SimulationEnd::Fell => "fell",
            SimulationEnd::WheelLift => "wheel_lift",
            SimulationEnd::Interrupted => "interrupted",
            SimulationEnd::Settled => "settled",
            SimulationEnd::NoContact => "no_contact",
            SimulationEnd::SingularPartition => "singular_partition",
            SimulationEnd::StepTooSmall => "step_too_small",
            SimulationEnd::TooManySteps => "too_many_steps",
        }
    }
}

impl SimulationEnd {
    /// Whether the run ended by a failure of the numerics (a singular partition, a step
    /// too small, too many steps) rather than by the time, an event of the motion or the
    /// caller.
    pub fn is_numerical_failure(self) -> bool {
        matches!(
            self,
            SimulationEnd::SingularPartition
                | SimulationEnd::StepTooSmall
                | SimulationEnd::TooManySteps
        )
    }
}

/// In words, for people: `end time`, `fell`, `wheel lift`, …
///
/// ```
/// use bike_core::simulate::SimulationEnd;
/// assert_eq!(SimulationEnd::EndTime.to_string(), "end time");
/// assert_eq!(SimulationEnd::EndTime.as_str(), "end_time");
/// ```
impl std::fmt::Display for SimulationEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.as_str().replace('_', " "))
    }
}

/// A simulated motion sampled at a fixed rate (plus the end point).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Coordinates at each sample (order of [`crate::kinematics::coordinate`]).
    pub q: Vec<[f64; 8]>,
    /// Speeds at each sample.
    pub u: Vec<[f64; 8]>,
    /// Total energy at each sample, J.
    pub energy: Vec<f64>,
    /// Forward speed of the rear contact at each sample, m/s.
    pub speed: Vec<f64>,
    /// Why it ended.
    pub end_reason: SimulationEnd,
    /// When it ended, s.
    pub end_time: f64,
    /// Integrator counters.
    pub steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Right-hand side evaluations.
    pub evaluations: usize,
    /// Work `[lean, steer, drive]` done by each input torque from the start to each sample,
    /// J (integrated with the motion from their powers, [`Inputs::powers`]; zero in a
    /// hands-free run).
    pub work: Vec<[f64; 3]>,
    /// Largest `|E(t) - E(0) - W(t)| / |E(0)|` over the samples, `W` the total
    /// [`work`](Self::work) of the inputs: the energy balance, which the exact motion keeps.
    pub energy_drift: f64,
    /// Largest front contact height (m) or contact-point velocity (m/s) over the samples.
    pub max_constraint_residual: f64,
    /// Input torques `[T_phi, T_delta, T_d]` (lean, steer, drive) at each sample, N m.
    pub inputs: Vec<[f64; 3]>,
    /// Forces of the ground on the wheels at each sample (empty unless
    /// [`SimOptions::contact_forces`]).
    pub contact_forces: Vec<ContactForces>,
}

impl Trajectory {
    /// The hands-free state `[lean, steer, lean_rate, steer_rate, rear_wheel_rate]` (rad,
    /// rad/s) at each sample: the state of [`crate::periodic`] and [`crate::hopf`].
    pub fn hands_free_states(&self) -> Vec<[f64; 5]> {
        use crate::kinematics::coordinate::{LEAN, REAR_WHEEL, STEER};
        self.q
            .iter()
            .zip(&self.u)
            .map(|(q, u)| [q[LEAN], q[STEER], u[LEAN], u[STEER], u[REAR_WHEEL]])
            .collect()
    }
}

/// The integrated state of a reduced state, with the inputs' work (zero) as entries 10 to 12
/// when `N` is 13.
fn reduced<const N: usize>(s: &ReducedState) -> [f64; N] {
    let y = [
        s.x,
        s.y,
        s.yaw,
        s.lean,
        s.steer,
        s.rear_wheel,
        s.front_wheel,
        s.lean_rate,
        s.steer_rate,
        s.rear_wheel_rate,
    ];
    std::array::from_fn(|k| y.get(k).copied().unwrap_or(0.0))
}

impl NonlinearModel {
    /// Simulate from `initial` with the given input torques.
    ///
    /// ```
    /// use bike_core::{NonlinearModel, Parameters, ReducedState};
    /// use bike_core::simulate::{Inputs, SimOptions};
    /// let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
    /// let start = ReducedState { lean_rate: 0.5, rear_wheel_rate: -4.6 / 0.3, ..Default::default() };
    /// let opts = SimOptions { duration: 2.0, ..Default::default() };
    /// let run = bike.simulate(&start, &Inputs::default(), &opts).unwrap();
    /// assert!(run.energy_drift < 1e-9);
    /// ```
    pub fn simulate(
        &self,
        initial: &ReducedState,
        inputs: &Inputs,
        opts: &SimOptions,
    ) -> Result<Trajectory, BikeError> {
        self.simulate_with(initial, inputs, opts, &RunControl::default())
    }

    /// [`simulate`](Self::simulate) with a cancellation flag (checked after every step; the
    /// run then ends with [`SimulationEnd::Interrupted`] and keeps what was computed) and a
    /// progress callback (fraction of the duration done).
    ///
    /// With input torques the integrated state carries the work of each as three more
    /// entries, so that the energy balance `E(t) = E(0) + W(t)` can be checked at the samples
    /// ([`Trajectory::energy_drift`]); a hands-free run integrates the ten states alone.
    pub fn simulate_with(
        &self,
        initial: &ReducedState,
        inputs: &Inputs,
        opts: &SimOptions,
        control: &RunControl<'_>,
    ) -> Result<Trajectory, BikeError> {
        opts.validate()?;
        inputs.validate()?;
        let isa = Isa::detect();
        if inputs.is_hands_free() {
            self.simulate_states::<10>(initial, inputs, opts, control, isa)
        } else {
            self.simulate_states::<13>(initial, inputs, opts, control, isa)
        }
    }

    /// The simulation with `N` integrated states: the ten of the reduced state, and the
    /// inputs' work when `N` is 13; its evaluations and samples run in `isa`. The samples are
    /// recorded on a second thread where `control` asks for it ([`recording`]).
    fn simulate_states<const N: usize>(
        &self,
        initial: &ReducedState,
        inputs: &Inputs,
        opts: &SimOptions,
        control: &RunControl<'_>,
        isa: Isa,
    ) -> Result<Trajectory, BikeError> {
        let start = self.state(initial)?;
        let y0: [f64; N] = reduced(initial);
        let geo = self.geometry();
        let pitch = PitchGuess::new(start.q[PITCH]);
        let mut recorder = Recorder::<N>::new(geo, inputs, opts, isa, self.energy(&start), pitch);
        let threaded = control.sample_thread && expected_samples(opts) >= SAMPLE_THREAD_MIN;
        if threaded {
            let ended = AtomicBool::new(false);
            let run = std::thread::scope(|scope| {
                let (queue, requests) = std::sync::mpsc::channel();
                let (recorder, ended) = (&mut recorder, &ended);
                let follower = std::thread::Builder::new()
                    .name("bike-samples".into())
                    .spawn_scoped(scope, move || recording::follow(recorder, requests, ended))
                    // Where no thread can be started, the run records its samples here.
                    .ok()?;
                let mut sampler = Sampler::Queued {
                    queue,
                    batch: Vec::with_capacity(recording::BATCH),
                    ended,
                    steps: Vec::new(),
                    last: None,
                };
                let (end, stats) =
                    self.integrate_run((y0, pitch), inputs, opts, control, isa, &mut sampler);
                let steps = sampler.into_steps();
                let sample_end = follower
                    .join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
                // A sample that ended the run ends it there, with the counters of its step,
                // whatever the integrator did after it.
                Some(match sample_end {
                    Some((reason, time, step)) => (
                        Some((reason, time)),
                        (
                            Outcome::Stopped,
                            steps.get(step).copied().unwrap_or(stats.1),
                        ),
                    ),
                    None => (end, stats),
                })
            });
            if let Some((end, stats)) = run {
                return Ok(finish(recorder.out, end, stats, opts));
            }
        }
        let mut sampler = Sampler::Here(&mut recorder);
        let (end, stats) =
            self.integrate_run((y0, pitch), inputs, opts, control, isa, &mut sampler);
        Ok(finish(recorder.out, end, stats, opts))
    }

    /// Integrate from `start`, the integrated state with the pitch its first solve starts
    /// from, and put the samples in `sampler` (the start first); returns the end the
    /// integration found (by its observer: an event, a sample, a stop, a cancel; or by the
    /// integrator itself) and the integrator's counters.
    ///
    /// The events that end a run are located on each accepted step's interpolant: the fall
    /// (`|lean|` reaching the fall angle, by bisection) and a wheel lift (the smaller normal
    /// force reaching zero, by Brent's method on [`evaluation::normal_forces`] along the
    /// interpolant; checked at every step's end and where an input piece starts, since a
    /// jump of a torque can lift a wheel at once). The run ends at the earlier one with a
    /// sample there. Where the state leaves the configurations with both wheels in contact,
    /// the integrator's steps shrink onto that boundary ([`dop853::integrate`]) and the run
    /// ends there, with a sample of the last state it reached.
    fn integrate_run<const N: usize>(
        &self,
        (y0, pitch): ([f64; N], PitchGuess),
        inputs: &Inputs,
        opts: &SimOptions,
        control: &RunControl<'_>,
        isa: Isa,
        sampler: &mut Sampler<'_, '_, N>,
    ) -> (Option<(SimulationEnd, f64)>, (Outcome, Statistics)) {
        // The pitch of the last evaluation (with its sine and cosine), where the next one's
        // Newton iteration starts.
        let last_pitch = Cell::new(pitch);
        // Why the last evaluation that failed did.
        let failure = Cell::new(None);
        let geo = *self.geometry();
        let rhs = |segment: (f64, f64), t: f64, y: &[f64; N]| -> Option<[f64; N]> {
            isa.run(
                #[inline(always)]
                || rates(&geo, inputs, &last_pitch, segment, t, y),
            )
            .map_err(|e| failure.set(Some(e)))
            .ok()
        };
        // The wheel-lift event function: the smaller normal force, N (its pitch solve starts
        // from the evaluations' last pitch, which it leaves as it is).
        let contact_margin = |segment: (f64, f64), t: f64, y: &[f64; N]| -> f64 {
            match isa.run(
                #[inline(always)]
                || normal_forces(&geo, inputs, &last_pitch.get(), segment, t, y),
            ) {
                Ok([rear, front]) => rear.min(front),
                // No configuration in contact there: as lifted.
                Err(_) => -1.0,
            }
        };
        sampler.take(0.0, &y0, 0, false);
        // Sample times k / rate, as people write them (10.7 s, not 1070 × 0.01 s).
        let at_sample = |k: usize| k as f64 / opts.rate;
        let mut next_sample = 1usize;
        let mut end: Option<(SimulationEnd, f64)> = None;
        let mut last_step: Option<(f64, [f64; N], usize)> = None;
        // One integration per smooth stretch of the input signals, so that no step crosses
        // a jump of a torque (a pulse shorter than the steps would otherwise be missed).
        let segments = inputs.segments(opts.duration);
        let mut piece = 0usize;
        // When the state last entered the settling band, s (none while outside it).
        let mut inside_since: Option<f64> = None;
        let result = integrate_pieces(rhs, &segments, y0, &opts.tolerances, |step, stats| {
            let index = sampler.step(stats);
            let t1 = step.t0 + step.h;
            last_step = Some((t1, step.y1, index));
            while piece + 1 < segments.len() && step.t0 >= segments[piece].1 {
                piece += 1;
            }
            let segment = segments[piece];
            // Fall: |lean| reaching the fall angle inside the step, located by bisection
            // on the interpolant.
            let fallen = |y: &[f64; N]| y[3].abs() >= opts.fall_angle;
            let fall_time = if fallen(&step.y1) {
                let (mut a, mut b) = (step.t0, t1);
                for _ in 0..60 {
                    let m = 0.5 * (a + b);
                    if fallen(&step.at(m)) {
                        b = m;
                    } else {
                        a = m;
                    }
                }
                Some(b)
            } else {
                None
            };
            // Wheel lift: at the start of a piece (a torque's jump), else inside the step.
            let lift_time =
                if step.t0 == segment.0 && contact_margin(segment, step.t0, &step.y0) < 0.0 {
                    Some(step.t0)
                } else if contact_margin(segment, t1, &step.y1) < 0.0 {
                    let margin = |t: f64| contact_margin(segment, t, &step.at(t));
                    let xtol = 1e-13 * t1.abs().max(1.0);
                    Some(brent(margin, step.t0, t1, xtol).unwrap_or(step.t0))
                } else {
                    None
                };
            let mut event = match (fall_time, lift_time) {
                (Some(f), Some(l)) if l < f => Some((SimulationEnd::WheelLift, l)),
                (Some(f), _) => Some((SimulationEnd::Fell, f)),
                (None, Some(l)) => Some((SimulationEnd::WheelLift, l)),
                (None, None) => None,
            };
            // Settling: the band's last entry tracked over the step's samples and end.
            if let Some(settle) = &control.settle {
                let margin = |t: f64| settle.margin(&step.at(t));
                let points = (next_sample..)
                    .map(at_sample)
                    .take_while(|&t| t < t1)
                    .chain(std::iter::once(t1));
                let mut last = (step.t0, settle.margin(&step.y0));
                for t in points {
                    let here = if t == t1 {
                        settle.margin(&step.y1)
                    } else {
                        margin(t)
                    };
                    if here <= 0.0 {
                        inside_since = None;
                    } else if last.1 <= 0.0 || inside_since.is_none() {
                        let xtol = 1e-13 * t.abs().max(1.0);
                        inside_since = Some(brent(margin, last.0, t, xtol).unwrap_or(last.0));
                    }
                    last = (t, here);
                }
                if let Some(entry) = inside_since {
                    let ts = entry + settle.time;
                    let speed = |t: f64| -geo.rR * step.at(t)[9];
                    if ts <= t1
                        && event.is_none_or(|(_, te)| ts < te)
                        && (settle.accept)(speed(ts.max(step.t0)))
                    {
                        event = Some((SimulationEnd::Settled, ts.max(step.t0)));
                    }
                }
            }
            let horizon = event.map_or(t1, |(_, t)| t);
            while at_sample(next_sample) <= horizon + 1e-12 * horizon.max(1.0) {
                let ts = at_sample(next_sample).min(opts.duration);
                end = sampler.take(ts, &step.at(ts.min(t1)), index, true);
                if end.is_some() {
                    return false;
                }
                next_sample += 1;
            }
            // The end state, where the duration is not a whole number of sample periods.
            if event.is_none()
                && t1 >= opts.duration
                && sampler
                    .last_time()
                    .is_some_and(|l| l < opts.duration * (1.0 - 1e-12))
            {
                end = sampler.take(opts.duration, &step.y1, index, true);
                if end.is_some() {
                    return false;
                }
            }
            if sampler.ended() {
                return false;
            }
            if control
                .cancel
                .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
            {
                end = Some((
                    SimulationEnd::Interrupted,
                    sampler.last_time().unwrap_or(0.0),
                ));
                return false;
            }
            if let Some(progress) = control.progress {
                progress(horizon / opts.duration);
            }
            if let Some((reason, te)) = event {
                if sampler.last_time().is_none_or(|l| l < te) {
                    sampler.take(te, &step.at(te), index, false);
                }
                end = Some((reason, te));
                return false;
            }
            true
        });
        // A run the integrator ended: a sample of the last state it reached, and why.
        if end.is_none() {
            let failed_at = match result.0 {
                Outcome::RhsFailed { time }
                | Outcome::StepTooSmall { time }
                | Outcome::TooManySteps { time } => Some(time),
                Outcome::Finished | Outcome::Stopped => None,
            };
            if let (Some(time), Some((t1, y1, index))) = (failed_at, last_step) {
                if t1 == time && sampler.last_time().is_some_and(|l| l < time) {
                    sampler.take(time, &y1, index, false);
                }
            }
            if let Outcome::RhsFailed { time } = result.0 {
                end = Some((
                    match failure.get() {
                        Some(RhsFailure::NoContact) => SimulationEnd::NoContact,
                        _ => SimulationEnd::SingularPartition,
                    },
                    time,
                ));
            }
        }
        (end, result)
    }
}

/// The run's trajectory `out` with its end and the integrator's counters: the end the
/// observer found, else the integrator's outcome.
fn finish(
    mut out: Trajectory,
    end: Option<(SimulationEnd, f64)>,
    (outcome, stats): (Outcome, Statistics),
    opts: &SimOptions,
) -> Trajectory {
    out.steps = stats.accepted;
    out.rejected_steps = stats.rejected;
    out.evaluations = stats.evaluations;
    let (reason, time) = match (end, outcome) {
        (Some(e), _) => e,
        (None, Outcome::Finished) => (SimulationEnd::EndTime, opts.duration),
        (None, Outcome::RhsFailed { time }) => (SimulationEnd::SingularPartition, time),
        (None, Outcome::StepTooSmall { time }) => (SimulationEnd::StepTooSmall, time),
        (None, Outcome::TooManySteps { time }) => (SimulationEnd::TooManySteps, time),
        // A sample ended the run (on the sample thread): the state it could not record
        // had no configuration in contact.
        (None, Outcome::Stopped) => (
            SimulationEnd::NoContact,
            out.time.last().copied().unwrap_or(0.0),
        ),
    };
    out.end_reason = reason;
    out.end_time = time;
    out
}

/// What the tests of the simulation's modules run: the benchmark bicycle, rolling at a speed
/// with a lean rate, and a 2 N m steer torque pulse from 0.5 s to 0.7 s.
#[cfg(test)]
mod test_runs {
    use super::{Inputs, Signal};
    use crate::{NonlinearModel, Parameters, ReducedState};

    pub(super) fn benchmark() -> NonlinearModel {
        NonlinearModel::new(&Parameters::benchmark()).unwrap()
    }

    /// The benchmark upright at `speed` (m/s) with lean rate `lean_rate` (rad/s).
    pub(super) fn rolling(speed: f64, lean_rate: f64) -> ReducedState {
        ReducedState {
            lean_rate,
            ..ReducedState::rolling(speed, Parameters::benchmark().rR)
        }
    }

    pub(super) fn steer_pulse() -> Inputs {
        Inputs {
            steer: Signal::Pulse {
                start: 0.5,
                duration: 0.2,
                value: 2.0,
            },
            ..Default::default()
        }
    }
}
