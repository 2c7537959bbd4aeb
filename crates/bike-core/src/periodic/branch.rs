//! A branch of periodic orbits by pseudo-arclength continuation (Keller's method) through
//! folds in energy, from the Hopf point or from a given orbit, with its notable points and
//! the reason it ends.

use super::branch_points::{BranchPoint, BranchPointKind, Step, stability_point};
use super::collocation::{EnergyScale, Problem, check_collocation};
use super::levels::{LevelsEnd, NaturalBranch, interpolate};
use super::mesh::remesh;
use super::orbit::{CollocationOptions, PeriodicOrbit};
use crate::dynamics::NonlinearModel;
use crate::error::{BikeError, InputError, StateError};
use crate::hopf::HopfPoint;
use crate::kinematics::Handlebar;
use nalgebra::DVector;
use serde::Serialize;

/// Options of the pseudo-arclength continuation of a branch of orbits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchOptions {
    /// Most orbits on the branch.
    pub max_orbits: usize,
    /// First arclength step, and the speed step of the two orbits that start the branch from
    /// the Hopf point, m/s (the arclength is measured in m/s, see [`NonlinearModel::orbit_branch`]).
    pub step: f64,
    /// Smallest arclength step: the branch ends with [`BranchEnd::StepTooSmall`] below it.
    pub min_step: f64,
    /// Largest arclength step.
    pub max_step: f64,
    /// The branch ends with [`BranchEnd::PeriodDiverges`] where the period exceeds this many
    /// times the reference period: the Hopf point's, or the given orbit's for
    /// [`NonlinearModel::orbit_branch_from`].
    pub max_period_ratio: f64,
    /// The mesh and Newton's method.
    pub collocation: CollocationOptions,
    /// Locate the notable points on the branch (each costs a few corrector solves), or
    /// report them midway between the two orbits they lie between.
    pub locate_points: bool,
}

impl Default for BranchOptions {
    fn default() -> Self {
        BranchOptions {
            max_orbits: 60,
            step: 0.02,
            min_step: 1e-4,
            max_step: 0.1,
            max_period_ratio: 10.0,
            collocation: CollocationOptions::default(),
            locate_points: true,
        }
    }
}

impl BranchOptions {
    /// `max_orbits` orbits from a first step `step` (m/s) on the mesh `collocation`, the
    /// other options their defaults, widened to admit `step`.
    pub fn new(max_orbits: usize, step: f64, collocation: CollocationOptions) -> Self {
        let defaults = BranchOptions::default();
        BranchOptions {
            max_orbits,
            step,
            min_step: defaults.min_step.min(step),
            max_step: defaults.max_step.max(step),
            collocation,
            ..defaults
        }
    }
}

/// Why a branch of orbits ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BranchEnd {
    /// The most orbits were reached.
    MaxOrbits,
    /// The continuation step fell below its minimum (Newton's method failed at every
    /// smaller step).
    StepTooSmall,
    /// The period grew beyond [`BranchOptions::max_period_ratio`] times the reference period.
    PeriodDiverges,
    /// The motion left the configurations where both wheels touch the ground.
    NoContact,
    /// The lean amplitude reached a right angle: the bicycle lies on the ground.
    FlatLimit,
    /// The mean forward speed reached zero.
    Standstill,
    /// Newton's method found no orbit on the next energy level (continuation in energy,
    /// [`NonlinearModel::weave_orbit_levels`]): past a fold in energy the levels hold no orbit
    /// nearby; continuation by pseudo-arclength goes round folds.
    NoConvergence,
}

impl BranchEnd {
    /// The kebab-case name, as serialized (`max-orbits`, …).
    pub fn as_str(&self) -> &'static str {
        match self {
            BranchEnd::MaxOrbits => "max-orbits",
            BranchEnd::StepTooSmall => "step-too-small",
            BranchEnd::PeriodDiverges => "period-diverges",
            BranchEnd::NoContact => "no-contact",
            BranchEnd::FlatLimit => "flat-limit",
            BranchEnd::Standstill => "standstill",
            BranchEnd::NoConvergence => "no-convergence",
        }
    }
}

/// In words, for people (the serialized name without its hyphens).
impl std::fmt::Display for BranchEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.as_str().replace('-', " "))
    }
}

/// A branch of periodic orbits by pseudo-arclength continuation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrbitBranch {
    /// The orbits in order along the branch.
    pub orbits: Vec<PeriodicOrbit>,
    /// Energy folds and changes of stability, in order along the branch.
    pub points: Vec<BranchPoint>,
    /// Why the branch ends.
    pub end: BranchEnd,
}

