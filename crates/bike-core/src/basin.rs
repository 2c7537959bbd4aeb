//! Basins of attraction of upright straight running: which initial perturbations of the
//! hands-free bicycle at a given speed die out, found by simulating the nonlinear model
//! (Basu-Mandal, Chatterjee & Papadopoulos 2007 show that the linear verdict of
//! self-stability holds only for small disturbances).
//!
//! Each perturbation (any of lean, steer, lean rate, steer rate, added to upright straight
//! running at forward speed `v`) is run hands-free until one of:
//!
//! - **recovered**: lean, steer and their rates have all stayed below
//!   [`Recovery::tolerance`] (rad, rad/s) for [`Recovery::settle_time`], at a forward speed
//!   where the linear model says straight running is asymptotically stable (so the motion,
//!   that close to upright, decays as the linear model says, however slowly); the time
//!   of recovery is located too, `settle_time` after the last entry into the band found on
//!   the interpolant ([`Settling`]);
//! - **fell**: |lean| reached the fall angle; **wheel lift**: a normal contact force reached
//!   zero (beyond it the ground would have to pull); **no contact**: the state left the
//!   configurations with both wheels down. All three are located on the integrator's steps
//!   ([`NonlinearModel::simulate`]), not at the samples, so a run ends as a direct
//!   simulation from the same state does;
//! - **time limit**: the horizon passed without either, and the end says whether the
//!   motion had settled onto a periodic one (**periodic**: the lean amplitude of the last
//!   two sixths of the run agree to [`PERIODIC_AMPLITUDE_CHANGE`] and exceed the tolerance);
//! - **failed**: a numerical failure of the run itself (a singular speed partition, a step
//!   too small, too many steps), with which and the state where it happened in its
//!   [`Outcome::detail`].
//!
//! Runs are independent and go in parallel (rayon). The boundary of the basin is refined by
//! bisection along rays from the origin (no perturbation) of the slice: along each ray the
//! grid's own outcomes bracket the first crossing, and simulations halve the bracket.

use crate::dynamics::{NonlinearModel, ReducedState};
use crate::error::{BikeError, InputError};
use crate::kinematics::Handlebar;
use crate::linear::LinearModel;
use crate::simulate::dop853::Tolerances;
use crate::simulate::{
    Feedback, Inputs, RunControl, Settling, SimOptions, SimulationEnd, Trajectory,
};
use rayon::prelude::*;
use serde::Serialize;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The largest relative change of the lean amplitude between the last two sixths of a run
/// that still counts as a periodic motion at the time limit.
pub const PERIODIC_AMPLITUDE_CHANGE: f64 = 0.02;

/// Most simulations one basin may ask for (grid points, before the boundary refinement).
pub const MAX_POINTS: usize = 1_000_000;

/// A perturbation of upright straight running.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Perturbation {
    /// Lean, rad.
    Lean,
    /// Steer, rad.
    Steer,
    /// Lean rate, rad/s.
    LeanRate,
    /// Steer rate, rad/s.
    SteerRate,
}

impl Perturbation {
    /// Every perturbation, in the order of the state.
    pub const ALL: [Perturbation; 4] = [
        Perturbation::Lean,
        Perturbation::Steer,
        Perturbation::LeanRate,
        Perturbation::SteerRate,
    ];

    /// Its name: `lean`, `steer`, `lean_rate`, `steer_rate`.
    pub fn as_str(self) -> &'static str {
        match self {
            Perturbation::Lean => "lean",
            Perturbation::Steer => "steer",
            Perturbation::LeanRate => "lean_rate",
            Perturbation::SteerRate => "steer_rate",
        }
    }

    /// Its unit: `rad` or `rad/s`.
    pub fn unit(self) -> &'static str {
        match self {
            Perturbation::Lean | Perturbation::Steer => "rad",
            _ => "rad/s",
        }
    }

    /// Set this perturbation of `state` to `value` (rad or rad/s).
    pub fn apply(self, state: &mut ReducedState, value: f64) {
        match self {
            Perturbation::Lean => state.lean = value,
            Perturbation::Steer => state.steer = value,
            Perturbation::LeanRate => state.lean_rate = value,
            Perturbation::SteerRate => state.steer_rate = value,
        }
    }
}

