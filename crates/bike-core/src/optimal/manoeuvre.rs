//! The manoeuvres of the steer-controlled bicycle: the lane change and the following of a
//! given path, with their objectives, weights, inputs and bounds, and their nodes as a
//! trajectory for files and plots.

use super::path::{Path, PathTracking};
use super::problem::{Collocation, Problem, Solution, SolverOptions};
use super::steer_controlled::SteerControlled;
use super::system::{ControlSystem, NoRunningCost};
use super::transcription::solve_with;
use crate::dynamics::NonlinearModel;
use crate::error::{BikeError, InputError};

/// What a manoeuvre minimizes, each with its weights' defaults (see [`Manoeuvre::new`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ManoeuvreObjective {
    /// The steer effort `∫ T_delta² dt`.
    Effort,
    /// The squared distance to the path, `∫ d² dt`.
    Tracking,
    /// The duration, with the drive torque as a second input.
    Time,
}

crate::named!(ManoeuvreObjective, "objective", [Effort => "effort", Tracking => "tracking", Time => "time"]);

/// What a user may set on a manoeuvre beyond its objective's defaults, as the shells take it
/// (`--effort-weight`, `max_lean=…`): each `None` keeps the objective's default
/// ([`Manoeuvre::configured`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ManoeuvreSettings {
    /// Weight of `∫ T_delta² dt`, per N² m² s.
    pub effort_weight: Option<f64>,
    /// Weight of `∫ d² dt` to the path, per m² s.
    pub tracking_weight: Option<f64>,
    /// Weight of the duration, per s (positive frees the duration).
    pub time_weight: Option<f64>,
    /// Add the drive torque on the rear wheel as an input (the time objective always has it).
    pub drive: bool,
    /// Bound on |steer torque|, N m.
    pub max_steer_torque: Option<f64>,
    /// Bound on |drive torque|, N m.
    pub max_drive_torque: Option<f64>,
    /// Bound on |lean|, rad.
    pub max_lean: Option<f64>,
    /// The collocation rule.
    pub collocation: Collocation,
}

/// The weights, inputs and bounds of a manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Manoeuvre {
    /// Forward speed at the start, m/s.
    pub speed: f64,
    /// Collocation nodes (at least 10).
    pub nodes: usize,
    /// Weight of `∫ T_delta² dt`, per N² m² s.
    pub effort_weight: f64,
    /// Weight of `∫ T_d² dt` with the drive, per N² m² s.
    pub drive_effort_weight: f64,
    /// Weight of `∫ d² dt`, the squared distance of the rear contact to the path, per m² s.
    pub tracking_weight: f64,
    /// Weight of the duration, per s; positive makes the duration free (the manoeuvre must
    /// then end at a given place).
    pub time_weight: f64,
    /// Whether the drive torque on the rear wheel is an input.
    pub drive: bool,
    /// Bound on |T_delta|, N m (`∞`: none).
    pub max_steer_torque: f64,
    /// Bound on |T_d|, N m (`∞`: none).
    pub max_drive_torque: f64,
    /// Bound on |lean|, rad (`∞`: none).
    pub max_lean: f64,
    /// The collocation rule.
    pub collocation: Collocation,
}

impl Manoeuvre {
    /// The defaults of `objective` at `speed` (m/s) on `nodes` nodes:
    /// - effort: effort weight 1, nothing else, no bounds;
    /// - tracking: tracking weight 1 and effort weight 1e-2 (without an effort term the
    ///   torque at the nodes is all but undetermined and Newton's method stalls), no bounds;
    /// - time: time weight 1, the drive torque as an input with effort weight 1e-4, the
    ///   steer effort weight 1e-2, both torques bounded by 10 N m (without bounds the least
    ///   time is zero).
    pub fn new(objective: ManoeuvreObjective, speed: f64, nodes: usize) -> Manoeuvre {
        let base = Manoeuvre {
            speed,
            nodes,
            effort_weight: 1.0,
            drive_effort_weight: 1.0,
            tracking_weight: 0.0,
            time_weight: 0.0,
            drive: false,
            max_steer_torque: f64::INFINITY,
            max_drive_torque: f64::INFINITY,
            max_lean: f64::INFINITY,
            collocation: Collocation::Trapezoidal,
        };
        match objective {
            ManoeuvreObjective::Effort => base,
            ManoeuvreObjective::Tracking => Manoeuvre {
                effort_weight: 1e-2,
                tracking_weight: 1.0,
                ..base
            },
            ManoeuvreObjective::Time => Manoeuvre {
                effort_weight: 1e-2,
                drive_effort_weight: 1e-4,
                time_weight: 1.0,
                drive: true,
                max_steer_torque: 10.0,
                max_drive_torque: 10.0,
                ..base
            },
        }
    }

