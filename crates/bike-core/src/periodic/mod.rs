//! Periodic motions of the hands-free bicycle: the weave oscillations born at the weave
//! speed, by orthogonal collocation, followed in energy from the Hopf point.
//!
//! **The equations.** The reduced hands-free state is `x = [phi, delta, phi_dot, delta_dot,
//! w]` (lean, steer, their rates, the rear wheel rate; pitch and the dependent speeds from
//! the constraints, yaw, position and wheel angles ignorable), `x' = f(x)` the equations the
//! simulator integrates (Kane's equations of [`crate::dynamics::kane`], in their two parts
//! so that the Jacobian is exact by dual numbers at little cost; see `point.rs`). The energy
//! `E(x)` is conserved, so periodic orbits come in a family, one per energy level, and the
//! Newton system is unfolded as in Muñoz-Almaraz, Freire, Galán, Doedel & Vanderbauwhede
//! (2003): `x' = T (f(x) + λ ∇E(x))` on `τ ∈ [0, 1]` with the period `T` and `λ` unknown; on
//! a solution `λ = 0` (reported as a check).
//!
//! **Collocation.** `N` mesh intervals (equal, or adapted to each orbit with
//! [`CollocationOptions::adaptive_mesh`]), on each a polynomial of degree `m` (default 4)
//! through `m + 1` equally spaced nodes, collocated at the `m` Gauss–Legendre points; nodes
//! are shared between intervals (continuity) and the last is the first (periodicity). Two
//! more equations fix the orbit: the phase, `phi(0) = 0` (the state reported is where lean
//! crosses zero), and the level, `E(x(0)) = E`.
//!
//! **Newton's method.** The Jacobian is the exact derivative of the residual (dual numbers
//! for `∂f/∂x` and `∇E`) on every solution: the one term it leaves out, `λ ∂²E/∂x²` in the
//! unfolding's derivative, vanishes where `λ = 0`, which is every solution. Away from one it
//! is of the size of the error itself (`λ` is), so the iteration keeps Newton's quadratic
//! convergence (Dennis & Moré), and the solution is that of the residual, which is exact.
//! Each system is solved by condensation, interval by interval (`condensed.rs`, as AUTO-07p
//! does), in work proportional to `N`. Newton stops where the correction, or the error it
//! leaves by the contraction of the last two (Hairer & Wanner), is below the tolerance.
//!
//! **Stability.** The Floquet multipliers are the eigenvalues of the monodromy matrix of the
//! collocation system: the variational equations collocated as the orbit is, with the
//! exact Jacobian, a product of one transfer matrix per mesh interval.
//! [`NonlinearModel::monodromy`] integrates the variational equations instead (DOP853), the
//! check in the tests. Two multipliers are 1 (along the orbit, and across the energy levels)
//! and are reported first, not as stability.
//!
//! **From the Hopf point.** The first orbit of a branch starts from the normal form of
//! [`crate::hopf`]: `x(τ) = x0 + 2ρ Re(q e^{i(2πτ − π/2)})` with `ρ² = −α/(ω l1)` and
//! `T = 2π/ω`; later ones from the secant through the last two.

mod condensed;
mod point;

use crate::dynamics::{NonlinearModel, ReducedState};
use crate::error::{BikeError, InputError, NumericalError, StateError};
use crate::hopf::HopfPoint;
use crate::linear::Handlebar;
use crate::numerics::roots::illinois;
use condensed::Blocks;
use nalgebra::{DMatrix, DVector, SMatrix};
use serde::Serialize;

/// Orbits of a branch, their collocation solutions, and the mesh these are on.
type NaturalBranch = (Vec<PeriodicOrbit>, Vec<DVector<f64>>, Vec<f64>);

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
    /// The Floquet multipliers `[re, im]`: the two trivial ones (1: along the orbit and
    /// across the energy levels) first, then the others by decreasing modulus.
    pub floquet_multipliers: Vec<[f64; 2]>,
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