impl std::str::FromStr for Perturbation {
    type Err = InputError;

    /// `lean`, `steer`, `lean_rate` or `steer_rate`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Perturbation::ALL
            .into_iter()
            .find(|p| p.as_str() == s)
            .ok_or_else(|| InputError::UnknownName {
                what: "perturbation",
                name: s.to_string(),
                known: "lean, steer, lean_rate, steer_rate".into(),
            })
    }
}

/// When a perturbed motion counts as recovered: back near upright straight running, at a
/// speed where straight running is linearly stable.
///
/// The default tolerance, 0.01 rad and rad/s, is small enough that the nonlinear terms are
/// about 1 % of the linear ones there, so a motion that stays within it for `settle_time`
/// at a linearly stable speed decays as the linear model says; a much smaller one would call
/// slowly decaying motions (the capsize mode near the capsize speed, the weave near the
/// weave speed) a time limit. Within about 0.01 m/s of the ends of the stable range, where
/// the linear decay vanishes, a smaller tolerance is the safer choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Recovery {
    /// Bound on |lean|, |steer| (rad) and |lean rate|, |steer rate| (rad/s).
    pub tolerance: f64,
    /// How long all four must have stayed below it, s.
    pub settle_time: f64,
}

impl Default for Recovery {
    fn default() -> Self {
        Recovery {
            tolerance: 1e-2,
            settle_time: 1.0,
        }
    }
}

/// Options of the basin runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasinOptions {
    /// Horizon of each run, s.
    pub duration: f64,
    /// Rate at which recovery and wheel lift are checked, Hz.
    pub rate: f64,
    /// Integrator tolerances.
    pub tolerances: Tolerances,
    /// What counts as recovered.
    pub recovery: Recovery,
    /// |lean| at which the bicycle has fallen, rad.
    pub fall_angle: f64,
    /// Rays from the origin along which a 2-D boundary is refined (a 1-D slice has two).
    pub rays: usize,
    /// Bisections along each ray.
    pub bisections: usize,
}

impl Default for BasinOptions {
    fn default() -> Self {
        BasinOptions {
            duration: 20.0,
            rate: 20.0,
            // The steps are held to 1e-8; the samples only feed the checks of recovery (to
            // 0.01), falling and wheel lift, so the interpolant between steps is not held
            // to the tolerances as well (a third fewer steps).
            tolerances: Tolerances {
                rtol: 1e-8,
                atol: 1e-10,
                dense_output_control: false,
                ..Tolerances::default()
            },
            recovery: Recovery::default(),
            fall_angle: 60f64.to_radians(),
            rays: 32,
            bisections: 12,
        }
    }
}

impl BasinOptions {
    fn validate(&self) -> Result<(), InputError> {
        let bad = |reason: String| InputError::InvalidOption { reason };
        let r = &self.recovery;
        if !(r.tolerance.is_finite() && r.tolerance > 0.0) {
            return Err(bad(format!(
                "the recovery tolerance must be positive, got {}",
                r.tolerance
            )));
        }
        if !(r.settle_time.is_finite() && r.settle_time > 0.0 && r.settle_time < self.duration) {
            return Err(bad(format!(
                "the settling time must be positive and shorter than the duration {} s, got {}",
                self.duration, r.settle_time
            )));
        }
        if self.rays > 10_000 || self.bisections > 60 {
            return Err(bad(format!(
                "at most 10000 rays and 60 bisections, got {} and {}",
                self.rays, self.bisections
            )));
        }
        self.simulation().validate()
    }

    /// The options of each run, as a direct simulation ([`NonlinearModel::simulate`]) takes
    /// them: the horizon, rate, tolerances and fall angle, with the contact forces recorded
    /// (which wheel lifted is read from them).
    pub fn simulation(&self) -> SimOptions {
        SimOptions {
            duration: self.duration,
            rate: self.rate,
            tolerances: self.tolerances,
            fall_angle: self.fall_angle,
            contact_forces: true,
        }
    }
}