    /// The defaults of [`new`](Self::new) for following a path
    /// ([`path_following`]): the path enters through the tracking term, so its weight is 1
    /// under every objective (the effort's and time's defaults have none).
    pub fn following(objective: ManoeuvreObjective, speed: f64, nodes: usize) -> Manoeuvre {
        let m = Manoeuvre::new(objective, speed, nodes);
        Manoeuvre {
            tracking_weight: m.tracking_weight.max(1.0),
            ..m
        }
    }

    /// The manoeuvre of `objective` at `speed` (m/s) on `nodes` nodes ([`new`](Self::new),
    /// or [`following`](Self::following) a path when `following`), with what `settings` sets
    /// in place of the defaults; the drive is added when either asks for it.
    ///
    /// ```
    /// use bike_core::optimal::{Manoeuvre, ManoeuvreObjective, ManoeuvreSettings};
    /// let settings = ManoeuvreSettings { max_lean: Some(0.3), ..Default::default() };
    /// let m = Manoeuvre::configured(ManoeuvreObjective::Effort, 5.0, 60, false, &settings);
    /// assert_eq!(m.max_lean, 0.3);
    /// assert_eq!(m.effort_weight, Manoeuvre::new(ManoeuvreObjective::Effort, 5.0, 60).effort_weight);
    /// ```
    pub fn configured(
        objective: ManoeuvreObjective,
        speed: f64,
        nodes: usize,
        following: bool,
        settings: &ManoeuvreSettings,
    ) -> Manoeuvre {
        let mut m = if following {
            Manoeuvre::following(objective, speed, nodes)
        } else {
            Manoeuvre::new(objective, speed, nodes)
        };
        let s = settings;
        m.effort_weight = s.effort_weight.unwrap_or(m.effort_weight);
        m.tracking_weight = s.tracking_weight.unwrap_or(m.tracking_weight);
        m.time_weight = s.time_weight.unwrap_or(m.time_weight);
        m.drive |= s.drive;
        m.max_steer_torque = s.max_steer_torque.unwrap_or(m.max_steer_torque);
        m.max_drive_torque = s.max_drive_torque.unwrap_or(m.max_drive_torque);
        m.max_lean = s.max_lean.unwrap_or(m.max_lean);
        m.collocation = s.collocation;
        m
    }

    fn validate(&self) -> Result<(), InputError> {
        let bad = |reason: String| Err(InputError::InvalidOption { reason });
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return Err(InputError::InvalidSpeed { speed: self.speed });
        }
        for (name, w) in [
            ("effort", self.effort_weight),
            ("drive effort", self.drive_effort_weight),
            ("tracking", self.tracking_weight),
            ("time", self.time_weight),
        ] {
            if !(w.is_finite() && w >= 0.0) {
                return bad(format!("the {name} weight must be non-negative, got {w}"));
            }
        }
        if self.effort_weight + self.tracking_weight + self.time_weight == 0.0 {
            return bad(
                "at least one of the effort, tracking and time weights must be positive".into(),
            );
        }
        for (name, b) in [
            ("steer torque", self.max_steer_torque),
            ("drive torque", self.max_drive_torque),
            ("lean", self.max_lean),
        ] {
            if b.is_nan() || b <= 0.0 {
                return bad(format!(
                    "infeasible bound: the largest |{name}| must be positive, got {b}"
                ));
            }
        }
        Ok(())
    }

    /// The node variables' bounds (empty when there are none).
    fn bounds(&self, system: &SteerControlled, path_length: Option<f64>) -> (Vec<f64>, Vec<f64>) {
        let inf = f64::INFINITY;
        let mut hi = vec![inf, inf, inf, self.max_lean, inf, inf, inf, inf];
        hi.push(self.max_steer_torque);
        if system.drive {
            hi.push(self.max_drive_torque);
        }
        let mut lo: Vec<f64> = hi.iter().map(|h| -h).collect();
        if let Some(l) = path_length {
            lo.push(0.0);
            hi.push(l);
        }
        if lo.iter().chain(&hi).all(|b| b.is_infinite()) {
            return (Vec::new(), Vec::new());
        }
        (lo, hi)
    }
}