/// The samples `states` at `times` (increasing, at least two), linearly interpolated at `t`
/// (extrapolated beyond the ends); with `period`, the samples are one period of a periodic
/// motion, and past the last one the interpolation runs to the first at time `period`.
fn interpolate(times: &[f64], states: &[[f64; 5]], t: f64, period: Option<f64>) -> [f64; 5] {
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

/// `n` equal intervals of `[0, 1]`: their `n + 1` points.
fn uniform_mesh(n: usize) -> Vec<f64> {
    (0..=n).map(|j| j as f64 / n as f64).collect()
}

/// `τ` of node `g` of a mesh with polynomials of degree `m` (node `i` of interval `j` is
/// `g = j m + i`, at `i/m` of the interval).
fn node_tau(mesh: &[f64], m: usize, g: usize) -> f64 {
    let (j, i) = (g / m, g % m);
    mesh[j] + (mesh[j + 1] - mesh[j]) * i as f64 / m as f64
}

/// A collocation vector `z` (the nodes' states, then the other unknowns) on the mesh `from`
/// carried onto the mesh `to`: the piecewise polynomials of degree `m` evaluated at the new
/// nodes (periodically); the unknowns after the nodes are copied. Linear in `z`, so it
/// carries tangents too.
fn remesh(from: &[f64], to: &[f64], m: usize, z: &DVector<f64>) -> DVector<f64> {
    let n = from.len() - 1;
    let nodes = n * m;
    let mut out = z.clone();
    for g in 0..nodes {
        let tau = node_tau(to, m, g);
        let j = from[1..].partition_point(|&x| x <= tau).min(n - 1);
        let h = from[j + 1] - from[j];
        let s = (tau - from[j]) / h;
        for c in 0..5 {
            out[5 * g + c] = (0..=m)
                .map(|i| {
                    let ell: f64 = (0..=m)
                        .filter(|&l| l != i)
                        .map(|l| (s - l as f64 / m as f64) / ((i as f64 - l as f64) / m as f64))
                        .product();
                    ell * z[5 * ((j * m + i) % nodes) + c]
                })
                .sum();
        }
    }
    out
}

/// Gauss–Legendre points of degree `m` on `[0, 1]`, by Newton's method on `P_m`.
fn gauss_points(m: usize) -> Vec<f64> {
    (0..m)
        .map(|k| {
            let mut x = -(std::f64::consts::PI * (k as f64 + 0.75) / (m as f64 + 0.5)).cos();
            for _ in 0..100 {
                // P_m and its derivative by the recurrence.
                let (mut p0, mut p1) = (1.0, x);
                for n in 2..=m {
                    let p2 = ((2 * n - 1) as f64 * x * p1 - (n - 1) as f64 * p0) / n as f64;
                    p0 = p1;
                    p1 = p2;
                }
                let (p, dp) = if m == 1 {
                    (x, 1.0)
                } else {
                    (p1, m as f64 * (x * p1 - p0) / (x * x - 1.0))
                };
                let step = p / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            0.5 * (x + 1.0)
        })
        .collect()
}

/// The Gauss weights on `[0, 1]` of the points `c`: the solution of `Σ_k w_k c_k^p =
/// 1/(p+1)` for `p < len(c)`.
fn gauss_weights(c: &[f64]) -> Vec<f64> {
    let m = c.len();
    let a = DMatrix::from_fn(m, m, |p, k| c[k].powi(p as i32));
    let b = DVector::from_fn(m, |p, _| 1.0 / (p + 1) as f64);
    a.lu()
        .solve(&b)
        .map(|w| w.iter().copied().collect())
        .unwrap_or_else(|| vec![1.0 / m as f64; m])
}

/// The collocation matrices: `L[k][i] = ℓ_i(c_k)` and `D[k][i] = ℓ_i'(c_k)` for the Lagrange
/// basis on the nodes `i/m` and the Gauss points `c_k`.
fn collocation_matrices(m: usize) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let nodes: Vec<f64> = (0..=m).map(|i| i as f64 / m as f64).collect();
    let c = gauss_points(m);
    let ell = |i: usize, s: f64| -> f64 {
        (0..=m)
            .filter(|&j| j != i)
            .map(|j| (s - nodes[j]) / (nodes[i] - nodes[j]))
            .product()
    };
    let l: Vec<Vec<f64>> = c
        .iter()
        .map(|&s| (0..=m).map(|i| ell(i, s)).collect())
        .collect();
    let d: Vec<Vec<f64>> = c
        .iter()
        .map(|&s| {
            (0..=m)
                .map(|i| {
                    ell(i, s)
                        * (0..=m)
                            .filter(|&j| j != i)
                            .map(|j| 1.0 / (s - nodes[j]))
                            .sum::<f64>()
                })
                .collect()
        })
        .collect();
    (l, d)
}

/// The collocation problem of one energy level.
struct Problem<'a> {
    model: &'a NonlinearModel,
    geo: point::Geometries,
    opts: CollocationOptions,
    l: Vec<Vec<f64>>,
    d: Vec<Vec<f64>>,
    energy: f64,
    pitch_guess: f64,
    /// The mesh points in `τ`, from 0 to 1 (`intervals + 1` of them).
    mesh: Vec<f64>,
    /// `∂f/∂x` at the Gauss points of the last Newton system, with the unknowns and mesh it
    /// was made at (the Floquet multipliers reuse it at the solution).
    jacobians: std::cell::RefCell<Option<GaussJacobians>>,
}

/// The unknowns and mesh of a collocation system, and `∂f/∂x` at its Gauss points (interval
/// by interval).
type GaussJacobians = (DVector<f64>, Vec<f64>, Vec<[[f64; 5]; 5]>);

impl<'a> Problem<'a> {
    fn new(
        model: &'a NonlinearModel,
        opts: CollocationOptions,
        energy: f64,
        pitch_guess: f64,
    ) -> Self {
        let p = model.parameters();
        let (l, d) = collocation_matrices(opts.degree);
        Problem {
            model,
            geo: point::Geometries::new(p),
            opts,
            l,
            d,
            energy,
            pitch_guess,
            mesh: uniform_mesh(opts.intervals),
            jacobians: std::cell::RefCell::new(None),
        }
    }

    /// The same problem on the mesh `mesh` (`intervals + 1` points from 0 to 1).
    fn with_mesh(mut self, mesh: &[f64]) -> Self {
        self.mesh = mesh.to_vec();
        self
    }

    /// `τ` of node `g` (node `i` of interval `j` is `g = j m + i`).
    fn node_tau(&self, g: usize) -> f64 {
        node_tau(&self.mesh, self.opts.degree, g)
    }

