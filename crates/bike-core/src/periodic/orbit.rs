//! A periodic orbit and what it carries: period, energy, amplitudes, the states over one
//! period, and its stability (the Floquet multipliers of its monodromy matrix, by the
//! collocation, and independently by integrating the variational equations).

use super::point;
use crate::dynamics::{NonlinearModel, ReducedState};
use crate::error::{BikeError, InputError, NumericalError};
use crate::kinematics::Handlebar;
use crate::scalar::C64;
use nalgebra::SMatrix;
use serde::Serialize;

/// Options of the collocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollocationOptions {
    /// Mesh intervals.
    pub intervals: usize,
    /// Degree of the polynomial on each interval (collocation at as many Gauss points).
    pub degree: usize,
    /// Newton stops when the largest correction is below this (scaled by the unknowns).
    pub tolerance: f64,
    /// Most Newton iterations.
    pub max_iterations: usize,
    /// Move the mesh points after each orbit so that they equidistribute the collocation
    /// error (the estimated `(m+1)`-th derivative, as AUTO does), keeping the number of
    /// intervals and so the shape of the Newton systems; off by default, the mesh stays
    /// equal. The weave orbits are smooth and nearly harmonic, so equal intervals serve
    /// them well: on 10 intervals the adapted mesh returns 5 to 40 % closer under the
    /// simulator for the benchmark's orbits of 13 to 18 degrees of lean, moves too little
    /// to matter below that, and does worse near the fold in energy (19 degrees and
    /// beyond).
    pub adaptive_mesh: bool,
}

impl Default for CollocationOptions {
    fn default() -> Self {
        CollocationOptions {
            intervals: 40,
            degree: 4,
            tolerance: 1e-12,
            max_iterations: 25,
            adaptive_mesh: false,
        }
    }
}

/// A periodic orbit of the hands-free bicycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeriodicOrbit {
    /// Period, s.
    pub period: f64,
    /// Energy `T + V`, J.
    pub energy: f64,
    /// The unfolding parameter `λ` of the solution (zero for a true orbit).
    pub unfolding: f64,
    /// Mean forward speed of the rear contact over a period, m/s.
    pub mean_speed: f64,
    /// Largest |lean| over the nodes, rad.
    pub lean_amplitude: f64,
    /// Largest |steer − steer of straight running| over the nodes, rad.
    pub steer_amplitude: f64,
    /// The state where lean crosses zero with positive lean rate: `[lean, steer, lean_rate,
    /// steer_rate, rear_wheel_rate]` (rad, rad/s).
    pub state: [f64; 5],
    /// Forward speed of the rear contact at `state` (`-rR * rear_wheel_rate`), m/s: the
    /// speed to start `simulate` with.
    pub speed: f64,
    /// Times of the nodes over one period, s (from 0, the last node before `period`).
    pub times: Vec<f64>,
    /// The states at the nodes.
    pub states: Vec<[f64; 5]>,
    /// Newton iterations taken.
    pub iterations: usize,
    /// The Floquet multipliers: the two trivial ones (1: along the orbit and
    /// across the energy levels) first, then the others by decreasing modulus.
    pub floquet_multipliers: Vec<C64>,
    /// Whether every non-trivial multiplier lies inside the unit circle (orbital stability
    /// within the energy level).
    pub stable: bool,
    /// The monodromy matrix over one period from `state` (row-major; the Floquet
    /// multipliers are its eigenvalues), of the collocated variational equations.
    pub monodromy: [[f64; 5]; 5],
}

impl PeriodicOrbit {
    /// The state as the simulator takes it: [`ReducedState`] with forward speed
    /// `-rR * rear_wheel_rate`.
    pub fn reduced_state(&self) -> ReducedState {
        let [lean, steer, lean_rate, steer_rate, rear_wheel_rate] = self.state;
        ReducedState {
            lean,
            steer,
            lean_rate,
            steer_rate,
            rear_wheel_rate,
            ..ReducedState::default()
        }
    }

    /// One period of the orbit by the simulator from [`state`](Self::state), sampled at
    /// `rate` Hz with the last sample at [`period`](Self::period), contact forces recorded:
    /// the motion to show or to write ([`crate::io::mcap::write_orbits`]). Tolerances 1e-12,
    /// so that the run returns to its start to about 1e-9 (scaled).
    pub fn one_period(
        &self,
        model: &NonlinearModel,
        rate: f64,
    ) -> Result<crate::simulate::Trajectory, BikeError> {
        let opts = crate::simulate::SimOptions {
            duration: self.period,
            rate,
            contact_forces: true,
            tolerances: crate::simulate::dop853::Tolerances {
                rtol: 1e-12,
                atol: 1e-12,
                ..Default::default()
            },
            ..Default::default()
        };
        model.simulate(
            &self.reduced_state(),
            &crate::simulate::Inputs::default(),
            &opts,
        )
    }
}