/// The lane change with the least steer effort: from upright straight running at `speed`
/// (m/s) along x to upright straight running shifted `shift` (m, positive right) after
/// `length` (m) of travel (duration `length / speed`), on `nodes` nodes. The final x and
/// speed are free. See [`lane_change_with`] for the other objectives.
///
/// ```
/// use bike_core::optimal::{SolverOptions, lane_change};
/// use bike_core::{NonlinearModel, Parameters};
/// let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
/// let s = lane_change(&bike, 5.0, 1.0, 18.0, 40, &SolverOptions::default()).unwrap();
/// assert!(s.converged() && s.stationarity < 1e-8);
/// assert!((s.states[39][1] - 1.0).abs() < 1e-9);
/// ```
pub fn lane_change(
    model: &NonlinearModel,
    speed: f64,
    shift: f64,
    length: f64,
    nodes: usize,
    opts: &SolverOptions,
) -> Result<Solution, BikeError> {
    let m = Manoeuvre::new(ManoeuvreObjective::Effort, speed, nodes);
    lane_change_with(model, shift, length, &m, opts)
}

/// The lane change of [`lane_change`] under the weights, inputs and bounds of `m`. The
/// tracked path is the quintic smooth step `y = shift (10 σ³ - 15 σ⁴ + 6 σ⁵)`,
/// `σ = x / length`, continued straight for a fifth of the length. With a time weight the
/// duration is free (between a fifth and five times `length / speed`) and the manoeuvre ends
/// at `x = length`.
pub fn lane_change_with(
    model: &NonlinearModel,
    shift: f64,
    length: f64,
    m: &Manoeuvre,
    opts: &SolverOptions,
) -> Result<Solution, BikeError> {
    m.validate()?;
    if !(shift.is_finite() && length.is_finite() && length > 0.0) {
        return Err(InputError::InvalidOption {
            reason: format!(
                "the shift must be finite and the length positive, got {shift} m and {length} m"
            ),
        }
        .into());
    }
    let reference = (m.tracking_weight > 0.0).then(|| {
        let count = 121;
        let points: Vec<(f64, f64)> = (0..count)
            .map(|k| {
                let x = 1.2 * length * k as f64 / (count - 1) as f64;
                let s = (x / length).min(1.0);
                (x, shift * s * s * s * (10.0 - 15.0 * s + 6.0 * s * s))
            })
            .collect();
        Path::new(&points)
    });
    let reference = reference.transpose()?;
    let terminal = lane_change_terminal(shift, length, m);
    let guess = |k| lane_change_guess(shift, length, m.nodes, k);
    solve_on(
        model,
        m,
        length,
        (0.0, 0.0, 0.0),
        terminal,
        reference.as_ref(),
        guess,
        opts,
    )
}

/// The lane change's final conditions: upright and straight at `shift`, and at `x = length`
/// when the duration is free.
fn lane_change_terminal(shift: f64, length: f64, m: &Manoeuvre) -> Vec<Option<f64>> {
    let mut terminal = vec![
        None,
        Some(shift),
        Some(0.0),
        Some(0.0),
        Some(0.0),
        Some(0.0),
        Some(0.0),
        None,
    ];
    if m.time_weight > 0.0 {
        terminal[0] = Some(length);
    }
    terminal
}