/// How one perturbed run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BasinEnd {
    /// Back to upright straight running (within the recovery tolerance, at a linearly
    /// stable speed).
    Recovered,
    /// |lean| reached the fall angle.
    Fell,
    /// A wheel's normal force reached zero: it would have left the ground.
    WheelLift,
    /// The state left (or started outside) the configurations with both wheels on the
    /// ground.
    NoContact,
    /// The horizon passed with the motion settled onto a periodic one.
    Periodic,
    /// The horizon passed with neither.
    TimeLimit,
    /// A numerical failure of the run (a singular speed partition, a step too small, too
    /// many steps).
    Failed,
}

impl BasinEnd {
    /// Its name in files: `recovered`, `fell`, `wheel_lift`, `no_contact`, `periodic`,
    /// `time_limit`, `failed`.
    pub fn as_str(self) -> &'static str {
        match self {
            BasinEnd::Recovered => "recovered",
            BasinEnd::Fell => "fell",
            BasinEnd::WheelLift => "wheel_lift",
            BasinEnd::NoContact => "no_contact",
            BasinEnd::Periodic => "periodic",
            BasinEnd::TimeLimit => "time_limit",
            BasinEnd::Failed => "failed",
        }
    }
}

/// The outcome of one perturbed run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// Whether it recovered.
    pub recovered: bool,
    /// How it ended.
    pub end_reason: BasinEnd,
    /// When, s.
    pub end_time: f64,
    /// More on the end, where there is more: which wheel lifted (`rear wheel`, `front
    /// wheel`); for `failed`, which failure and the state where it happened (`singular
    /// partition at 10.4 s; lean -0.88 rad; steer -1.2 rad; lean rate 1.1 rad/s; steer rate
    /// -18 rad/s`); for `no_contact`, the lean and steer.
    pub detail: Option<String>,
}

/// One grid point of a basin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BasinPoint {
    /// The perturbation values, one per varied name (rad, rad/s).
    pub values: Vec<f64>,
    /// How its run ended.
    #[serde(flatten)]
    pub outcome: Outcome,
}

/// A point of the refined boundary: on a ray from the origin, between a perturbation that
/// recovers and a slightly larger one that does not.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundaryPoint {
    /// Midpoint of the final bracket.
    pub values: Vec<f64>,
    /// The recovering end of the bracket.
    pub inside: Vec<f64>,
    /// The end that does not recover.
    pub outside: Vec<f64>,
}

/// A basin of attraction over a grid of one or two perturbations.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Basin {
    /// Forward speed of the rear contact, m/s.
    pub speed: f64,
    /// The varied perturbations.
    pub vary: Vec<Perturbation>,
    /// Every grid point, the last axis varying fastest.
    pub points: Vec<BasinPoint>,
    /// The refined boundary, ray by ray (rays that cross no boundary inside the grid have
    /// no point).
    pub boundary: Vec<BoundaryPoint>,
}

impl NonlinearModel {
    /// Run upright straight running at forward `speed` (m/s) perturbed by `perturbation`
    /// hands-free, and say how it ends.
    ///
    /// ```
    /// use bike_core::basin::{BasinEnd, BasinOptions, Perturbation};
    /// use bike_core::{NonlinearModel, Parameters};
    /// let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
    /// let o = BasinOptions::default();
    /// let small = bike.perturbed_run(5.0, &[(Perturbation::LeanRate, 0.5)], &o, None).unwrap();
    /// assert_eq!(small.end_reason, BasinEnd::Recovered);
    /// let large = bike.perturbed_run(5.0, &[(Perturbation::LeanRate, 5.0)], &o, None).unwrap();
    /// assert!(!large.recovered);
    /// ```
    pub fn perturbed_run(
        &self,
        speed: f64,
        perturbation: &[(Perturbation, f64)],
        opts: &BasinOptions,
        cancel: Option<&AtomicBool>,
    ) -> Result<Outcome, BikeError> {
        opts.validate()?;
        self.perturbed_run_with(
            speed,
            perturbation,
            opts,
            cancel,
            &self.straight_running_linear(Handlebar::Forward)?,
            None,
        )
    }