    /// The mesh that equidistributes the collocation error of the solution `z`, or `None`
    /// where the mesh is not to adapt or would move by less than a tenth of any interval.
    ///
    /// On interval `j` the collocation polynomial's `m`-th derivative `p_j^(m)` is a
    /// constant vector; the `(m+1)`-th derivative is estimated from its jumps to the
    /// neighbouring intervals (periodically; the largest over the components, in rad and
    /// rad/s), and the new mesh gives every interval an equal share of `∫ |x^(m+1)|^(1/(m+1))
    /// dτ` (the monitor kept above a thousandth of its largest value).
    fn adapted_mesh(&self, z: &DVector<f64>) -> Option<Vec<f64>> {
        if !self.opts.adaptive_mesh {
            return None;
        }
        let (n, m) = (self.opts.intervals, self.opts.degree);
        let nodes = self.nodes();
        // m! / Π_{l≠i} (i − l)/m: the m-th derivative of the Lagrange basis on equally
        // spaced nodes of a unit interval.
        let factorial: f64 = (1..=m).map(|k| k as f64).product();
        let weight: Vec<f64> = (0..=m)
            .map(|i| {
                factorial
                    / (0..=m)
                        .filter(|&l| l != i)
                        .map(|l| (i as f64 - l as f64) / m as f64)
                        .product::<f64>()
            })
            .collect();
        let h: Vec<f64> = self.mesh.windows(2).map(|w| w[1] - w[0]).collect();
        let derivative: Vec<[f64; 5]> = (0..n)
            .map(|j| {
                std::array::from_fn(|c| {
                    (0..=m)
                        .map(|i| weight[i] * z[5 * ((j * m + i) % nodes) + c])
                        .sum::<f64>()
                        / h[j].powi(m as i32)
                })
            })
            .collect();
        let mid = |j: usize| self.mesh[j] + 0.5 * h[j];
        let monitor: Vec<f64> = (0..n)
            .map(|j| {
                let (prev, next) = ((j + n - 1) % n, (j + 1) % n);
                let mut span = mid(next) - mid(prev);
                if span <= 0.0 {
                    span += 1.0;
                }
                (0..5)
                    .map(|c| (derivative[next][c] - derivative[prev][c]).abs() / span)
                    .fold(0.0, f64::max)
                    .powf(1.0 / (m as f64 + 1.0))
            })
            .collect();
        let top = monitor.iter().copied().fold(0.0, f64::max);
        if !(top.is_finite() && top > 0.0) {
            return None;
        }
        let monitor: Vec<f64> = monitor.iter().map(|v| v.max(1e-3 * top)).collect();
        let mut cumulative = vec![0.0; n + 1];
        for j in 0..n {
            cumulative[j + 1] = cumulative[j] + monitor[j] * h[j];
        }
        let total = cumulative[n];
        let mut mesh = uniform_mesh(n);
        let mut j = 0;
        for (k, point) in mesh.iter_mut().enumerate().take(n).skip(1) {
            let target = total * k as f64 / n as f64;
            while cumulative[j + 1] < target {
                j += 1;
            }
            *point = self.mesh[j] + (target - cumulative[j]) / (monitor[j] * h[j]) * h[j];
        }
        let moved = mesh
            .windows(2)
            .zip(&h)
            .map(|(w, h)| ((w[1] - w[0]) / h - 1.0).abs())
            .fold(0.0, f64::max);
        (moved > 0.1).then_some(mesh)
    }

    /// Newton's method as [`Problem::solve`], then, while the mesh adapts
    /// ([`Problem::adapted_mesh`], at most twice), the solution carried onto the new mesh
    /// and solved again there (the same number of unknowns). The problem keeps the
    /// final mesh; the solution is on it.
    fn solve_adaptive(&mut self, z: DVector<f64>) -> Result<(DVector<f64>, usize), BikeError> {
        let (mut z, mut iterations) = self.solve(z)?;
        for _ in 0..2 {
            let Some(mesh) = self.adapted_mesh(&z) else {
                break;
            };
            let moved = remesh(&self.mesh, &mesh, self.opts.degree, &z);
            let before = std::mem::replace(&mut self.mesh, mesh);
            match self.solve(moved) {
                Ok((solved, more)) => {
                    z = solved;
                    iterations += more;
                }
                Err(_) => {
                    // Keep the converged solution on the mesh it converged on.
                    self.mesh = before;
                    break;
                }
            }
        }
        Ok((z, iterations))
    }

    fn nodes(&self) -> usize {
        self.opts.intervals * self.opts.degree
    }

    /// `f` and its Jacobian at `x`.
    fn f_and_jacobian(&self, x: &[f64; 5]) -> Result<([f64; 5], [[f64; 5]; 5]), BikeError> {
        let d = point::derivatives(&self.geo, x, self.pitch_guess)?;
        Ok((d.rates, d.jacobian))
    }

    /// `E` at `x`, J.
    fn energy_at(&self, x: &[f64; 5]) -> Result<f64, BikeError> {
        point::energy(&self.geo, x, self.pitch_guess)
    }

    /// The mean over `τ` of the rear wheel rate of the solution `z`, by Gauss quadrature on
    /// each interval (weights from the Lagrange basis at the Gauss points).
    fn mean_rear_wheel_rate(&self, z: &DVector<f64>) -> f64 {
        let (n, m) = (self.opts.intervals, self.opts.degree);
        let nodes = self.nodes();
        let c = gauss_points(m);
        // Gauss weights on [0, 1]: w_k = ∫ ℓ_k over the Gauss-point basis, computed as the
        // exact integrals of the interpolant through the Gauss points of 1, σ, σ², …
        let weights = gauss_weights(&c);
        let mut sum = 0.0;
        for j in 0..n {
            let h = self.mesh[j + 1] - self.mesh[j];
            for (k, w) in weights.iter().enumerate() {
                let x: f64 = (0..=m)
                    .map(|i| self.l[k][i] * z[5 * ((j * m + i) % nodes) + 4])
                    .sum();
                sum += w * x * h;
            }
        }
        sum
    }

