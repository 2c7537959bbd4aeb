//! The collocation program for external solvers with the interface of IPOPT.

use super::problem::Problem;
use super::system::{ControlSystem, RunningCost, node_cost};
use super::transcription::{Evaluation, Transcription};
use crate::error::BikeError;
use crate::numerics::interior_point::Program;

/// The collocation problem as the nonlinear program `min J(z)` subject to `c(z) = 0` and
/// `l ≤ z ≤ u` over `z = [z_0, …, z_{N-1}, (T)]` (node variables `[x, u]` in order, the free
/// duration last), for an external NLP solver with the interface of IPOPT: the same
/// transcription [`solve_with`](super::solve_with) solves, its derivatives exact (dual and hyper-dual numbers),
/// its Jacobian and Hessian as triplets on a fixed pattern.
pub struct Nlp<'a, S, C> {
    t: Transcription<'a, S, C>,
}

/// An entry of a sparse matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entry {
    /// Its row.
    pub row: usize,
    /// Its column.
    pub column: usize,
    /// Its value.
    pub value: f64,
}

fn entry((row, column, value): (usize, usize, f64)) -> Entry {
    Entry { row, column, value }
}

impl<'a, S: ControlSystem, C: RunningCost> Nlp<'a, S, C> {
    /// The program of `problem` for `system` with the running cost `cost`.
    pub fn new(system: &'a S, cost: &'a C, problem: &'a Problem) -> Result<Self, BikeError> {
        let (nx, nu) = (system.state_size(), system.input_size());
        problem.validate(&system.names(), nx, nu)?;
        Ok(Nlp {
            t: Transcription::new(system, cost, problem),
        })
    }

    /// Numbers of unknowns and of constraints.
    pub fn sizes(&self) -> (usize, usize) {
        (self.t.nz, self.t.m)
    }

    /// Lower and upper bounds of the unknowns (infinite where none; fixed boundary values
    /// are constraints, not bounds).
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (self.t.lo.clone(), self.t.hi.clone())
    }

    /// The starting point [`solve_with`](super::solve_with) uses (the guess, inside the bounds).
    pub fn start(&self) -> Vec<f64> {
        self.t.start()
    }

    /// The objective `J(z)`.
    pub fn objective(&self, z: &[f64]) -> Result<f64, BikeError> {
        Ok(self.t.objective(z, &self.t.evaluate(z, false)?))
    }

    /// The gradient `∇J(z)` (the running cost's derivatives only; no rates are evaluated).
    pub fn gradient(&self, z: &[f64]) -> Result<Vec<f64>, BikeError> {
        let t = &self.t;
        let costs = (0..t.n)
            .map(|k| {
                node_cost(
                    t.cost,
                    &t.problem.input_weights,
                    t.nx,
                    &z[k * t.nv..(k + 1) * t.nv],
                )
            })
            .collect();
        let e = Evaluation {
            nodes: Vec::new(),
            costs,
        };
        Ok(t.gradient(z, &e))
    }

    /// The constraints `c(z)`: the defects (one row of states per interval), then the fixed
    /// boundary values.
    pub fn constraints(&self, z: &[f64]) -> Result<Vec<f64>, BikeError> {
        Ok(self.t.constraints(z, &self.t.evaluate(z, false)?))
    }

    /// The constraints' Jacobian, every structural entry in the same order at every `z`.
    pub fn jacobian(&self, z: &[f64]) -> Result<Vec<Entry>, BikeError> {
        let triplets = self.t.jacobian(z, &self.t.evaluate(z, true)?);
        Ok(triplets.into_iter().map(entry).collect())
    }

    /// The lower triangle (row ≥ column) of the Hessian of `σ J + λᵀ c`, every structural
    /// entry in the same order at every `z`.
    pub fn hessian(&self, z: &[f64], sigma: f64, lambda: &[f64]) -> Result<Vec<Entry>, BikeError> {
        let t = &self.t;
        let (nx, nv, n) = (t.nx, t.nv, t.n);
        let e = t.evaluate(z, true)?;
        let hf = 1.0 / (n - 1) as f64;
        let h = t.duration(z) * hf;
        let mut out = Vec::new();
        for k in 0..n {
            let (mu_k, nu_k) = t.node_multipliers(z, lambda, k);
            let hk = t
                .system
                .weighted_hessian(&z[k * nv..(k + 1) * nv], &mu_k, &e.nodes[k])?;
            for a in 0..nv {
                for b in 0..=a {
                    let v = hk[a * nv + b] + sigma * h * t.omega(k) * e.costs[k].2[a * nv + b];
                    out.push(entry((k * nv + a, k * nv + b, v)));
                }
            }
            if t.free() {
                let jk = &e.nodes[k].jacobian;
                for j in 0..nv {
                    let v = sigma * hf * t.omega(k) * e.costs[k].1[j]
                        + (0..nx).map(|i| nu_k[i] * jk[i * nv + j]).sum::<f64>();
                    out.push(entry((t.nz - 1, k * nv + j, v)));
                }
            }
        }
        if t.free() {
            out.push(entry((t.nz - 1, t.nz - 1, 0.0)));
        }
        Ok(out)
    }
}