    /// [`NonlinearModel::perturbed_run`] with straight running's linear model `linear`
    /// given (made once for a whole grid), hands free or under balance `feedback` (then
    /// "linearly stable" is said of the closed loop `A - B K`).
    fn perturbed_run_with(
        &self,
        speed: f64,
        perturbation: &[(Perturbation, f64)],
        opts: &BasinOptions,
        cancel: Option<&AtomicBool>,
        linear: &LinearModel,
        feedback: Option<&Feedback>,
    ) -> Result<Outcome, BikeError> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(InputError::InvalidSpeed { speed }.into());
        }
        let mut initial = ReducedState::rolling(speed, self.parameters().rR);
        for &(p, value) in perturbation {
            if !value.is_finite() {
                return Err(InputError::InvalidOption {
                    reason: format!(
                        "the perturbation `{}` must be finite, got {value}",
                        p.as_str()
                    ),
                }
                .into());
            }
            p.apply(&mut initial, value);
        }
        let sim = opts.simulation();
        let recovery = opts.recovery;
        // A settled motion counts as recovered only at a speed where straight running is
        // asymptotically stable.
        let stable_at = |v: f64| match feedback {
            None => linear
                .eigen(v)
                .is_ok_and(|e| e.values.iter().all(|l| l.re < 0.0)),
            Some(f) => {
                let (a, b) = linear.state_space(v);
                crate::eigen::schur_eigenvalues(&(a - b * f.gain(v)), v)
                    .is_ok_and(|e| e.iter().all(|l| l.re < 0.0))
            }
        };
        let control = RunControl {
            cancel,
            settle: Some(Settling {
                tolerance: recovery.tolerance,
                time: recovery.settle_time,
                accept: &stable_at,
            }),
            ..Default::default()
        };
        let inputs = Inputs {
            feedback: feedback.cloned(),
            ..Default::default()
        };
        let run = match self.simulate_with(&initial, &inputs, &sim, &control) {
            Ok(run) => run,
            // A perturbation the model cannot start from (no contact configuration).
            Err(BikeError::State(e)) => {
                return Ok(Outcome {
                    recovered: false,
                    end_reason: BasinEnd::NoContact,
                    end_time: 0.0,
                    detail: Some(format!("at the start: {e}")),
                });
            }
            Err(e) => return Err(e),
        };
        let end_reason = match run.end_reason {
            SimulationEnd::Settled => BasinEnd::Recovered,
            SimulationEnd::Fell => BasinEnd::Fell,
            SimulationEnd::WheelLift => BasinEnd::WheelLift,
            SimulationEnd::NoContact => BasinEnd::NoContact,
            SimulationEnd::EndTime if periodic(&run, &recovery) => BasinEnd::Periodic,
            SimulationEnd::EndTime => BasinEnd::TimeLimit,
            SimulationEnd::Interrupted => return Err(BikeError::Interrupted),
            _ => BasinEnd::Failed,
        };
        Ok(Outcome {
            recovered: end_reason == BasinEnd::Recovered,
            end_reason,
            end_time: run.end_time,
            detail: detail(&run, end_reason),
        })
    }
}

/// What more there is to say of a run's end `end` ([`Outcome::detail`]), from its last
/// sample (at its end time: events and failures record one there).
fn detail(run: &Trajectory, end: BasinEnd) -> Option<String> {
    use crate::kinematics::coordinate::{LEAN, STEER};
    let (q, u) = (run.q.last()?, run.u.last()?);
    let state = format!(
        "lean {:.6} rad; steer {:.6} rad; lean rate {:.6} rad/s; steer rate {:.6} rad/s",
        q[LEAN], q[STEER], u[LEAN], u[STEER]
    );
    match end {
        BasinEnd::WheelLift => {
            let f = run.contact_forces.last()?;
            // The one whose normal force (-z, z down) reached zero is the smaller.
            Some(
                if -f.rear[2] <= -f.front[2] {
                    "rear wheel"
                } else {
                    "front wheel"
                }
                .into(),
            )
        }
        BasinEnd::NoContact => Some(state),
        BasinEnd::Failed => Some(format!(
            "{} at {:.6} s; {state}",
            run.end_reason, run.end_time
        )),
        _ => None,
    }
}