/// Refuse branch options the continuation cannot use.
pub(super) fn check_branch_options(opts: &BranchOptions) -> Result<(), BikeError> {
    let valid = (2..=10_000).contains(&opts.max_orbits)
        && opts.min_step.is_finite()
        && opts.min_step > 0.0
        && opts.min_step <= opts.step
        && opts.step <= opts.max_step
        && opts.max_step.is_finite()
        && opts.max_period_ratio > 1.0;
    if !valid {
        return Err(InputError::InvalidOption {
            reason: format!(
                "need 2 to 10000 orbits, 0 < min_step <= step <= max_step and a period ratio \
                 above 1, got {} orbits, steps {} <= {} <= {}, ratio {}",
                opts.max_orbits, opts.min_step, opts.step, opts.max_step, opts.max_period_ratio
            ),
        }
        .into());
    }
    Ok(())
}

/// Which way along the energy a branch through a given orbit goes first
/// ([`NonlinearModel::orbit_branch_from`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnergyDirection {
    /// Towards higher energy.
    Up,
    /// Towards lower energy.
    Down,
}

crate::named!(EnergyDirection, "direction", [Up => "up", Down => "down"]);

/// How a branch of orbits from the Hopf point is followed: on energy levels a step apart
/// ([`NonlinearModel::weave_orbits`], which stops at a fold in energy), or by
/// pseudo-arclength ([`NonlinearModel::orbit_branch`], round folds, with the notable points
/// and the end).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Continuation {
    /// On energy levels a step apart.
    #[default]
    Energy,
    /// By pseudo-arclength.
    Arclength,
}

crate::named!(Continuation, "continuation", [Energy => "energy", Arclength => "arclength"]);

impl NonlinearModel {
    /// [`NonlinearModel::weave_orbits`] as a branch that says how it ended: `max-orbits`
    /// when all `count` were found, `standstill` where the next level's speed would be zero
    /// or less, `no-convergence` where Newton's method found no orbit on the next level
    /// (typically just past a fold in energy, where the levels beyond hold no orbit nearby:
    /// continuation by pseudo-arclength, [`NonlinearModel::orbit_branch`], goes round it).
    /// It lists no notable points.
    pub fn weave_orbit_levels(
        &self,
        hopf: &HopfPoint,
        count: usize,
        step: f64,
        opts: &CollocationOptions,
    ) -> Result<OrbitBranch, BikeError> {
        let ((orbits, _, _), end) = self.natural_branch(hopf, count, step, opts)?;
        Ok(OrbitBranch {
            orbits,
            points: Vec::new(),
            end: match end {
                LevelsEnd::AllFound => BranchEnd::MaxOrbits,
                LevelsEnd::Standstill => BranchEnd::Standstill,
                LevelsEnd::NoConvergence => BranchEnd::NoConvergence,
            },
        })
    }

    /// The branch of periodic weave motions born at the Hopf point `hopf`, followed by
    /// pseudo-arclength continuation (Keller's method) through folds in energy, with its
    /// notable points and the reason it ends.
    ///
    /// Two orbits on the levels of straight running at `step` and `2 step` m/s from the
    /// weave speed start it ([`NonlinearModel::weave_orbits`]); then the energy joins the
    /// unknowns and each orbit solves the collocation system plus `⟨z − z_k, t_k⟩_W = Δs`,
    /// with `t_k` the unit secant through the last two solutions. The norm `W` measures the
    /// branch in m/s: the energy by `dE/dv` of straight running at the weave speed, the rear
    /// wheel rate by `rR`, lean, steer and their rates in rad and rad/s as a mean square over
    /// the nodes, the period in s. The step grows by 1.5 after an easy corrector (at most 4
    /// iterations), shrinks by 0.7 after a slow one (more than 6) and halves after a failed
    /// one.
    ///
    /// Notable points: an energy fold where the energy component of the secant changes
    /// sign; a change of stability where the number of non-trivial Floquet multipliers
    /// outside the unit circle changes, classified by the crossing multiplier (+1 cyclic
    /// fold, −1 period doubling, complex pair torus).
    pub fn orbit_branch(
        &self,
        hopf: &HopfPoint,
        opts: &BranchOptions,
    ) -> Result<OrbitBranch, BikeError> {
        check_branch_options(opts)?;
        let ((orbits, solutions, mesh), _) =
            self.natural_branch(hopf, 2, opts.step, &opts.collocation)?;
        if orbits.len() < 2 {
            return Ok(OrbitBranch {
                orbits,
                points: Vec::new(),
                end: BranchEnd::StepTooSmall,
            });
        }
        let scale = EnergyScale::new(self, hopf.speed, hopf.handlebar)?;
        self.continue_branch(
            hopf.handlebar,
            hopf.period,
            &scale,
            (orbits, solutions, mesh),
            opts,
        )
    }

