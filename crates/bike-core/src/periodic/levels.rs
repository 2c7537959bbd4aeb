//! Orbits on given energy levels: the first ones of the branch born at the Hopf point, on
//! the levels of straight running at speeds a step apart, and the orbit near a simulated
//! motion that has settled onto one.

use super::collocation::{Problem, check_collocation};
use super::mesh::{remesh, uniform_mesh};
use super::orbit::{CollocationOptions, PeriodicOrbit};
use crate::dynamics::NonlinearModel;
use crate::error::{BikeError, InputError, NumericalError};
use crate::hopf::HopfPoint;
use crate::kinematics::Handlebar;
use nalgebra::DVector;

/// Orbits of a branch, their collocation solutions, and the mesh these are on.
pub(super) type NaturalBranch = (Vec<PeriodicOrbit>, Vec<DVector<f64>>, Vec<f64>);

/// How a continuation over energy levels ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum LevelsEnd {
    /// Every orbit asked for was found.
    AllFound,
    /// The next level's speed would be zero or less.
    Standstill,
    /// Newton's method found no orbit on the next level.
    NoConvergence,
}

/// The samples `states` at `times` (increasing, at least two), linearly interpolated at `t`
/// (extrapolated beyond the ends); with `period`, the samples are one period of a periodic
/// motion, and past the last one the interpolation runs to the first at time `period`.
pub(super) fn interpolate(
    times: &[f64],
    states: &[[f64; 5]],
    t: f64,
    period: Option<f64>,
) -> [f64; 5] {
    let i = times.partition_point(|&s| s <= t);
    let (t0, x0, t1, x1) = match period {
        Some(p) if i == times.len() => (times[i - 1], states[i - 1], p, states[0]),
        _ => {
            let i = i.clamp(1, times.len() - 1);
            (times[i - 1], states[i - 1], times[i], states[i])
        }
    };
    let w = (t - t0) / (t1 - t0);
    std::array::from_fn(|k| x0[k] + w * (x1[k] - x0[k]))
}

impl NonlinearModel {
    /// The first `count` periodic weave motions of the branch born at the Hopf point `hopf`
    /// (from [`NonlinearModel::weave_hopf`]), on the energy levels of straight running at
    /// speeds `step`, `2 step`, … m/s away from the weave speed on the side where the
    /// orbits exist (below it when supercritical). The branch ends early where Newton's
    /// method fails; the orbits found are returned ([`NonlinearModel::weave_orbit_levels`]
    /// says how the branch ended).
    pub fn weave_orbits(
        &self,
        hopf: &HopfPoint,
        count: usize,
        step: f64,
        opts: &CollocationOptions,
    ) -> Result<Vec<PeriodicOrbit>, BikeError> {
        Ok(self.natural_branch(hopf, count, step, opts)?.0.0)
    }

    /// [`NonlinearModel::weave_orbits`] with the collocation solutions of the orbits, all on
    /// the last orbit's mesh, and that mesh; and how the branch ended.
    pub(super) fn natural_branch(
        &self,
        hopf: &HopfPoint,
        count: usize,
        step: f64,
        opts: &CollocationOptions,
    ) -> Result<(NaturalBranch, LevelsEnd), BikeError> {
        if !(step.is_finite() && step > 0.0) || count == 0 || count > 10_000 {
            return Err(InputError::InvalidOption {
                reason: format!(
                    "need 1 to 10000 orbits and a positive speed step, got {count} and {step}"
                ),
            }
            .into());
        }
        check_collocation(opts)?;
        let l1 = hopf.first_lyapunov_coefficient;
        if !l1.is_finite() || l1 == 0.0 {
            return Err(NumericalError::NoConvergence {
                what: "branch of periodic orbits (the Hopf point is degenerate)",
                hint: "",
            }
            .into());
        }
        // Supercritical: orbits on the unstable side, which is below the weave speed.
        let side = if l1 < 0.0 { -1.0 } else { 1.0 };
        let steer0 = hopf.handlebar.steer();
        let pitch0 = crate::kinematics::pitch(self.geometry(), 0.0, steer0, 0.0)?;
        let linear = self.straight_running_linear(hopf.handlebar)?;
        let rr = self.parameters().rR;
        let q = hopf.eigenvector;
        let mut orbits: Vec<PeriodicOrbit> = Vec::new();
        let mut solutions: Vec<DVector<f64>> = Vec::new();
        // One number of intervals along the branch; the mesh points move with the orbits
        // (the earlier solutions are carried onto each new mesh for the secant).
        let mut mesh = uniform_mesh(opts.intervals);
        let mut end = LevelsEnd::AllFound;
        for k in 1..=count {
            let speed = hopf.speed + side * step * k as f64;
            if speed <= 0.0 {
                end = LevelsEnd::Standstill;
                break;
            }
            let level = self.straight_running_energy(speed, hopf.handlebar)?;
            let mut problem = Problem::new(self, *opts, level, pitch0).with_mesh(&mesh);
            let nodes = problem.nodes();
            let guess = match solutions.as_slice() {
                [.., a, b] => b * 2.0 - a,
                [b] => b.clone(),
                [] => {
                    let alpha = linear
                        .eigen(speed)?
                        .values
                        .iter()
                        .filter(|l| l.im.abs() > 0.5 * hopf.frequency)
                        .map(|l| l.re)
                        .next()
                        .unwrap_or(0.0);
                    let rho = (-alpha / (hopf.frequency * l1)).max(0.0).sqrt();
                    let mut z = DVector::zeros(5 * nodes + 2);
                    for g in 0..nodes {
                        let angle = 2.0 * std::f64::consts::PI * problem.node_tau(g)
                            - std::f64::consts::FRAC_PI_2;
                        let e = nalgebra::Complex::new(angle.cos(), angle.sin());
                        for c in 0..4 {
                            z[5 * g + c] = 2.0 * rho * (q[c] * e).re;
                        }
                        z[5 * g + 1] += steer0;
                        z[5 * g + 4] = -speed / rr;
                    }
                    z[5 * nodes] = hopf.period;
                    z
                }
            };
            match problem.solve_adaptive(guess) {
                Ok((z, iterations)) => {
                    orbits.push(problem.orbit(&z, iterations, steer0)?);
                    if problem.mesh != mesh {
                        for s in solutions.iter_mut() {
                            *s = remesh(&mesh, &problem.mesh, opts.degree, s);
                        }
                        mesh = problem.mesh.clone();
                    }
                    solutions.push(z);
                }
                Err(_) if !orbits.is_empty() => {
                    end = LevelsEnd::NoConvergence;
                    break;
                }
                Err(e) => return Err(e),
            }
        }
        Ok(((orbits, solutions, mesh), end))
    }