/// Whether the lean amplitude of the last sixth of the run matches that of the sixth before
/// it (to [`PERIODIC_AMPLITUDE_CHANGE`]) and is larger than the tolerance.
fn periodic(run: &Trajectory, r: &Recovery) -> bool {
    use crate::kinematics::coordinate::LEAN;
    let n = run.time.len();
    if n < 12 {
        return false;
    }
    let sixth = n / 6;
    let amplitude =
        |range: std::ops::Range<usize>| range.map(|i| run.q[i][LEAN].abs()).fold(0.0, f64::max);
    let (a, b) = (amplitude(n - 2 * sixth..n - sixth), amplitude(n - sixth..n));
    b > r.tolerance && (a - b).abs() <= PERIODIC_AMPLITUDE_CHANGE * b
}

/// The basin of upright straight running at forward `speed` (m/s) over a grid of one or two
/// perturbations (`vary`: each a perturbation and its values, rad or rad/s), in parallel.
/// `cancel` stops it with [`BikeError::Interrupted`]; `progress` is called with the number
/// of runs done.
pub fn basin(
    model: &NonlinearModel,
    speed: f64,
    vary: &[(Perturbation, Vec<f64>)],
    opts: &BasinOptions,
    cancel: Option<&AtomicBool>,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<Basin, BikeError> {
    let bad = |reason: String| -> BikeError { InputError::InvalidGrid { reason }.into() };
    opts.validate()?;
    if !(speed.is_finite() && speed > 0.0) {
        return Err(InputError::InvalidSpeed { speed }.into());
    }
    match vary {
        [_] => {}
        [a, b] if a.0 == b.0 => return Err(bad(format!("`{}` is varied twice", a.0.as_str()))),
        [_, _] => {}
        _ => {
            return Err(bad(format!(
                "vary one or two perturbations, got {}",
                vary.len()
            )));
        }
    }
    for (p, values) in vary {
        if values.is_empty() {
            return Err(bad(format!("`{}` has no values", p.as_str())));
        }
        if let Some(x) = values.iter().find(|x| !x.is_finite()) {
            return Err(bad(format!("`{}` has a non-finite value {x}", p.as_str())));
        }
        if values.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad(format!("the values of `{}` must increase", p.as_str())));
        }
    }
    let n: usize = vary.iter().map(|(_, v)| v.len()).product();
    if n > MAX_POINTS {
        return Err(bad(format!(
            "{n} perturbations is more than the limit of {MAX_POINTS}"
        )));
    }
    let keys: Vec<Perturbation> = vary.iter().map(|(p, _)| *p).collect();
    let grid: Vec<Vec<f64>> = match vary {
        [(_, a)] => a.iter().map(|&x| vec![x]).collect(),
        [(_, a), (_, b)] => a
            .iter()
            .flat_map(|&x| b.iter().map(move |&y| vec![x, y]))
            .collect(),
        _ => unreachable!("checked above"),
    };
    let stopped = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let done = AtomicUsize::new(0);
    let linear = model.straight_running_linear(Handlebar::Forward)?;
    let run = |values: &[f64]| -> Result<Outcome, BikeError> {
        let perturbation: Vec<(Perturbation, f64)> =
            keys.iter().copied().zip(values.iter().copied()).collect();
        model.perturbed_run_with(speed, &perturbation, opts, cancel, &linear, None)
    };
    let points: Vec<Option<Result<BasinPoint, BikeError>>> = grid
        .into_par_iter()
        .map(|values| {
            if stopped() {
                return None;
            }
            let outcome = match run(&values) {
                Ok(o) => o,
                Err(BikeError::Interrupted) => return None,
                Err(e) => return Some(Err(e)),
            };
            let k = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(f) = progress {
                f(k);
            }
            Some(Ok(BasinPoint { values, outcome }))
        })
        .collect();
    if points.iter().any(Option::is_none) {
        return Err(BikeError::Interrupted);
    }
    let points: Vec<BasinPoint> = points.into_iter().flatten().collect::<Result<_, _>>()?;
    let boundary = refine_boundary(vary, &points, opts, &run, &stopped)?;
    if stopped() {
        return Err(BikeError::Interrupted);
    }
    Ok(Basin {
        speed,
        vary: keys,
        points,
        boundary,
    })
}