    /// The branch of periodic orbits through an approximate orbit given by one period of
    /// samples: `states` (`[lean, steer, lean_rate, steer_rate, rear_wheel_rate]`, rad,
    /// rad/s) at `times` (s, increasing from 0 and below `period`, s), for example the
    /// `times`, `states` and `period` of a [`PeriodicOrbit`] from
    /// [`NonlinearModel::orbit_from_samples`] or of another branch. The orbit is converged
    /// on the mesh of `opts` at the mean energy of the samples, then followed by
    /// pseudo-arclength continuation as in [`NonlinearModel::orbit_branch`], towards higher
    /// or lower energy first as `direction` says. `handlebar` says which straight running
    /// the steer amplitude is measured from. The second orbit lies `step` m/s of straight
    /// running away in energy (`dE/dv` of straight running at the samples' mean speed
    /// `-rR · rear_wheel_rate`); the branch ends with [`BranchEnd::PeriodDiverges`] where the
    /// period exceeds [`BranchOptions::max_period_ratio`] times the first orbit's.
    pub fn orbit_branch_from(
        &self,
        times: &[f64],
        states: &[[f64; 5]],
        period: f64,
        handlebar: Handlebar,
        direction: EnergyDirection,
        opts: &BranchOptions,
    ) -> Result<OrbitBranch, BikeError> {
        check_branch_options(opts)?;
        check_collocation(&opts.collocation)?;
        let valid = period.is_finite()
            && period > 0.0
            && states.len() == times.len()
            && states.len() >= 4
            && states.iter().flatten().all(|x| x.is_finite())
            && times.first() == Some(&0.0)
            && times.windows(2).all(|w| w[1] > w[0])
            && times.last().is_some_and(|t| *t < period);
        if !valid {
            return Err(InputError::InvalidOption {
                reason: format!(
                    "the orbit to continue needs a positive period and at least 4 finite \
                     states at times increasing from 0 to below the period; got period \
                     {period}, {} times and {} states",
                    times.len(),
                    states.len()
                ),
            }
            .into());
        }
        let steer0 = handlebar.steer();
        let pitch0 = crate::kinematics::pitch(self.geometry(), 0.0, steer0, 0.0)?;
        let rr = self.parameters().rR;
        let speed = -rr * states.iter().map(|x| x[4]).sum::<f64>() / states.len() as f64;
        let scale = EnergyScale::new(self, speed, handlebar)?;
        let mut problem = Problem::new(self, opts.collocation, 0.0, pitch0);
        for x in states {
            problem.energy += problem.energy_at(x)? / states.len() as f64;
        }
        let nodes = problem.nodes();
        // The guess at the nodes: the samples, linearly interpolated round the period.
        let mut z = DVector::zeros(5 * nodes + 2);
        for g in 0..nodes {
            let x = interpolate(
                times,
                states,
                period * g as f64 / nodes as f64,
                Some(period),
            );
            z.rows_mut(5 * g, 5).copy_from_slice(&x);
        }
        z[5 * nodes] = period;
        let (z0, iterations) = problem.solve_adaptive(z)?;
        let first = problem.orbit(&z0, iterations, steer0)?;
        let sign = match direction {
            EnergyDirection::Up => 1.0,
            EnergyDirection::Down => -1.0,
        };
        problem.energy = first.energy + sign * scale.de_dv.abs() * opts.step;
        let (z1, iterations) = problem.solve(z0.clone())?;
        let second = problem.orbit(&z1, iterations, steer0)?;
        let period = first.period;
        self.continue_branch(
            handlebar,
            period,
            &scale,
            (vec![first, second], vec![z0, z1], problem.mesh.clone()),
            opts,
        )
    }

