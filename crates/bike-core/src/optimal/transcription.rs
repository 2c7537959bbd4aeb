//! The collocation problem as a nonlinear program over `z = [z_0, …, z_{N-1}, (T)]` (the
//! node variables `[x, u]` in order, a free duration last): its objective, defects, exact
//! derivatives and Lagrangian Hessian for the interior-point method, and the solution read
//! off its last iterate.

use super::problem::{Problem, Solution, SolverOptions};
use super::system::{ControlSystem, NoRunningCost, NodeLinearization, RunningCost, node_cost};
use crate::error::BikeError;
use crate::numerics::interior_point::{self, LagrangianHessian, Program, Settings};
use rayon::prelude::*;

/// The collocation problem as a nonlinear program over `z = [z_0, …, z_{N-1}, (T)]`.
pub(super) struct Transcription<'a, S, C> {
    pub(super) system: &'a S,
    pub(super) cost: &'a C,
    pub(super) problem: &'a Problem,
    pub(super) nx: usize,
    pub(super) nv: usize,
    pub(super) n: usize,
    pub(super) nz: usize,
    /// Number of constraints.
    pub(super) m: usize,
    /// Fixed boundary values: index into z, value.
    pub(super) fixed: Vec<(usize, f64)>,
    /// Bounds of every variable of z (infinite where none).
    pub(super) lo: Vec<f64>,
    pub(super) hi: Vec<f64>,
    /// Weights of f_k and f_{k+1} in the defects.
    pub(super) a: f64,
    pub(super) b: f64,
}

/// Rates, Jacobian and node cost (value, gradient, Hessian) at every node.
pub(super) struct Evaluation {
    pub(super) nodes: Vec<NodeLinearization>,
    pub(super) costs: Vec<(f64, Vec<f64>, Vec<f64>)>,
}

impl<'a, S: ControlSystem, C: RunningCost> Transcription<'a, S, C> {
    pub(super) fn new(system: &'a S, cost: &'a C, problem: &'a Problem) -> Self {
        let (nx, nu) = (system.state_size(), system.input_size());
        let nv = nx + nu;
        let n = problem.nodes;
        let nz = n * nv + usize::from(problem.free_duration.is_some());
        let fixed: Vec<(usize, f64)> = problem
            .initial
            .iter()
            .enumerate()
            .filter_map(|(i, v)| v.map(|v| (i, v)))
            .chain(
                problem
                    .terminal
                    .iter()
                    .enumerate()
                    .filter_map(|(i, v)| v.map(|v| ((n - 1) * nv + i, v))),
            )
            .collect();
        let mut lo = vec![f64::NEG_INFINITY; nz];
        let mut hi = vec![f64::INFINITY; nz];
        if !problem.lower.is_empty() {
            for k in 0..n {
                for j in 0..nv {
                    lo[k * nv + j] = problem.lower[j];
                    hi[k * nv + j] = problem.upper[j];
                }
            }
            // A fixed value is kept by its equality; its bound would only make the
            // interior empty.
            for &(j, _) in &fixed {
                lo[j] = f64::NEG_INFINITY;
                hi[j] = f64::INFINITY;
            }
        }
        if let Some((l, u)) = problem.free_duration {
            lo[nz - 1] = l;
            hi[nz - 1] = u;
        }
        let (a, b) = problem.collocation.weights();
        Transcription {
            system,
            cost,
            problem,
            nx,
            nv,
            n,
            nz,
            m: (n - 1) * nx + fixed.len(),
            fixed,
            lo,
            hi,
            a,
            b,
        }
    }

    pub(super) fn free(&self) -> bool {
        self.problem.free_duration.is_some()
    }

    /// The duration at `z`, s.
    pub(super) fn duration(&self, z: &[f64]) -> f64 {
        if self.free() {
            z[self.nz - 1]
        } else {
            self.problem.duration
        }
    }

    /// Trapezoidal quadrature factor of node `k` (a fraction of the spacing).
    pub(super) fn omega(&self, k: usize) -> f64 {
        if k == 0 || k == self.n - 1 { 0.5 } else { 1.0 }
    }

    /// The starting point, strictly inside the bounds.
    pub(super) fn start(&self) -> Vec<f64> {
        let (nx, nv, n, p) = (self.nx, self.nv, self.n, self.problem);
        let mut z = vec![0.0; self.nz];
        for k in 0..n {
            let s = k as f64 / (n - 1) as f64;
            match &p.guess {
                Some(g) => z[k * nv..k * nv + g[k].len()].copy_from_slice(&g[k]),
                None => {
                    for i in 0..nx {
                        let a = p.initial[i].or(p.terminal[i]).unwrap_or(0.0);
                        let b = p.terminal[i].or(p.initial[i]).unwrap_or(0.0);
                        z[k * nv + i] = a + (b - a) * s;
                    }
                }
            }
        }
        if self.free() {
            z[self.nz - 1] = p.duration;
        }
        for &(j, v) in &self.fixed {
            z[j] = v;
        }
        for j in 0..self.nz {
            let (l, u) = (self.lo[j], self.hi[j]);
            // Push into the interior (as IPOPT does, by 1e-2 of the bound or the range).
            let pad = |b: f64| 1e-2 * b.abs().max(1.0);
            let (mut l2, mut u2) = (l + pad(l), u - pad(u));
            if l.is_finite() && u.is_finite() && l2 >= u2 {
                l2 = l + 0.25 * (u - l);
                u2 = u - 0.25 * (u - l);
            }
            if l.is_finite() {
                z[j] = z[j].max(l2);
            }
            if u.is_finite() {
                z[j] = z[j].min(u2);
            }
        }
        z
    }