/// The grid point nearest `x` on each axis (values increasing).
fn nearest(axis: &[f64], x: f64) -> Option<usize> {
    let (lo, hi) = (axis[0], axis[axis.len() - 1]);
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let step = span / (axis.len().max(2) - 1) as f64;
    if x < lo - 0.5 * step || x > hi + 0.5 * step {
        return None;
    }
    let i = axis.partition_point(|&a| a < x);
    match i {
        0 => Some(0),
        i if i == axis.len() => Some(i - 1),
        i if (x - axis[i - 1]) <= (axis[i] - x) => Some(i - 1),
        i => Some(i),
    }
}

/// Bisection along rays from the origin: on each ray, the first pair of neighbouring ray
/// points whose nearest grid points differ in outcome brackets the crossing; simulations at
/// both ends confirm it, and `opts.bisections` more halve it.
fn refine_boundary(
    vary: &[(Perturbation, Vec<f64>)],
    points: &[BasinPoint],
    opts: &BasinOptions,
    run: &(dyn Fn(&[f64]) -> Result<Outcome, BikeError> + Sync),
    stopped: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<BoundaryPoint>, BikeError> {
    let axes: Vec<&[f64]> = vary.iter().map(|(_, v)| v.as_slice()).collect();
    let outcome_at = |x: &[f64]| -> Option<bool> {
        let idx: Option<Vec<usize>> = axes.iter().zip(x).map(|(a, &v)| nearest(a, v)).collect();
        let idx = idx?;
        let flat = match idx.as_slice() {
            [i] => *i,
            [i, j] => i * axes[1].len() + j,
            _ => return None,
        };
        Some(points[flat].outcome.recovered)
    };
    // Ray directions: the half-widths of the grid on each side of the origin, scaled.
    let reach = |a: &[f64], sign: f64| -> f64 {
        if sign > 0.0 {
            a[a.len() - 1].max(0.0)
        } else {
            (-a[0]).max(0.0)
        }
    };
    let directions: Vec<Vec<f64>> = match axes.as_slice() {
        [a] => vec![vec![reach(a, 1.0)], vec![-reach(a, -1.0)]],
        [a, b] => (0..opts.rays)
            .map(|k| {
                let th = 2.0 * std::f64::consts::PI * k as f64 / opts.rays as f64;
                let (c, s) = (th.cos(), th.sin());
                vec![c * reach(a, c.signum()), s * reach(b, s.signum())]
            })
            .collect(),
        _ => Vec::new(),
    };
    let steps = axes.iter().map(|a| a.len()).max().unwrap_or(2).max(2) * 2;
    let rays: Vec<Option<Result<BoundaryPoint, BikeError>>> = directions
        .into_par_iter()
        .filter(|d| d.iter().any(|x| *x != 0.0))
        .map(|d| {
            let at = |r: f64| -> Vec<f64> { d.iter().map(|x| r * x).collect() };
            // Walk outward over the grid's outcomes to the first change.
            let mut previous: Option<(f64, bool)> = None;
            let mut bracket = None;
            for k in 0..=steps {
                let r = k as f64 / steps as f64;
                let Some(now) = (if k == 0 {
                    Some(true)
                } else {
                    outcome_at(&at(r))
                }) else {
                    break;
                };
                if let Some((r0, was)) = previous {
                    if was && !now {
                        bracket = Some((r0, r));
                        break;
                    }
                }
                previous = Some((r, now));
            }
            let (mut lo, mut hi) = bracket?;
            if stopped() {
                return None;
            }
            // Confirm the bracket by simulation: the ray's points lie up to half a cell from
            // the grid points that suggested it, so move an end that disagrees (inward for the
            // recovering one, outward for the other) a few times before giving the ray up.
            let recovers = |r: f64| run(&at(r)).map(|o| o.recovered);
            let width = hi - lo;
            let mut tries = 0;
            loop {
                match (recovers(lo), recovers(hi)) {
                    (Ok(true), Ok(false)) => break,
                    (Err(e), _) | (_, Err(e)) => return Some(Err(e)),
                    (Ok(inside), Ok(_)) if tries < 4 => {
                        if !inside {
                            lo = (lo - width).max(0.0);
                        } else {
                            hi = (hi + width).min(1.0);
                        }
                        tries += 1;
                    }
                    _ => return None,
                }
            }
            for _ in 0..opts.bisections {
                if stopped() {
                    return None;
                }
                let mid = 0.5 * (lo + hi);
                match recovers(mid) {
                    Ok(true) => lo = mid,
                    Ok(false) => hi = mid,
                    Err(e) => return Some(Err(e)),
                }
            }
            Some(Ok(BoundaryPoint {
                values: at(0.5 * (lo + hi)),
                inside: at(lo),
                outside: at(hi),
            }))
        })
        .collect();
    rays.into_iter().flatten().collect()
}

/// The disturbance tolerance against speed: at each forward speed (m/s) the largest value
/// of `perturbation` in `(0, max]` (rad or rad/s, its sign the direction) from which the
/// bicycle recovers, by bisection to `max / 2^bisections`. Returns, per speed, the bracket
/// `(largest recovering, smallest failing)`; the second is `None` where even `max` recovers,
/// the first is 0 where nothing tried recovers.
pub fn disturbance_tolerance(
    model: &NonlinearModel,
    speeds: &[f64],
    perturbation: Perturbation,
    max: f64,
    opts: &BasinOptions,
    cancel: Option<&AtomicBool>,
) -> Result<Vec<(f64, Option<f64>)>, BikeError> {
    controlled_disturbance_tolerance(model, speeds, perturbation, max, opts, None, cancel)
}

/// [`disturbance_tolerance`] of the bicycle under balance `feedback` (hands free with
/// `None`): the speed is held only by the bicycle's inertia, and a settled motion counts as
/// recovered where the closed loop `A - B K(v)` of the linear model is stable.
pub fn controlled_disturbance_tolerance(
    model: &NonlinearModel,
    speeds: &[f64],
    perturbation: Perturbation,
    max: f64,
    opts: &BasinOptions,
    feedback: Option<&Feedback>,
    cancel: Option<&AtomicBool>,
) -> Result<Vec<(f64, Option<f64>)>, BikeError> {
    opts.validate()?;
    if let Some(f) = feedback {
        Inputs {
            feedback: Some(f.clone()),
            ..Default::default()
        }
        .validate()?;
    }
    if speeds.is_empty() || speeds.len() > 100_000 {
        return Err(InputError::InvalidSpeedGrid {
            reason: format!("need 1 to 100000 speeds, got {}", speeds.len()),
        }
        .into());
    }
    if let Some(v) = speeds.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return Err(InputError::InvalidSpeed { speed: *v }.into());
    }
    if !(max.is_finite() && max != 0.0) {
        return Err(InputError::InvalidOption {
            reason: format!("the largest perturbation must be finite and nonzero, got {max}"),
        }
        .into());
    }
    let linear = model.straight_running_linear(Handlebar::Forward)?;
    speeds
        .par_iter()
        .map(|&v| {
            let recovers = |x: f64| {
                model
                    .perturbed_run_with(v, &[(perturbation, x)], opts, cancel, &linear, feedback)
                    .map(|o| o.recovered)
            };
            if recovers(max)? {
                return Ok((max, None));
            }
            let (mut lo, mut hi) = (0.0, max);
            for _ in 0..opts.bisections {
                let mid = 0.5 * (lo + hi);
                if recovers(mid)? {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            Ok((lo, Some(hi)))
        })
        .collect()
}