/// The eigenvalues of a monodromy matrix as Floquet multipliers `[re, im]`: the two nearest
/// 1 (the trivial ones) first, then the others by decreasing modulus; and whether every
/// non-trivial one lies inside the unit circle.
pub(super) fn floquet_multipliers(
    monodromy: SMatrix<f64, 5, 5>,
) -> Result<(Vec<C64>, bool), BikeError> {
    let schur = nalgebra::Schur::try_new(monodromy, 1e-15, 10_000).ok_or(
        NumericalError::NoConvergence {
            what: "Floquet multipliers",
            hint: " (the Schur decomposition of the monodromy matrix did not converge)",
        },
    )?;
    let mut mu: Vec<C64> = schur.complex_eigenvalues().iter().copied().collect();
    mu.sort_by(|a, b| (a - 1.0).norm().total_cmp(&(b - 1.0).norm()));
    let (trivial, rest) = mu.split_at_mut(2);
    rest.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    let stable = rest.iter().all(|m| m.norm() < 1.0);
    let out = trivial.iter().chain(rest.iter()).copied().collect();
    Ok((out, stable))
}

impl NonlinearModel {
    /// Energy of straight running at forward speed `speed` (m/s) with handlebar `handlebar`.
    pub fn straight_running_energy(
        &self,
        speed: f64,
        handlebar: Handlebar,
    ) -> Result<f64, BikeError> {
        let s = self.state(&ReducedState {
            steer: handlebar.steer(),
            ..ReducedState::rolling(speed, self.parameters().rR)
        })?;
        Ok(self.energy(&s))
    }

    /// The monodromy matrix of the hands-free equations over `period` (s) from `state`
    /// (`[lean, steer, lean_rate, steer_rate, rear_wheel_rate]`, rad, rad/s): the variational
    /// equations `Φ' = ∂f/∂x Φ`, `Φ(0) = I`, integrated with the motion by DOP853 at rtol =
    /// atol = 1e-12, the Jacobian exact (dual numbers). `handlebar` says about which
    /// straight running the pitch is sought. At the `state` and `period` of a
    /// [`PeriodicOrbit`] its eigenvalues are the orbit's Floquet multipliers, which the
    /// orbits themselves get from their collocation system; this is the independent check.
    pub fn monodromy(
        &self,
        state: [f64; 5],
        period: f64,
        handlebar: Handlebar,
    ) -> Result<SMatrix<f64, 5, 5>, BikeError> {
        use crate::simulate::dop853::{Outcome, Tolerances, integrate};
        if !(period.is_finite() && period > 0.0 && state.iter().all(|v| v.is_finite())) {
            return Err(InputError::InvalidOption {
                reason: format!(
                    "the monodromy matrix needs a finite state and a positive period, got \
                     {state:?} and {period}"
                ),
            }
            .into());
        }
        let geo = point::Geometries::new(self.parameters());
        let pitch0 = crate::kinematics::pitch(self.geometry(), 0.0, handlebar.steer(), 0.0)?;
        let mut y0 = [0.0; 30];
        y0[..5].copy_from_slice(&state);
        for i in 0..5 {
            y0[5 + 6 * i] = 1.0;
        }
        let f = |_t: f64, y: &[f64; 30]| -> Option<[f64; 30]> {
            let x: [f64; 5] = std::array::from_fn(|k| y[k]);
            let d = point::derivatives(&geo, &x, pitch0).ok()?;
            let mut out = [0.0; 30];
            out[..5].copy_from_slice(&d.rates);
            for r in 0..5 {
                for c in 0..5 {
                    out[5 + 5 * r + c] = (0..5).map(|k| d.jacobian[r][k] * y[5 + 5 * k + c]).sum();
                }
            }
            Some(out)
        };
        let tol = Tolerances {
            rtol: 1e-12,
            atol: 1e-12,
            ..Tolerances::default()
        };
        let mut last = y0;
        let (outcome, _) = integrate(f, 0.0, y0, period, &tol, |step, _| {
            last = step.y1;
            true
        });
        if outcome != Outcome::Finished {
            return Err(NumericalError::NoConvergence {
                what: "monodromy matrix",
                hint: " (the variational equations could not be integrated over the period)",
            }
            .into());
        }
        Ok(SMatrix::from_fn(|r, c| last[5 + 5 * r + c]))
    }
}