    /// The state and its `τ`-derivative at Gauss point `k` of mesh interval `j` of the
    /// collocation solution `z`.
    fn gauss_state(&self, z: &DVector<f64>, j: usize, k: usize) -> ([f64; 5], [f64; 5]) {
        let (m, nodes) = (self.opts.degree, self.nodes());
        let h = self.mesh[j + 1] - self.mesh[j];
        let mut x = [0.0; 5];
        let mut dx = [0.0; 5];
        for i in 0..=m {
            let g = 5 * ((j * m + i) % nodes);
            for c in 0..5 {
                x[c] += self.l[k][i] * z[g + c];
                dx[c] += self.d[k][i] * z[g + c] / h;
            }
        }
        (x, dx)
    }

    /// The monodromy matrix of the collocation solution `z` (its eigenvalues are the
    /// Floquet multipliers): the variational equations `Y' = T ∂f/∂x Y` collocated as the
    /// orbit is (the same mesh and Gauss points, the exact Jacobian at the solution: that of the
    /// last Newton system where it was made within `1e-9` of the solution, as it is after
    /// Newton's method converges, at the solution itself otherwise). On each mesh
    /// interval the collocation equations give the nodes inside and at the end from the
    /// node at the start, `Y_end = Φ_j Y_start` (one solve of `5m` equations); the monodromy
    /// matrix is `Φ_{N−1} ⋯ Φ_0`. Its error is the collocation's (the superconvergent order
    /// `2m` at the mesh points); [`NonlinearModel::monodromy`] integrates the variational
    /// equations instead, as a check.
    fn floquet(&self, z: &DVector<f64>) -> Result<SMatrix<f64, 5, 5>, BikeError> {
        let (n, m) = (self.opts.intervals, self.opts.degree);
        let nodes = self.nodes();
        let t = z[5 * nodes];
        let scale = z.rows(0, 5 * nodes + 1).amax().max(1.0);
        let cached = self.jacobians.borrow();
        let reuse = cached.as_ref().and_then(|(at, mesh, jacobians)| {
            let near = at.len() > 5 * nodes
                && *mesh == self.mesh
                && (0..=5 * nodes).all(|i| (at[i] - z[i]).abs() <= 1e-9 * scale);
            near.then_some(jacobians)
        });
        let mut monodromy = SMatrix::<f64, 5, 5>::identity();
        for j in 0..n {
            let h = self.mesh[j + 1] - self.mesh[j];
            let mut a = DMatrix::<f64>::zeros(5 * m, 5 * m);
            let mut b = DMatrix::<f64>::zeros(5 * m, 5);
            for k in 0..m {
                let jf = match reuse {
                    Some(jacobians) => jacobians[j * m + k],
                    None => self.f_and_jacobian(&self.gauss_state(z, j, k).0)?.1,
                };
                for i in 0..=m {
                    for r in 0..5 {
                        for c in 0..5 {
                            let diagonal = if r == c { self.d[k][i] / h } else { 0.0 };
                            let v = diagonal - t * self.l[k][i] * jf[r][c];
                            if i == 0 {
                                b[(5 * k + r, c)] = -v;
                            } else {
                                a[(5 * k + r, 5 * (i - 1) + c)] = v;
                            }
                        }
                    }
                }
            }
            let y = a.lu().solve(&b).ok_or(NumericalError::Singular {
                system: "collocated variational equations of the orbit",
            })?;
            let phi = SMatrix::<f64, 5, 5>::from_fn(|r, c| y[(5 * (m - 1) + r, c)]);
            monodromy = phi * monodromy;
        }
        Ok(monodromy)
    }

    /// Residual and Jacobian at the unknowns `z = [X_0, …, X_{Nm−1}, T, λ]`, by mesh
    /// interval, with the phase and level rows.
    fn system(&self, z: &DVector<f64>) -> Result<Blocks, BikeError> {
        self.system_at(z, self.energy, 2)
    }

    /// [`Problem::system`] on the level `energy` instead of the problem's own, with `border`
    /// unknowns after the nodes (`T`, `λ`, then any the caller adds; their columns zero
    /// here).
    fn system_at(&self, z: &DVector<f64>, energy: f64, border: usize) -> Result<Blocks, BikeError> {
        let (n, m) = (self.opts.intervals, self.opts.degree);
        let nodes = self.nodes();
        let (t, lambda) = (z[5 * nodes], z[5 * nodes + 1]);
        let node = |g: usize| -> [f64; 5] { std::array::from_fn(|k| z[5 * (g % nodes) + k]) };
        let mut b = Blocks::new(n, m, border);
        let mut jacobians = Vec::with_capacity(n * m);
        for j in 0..n {
            let h = self.mesh[j + 1] - self.mesh[j];
            for k in 0..m {
                let (x, dx) = self.gauss_state(z, j, k);
                let point = point::derivatives(&self.geo, &x, self.pitch_guess)?;
                let (f, jf, grad) = (point.rates, point.jacobian, point.gradient);
                jacobians.push(jf);
                for a in 0..5 {
                    b.residuals[5 * (j * m + k) + a] = dx[a] - t * (f[a] + lambda * grad[a]);
                    let row = b.row_mut(j, 5 * k + a);
                    for i in 0..=m {
                        for c in 0..5 {
                            let diagonal = if a == c { self.d[k][i] / h } else { 0.0 };
                            row[5 * i + c] = diagonal - t * self.l[k][i] * jf[a][c];
                        }
                    }
                    row[5 * (m + 1)] = -(f[a] + lambda * grad[a]);
                    row[5 * (m + 1) + 1] = -t * grad[a];
                }
            }
        }
        self.jacobians
            .replace(Some((z.clone(), self.mesh.clone(), jacobians)));
        // Phase: lean zero at τ = 0. Level: the energy of the first node.
        let mut phase = b.zero_row();
        phase[0] = 1.0;
        let gradient = point::energy_gradient(&self.geo, &node(0), self.pitch_guess)?;
        let mut level = b.zero_row();
        level[..5].copy_from_slice(&gradient);
        b.extra = vec![(phase, z[0]), (level, self.energy_at(&node(0))? - energy)];
        Ok(b)
    }