/// The lane change's starting guess at node `k` of `nodes`: `(x, y, yaw)` on the straight
/// line to the end.
fn lane_change_guess(shift: f64, length: f64, nodes: usize, k: usize) -> (f64, f64, f64) {
    let s = k as f64 / (nodes.max(2) - 1) as f64;
    (length * s, shift * s, 0.0)
}

/// The collocation program of [`lane_change_with`] without a tracked path (the tracking
/// weight must be zero): the system and the problem [`solve`](super::solve) takes, for
/// external solvers through [`Nlp`](super::Nlp).
pub fn lane_change_problem<'a>(
    model: &'a NonlinearModel,
    shift: f64,
    length: f64,
    m: &Manoeuvre,
) -> Result<(SteerControlled<'a>, Problem), BikeError> {
    m.validate()?;
    if m.tracking_weight > 0.0 {
        return Err(InputError::InvalidOption {
            reason: "the lane change's program without a path needs a zero tracking weight".into(),
        }
        .into());
    }
    let system = SteerControlled::new(model);
    let system = if m.drive { system.with_drive() } else { system };
    let terminal = lane_change_terminal(shift, length, m);
    let guess = |k| lane_change_guess(shift, length, m.nodes, k);
    let problem = problem_of(
        model,
        m,
        &system,
        length,
        (0.0, 0.0, 0.0),
        terminal,
        None,
        &guess,
    );
    Ok((system, problem))
}

/// Following `path` with the least tracking (and effort) cost of `m`: from upright
/// straight running at `m.speed` (m/s) at the path's start along its heading, for the
/// duration `path.length() / m.speed`; the final state is free. With a positive time weight
/// the duration is free (within 0.2 to 5 times that) and the rear contact ends at the path's
/// end point: the least time along the path (give the drive torque and bounds, as
/// [`Manoeuvre::following`] with [`ManoeuvreObjective::Time`] does). The tracking weight
/// must be positive (the path enters through it alone).
pub fn path_following(
    model: &NonlinearModel,
    path: &Path,
    m: &Manoeuvre,
    opts: &SolverOptions,
) -> Result<Solution, BikeError> {
    m.validate()?;
    if m.tracking_weight <= 0.0 {
        return Err(InputError::InvalidOption {
            reason: "following a path needs a positive tracking weight".into(),
        }
        .into());
    }
    let (x0, y0) = path.point(0.0);
    let yaw0 = path.heading(0.0);
    let length = path.length();
    let mut terminal = vec![None; 8];
    if m.time_weight > 0.0 {
        // The least time to the path's end: the duration is free, the end point fixed.
        let (x1, y1) = path.point(length);
        terminal[0] = Some(x1);
        terminal[1] = Some(y1);
    }
    let nodes = m.nodes;
    let guess = |k: usize| {
        let s = length * k as f64 / (nodes.max(2) - 1) as f64;
        let (x, y) = path.point(s);
        (x, y, path.heading(s))
    };
    let origin = (x0, y0, yaw0);
    solve_on(model, m, length, origin, terminal, Some(path), guess, opts)
}

/// The manoeuvre `m` over `length` (m, at `m.speed`: its duration) from `origin`
/// `(x, y, yaw)`, tracking `path` when given.
#[allow(clippy::too_many_arguments)]
fn solve_on(
    model: &NonlinearModel,
    m: &Manoeuvre,
    length: f64,
    origin: (f64, f64, f64),
    terminal: Vec<Option<f64>>,
    path: Option<&Path>,
    guess: impl Fn(usize) -> (f64, f64, f64),
    opts: &SolverOptions,
) -> Result<Solution, BikeError> {
    let system = SteerControlled::new(model);
    let system = if m.drive { system.with_drive() } else { system };
    match path {
        Some(path) => {
            let system = system.with_path_parameter();
            let problem = problem_of(
                model,
                m,
                &system,
                length,
                origin,
                terminal,
                Some(path),
                &guess,
            );
            let cost = PathTracking {
                path,
                weight: m.tracking_weight,
                parameter: system.input_size() + 7,
            };
            solve_with(&system, &cost, &problem, opts)
        }
        None => {
            let problem = problem_of(model, m, &system, length, origin, terminal, None, &guess);
            solve_with(&system, &NoRunningCost, &problem, opts)
        }
    }
}