    /// The multipliers of node k's rates: `(μ_k, ν_k)` with `μ_k = -h (b λ_{k-1} + a λ_k)`
    /// and `ν_k = μ_k / T` (its derivative in T).
    pub(super) fn node_multipliers(
        &self,
        z: &[f64],
        lambda: &[f64],
        k: usize,
    ) -> (Vec<f64>, Vec<f64>) {
        let nx = self.nx;
        let hf = 1.0 / (self.n - 1) as f64;
        let nu: Vec<f64> = (0..nx)
            .map(|i| {
                let before = if k > 0 { lambda[(k - 1) * nx + i] } else { 0.0 };
                let after = if k < self.n - 1 {
                    lambda[k * nx + i]
                } else {
                    0.0
                };
                -hf * (self.b * before + self.a * after)
            })
            .collect();
        let t = self.duration(z);
        (nu.iter().map(|v| v * t).collect(), nu)
    }

    /// Solve by the interior-point method, the nodes' times, states, inputs and multipliers
    /// read off the last iterate.
    pub(super) fn solve(&self, opts: &SolverOptions) -> Result<Solution, BikeError> {
        let (nx, nv, n) = (self.nx, self.nv, self.n);
        let hf = 1.0 / (n - 1) as f64;
        let settings = Settings {
            max_iterations: opts.max_iterations,
            tolerance: opts.tolerance,
            system: "KKT system of the optimal control problem",
        };
        let out = interior_point::solve(self, &settings)?;
        let z = &out.z;
        let t = self.duration(z);
        Ok(Solution {
            end: out.end,
            iterations: out.iterations,
            objective: out.objective,
            max_constraint_violation: out.max_constraint_violation,
            stationarity: out.stationarity,
            complementarity: out.complementarity,
            times: (0..n).map(|k| k as f64 * t * hf).collect(),
            states: (0..n).map(|k| z[k * nv..k * nv + nx].to_vec()).collect(),
            inputs: (0..n)
                .map(|k| z[k * nv + nx..(k + 1) * nv].to_vec())
                .collect(),
            multipliers: out
                .lambda
                .chunks(nx)
                .take(n - 1)
                .map(<[f64]>::to_vec)
                .collect(),
        })
    }
}