    /// The pseudo-arclength system at `z = [X_0, …, X_{Nm−1}, T, λ, e]`: the collocation
    /// system on the level `E = scale.reference + scale.de_dv e`, and `⟨z − last, row⟩ =
    /// ds` (`row` the tangent weighed by the norm's weights squared).
    fn arclength_system(
        &self,
        z: &DVector<f64>,
        scale: &EnergyScale,
        row: &DVector<f64>,
        last: &DVector<f64>,
        ds: f64,
    ) -> Result<Blocks, BikeError> {
        let size = z.len();
        let mut b = self.system_at(z, scale.energy(z[size - 1]), 3)?;
        b.extra[1].0[size - 1] = -scale.de_dv;
        b.extra
            .push((row.as_slice().to_vec(), row.dot(&(z - last)) - ds));
        Ok(b)
    }

    /// The orbit of a solution `z` of the arclength system (its last unknown the energy).
    fn arclength_orbit(
        &self,
        z: &DVector<f64>,
        scale: &EnergyScale,
        iterations: usize,
        steer0: f64,
    ) -> Result<PeriodicOrbit, BikeError> {
        let size = z.len();
        let nodes_and_border = z.rows(0, size - 1).into_owned();
        self.orbit_at(
            &nodes_and_border,
            scale.energy(z[size - 1]),
            iterations,
            steer0,
        )
    }

    /// `dz/ds` along the branch at the solution `z` of the arclength system (`J dz/ds = ∂r/∂s`:
    /// the same Jacobian, the residual 1 in the arclength row and 0 elsewhere).
    fn branch_tangent(
        &self,
        z: &DVector<f64>,
        scale: &EnergyScale,
        row: &DVector<f64>,
        last: &DVector<f64>,
    ) -> Result<DVector<f64>, BikeError> {
        let mut b = self.arclength_system(z, scale, row, last, 0.0)?;
        b.residuals.fill(0.0);
        for (k, (_, r)) in b.extra.iter_mut().enumerate() {
            *r = if k == 2 { 1.0 } else { 0.0 };
        }
        Ok(DVector::from_vec(
            condensed::solve(&b).ok_or_else(singular_collocation)?,
        ))
    }

    /// Newton's method from `z` on the collocation system, condensed interval by interval.
    fn solve(&self, z: DVector<f64>) -> Result<(DVector<f64>, usize), BikeError> {
        self.newton(z, self.opts.tolerance, |z| self.system(z))
    }

    /// Newton's method on `system`, to `tolerance` (scaled by the unknowns).
    fn newton(
        &self,
        mut z: DVector<f64>,
        tolerance: f64,
        system: impl Fn(&DVector<f64>) -> Result<Blocks, BikeError>,
    ) -> Result<(DVector<f64>, usize), BikeError> {
        let mut previous = f64::INFINITY;
        for iteration in 1..=self.opts.max_iterations {
            let blocks = system(&z)?;
            let step =
                DVector::from_vec(condensed::solve(&blocks).ok_or_else(singular_collocation)?);
            z -= &step;
            let scale = z.amax().max(1.0);
            if !z.iter().all(|v| v.is_finite()) {
                break;
            }
            // Converged where the correction, or the error it leaves, is below the
            // tolerance: with the contraction θ = |Δ_k| / |Δ_{k−1}| < 1 the error left is at
            // most θ / (1 − θ) |Δ_k| (Hairer & Wanner's estimate; at the quadratic
            // convergence of Newton's method it is smaller still).
            let size = step.amax();
            let theta = size / previous;
            let left = if iteration > 1 && theta < 1.0 {
                theta / (1.0 - theta) * size
            } else {
                f64::INFINITY
            };
            if size.min(left) <= tolerance * scale {
                return Ok((z, iteration));
            }
            previous = size;
        }
        Err(NumericalError::NoConvergence {
            what: "periodic orbit",
            hint: "; start closer to it or on a finer mesh",
        }
        .into())
    }

    fn orbit(
        &self,
        z: &DVector<f64>,
        iterations: usize,
        steer0: f64,
    ) -> Result<PeriodicOrbit, BikeError> {
        self.orbit_at(z, self.energy, iterations, steer0)
    }