/// The collocation problem of a manoeuvre over `length` (m) from `origin` `(x, y, yaw)`.
#[allow(clippy::too_many_arguments)]
fn problem_of(
    model: &NonlinearModel,
    m: &Manoeuvre,
    system: &SteerControlled,
    length: f64,
    origin: (f64, f64, f64),
    terminal: Vec<Option<f64>>,
    path: Option<&Path>,
    guess: &dyn Fn(usize) -> (f64, f64, f64),
) -> Problem {
    let w = -m.speed / model.parameters().rR;
    let nodes = m.nodes;
    let duration = length / m.speed;
    let (lower, upper) = m.bounds(system, path.map(Path::length));
    let inputs = system.input_size();
    let mut weights = vec![m.effort_weight];
    if system.drive {
        weights.push(m.drive_effort_weight);
    }
    if system.path_parameter {
        weights.push(0.0);
    }
    let (x0, y0, yaw0) = origin;
    let initial = [x0, y0, yaw0, 0.0, 0.0, 0.0, 0.0, w].map(Some).to_vec();
    Problem {
        duration,
        free_duration: (m.time_weight > 0.0).then_some((0.2 * duration, 5.0 * duration)),
        nodes,
        initial,
        terminal,
        input_weights: weights,
        time_weight: m.time_weight,
        lower,
        upper,
        collocation: m.collocation,
        guess: Some(
            (0..nodes)
                .map(|k| {
                    let (x, y, yaw) = guess(k);
                    let mut row = vec![x, y, yaw, 0.0, 0.0, 0.0, 0.0, w];
                    row.extend(std::iter::repeat_n(0.0, inputs));
                    if let Some(p) = path {
                        row[8 + inputs - 1] = p.length() * k as f64 / (nodes.max(2) - 1) as f64;
                    }
                    row
                })
                .collect(),
        ),
    }
}

/// The nodes of a [`SteerControlled`] solution as a [`Trajectory`](crate::simulate::Trajectory)
/// (pitch and dependent speeds completed, energy and speed at each node, the steer torque
/// and the drive torque when `drive` as the inputs, no contact forces), for files and plots.
pub fn nodes_trajectory(
    model: &NonlinearModel,
    solution: &Solution,
    drive: bool,
) -> Result<crate::simulate::Trajectory, BikeError> {
    use crate::dynamics::ReducedState;
    use crate::simulate::{SimulationEnd, Trajectory};
    let mut out = Trajectory {
        time: solution.times.clone(),
        q: Vec::new(),
        u: Vec::new(),
        energy: Vec::new(),
        speed: Vec::new(),
        end_reason: SimulationEnd::EndTime,
        end_time: solution.times.last().copied().unwrap_or(0.0),
        steps: 0,
        rejected_steps: 0,
        evaluations: 0,
        work: Vec::new(),
        energy_drift: 0.0,
        max_constraint_residual: 0.0,
        inputs: Vec::new(),
        contact_forces: Vec::new(),
    };
    for (x, u) in solution.states.iter().zip(&solution.inputs) {
        let s = model.state(&ReducedState {
            x: x[0],
            y: x[1],
            yaw: x[2],
            lean: x[3],
            steer: x[4],
            lean_rate: x[5],
            steer_rate: x[6],
            rear_wheel_rate: x[7],
            ..Default::default()
        })?;
        out.energy.push(model.energy(&s));
        out.speed.push(-model.parameters().rR * x[7]);
        out.q.push(s.q);
        out.u.push(s.u);
        out.inputs.push([0.0, u[0], if drive { u[1] } else { 0.0 }]);
        out.work.push([0.0; 3]);
    }
    Ok(out)
}