impl<S: ControlSystem, C: RunningCost> Program for Transcription<'_, S, C> {
    type Point = Evaluation;

    fn sizes(&self) -> (usize, usize) {
        (self.nz, self.m)
    }

    fn lower(&self) -> &[f64] {
        &self.lo
    }

    fn upper(&self) -> &[f64] {
        &self.hi
    }

    fn start(&self) -> Vec<f64> {
        Transcription::start(self)
    }

    fn evaluate(&self, z: &[f64], derivatives: bool) -> Result<Evaluation, BikeError> {
        let (nx, nv) = (self.nx, self.nv);
        let nodes: Vec<NodeLinearization> = (0..self.n)
            .into_par_iter()
            .map(|k| {
                let zk = &z[k * nv..(k + 1) * nv];
                if derivatives {
                    self.system.linearization(zk)
                } else {
                    Ok(NodeLinearization {
                        rates: self.system.rates(&zk[..nx], &zk[nx..])?,
                        jacobian: Vec::new(),
                    })
                }
            })
            .collect::<Result<_, _>>()?;
        let costs = (0..self.n)
            .map(|k| {
                let zk = &z[k * nv..(k + 1) * nv];
                if derivatives {
                    node_cost(self.cost, &self.problem.input_weights, nx, zk)
                } else {
                    let value = self.cost.cost(zk)
                        + (0..nv - nx)
                            .map(|i| self.problem.input_weights[i] * zk[nx + i].powi(2))
                            .sum::<f64>();
                    (value, Vec::new(), Vec::new())
                }
            })
            .collect();
        Ok(Evaluation { nodes, costs })
    }

    fn objective(&self, z: &[f64], e: &Evaluation) -> f64 {
        let h = self.duration(z) / (self.n - 1) as f64;
        let running: f64 = (0..self.n).map(|k| self.omega(k) * e.costs[k].0).sum();
        h * running + self.problem.time_weight * self.duration(z)
    }

    fn gradient(&self, z: &[f64], e: &Evaluation) -> Vec<f64> {
        let hf = 1.0 / (self.n - 1) as f64;
        let h = self.duration(z) * hf;
        let mut g = vec![0.0; self.nz];
        for k in 0..self.n {
            for j in 0..self.nv {
                g[k * self.nv + j] = h * self.omega(k) * e.costs[k].1[j];
            }
        }
        if self.free() {
            g[self.nz - 1] = hf
                * (0..self.n)
                    .map(|k| self.omega(k) * e.costs[k].0)
                    .sum::<f64>()
                + self.problem.time_weight;
        }
        g
    }

    fn constraints(&self, z: &[f64], e: &Evaluation) -> Vec<f64> {
        let (nx, nv) = (self.nx, self.nv);
        let h = self.duration(z) / (self.n - 1) as f64;
        let mut c = Vec::with_capacity(self.m);
        for k in 0..self.n - 1 {
            for i in 0..nx {
                c.push(
                    z[(k + 1) * nv + i]
                        - z[k * nv + i]
                        - h * (self.a * e.nodes[k].rates[i] + self.b * e.nodes[k + 1].rates[i]),
                );
            }
        }
        c.extend(self.fixed.iter().map(|&(j, v)| z[j] - v));
        c
    }

    /// The constraints' Jacobian as (row, column, value), every structural entry written.
    fn jacobian(&self, z: &[f64], e: &Evaluation) -> Vec<(usize, usize, f64)> {
        let (nx, nv) = (self.nx, self.nv);
        let hf = 1.0 / (self.n - 1) as f64;
        let h = self.duration(z) * hf;
        let mut out = Vec::new();
        for k in 0..self.n - 1 {
            for i in 0..nx {
                let row = k * nx + i;
                for (node, w, sign) in [(k, self.a, -1.0), (k + 1, self.b, 1.0)] {
                    let jac = &e.nodes[node].jacobian;
                    for j in 0..nv {
                        let mut v = -h * w * jac[i * nv + j];
                        if j == i {
                            v += sign;
                        }
                        out.push((row, node * nv + j, v));
                    }
                }
                if self.free() {
                    let v = -hf * (self.a * e.nodes[k].rates[i] + self.b * e.nodes[k + 1].rates[i]);
                    out.push((row, self.nz - 1, v));
                }
            }
        }
        for (r, &(j, _)) in self.fixed.iter().enumerate() {
            out.push(((self.n - 1) * nx + r, j, 1.0));
        }
        out
    }

    /// The node blocks of the Lagrangian's Hessian (the cost's and the multiplier-weighted
    /// rates'), and with a free duration its row: `∂²/∂T∂z_k = hf ω_k ∇L_k + J_kᵀ ν_k`.
    fn hessian(
        &self,
        z: &[f64],
        eval: &Evaluation,
        lambda: &[f64],
    ) -> Result<LagrangianHessian, BikeError> {
        let (nx, nv, n) = (self.nx, self.nv, self.n);
        let hf = 1.0 / (n - 1) as f64;
        let t = self.duration(z);
        let h = t * hf;
        let blocks: Vec<Vec<f64>> = (0..n)
            .into_par_iter()
            .map(|k| {
                let (mu_k, _) = self.node_multipliers(z, lambda, k);
                let zk = &z[k * nv..(k + 1) * nv];
                let mut hk = self.system.weighted_hessian(zk, &mu_k, &eval.nodes[k])?;
                for (x, c) in hk.iter_mut().zip(&eval.costs[k].2) {
                    *x += h * self.omega(k) * c;
                }
                Ok(hk)
            })
            .collect::<Result<_, BikeError>>()?;
        let border = self.free().then(|| {
            (0..n)
                .flat_map(|k| {
                    let (_, nu_k) = self.node_multipliers(z, lambda, k);
                    let jk = &eval.nodes[k].jacobian;
                    (0..nv)
                        .map(|j| {
                            hf * self.omega(k) * eval.costs[k].1[j]
                                + (0..nx).map(|i| nu_k[i] * jk[i * nv + j]).sum::<f64>()
                        })
                        .collect::<Vec<_>>()
                })
                .collect()
        });
        Ok(LagrangianHessian {
            block: nv,
            blocks,
            border,
        })
    }
}

/// Solve `problem` for `system` with the effort as the only running cost.
pub fn solve<S: ControlSystem>(
    system: &S,
    problem: &Problem,
    opts: &SolverOptions,
) -> Result<Solution, BikeError> {
    solve_with(system, &NoRunningCost, problem, opts)
}

/// Solve `problem` for `system` with the running cost `cost` beside the effort.
pub fn solve_with<S: ControlSystem, C: RunningCost>(
    system: &S,
    cost: &C,
    problem: &Problem,
    opts: &SolverOptions,
) -> Result<Solution, BikeError> {
    let (nx, nu) = (system.state_size(), system.input_size());
    problem.validate(&system.names(), nx, nu)?;
    Transcription::new(system, cost, problem).solve(opts)
}