    /// [`Problem::orbit`] of a solution on the level `energy`.
    fn orbit_at(
        &self,
        z: &DVector<f64>,
        energy: f64,
        iterations: usize,
        steer0: f64,
    ) -> Result<PeriodicOrbit, BikeError> {
        let nodes = self.nodes();
        let period = z[5 * nodes];
        let all: Vec<[f64; 5]> = (0..nodes)
            .map(|g| std::array::from_fn(|k| z[5 * g + k]))
            .collect();
        // The mesh points, where collocation at Gauss points is superconvergent (order 2m);
        // the nodes inside the intervals (order m + 1) only refine the amplitudes.
        let m = self.opts.degree;
        let states: Vec<[f64; 5]> = all.iter().step_by(m).copied().collect();
        let n = self.opts.intervals;
        let times = (0..n).map(|j| period * self.mesh[j]).collect();
        let rr = self.model.parameters().rR;
        // The mean of w over the period: Gauss quadrature of the collocation polynomials.
        let mean_speed = -rr * self.mean_rear_wheel_rate(z);
        let monodromy = self.floquet(z)?;
        let (floquet_multipliers, stable) = floquet_multipliers(monodromy)?;
        Ok(PeriodicOrbit {
            floquet_multipliers,
            stable,
            monodromy: std::array::from_fn(|r| std::array::from_fn(|c| monodromy[(r, c)])),
            period,
            energy,
            unfolding: z[5 * nodes + 1],
            mean_speed,
            lean_amplitude: all.iter().map(|s| s[0].abs()).fold(0.0, f64::max),
            steer_amplitude: all
                .iter()
                .map(|s| (s[1] - steer0).abs())
                .fold(0.0, f64::max),
            state: states[0],
            speed: -rr * states[0][4],
            times,
            states,
            iterations,
        })
    }
}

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
        }
    }
}

/// In words, for people (the serialized name without its hyphens).
impl std::fmt::Display for BranchEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.as_str().replace('-', " "))
    }
}

/// The kinds of notable points between two orbits of a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BranchPointKind {
    /// The energy has an extremum along the branch: it turns back (a fold in energy).
    EnergyFold,
    /// A real multiplier crosses the unit circle at +1: a fold of cycles or a branch point.
    CyclicFold,
    /// A real multiplier crosses the unit circle at −1: a period doubling.
    PeriodDoubling,
    /// A complex pair crosses the unit circle: a torus (Neimark–Sacker) bifurcation.
    Torus,
}

impl BranchPointKind {
    /// The kebab-case name, as serialized (`energy-fold`, …).
    pub fn as_str(&self) -> &'static str {
        match self {
            BranchPointKind::EnergyFold => "energy-fold",
            BranchPointKind::CyclicFold => "cyclic-fold",
            BranchPointKind::PeriodDoubling => "period-doubling",
            BranchPointKind::Torus => "torus",
        }
    }
}

/// A notable point of a branch, between orbits `index − 1` and `index`: located on the
/// branch where its test function is zero ([`BranchOptions::locate_points`]), or else
/// midway between the two orbits.
///
/// The test functions, zero exactly at the point and of opposite signs on either side:
/// - energy fold: the energy component of the branch's tangent `dz/ds` (from the Jacobian
///   of the arclength system);
/// - cyclic fold (a multiplier through +1): the sum of the principal 3×3 minors of `I − Φ`,
///   `Φ` the monodromy matrix, which is `q(1)` for the characteristic polynomial `(μ − 1)²
///   q(μ)`: the product of `1 − μ` over the non-trivial multipliers, found without telling
///   them from the trivial pair at 1 (which an error splits);
/// - period doubling (through −1): `det(I + Φ)`;
/// - torus (a complex pair through the circle): `|μ|² − 1` of the complex pair nearest it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchPoint {
    /// What happens there.
    pub kind: BranchPointKind,
    /// The orbit just past the point (the point lies between this orbit and the one before).
    pub index: usize,
    /// Mean forward speed of the orbit at the point, m/s.
    pub mean_speed: f64,
    /// Its energy, J.
    pub energy: f64,
    /// Its period, s.
    pub period: f64,
    /// Its largest |lean|, rad.
    pub lean_amplitude: f64,
    /// For a change of stability, the crossing multiplier `[re, im]`: where located, the
    /// non-trivial one nearest +1 (cyclic fold), −1 (period doubling) or the unit circle
    /// (torus) at the point (at a cyclic fold three multipliers meet at 1, and the error of
    /// the monodromy matrix splits them by about its cube root); otherwise the non-trivial
    /// one nearest the circle on the orbit past the point. `None` for an energy fold.
    pub multiplier: Option<[f64; 2]>,
    /// Whether the orbits are stable past the point.
    pub stable_after: bool,
    /// Whether the point was located (its test function zero to `1e-6` of the step in
    /// arclength, `1e-4` where the corrector fails closer to it, as it may at a branch
    /// point), or lies midway between the two orbits (the search failed or was not asked
    /// for).
    pub located: bool,
}

impl BranchPoint {
    /// The point of kind `kind` midway between orbits `before` and `after` (`index`).
    fn midway(
        kind: BranchPointKind,
        before: &PeriodicOrbit,
        after: &PeriodicOrbit,
        index: usize,
        multiplier: Option<[f64; 2]>,
    ) -> Self {
        BranchPoint {
            kind,
            index,
            mean_speed: 0.5 * (before.mean_speed + after.mean_speed),
            energy: 0.5 * (before.energy + after.energy),
            period: 0.5 * (before.period + after.period),
            lean_amplitude: 0.5 * (before.lean_amplitude + after.lean_amplitude),
            multiplier,
            stable_after: after.stable,
            located: false,
        }
    }

    /// The point at the orbit `at`, where its test function is zero.
    fn place_at(&mut self, at: &PeriodicOrbit) {
        self.mean_speed = at.mean_speed;
        self.energy = at.energy;
        self.period = at.period;
        self.lean_amplitude = at.lean_amplitude;
        if self.multiplier.is_some() {
            // The crossing multiplier: the non-trivial one nearest +1, −1 or the circle.
            let distance = |m: &[f64; 2]| match self.kind {
                BranchPointKind::CyclicFold => (m[0] - 1.0).hypot(m[1]),
                BranchPointKind::PeriodDoubling => (m[0] + 1.0).hypot(m[1]),
                _ => (m[0].hypot(m[1]) - 1.0).abs(),
            };
            self.multiplier = at.floquet_multipliers[2..]
                .iter()
                .min_by(|a, b| distance(a).total_cmp(&distance(b)))
                .copied();
        }
        self.located = true;
    }
}