    /// The periodic orbit near an approximately periodic motion given by samples: `times`
    /// (s, increasing) and `states` (`[lean, steer, lean_rate, steer_rate,
    /// rear_wheel_rate]`, rad, rad/s), for example the tail of a simulation that has settled
    /// onto a weave oscillation. `handlebar` says which straight running the steer amplitude
    /// is measured from.
    ///
    /// The last full period between two upward zero crossings of lean (linear
    /// interpolation) gives the first guess: the period, the states at the mesh nodes
    /// (linear interpolation of the samples) and the energy level (the mean energy of the
    /// samples of that period, which a simulation conserves to its tolerance). Newton's method then solves
    /// the collocation system on that level, as for [`NonlinearModel::weave_orbits`].
    pub fn orbit_from_samples(
        &self,
        times: &[f64],
        states: &[[f64; 5]],
        handlebar: Handlebar,
        opts: &CollocationOptions,
    ) -> Result<PeriodicOrbit, BikeError> {
        check_collocation(opts)?;
        if times.len() != states.len() || times.len() < 4 {
            return Err(InputError::InvalidOption {
                reason: format!(
                    "need as many times as states, at least 4, got {} and {}",
                    times.len(),
                    states.len()
                ),
            }
            .into());
        }
        if !times.windows(2).all(|w| w[1] > w[0])
            || !times.iter().all(|t| t.is_finite())
            || !states.iter().flatten().all(|x| x.is_finite())
        {
            return Err(InputError::InvalidOption {
                reason: "the sample times must increase and every value be finite".into(),
            }
            .into());
        }
        // Upward zero crossings of lean.
        let crossings: Vec<f64> = (1..times.len())
            .filter(|&i| states[i - 1][0] < 0.0 && states[i][0] >= 0.0)
            .map(|i| {
                let (a, b) = (states[i - 1][0], states[i][0]);
                times[i - 1] + (times[i] - times[i - 1]) * (-a / (b - a))
            })
            .collect();
        let [.., start, end] = crossings[..] else {
            return Err(InputError::InvalidOption {
                reason: format!(
                    "the samples must hold a full period, between two upward zero crossings of \
                     lean; found {} crossing(s)",
                    crossings.len()
                ),
            }
            .into());
        };
        let period = end - start;
        let steer0 = handlebar.steer();
        let pitch0 = crate::kinematics::pitch(self.geometry(), 0.0, steer0, 0.0)?;
        let mut problem = Problem::new(self, *opts, 0.0, pitch0);
        let nodes = problem.nodes();
        let mut z = DVector::zeros(5 * nodes + 2);
        for g in 0..nodes {
            let x = interpolate(
                times,
                states,
                start + period * g as f64 / nodes as f64,
                None,
            );
            z.rows_mut(5 * g, 5).copy_from_slice(&x);
        }
        // The level: the mean energy of the samples of that period (interpolated states
        // would move it by the interpolation error).
        let inside: Vec<&[f64; 5]> = times
            .iter()
            .zip(states)
            .filter(|(t, _)| (start..=end).contains(*t))
            .map(|(_, x)| x)
            .collect();
        let mut level = 0.0;
        for x in &inside {
            level += problem.energy_at(x)? / inside.len() as f64;
        }
        z[0] = 0.0;
        z[5 * nodes] = period;
        problem.energy = level;
        let (z, iterations) = problem.solve_adaptive(z)?;
        problem.orbit(&z, iterations, steer0)
    }
}