    /// Pseudo-arclength continuation from the last two orbits of `start` (the orbits, their
    /// collocation solutions and the mesh these are on), as [`NonlinearModel::orbit_branch`]
    /// describes; `period` is the reference of [`BranchOptions::max_period_ratio`]. The mesh
    /// adapts to each orbit found, the continuation's vectors carried onto it.
    fn continue_branch(
        &self,
        handlebar: Handlebar,
        period: f64,
        scale: &EnergyScale,
        start: NaturalBranch,
        opts: &BranchOptions,
    ) -> Result<OrbitBranch, BikeError> {
        let (mut orbits, solutions, mesh) = start;
        let mut points = Vec::new();
        let steer0 = handlebar.steer();
        let pitch0 = crate::kinematics::pitch(self.geometry(), 0.0, steer0, 0.0)?;
        let mut problem = Problem::new(self, opts.collocation, 0.0, pitch0).with_mesh(&mesh);
        let nodes = problem.nodes();
        let size = 5 * nodes + 3;
        let EnergyScale { reference, de_dv } = *scale;
        // Changes of stability among the orbits given (from the Hopf point there are none).
        for k in 1..orbits.len() {
            points.extend(stability_point(&orbits[k - 1], &orbits[k], k));
        }
        let rr = self.parameters().rR;
        let node_weight = 1.0 / (nodes as f64).sqrt();
        let weights = DVector::from_fn(size, |i, _| {
            if i < 5 * nodes {
                node_weight * if i % 5 == 4 { rr } else { 1.0 }
            } else if i == 5 * nodes {
                1.0
            } else if i == 5 * nodes + 1 {
                0.0
            } else {
                1.0
            }
        });
        let norm = |d: &DVector<f64>| d.component_mul(&weights).norm();
        let extend = |z: &DVector<f64>, energy: f64| {
            let mut e = DVector::zeros(size);
            e.rows_mut(0, size - 1).copy_from(z);
            e[size - 1] = (energy - reference) / de_dv;
            e
        };
        let n = orbits.len();
        let mut last = extend(&solutions[n - 1], orbits[n - 1].energy);
        let secant = &last - extend(&solutions[n - 2], orbits[n - 2].energy);
        let mut tangent = &secant / norm(&secant);
        let mut ds = opts.step;
        let mut end = BranchEnd::MaxOrbits;
        let mut last_error: Option<BikeError> = None;
        while orbits.len() < opts.max_orbits {
            if ds < opts.min_step {
                end = match last_error {
                    Some(BikeError::State(StateError::NoContact { .. })) => BranchEnd::NoContact,
                    _ => BranchEnd::StepTooSmall,
                };
                break;
            }
            // The arclength row weighs the tangent by W².
            let row = tangent.component_mul(&weights).component_mul(&weights);
            let system = |z: &DVector<f64>| problem.arclength_system(z, scale, &row, &last, ds);
            let predicted = &last + &tangent * ds;
            let (z, iterations) =
                match problem.newton(predicted, opts.collocation.tolerance, system) {
                    Ok(solution) => solution,
                    Err(e) => {
                        last_error = Some(e);
                        ds *= 0.5;
                        continue;
                    }
                };
            let orbit = problem.arclength_orbit(&z, scale, iterations, steer0)?;
            let secant = &z - &last;
            let next = &secant / norm(&secant);
            let before = orbits.last().expect("two orbits");
            let mut found = Vec::new();
            if next[size - 1] * tangent[size - 1] < 0.0 {
                found.push(BranchPoint::midway(
                    BranchPointKind::EnergyFold,
                    before,
                    &orbit,
                    orbits.len(),
                    None,
                ));
            }
            found.extend(stability_point(before, &orbit, orbits.len()));
            if opts.locate_points {
                let step = Step {
                    problem: &problem,
                    scale,
                    row: &row,
                    last: &last,
                    next: &z,
                    ds,
                    steer0,
                };
                for point in &mut found {
                    // Where the search fails the point stays midway.
                    if let Ok(Some(at)) = step.locate(point.kind, before, &orbit) {
                        point.place_at(&at);
                    }
                }
            }
            points.extend(found);
            let stop = if orbit.period > opts.max_period_ratio * period {
                Some(BranchEnd::PeriodDiverges)
            } else if orbit.lean_amplitude >= std::f64::consts::FRAC_PI_2 {
                Some(BranchEnd::FlatLimit)
            } else if orbit.mean_speed <= 0.0 {
                Some(BranchEnd::Standstill)
            } else {
                None
            };
            orbits.push(orbit);
            last = z;
            tangent = next;
            last_error = None;
            // The mesh adapted to the orbit just found, the branch's vectors carried onto it.
            if let Some(new) = problem.adapted_mesh(&last.rows(0, size - 1).into_owned()) {
                let m = opts.collocation.degree;
                last = remesh(&problem.mesh, &new, m, &last);
                let carried = remesh(&problem.mesh, &new, m, &tangent);
                tangent = &carried / norm(&carried);
                problem.mesh = new;
            }
            if iterations <= 4 {
                ds = (ds * 1.5).min(opts.max_step);
            } else if iterations > 6 {
                ds *= 0.7;
            }
            if let Some(reason) = stop {
                end = reason;
                break;
            }
        }
        Ok(OrbitBranch {
            orbits,
            points,
            end,
        })
    }
}