/// The test function of a change of stability of kind `kind` at `orbit` (see
/// [`BranchPoint`]).
fn crossing_test(kind: BranchPointKind, orbit: &PeriodicOrbit) -> f64 {
    let phi = SMatrix::<f64, 5, 5>::from_fn(|r, c| orbit.monodromy[r][c]);
    let identity = SMatrix::<f64, 5, 5>::identity();
    match kind {
        BranchPointKind::CyclicFold => {
            let a = identity - phi;
            let mut sum = 0.0;
            for i in 0..5 {
                for j in i + 1..5 {
                    for k in j + 1..5 {
                        let idx = [i, j, k];
                        sum += nalgebra::Matrix3::from_fn(|r, c| a[(idx[r], idx[c])]).determinant();
                    }
                }
            }
            sum
        }
        BranchPointKind::PeriodDoubling => (identity + phi).determinant(),
        // Energy folds have their own test function, `Step::test`.
        BranchPointKind::Torus | BranchPointKind::EnergyFold => orbit.floquet_multipliers[2..]
            .iter()
            .filter(|m| m[1] != 0.0)
            .map(|m| m[0] * m[0] + m[1] * m[1] - 1.0)
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(f64::NAN),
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
fn check_branch_options(opts: &BranchOptions) -> Result<(), BikeError> {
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

/// The energy as an arclength unknown, in m/s of straight running near `speed`: `E =
/// reference + de_dv e` (a scale only, so a central difference serves for `de_dv`).
#[derive(Debug, Clone, Copy)]
struct EnergyScale {
    /// Energy of straight running at the speed, J.
    reference: f64,
    /// Its derivative with respect to the speed, J s/m.
    de_dv: f64,
}

impl EnergyScale {
    fn new(model: &NonlinearModel, speed: f64, handlebar: Handlebar) -> Result<Self, BikeError> {
        let dv = 1e-3;
        let reference = model.straight_running_energy(speed, handlebar)?;
        let de_dv = (model.straight_running_energy(speed + dv, handlebar)?
            - model.straight_running_energy(speed - dv, handlebar)?)
            / (2.0 * dv);
        if !(de_dv.is_finite() && de_dv != 0.0) {
            return Err(NumericalError::NoConvergence {
                what: "branch of periodic orbits (the energy does not change with speed)",
                hint: "",
            }
            .into());
        }
        Ok(EnergyScale { reference, de_dv })
    }

    /// The energy of the arclength unknown `e`, J.
    fn energy(&self, e: f64) -> f64 {
        self.reference + self.de_dv * e
    }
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

/// Refuse meshes the collocation cannot use.
fn check_collocation(opts: &CollocationOptions) -> Result<(), BikeError> {
    if opts.intervals < 4
        || opts.degree < 1
        || opts.degree > 8
        || opts.intervals * opts.degree > 2000
    {
        return Err(InputError::InvalidOption {
            reason: format!(
                "need at least 4 mesh intervals, degree 1 to 8 and at most 2000 nodes, got {} and {}",
                opts.intervals, opts.degree
            ),
        }
        .into());
    }
    Ok(())
}

/// The error of a singular collocation system.
fn singular_collocation() -> NumericalError {
    NumericalError::Singular {
        system: "collocation system of the periodic orbit",
    }
}

/// The eigenvalues of a monodromy matrix as Floquet multipliers `[re, im]`: the two nearest
/// 1 (the trivial ones) first, then the others by decreasing modulus; and whether every
/// non-trivial one lies inside the unit circle.
fn floquet_multipliers(monodromy: SMatrix<f64, 5, 5>) -> Result<(Vec<[f64; 2]>, bool), BikeError> {
    let schur = nalgebra::Schur::try_new(monodromy, 1e-15, 10_000).ok_or(
        NumericalError::NoConvergence {
            what: "Floquet multipliers",
            hint: " (the Schur decomposition of the monodromy matrix did not converge)",
        },
    )?;
    let mut mu: Vec<nalgebra::Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    mu.sort_by(|a, b| (a - 1.0).norm().total_cmp(&(b - 1.0).norm()));
    let (trivial, rest) = mu.split_at_mut(2);
    rest.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    let stable = rest.iter().all(|m| m.norm() < 1.0);
    let out = trivial
        .iter()
        .chain(rest.iter())
        .map(|m| [m.re, m.im])
        .collect();
    Ok((out, stable))
}

/// The non-trivial multipliers of `orbit` outside the unit circle.
fn unstable_multipliers(orbit: &PeriodicOrbit) -> usize {
    orbit.floquet_multipliers[2..]
        .iter()
        .filter(|m| m[0].hypot(m[1]) > 1.0)
        .count()
}

/// The change of stability between `before` and `after` (orbit `index` of the branch), if
/// the number of non-trivial multipliers outside the unit circle changes between them.
fn stability_point(
    before: &PeriodicOrbit,
    after: &PeriodicOrbit,
    index: usize,
) -> Option<BranchPoint> {
    if unstable_multipliers(before) == unstable_multipliers(after) {
        return None;
    }
    let (kind, multiplier) = stability_change(after);
    Some(BranchPoint::midway(
        kind,
        before,
        after,
        index,
        Some(multiplier),
    ))
}

/// The kind of a change of stability, from the non-trivial multiplier of `orbit` nearest the
/// unit circle (which has just crossed it).
fn stability_change(orbit: &PeriodicOrbit) -> (BranchPointKind, [f64; 2]) {
    let m = *orbit.floquet_multipliers[2..]
        .iter()
        .min_by(|a, b| {
            (a[0].hypot(a[1]) - 1.0)
                .abs()
                .total_cmp(&(b[0].hypot(b[1]) - 1.0).abs())
        })
        .expect("five multipliers");
    let kind = if m[1].abs() > 1e-6 * m[0].hypot(m[1]) {
        BranchPointKind::Torus
    } else if m[0] > 0.0 {
        BranchPointKind::CyclicFold
    } else {
        BranchPointKind::PeriodDoubling
    };
    (kind, m)
}

/// One step of the pseudo-arclength continuation: from the solution `last` along the
/// tangent (`row`, weighed) by `ds` to the solution `next`.
struct Step<'a> {
    problem: &'a Problem<'a>,
    scale: &'a EnergyScale,
    row: &'a DVector<f64>,
    last: &'a DVector<f64>,
    next: &'a DVector<f64>,
    ds: f64,
    steer0: f64,
}

impl Step<'_> {
    /// The solution and orbit at arclength `s` of the step (Newton's method from
    /// `predicted`).
    fn orbit_at(
        &self,
        s: f64,
        predicted: DVector<f64>,
    ) -> Result<(DVector<f64>, PeriodicOrbit), BikeError> {
        // Near a branch point (a cyclic fold where the energy does not fold) the Jacobian is
        // nearly singular and round-off leaves corrections of about 1e-9 of the unknowns, so
        // the corrector stops there.
        let tolerance = self.problem.opts.tolerance.max(1e-9);
        let (z, iterations) = self.problem.newton(predicted, tolerance, |y| {
            self.problem
                .arclength_system(y, self.scale, self.row, self.last, s)
        })?;
        let orbit = self
            .problem
            .arclength_orbit(&z, self.scale, iterations, self.steer0)?;
        Ok((z, orbit))
    }

    /// The test function of `kind` (see [`BranchPoint`]) at the solution `z`, orbit `orbit`.
    fn test(
        &self,
        kind: BranchPointKind,
        z: &DVector<f64>,
        orbit: &PeriodicOrbit,
    ) -> Result<f64, BikeError> {
        Ok(match kind {
            BranchPointKind::EnergyFold => {
                let tangent = self
                    .problem
                    .branch_tangent(z, self.scale, self.row, self.last)?;
                tangent[z.len() - 1]
            }
            kind => crossing_test(kind, orbit),
        })
    }

    /// The orbit where the test function of `kind` is zero between the step's ends (the
    /// orbits `before` and `after`). Each corrector starts from the interpolation between
    /// the solutions at the ends of the current bracket, so that it starts close even where
    /// the point is a branch point (a cyclic fold where the energy does not fold), at which
    /// the Jacobian itself is singular.
    fn locate(
        &self,
        kind: BranchPointKind,
        before: &PeriodicOrbit,
        after: &PeriodicOrbit,
    ) -> Result<Option<PeriodicOrbit>, BikeError> {
        let g0 = self.test(kind, self.last, before)?;
        let g1 = self.test(kind, self.next, after)?;
        let found = illinois::<_, BikeError>(
            self.ds,
            (g0, (self.last.clone(), before.clone())),
            (g1, (self.next.clone(), after.clone())),
            |s, (sa, (za, _)), (sb, (zb, _))| {
                let predicted = za + (zb - za) * ((s - sa) / (sb - sa));
                let (z, orbit) = self.orbit_at(s, predicted)?;
                Ok((self.test(kind, &z, &orbit)?, (z, orbit)))
            },
        )?;
        Ok(found.map(|(_, orbit)| orbit))
    }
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

    /// The first `count` periodic weave motions of the branch born at the Hopf point `hopf`
    /// (from [`NonlinearModel::weave_hopf`]), on the energy levels of straight running at
    /// speeds `step`, `2 step`, … m/s away from the weave speed on the side where the
    /// orbits exist (below it when supercritical). The branch ends early where Newton's
    /// method fails; the orbits found are returned.
    pub fn weave_orbits(
        &self,
        hopf: &HopfPoint,
        count: usize,
        step: f64,
        opts: &CollocationOptions,
    ) -> Result<Vec<PeriodicOrbit>, BikeError> {
        Ok(self.natural_branch(hopf, count, step, opts)?.0)
    }

    /// [`NonlinearModel::weave_orbits`] with the collocation solutions of the orbits, all on
    /// the last orbit's mesh, and that mesh.
    fn natural_branch(
        &self,
        hopf: &HopfPoint,
        count: usize,
        step: f64,
        opts: &CollocationOptions,
    ) -> Result<NaturalBranch, BikeError> {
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
        let q: Vec<nalgebra::Complex<f64>> = hopf
            .eigenvector
            .iter()
            .map(|z| nalgebra::Complex::new(z[0], z[1]))
            .collect();
        let mut orbits: Vec<PeriodicOrbit> = Vec::new();
        let mut solutions: Vec<DVector<f64>> = Vec::new();
        // One number of intervals along the branch; the mesh points move with the orbits
        // (the earlier solutions are carried onto each new mesh for the secant).
        let mut mesh = uniform_mesh(opts.intervals);
        for k in 1..=count {
            let speed = hopf.speed + side * step * k as f64;
            if speed <= 0.0 {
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
                Err(_) if !orbits.is_empty() => break,
                Err(e) => return Err(e),
            }
        }
        Ok((orbits, solutions, mesh))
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
        let (orbits, solutions, mesh) =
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
