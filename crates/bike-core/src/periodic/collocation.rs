//! The collocation problem of one energy level (or of the arclength continuation, with the
//! energy an unknown): its residual and exact Jacobian by mesh interval, Newton's method on
//! it, the mesh adapted to a solution, the monodromy matrix of the collocated variational
//! equations, and the orbit a solution describes.

use super::condensed::{self, Blocks};
use super::mesh::{
    collocation_matrices, gauss_points, gauss_weights, node_tau, remesh, uniform_mesh,
};
use super::orbit::{CollocationOptions, PeriodicOrbit, floquet_multipliers};
use super::point;
use crate::dynamics::NonlinearModel;
use crate::error::{BikeError, InputError, NumericalError};
use crate::kinematics::Handlebar;
use nalgebra::{DMatrix, DVector, SMatrix};

/// The collocation problem of one energy level.
pub(super) struct Problem<'a> {
    pub(super) model: &'a NonlinearModel,
    pub(super) geo: point::Geometries,
    pub(super) opts: CollocationOptions,
    pub(super) l: Vec<Vec<f64>>,
    pub(super) d: Vec<Vec<f64>>,
    pub(super) energy: f64,
    pub(super) pitch_guess: f64,
    /// The mesh points in `τ`, from 0 to 1 (`intervals + 1` of them).
    pub(super) mesh: Vec<f64>,
    /// `∂f/∂x` at the Gauss points of the last Newton system, with the unknowns and mesh it
    /// was made at (the Floquet multipliers reuse it at the solution).
    pub(super) jacobians: std::cell::RefCell<Option<GaussJacobians>>,
}

/// The unknowns and mesh of a collocation system, and `∂f/∂x` at its Gauss points (interval
/// by interval).
pub(super) type GaussJacobians = (DVector<f64>, Vec<f64>, Vec<[[f64; 5]; 5]>);

impl<'a> Problem<'a> {
    pub(super) fn new(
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
    pub(super) fn with_mesh(mut self, mesh: &[f64]) -> Self {
        self.mesh = mesh.to_vec();
        self
    }

    /// `τ` of node `g` (node `i` of interval `j` is `g = j m + i`).
    pub(super) fn node_tau(&self, g: usize) -> f64 {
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
    pub(super) fn adapted_mesh(&self, z: &DVector<f64>) -> Option<Vec<f64>> {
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
    pub(super) fn solve_adaptive(
        &mut self,
        z: DVector<f64>,
    ) -> Result<(DVector<f64>, usize), BikeError> {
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

    pub(super) fn nodes(&self) -> usize {
        self.opts.intervals * self.opts.degree
    }

    /// `f` and its Jacobian at `x`.
    pub(super) fn f_and_jacobian(
        &self,
        x: &[f64; 5],
    ) -> Result<([f64; 5], [[f64; 5]; 5]), BikeError> {
        let d = point::derivatives(&self.geo, x, self.pitch_guess)?;
        Ok((d.rates, d.jacobian))
    }

    /// `E` at `x`, J.
    pub(super) fn energy_at(&self, x: &[f64; 5]) -> Result<f64, BikeError> {
        point::energy(&self.geo, x, self.pitch_guess)
    }

    /// The mean over `τ` of the rear wheel rate of the solution `z`, by Gauss quadrature on
    /// each interval (weights from the Lagrange basis at the Gauss points).
    pub(super) fn mean_rear_wheel_rate(&self, z: &DVector<f64>) -> f64 {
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
    pub(super) fn gauss_state(&self, z: &DVector<f64>, j: usize, k: usize) -> ([f64; 5], [f64; 5]) {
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
    pub(super) fn floquet(&self, z: &DVector<f64>) -> Result<SMatrix<f64, 5, 5>, BikeError> {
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
    pub(super) fn system(&self, z: &DVector<f64>) -> Result<Blocks, BikeError> {
        self.system_at(z, self.energy, 2)
    }

    /// [`Problem::system`] on the level `energy` instead of the problem's own, with `border`
    /// unknowns after the nodes (`T`, `λ`, then any the caller adds; their columns zero
    /// here).
    pub(super) fn system_at(
        &self,
        z: &DVector<f64>,
        energy: f64,
        border: usize,
    ) -> Result<Blocks, BikeError> {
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
    pub(super) fn arclength_system(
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
    pub(super) fn arclength_orbit(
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
    pub(super) fn branch_tangent(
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
    pub(super) fn solve(&self, z: DVector<f64>) -> Result<(DVector<f64>, usize), BikeError> {
        self.newton(z, self.opts.tolerance, |z| self.system(z))
    }

    /// Newton's method on `system`, to `tolerance` (scaled by the unknowns).
    pub(super) fn newton(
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

    pub(super) fn orbit(
        &self,
        z: &DVector<f64>,
        iterations: usize,
        steer0: f64,
    ) -> Result<PeriodicOrbit, BikeError> {
        self.orbit_at(z, self.energy, iterations, steer0)
    }

    /// [`Problem::orbit`] of a solution on the level `energy`.
    pub(super) fn orbit_at(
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

/// The energy as an arclength unknown, in m/s of straight running near `speed`: `E =
/// reference + de_dv e` (a scale only, so a central difference serves for `de_dv`).
#[derive(Debug, Clone, Copy)]
pub(super) struct EnergyScale {
    /// Energy of straight running at the speed, J.
    pub(super) reference: f64,
    /// Its derivative with respect to the speed, J s/m.
    pub(super) de_dv: f64,
}

impl EnergyScale {
    pub(super) fn new(
        model: &NonlinearModel,
        speed: f64,
        handlebar: Handlebar,
    ) -> Result<Self, BikeError> {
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
    pub(super) fn energy(&self, e: f64) -> f64 {
        self.reference + self.de_dv * e
    }
}

/// Refuse meshes the collocation cannot use.
pub(super) fn check_collocation(opts: &CollocationOptions) -> Result<(), BikeError> {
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
pub(super) fn singular_collocation() -> NumericalError {
    NumericalError::Singular {
        system: "collocation system of the periodic orbit",
    }
}
