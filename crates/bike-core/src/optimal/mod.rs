//! Optimal control by direct collocation: the input history that carries a system between
//! given boundary conditions, within bounds, at the least cost
//! `J = ∫ (Σ r_i u_i² + L(x, u)) dt + w_T T`.
//!
//! The unknowns are the states and inputs at `N` equally spaced nodes, and the duration `T`
//! when it is free. The constraints are the collocation defects, trapezoidal
//! `x_{k+1} - x_k - h/2 (f_k + f_{k+1}) = 0` or backward Euler `x_{k+1} - x_k - h f_{k+1} = 0`
//! with `h = T / (N - 1)`, and the fixed boundary values; the objective is the trapezoidal
//! sum of the running cost. Bounds on the node variables (`l ≤ z ≤ u`, at every node) are
//! kept by a primal-dual interior-point method: the barrier `-μ Σ ln(z - l) - μ Σ ln(u - z)`
//! with the bound multipliers as unknowns, the fraction-to-the-boundary rule and a
//! monotonically falling `μ` (Nocedal & Wright 2006, ch. 19; Wächter & Biegler 2006). Each
//! Newton step of the Karush–Kuhn–Tucker conditions solves the sparse saddle-point system
//! `[H + Σ + δI, Aᵀ; A, 0]` (exact Hessian `H` of the Lagrangian, `Σ` from the bounds, `δ`
//! a regularization raised until the step descends), factored by faer's sparse LU with the
//! symbolic factorization made once, under a backtracking line search on the ℓ1 merit
//! function. Without bounds this is sequential quadratic programming with the exact Hessian.
//! Jacobians come from dual numbers (one direction per node variable) and Hessians from
//! hyper-dual numbers (one pair of directions at a time), so all derivatives are exact. The
//! inputs are piecewise linear between the nodes, as a
//! [`Signal::Table`](crate::simulate::Signal::Table) plays them back.

mod bicycle;
mod path;

pub use bicycle::{
    Manoeuvre, ManoeuvreObjective, STATE_NAMES, SteerControlled, lane_change, lane_change_problem,
    lane_change_with, nodes_trajectory, path_following,
};
pub use path::{Path, PathTracking};

use crate::error::{BikeError, InputError, NumericalError};
use crate::scalar::Real;
use faer::Mat;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::lu::{LuSymbolicParams, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat, Triplet};
use faer::{Conj, Par};
use num_dual::{Dual64, HyperDual64};
use rayon::prelude::*;

/// A control system `x' = f(x, u)` whose rates can be evaluated in any [`Real`] scalar (so
/// that their derivatives are exact).
pub trait ControlSystem: Sync {
    /// Number of states.
    fn state_size(&self) -> usize;
    /// Number of inputs (including any algebraic node variables the rates ignore, such as a
    /// path parameter).
    fn input_size(&self) -> usize;
    /// The rates `f(x, u)` (one per state).
    fn rates<T: Real>(&self, x: &[T], u: &[T]) -> Result<Vec<T>, BikeError>;

    /// For each variable of `[x, u]`, whether the rates may depend on it nonlinearly
    /// together with any variable; second derivatives involving the others are zero and are
    /// not evaluated. By default all.
    fn curved(&self) -> Vec<bool> {
        vec![true; self.state_size() + self.input_size()]
    }

    /// The name of each variable of `[x, u]`, for messages. By default `z0, z1, ...`.
    fn names(&self) -> Vec<String> {
        (0..self.state_size() + self.input_size())
            .map(|i| format!("z{i}"))
            .collect()
    }

    /// The rates and their Jacobian at `z = [x, u]` (row-major, `nx × nv`), exact. By default
    /// [`node_jacobian`] (dual numbers, one direction per variable); a system may use its
    /// structure (variables the rates ignore, symmetries), as long as the result is the same.
    fn linearization(&self, z: &[f64]) -> Result<NodeLinearization, BikeError>
    where
        Self: Sized,
    {
        node_jacobian(self, z)
    }

    /// The Hessian (`nv × nv`, row-major) of `μᵀ f` at `z`, exact, given the
    /// [`linearization`](Self::linearization) there. By default [`node_hessian`] (hyper-dual
    /// numbers, one pair of [`curved`](Self::curved) variables at a time); a system may use
    /// its structure, as long as the result is the same.
    fn weighted_hessian(
        &self,
        z: &[f64],
        mu: &[f64],
        linearization: &NodeLinearization,
    ) -> Result<Vec<f64>, BikeError>
    where
        Self: Sized,
    {
        let _ = linearization;
        node_hessian(self, z, mu)
    }
}

/// A running cost `L(x, u)` (per second) beside the effort, differentiated exactly.
pub trait RunningCost: Sync {
    /// The cost rate at one node's variables `z = [x, u]`.
    fn cost<T: Real>(&self, z: &[T]) -> T;
}

/// No running cost beyond the effort.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoRunningCost;

impl RunningCost for NoRunningCost {
    fn cost<T: Real>(&self, _z: &[T]) -> T {
        T::from(0.0)
    }
}

/// How the states are carried from node to node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Collocation {
    /// `x_{k+1} - x_k - h/2 (f_k + f_{k+1}) = 0`: second order.
    #[default]
    Trapezoidal,
    /// `x_{k+1} - x_k - h f_{k+1} = 0`: first order (opty's default).
    BackwardEuler,
}

impl Collocation {
    /// The weights `(a, b)` of `f_k` and `f_{k+1}` in the defect.
    fn weights(self) -> (f64, f64) {
        match self {
            Collocation::Trapezoidal => (0.5, 0.5),
            Collocation::BackwardEuler => (0.0, 1.0),
        }
    }
}

/// An optimal control problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Duration, s: fixed, or the starting guess when [`free_duration`](Self::free_duration)
    /// is set.
    pub duration: f64,
    /// Lower and upper bound of the duration when it is free, s.
    pub free_duration: Option<(f64, f64)>,
    /// Number of nodes (at least 10).
    pub nodes: usize,
    /// Initial value of each state, `None` where free.
    pub initial: Vec<Option<f64>>,
    /// Final value of each state, `None` where free.
    pub terminal: Vec<Option<f64>>,
    /// Effort weight `r_i` of each input (non-negative), per unit² and second.
    pub input_weights: Vec<f64>,
    /// Weight `w_T` of the duration in the objective (non-negative), per second.
    pub time_weight: f64,
    /// Lower bound of each node variable `[x, u]` at every node (`-∞` where unbounded);
    /// empty: no bounds. Fixed boundary values must lie within the bounds.
    pub lower: Vec<f64>,
    /// Upper bound of each node variable (`+∞` where unbounded); empty: no bounds.
    pub upper: Vec<f64>,
    /// The collocation rule.
    pub collocation: Collocation,
    /// Starting guess at the nodes (one row per node): the states (inputs start at zero) or
    /// the states and inputs; `None`: linear between the boundary values (free ones held at
    /// the other end's value, or zero).
    pub guess: Option<Vec<Vec<f64>>>,
}

impl Problem {
    /// A minimum-effort transfer over a fixed `duration` (s) on `nodes` nodes, without
    /// bounds, trapezoidal.
    pub fn new(
        duration: f64,
        nodes: usize,
        initial: Vec<Option<f64>>,
        terminal: Vec<Option<f64>>,
        input_weights: Vec<f64>,
    ) -> Problem {
        Problem {
            duration,
            free_duration: None,
            nodes,
            initial,
            terminal,
            input_weights,
            time_weight: 0.0,
            lower: Vec::new(),
            upper: Vec::new(),
            collocation: Collocation::Trapezoidal,
            guess: None,
        }
    }
}

/// Options of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions {
    /// Most Newton iterations.
    pub max_iterations: usize,
    /// Converged when the stationarity residual `|∇J + Aᵀλ - z_L + z_U|∞`, the constraint
    /// violation `|c|∞` and the complementarity `max (z - l) z_L, (u - z) z_U` are all below
    /// this.
    pub tolerance: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            max_iterations: 200,
            tolerance: 1e-8,
        }
    }
}

/// The solution, or the solver's last iterate when it did not converge.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Whether all residuals fell below the tolerance.
    pub converged: bool,
    /// Newton iterations made.
    pub iterations: usize,
    /// The objective `J` (trapezoidal sum of the running cost, plus `w_T T`).
    pub objective: f64,
    /// Largest |constraint| (defects and boundary values).
    pub max_constraint_violation: f64,
    /// Largest |∇J + Aᵀ λ - z_L + z_U|: first-order optimality.
    pub stationarity: f64,
    /// Largest complementarity product of a bound and its multiplier (zero without bounds).
    pub complementarity: f64,
    /// Node times, s.
    pub times: Vec<f64>,
    /// States at the nodes.
    pub states: Vec<Vec<f64>>,
    /// Inputs at the nodes.
    pub inputs: Vec<Vec<f64>>,
    /// The multipliers of the defects, one row of states per interval.
    pub multipliers: Vec<Vec<f64>>,
}

/// Rates and Jacobian (row-major, `nx × (nx + nu)`) at one node.
pub type NodeLinearization = (Vec<f64>, Vec<f64>);

/// Rates and Jacobian (row-major, `nx × (nx + nu)`) at `z = [x, u]`, exact by dual
/// numbers, one direction at a time.
pub fn node_jacobian<S: ControlSystem>(
    s: &S,
    z: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), BikeError> {
    let (nx, nv) = (s.state_size(), z.len());
    let mut jac = vec![0.0; nx * nv];
    let mut f = vec![0.0; nx];
    for j in 0..nv {
        let d = dual(z, j);
        let r = s.rates(&d[..nx], &d[nx..])?;
        for i in 0..nx {
            jac[i * nv + j] = r[i].eps;
            f[i] = r[i].re;
        }
    }
    Ok((f, jac))
}

/// Hessian (`nv × nv`, symmetric, row-major) of `μᵀ f` at `z = [x, u]`, exact by hyper-dual
/// numbers, one pair of directions at a time (pairs with a variable that is not
/// [`curved`](ControlSystem::curved) are zero).
pub fn node_hessian<S: ControlSystem>(s: &S, z: &[f64], mu: &[f64]) -> Result<Vec<f64>, BikeError> {
    let (nx, nv) = (s.state_size(), z.len());
    if mu.iter().all(|&m| m == 0.0) {
        // Zero weights (the first iteration's multipliers): the Hessian is zero.
        return Ok(vec![0.0; nv * nv]);
    }
    let curved = s.curved();
    let mut failure = None;
    let h = pair_hessian(nv, &curved, |a, b| {
        let d = hyper_dual(z, a, b);
        match s.rates(&d[..nx], &d[nx..]) {
            Ok(r) => r.iter().zip(mu).map(|(ri, m)| ri.eps1eps2 * m).sum(),
            Err(e) => {
                failure = Some(e);
                0.0
            }
        }
    });
    match failure {
        Some(e) => Err(e),
        None => Ok(h),
    }
}

/// `z` as dual numbers seeded along variable `j`.
pub(super) fn dual(z: &[f64], j: usize) -> Vec<Dual64> {
    (0..z.len())
        .map(|i| {
            let v = Dual64::from(z[i]);
            if i == j { v.derivative() } else { v }
        })
        .collect()
}

/// `z` as hyper-dual numbers seeded along variables `a` and `b`.
pub(super) fn hyper_dual(z: &[f64], a: usize, b: usize) -> Vec<HyperDual64> {
    (0..z.len())
        .map(|i| {
            HyperDual64::new(
                z[i],
                if i == a { 1.0 } else { 0.0 },
                if i == b { 1.0 } else { 0.0 },
                0.0,
            )
        })
        .collect()
}

/// A symmetric `nv × nv` matrix whose entry `(a, b)`, `a ≤ b`, both curved, is `entry(a, b)`
/// (the others zero).
fn pair_hessian(
    nv: usize,
    curved: &[bool],
    mut entry: impl FnMut(usize, usize) -> f64,
) -> Vec<f64> {
    let mut h = vec![0.0; nv * nv];
    for a in 0..nv {
        for b in a..nv {
            if curved[a] && curved[b] {
                let v = entry(a, b);
                h[a * nv + b] = v;
                h[b * nv + a] = v;
            }
        }
    }
    h
}

/// Value, gradient and Hessian (row-major) of the node cost rate `Σ r_i u_i² + L(z)`.
fn node_cost<C: RunningCost>(
    cost: &C,
    weights: &[f64],
    nx: usize,
    z: &[f64],
) -> (f64, Vec<f64>, Vec<f64>) {
    let nv = z.len();
    let mut grad = vec![0.0; nv];
    let mut value = cost.cost(z);
    let mut hess = pair_hessian(nv, &vec![true; nv], |a, b| {
        let r = cost.cost(&hyper_dual(z, a, b));
        if a == b {
            grad[a] = r.eps1;
        }
        r.eps1eps2
    });
    for (i, r) in weights.iter().enumerate() {
        let j = nx + i;
        value += r * z[j] * z[j];
        grad[j] += 2.0 * r * z[j];
        hess[j * nv + j] += 2.0 * r;
    }
    (value, grad, hess)
}

impl Problem {
    fn validate(&self, names: &[String], nx: usize, nu: usize) -> Result<(), InputError> {
        let bad = |reason: String| Err(InputError::InvalidOption { reason });
        let nv = nx + nu;
        if self.nodes < 10 {
            return bad(format!("at least 10 nodes, got {}", self.nodes));
        }
        if self.nodes > 100_000 {
            return bad(format!("at most 100000 nodes, got {}", self.nodes));
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return bad(format!(
                "the duration must be positive, got {} s",
                self.duration
            ));
        }
        if let Some((lo, hi)) = self.free_duration {
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
                return bad(format!(
                    "the free duration's bounds must satisfy 0 < min < max, got [{lo}, {hi}] s"
                ));
            }
        }
        if self.initial.len() != nx || self.terminal.len() != nx {
            return bad(format!(
                "boundary conditions for {nx} states, got {} initial and {} final",
                self.initial.len(),
                self.terminal.len()
            ));
        }
        if self.input_weights.len() != nu
            || self
                .input_weights
                .iter()
                .any(|r| !(r.is_finite() && *r >= 0.0))
        {
            return bad(format!(
                "{nu} non-negative input weights, got {:?}",
                self.input_weights
            ));
        }
        if !(self.time_weight.is_finite() && self.time_weight >= 0.0) {
            return bad(format!(
                "the time weight must be non-negative, got {}",
                self.time_weight
            ));
        }
        let values = self.initial.iter().chain(&self.terminal).flatten();
        if let Some(v) = values.clone().find(|v| !v.is_finite()) {
            return bad(format!("boundary values must be finite, got {v}"));
        }
        if !(self.lower.is_empty() && self.upper.is_empty()) {
            if self.lower.len() != nv || self.upper.len() != nv {
                return bad(format!(
                    "bounds for {nv} node variables, got {} lower and {} upper",
                    self.lower.len(),
                    self.upper.len()
                ));
            }
            for j in 0..nv {
                let (lo, hi) = (self.lower[j], self.upper[j]);
                if lo.is_nan() || hi.is_nan() || lo >= hi || lo == f64::INFINITY {
                    return bad(format!(
                        "infeasible bound on {}: [{lo}, {hi}] is empty",
                        names[j]
                    ));
                }
            }
            for (end, values) in [("initial", &self.initial), ("final", &self.terminal)] {
                for (i, v) in values.iter().enumerate() {
                    if let Some(v) = *v {
                        if v < self.lower[i] || v > self.upper[i] {
                            return bad(format!(
                                "infeasible bound on {}: the {end} value {v} is outside [{}, {}]",
                                names[i], self.lower[i], self.upper[i]
                            ));
                        }
                    }
                }
            }
        }
        if let Some(g) = &self.guess {
            if g.len() != self.nodes || g.iter().any(|r| r.len() != nx && r.len() != nv) {
                return bad(format!(
                    "the guess must have {} rows of {nx} states or {nv} states and inputs",
                    self.nodes
                ));
            }
        }
        Ok(())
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

/// The collocation problem as the nonlinear program `min J(z)` subject to `c(z) = 0` and
/// `l ≤ z ≤ u` over `z = [z_0, …, z_{N-1}, (T)]` (node variables `[x, u]` in order, the free
/// duration last), for an external NLP solver with the interface of IPOPT: the same
/// transcription [`solve_with`] solves, its derivatives exact (dual and hyper-dual numbers),
/// its Jacobian and Hessian as triplets on a fixed pattern.
pub struct Nlp<'a, S, C> {
    t: Transcription<'a, S, C>,
}

/// A sparse matrix entry: row, column, value.
pub type Entry = (usize, usize, f64);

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

    /// The starting point [`solve_with`] uses (the guess, inside the bounds).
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
        Ok(self.t.jacobian(z, &self.t.evaluate(z, true)?))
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
                    out.push((k * nv + a, k * nv + b, v));
                }
            }
            if t.free() {
                let jk = &e.nodes[k].1;
                for j in 0..nv {
                    let v = sigma * hf * t.omega(k) * e.costs[k].1[j]
                        + (0..nx).map(|i| nu_k[i] * jk[i * nv + j]).sum::<f64>();
                    out.push((t.nz - 1, k * nv + j, v));
                }
            }
        }
        if t.free() {
            out.push((t.nz - 1, t.nz - 1, 0.0));
        }
        Ok(out)
    }
}

/// The collocation problem as a nonlinear program over `z = [z_0, …, z_{N-1}, (T)]`.
struct Transcription<'a, S, C> {
    system: &'a S,
    cost: &'a C,
    problem: &'a Problem,
    nx: usize,
    nv: usize,
    n: usize,
    nz: usize,
    /// Number of constraints.
    m: usize,
    /// Fixed boundary values: index into z, value.
    fixed: Vec<(usize, f64)>,
    /// Bounds of every variable of z (infinite where none).
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// Weights of f_k and f_{k+1} in the defects.
    a: f64,
    b: f64,
}

/// Rates, Jacobian and node cost (value, gradient, Hessian) at every node.
struct Evaluation {
    nodes: Vec<NodeLinearization>,
    costs: Vec<(f64, Vec<f64>, Vec<f64>)>,
}

impl<'a, S: ControlSystem, C: RunningCost> Transcription<'a, S, C> {
    fn new(system: &'a S, cost: &'a C, problem: &'a Problem) -> Self {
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

    fn free(&self) -> bool {
        self.problem.free_duration.is_some()
    }

    /// The duration at `z`, s.
    fn duration(&self, z: &[f64]) -> f64 {
        if self.free() {
            z[self.nz - 1]
        } else {
            self.problem.duration
        }
    }

    /// Trapezoidal quadrature factor of node `k` (a fraction of the spacing).
    fn omega(&self, k: usize) -> f64 {
        if k == 0 || k == self.n - 1 { 0.5 } else { 1.0 }
    }

    /// The starting point, strictly inside the bounds.
    fn start(&self) -> Vec<f64> {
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

    fn evaluate(&self, z: &[f64], derivatives: bool) -> Result<Evaluation, BikeError> {
        let (nx, nv) = (self.nx, self.nv);
        let nodes: Vec<NodeLinearization> = (0..self.n)
            .into_par_iter()
            .map(|k| {
                let zk = &z[k * nv..(k + 1) * nv];
                if derivatives {
                    self.system.linearization(zk)
                } else {
                    Ok((self.system.rates(&zk[..nx], &zk[nx..])?, Vec::new()))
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
                        - h * (self.a * e.nodes[k].0[i] + self.b * e.nodes[k + 1].0[i]),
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
                    let jac = &e.nodes[node].1;
                    for j in 0..nv {
                        let mut v = -h * w * jac[i * nv + j];
                        if j == i {
                            v += sign;
                        }
                        out.push((row, node * nv + j, v));
                    }
                }
                if self.free() {
                    let v = -hf * (self.a * e.nodes[k].0[i] + self.b * e.nodes[k + 1].0[i]);
                    out.push((row, self.nz - 1, v));
                }
            }
        }
        for (r, &(j, _)) in self.fixed.iter().enumerate() {
            out.push(((self.n - 1) * nx + r, j, 1.0));
        }
        out
    }

    /// The multipliers of node k's rates: `(μ_k, ν_k)` with `μ_k = -h (b λ_{k-1} + a λ_k)`
    /// and `ν_k = μ_k / T` (its derivative in T).
    fn node_multipliers(&self, z: &[f64], lambda: &[f64], k: usize) -> (Vec<f64>, Vec<f64>) {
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

    fn solve(&self, opts: &SolverOptions) -> Result<Solution, BikeError> {
        let (nx, nv, n, nz, m) = (self.nx, self.nv, self.n, self.nz, self.m);
        let hf = 1.0 / (n - 1) as f64;
        let bounded: Vec<usize> = (0..nz)
            .filter(|&j| self.lo[j].is_finite() || self.hi[j].is_finite())
            .collect();
        let inf = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let singular = || NumericalError::Singular {
            system: "KKT system of the optimal control problem",
        };
        let mut z = self.start();
        let mut lambda = vec![0.0; m];
        // The barrier parameter and the bound multipliers.
        let mut mu = if bounded.is_empty() { 0.0 } else { 0.1 };
        let gap_lo = |z: &[f64], j: usize| z[j] - self.lo[j];
        let gap_hi = |z: &[f64], j: usize| self.hi[j] - z[j];
        let mut zl: Vec<f64> = (0..nz)
            .map(|j| {
                if self.lo[j].is_finite() {
                    mu / gap_lo(&z, j)
                } else {
                    0.0
                }
            })
            .collect();
        let mut zu: Vec<f64> = (0..nz)
            .map(|j| {
                if self.hi[j].is_finite() {
                    mu / gap_hi(&z, j)
                } else {
                    0.0
                }
            })
            .collect();
        let barrier = |z: &[f64], mu: f64| -> f64 {
            bounded
                .iter()
                .map(|&j| {
                    let mut b = 0.0;
                    if self.lo[j].is_finite() {
                        b -= mu * gap_lo(z, j).ln();
                    }
                    if self.hi[j].is_finite() {
                        b -= mu * gap_hi(z, j).ln();
                    }
                    b
                })
                .sum()
        };
        // Aᵀ λ.
        let transpose_times = |jac: &[(usize, usize, f64)], lambda: &[f64]| -> Vec<f64> {
            let mut out = vec![0.0; nz];
            for &(r, col, v) in jac {
                out[col] += v * lambda[r];
            }
            out
        };
        // Constraints, gradient, Jacobian, the dual residual ∇J + Aᵀλ - z_L + z_U and the
        // largest complementarity (z - l) z_L - μ, (u - z) z_U - μ.
        let residuals =
            |z: &[f64], e: &Evaluation, lambda: &[f64], zl: &[f64], zu: &[f64], mu: f64| {
                let c = self.constraints(z, e);
                let grad = self.gradient(z, e);
                let jac = self.jacobian(z, e);
                let at_l = transpose_times(&jac, lambda);
                let dual: Vec<f64> = (0..nz).map(|j| grad[j] + at_l[j] - zl[j] + zu[j]).collect();
                let comp = bounded.iter().fold(0.0f64, |acc, &j| {
                    let mut a = acc;
                    if self.lo[j].is_finite() {
                        a = a.max((gap_lo(z, j) * zl[j] - mu).abs());
                    }
                    if self.hi[j].is_finite() {
                        a = a.max((gap_hi(z, j) * zu[j] - mu).abs());
                    }
                    a
                });
                (c, grad, jac, inf(&dual), comp)
            };

        // The bound multipliers' steps for the step `dz`, and the largest steps that keep
        // 1 - τ of the distance to the bounds and of the multipliers (fraction to the
        // boundary): (primal, dual, dz_L, dz_U).
        let bound_steps = |z: &[f64], zl: &[f64], zu: &[f64], dz: &[f64], mu: f64| {
            let tau = (1.0 - mu).max(0.99);
            let mut alpha_max = 1.0f64;
            let mut alpha_dual = 1.0f64;
            let mut dzl = vec![0.0; nz];
            let mut dzu = vec![0.0; nz];
            for &j in &bounded {
                if self.lo[j].is_finite() {
                    let g = gap_lo(z, j);
                    dzl[j] = mu / g - zl[j] - zl[j] / g * dz[j];
                    if dz[j] < 0.0 {
                        alpha_max = alpha_max.min(-tau * g / dz[j]);
                    }
                    if dzl[j] < 0.0 {
                        alpha_dual = alpha_dual.min(-tau * zl[j] / dzl[j]);
                    }
                }
                if self.hi[j].is_finite() {
                    let g = gap_hi(z, j);
                    dzu[j] = mu / g - zu[j] + zu[j] / g * dz[j];
                    if dz[j] > 0.0 {
                        alpha_max = alpha_max.min(tau * g / dz[j]);
                    }
                    if dzu[j] < 0.0 {
                        alpha_dual = alpha_dual.min(-tau * zu[j] / dzu[j]);
                    }
                }
            }
            (alpha_max, alpha_dual, dzl, dzu)
        };
        let mut symbolic: Option<SymbolicLu<usize>> = None;
        let mut numeric = NumericLu::<usize, f64>::new();
        let mut pattern: Option<(SymbolicSparseColMat<usize>, Argsort<usize>)> = None;
        let mut eval = self.evaluate(&z, true)?;
        let mut iterations = 0;
        let mut converged = false;
        let mut regularization = 0.0;
        let mut rho = 1.0f64;
        loop {
            let (c, grad, jac, stationarity, comp0) = residuals(&z, &eval, &lambda, &zl, &zu, 0.0);
            if stationarity <= opts.tolerance
                && inf(&c) <= opts.tolerance
                && comp0 <= opts.tolerance
            {
                converged = true;
                break;
            }
            // Lower μ while the barrier problem is solved to within 10 μ.
            while mu > 0.0 {
                let (_, _, _, _, comp) = residuals(&z, &eval, &lambda, &zl, &zu, mu);
                let error = stationarity.max(inf(&c)).max(comp);
                let floor = opts.tolerance / 10.0;
                if error > 10.0 * mu || mu <= floor {
                    break;
                }
                mu = floor.max((0.2 * mu).min(mu.powf(1.5)));
            }
            if iterations >= opts.max_iterations {
                break;
            }
            iterations += 1;
            // Node Hessians of the Lagrangian: the cost's and the multiplier-weighted rates'.
            let t = self.duration(&z);
            let h = t * hf;
            let hessians: Vec<Vec<f64>> = (0..n)
                .into_par_iter()
                .map(|k| {
                    let (mu_k, _) = self.node_multipliers(&z, &lambda, k);
                    let zk = &z[k * nv..(k + 1) * nv];
                    let mut hk = self.system.weighted_hessian(zk, &mu_k, &eval.nodes[k])?;
                    for (x, c) in hk.iter_mut().zip(&eval.costs[k].2) {
                        *x += h * self.omega(k) * c;
                    }
                    Ok(hk)
                })
                .collect::<Result<_, BikeError>>()?;
            // The duration's row: ∂²/∂T∂z_k = hf ω_k ∇L_k + J_kᵀ ν_k.
            let t_row: Vec<f64> = if self.free() {
                (0..n)
                    .flat_map(|k| {
                        let (_, nu_k) = self.node_multipliers(&z, &lambda, k);
                        let jk = &eval.nodes[k].1;
                        (0..nv)
                            .map(|j| {
                                hf * self.omega(k) * eval.costs[k].1[j]
                                    + (0..nx).map(|i| nu_k[i] * jk[i * nv + j]).sum::<f64>()
                            })
                            .collect::<Vec<_>>()
                    })
                    .collect()
            } else {
                Vec::new()
            };
            let sigma: Vec<f64> = (0..nz)
                .map(|j| {
                    let mut s = 0.0;
                    if self.lo[j].is_finite() {
                        s += zl[j] / gap_lo(&z, j);
                    }
                    if self.hi[j].is_finite() {
                        s += zu[j] / gap_hi(&z, j);
                    }
                    s
                })
                .collect();
            // The barrier's gradient, -μ/(z - l) + μ/(u - z).
            let barrier_grad: Vec<f64> = (0..nz)
                .map(|j| {
                    let mut g = 0.0;
                    if self.lo[j].is_finite() {
                        g -= mu / gap_lo(&z, j);
                    }
                    if self.hi[j].is_finite() {
                        g += mu / gap_hi(&z, j);
                    }
                    g
                })
                .collect();
            let phi_grad: Vec<f64> = grad.iter().zip(&barrier_grad).map(|(a, b)| a + b).collect();
            let mut accepted = false;
            for _attempt in 0..12 {
                // The KKT matrix [H + Σ + δI, Aᵀ; A, 0] as triplets (a fixed pattern: every
                // structural entry is written, zero or not, so the symbolic factorization is
                // reused). A free duration's row and column are dense; they are kept out of
                // the factorization and eliminated by the bordered solve below.
                let free = self.free();
                let nzf = nz - usize::from(free);
                let size = nzf + m;
                let mut trip: Vec<Triplet<usize, usize, f64>> =
                    Vec::with_capacity(n * nv * nv + 2 * jac.len());
                for (k, hk) in hessians.iter().enumerate() {
                    for a in 0..nv {
                        for b in 0..nv {
                            let mut v = hk[a * nv + b];
                            if a == b {
                                v += regularization + sigma[k * nv + a];
                            }
                            trip.push(Triplet::new(k * nv + a, k * nv + b, v));
                        }
                    }
                }
                // The duration's column (in the reduced ordering) and diagonal.
                let mut t_column = vec![0.0; if free { size } else { 0 }];
                if free {
                    t_column[..nzf].copy_from_slice(&t_row);
                }
                for &(r, col, v) in &jac {
                    if free && col == nz - 1 {
                        t_column[nzf + r] = v;
                        continue;
                    }
                    trip.push(Triplet::new(nzf + r, col, v));
                    trip.push(Triplet::new(col, nzf + r, v));
                }
                let t_diagonal = if free {
                    regularization + sigma[nz - 1]
                } else {
                    0.0
                };
                // The pattern and the order of the values in it are the same at every
                // iteration: sorted once.
                if pattern.is_none() {
                    let pairs: Vec<Pair<usize, usize>> =
                        trip.iter().map(|t| Pair::new(t.row, t.col)).collect();
                    pattern = Some(
                        SymbolicSparseColMat::try_new_from_indices(size, size, &pairs)
                            .map_err(|_| singular())?,
                    );
                }
                let (structure, order) = pattern.as_ref().expect("made above");
                let values: Vec<f64> = trip.iter().map(|t| t.val).collect();
                let kkt = SparseColMat::new_from_argsort(structure.clone(), order, &values)
                    .map_err(|_| singular())?;
                if symbolic.is_none() {
                    // The supernodal factorization: the KKT systems of collocation are banded
                    // with dense node blocks, where it takes half the simplicial one's work.
                    let params = LuSymbolicParams {
                        supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                        ..Default::default()
                    };
                    symbolic = Some(
                        factorize_symbolic_lu(kkt.symbolic(), params).map_err(|_| singular())?,
                    );
                }
                let sym = symbolic.as_ref().expect("made above");
                let mut scratch = MemBuffer::new(
                    sym.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
                );
                let lu = sym
                    .factorize_numeric_lu(
                        &mut numeric,
                        kkt.as_ref(),
                        Par::Seq,
                        MemStack::new(&mut scratch),
                        Default::default(),
                    )
                    .map_err(|_| singular())?;
                let mut solve_scratch =
                    MemBuffer::new(sym.solve_in_place_scratch::<f64>(2, Par::Seq));
                // Solve the whole system for the right-hand side `(r_z, r_c)` (z with the
                // duration last, then the constraints): with a free duration `T`, by block
                // elimination, `x = K⁻¹ (b - c dT)` and `dT = (b_T - cᵀ K⁻¹ b) / (d - cᵀ K⁻¹ c)`.
                let mut kkt_solve = |rz: &[f64], rc: &[f64]| -> Vec<f64> {
                    let columns = if free { 2 } else { 1 };
                    let mut rhs = Mat::<f64>::from_fn(size, columns, |i, j| match j {
                        0 if i < nzf => rz[i],
                        0 => rc[i - nzf],
                        _ => t_column[i],
                    });
                    lu.solve_in_place_with_conj(
                        Conj::No,
                        rhs.as_mut(),
                        Par::Seq,
                        MemStack::new(&mut solve_scratch),
                    );
                    let mut out = vec![0.0; nz + m];
                    let mut dt = 0.0;
                    if free {
                        let cb: f64 = (0..size).map(|i| t_column[i] * rhs[(i, 0)]).sum();
                        let cc: f64 = (0..size).map(|i| t_column[i] * rhs[(i, 1)]).sum();
                        dt = (rz[nz - 1] - cb) / (t_diagonal - cc);
                        out[nz - 1] = dt;
                    }
                    for i in 0..size {
                        let x = rhs[(i, 0)] - if free { rhs[(i, 1)] * dt } else { 0.0 };
                        out[if i < nzf { i } else { i + usize::from(free) }] = x;
                    }
                    out
                };
                let rz: Vec<f64> = phi_grad.iter().map(|g| -g).collect();
                let rc: Vec<f64> = c.iter().map(|v| -v).collect();
                let rhs = kkt_solve(&rz, &rc);
                let dz: Vec<f64> = rhs[..nz].to_vec();
                let lambda_new: Vec<f64> = rhs[nz..].to_vec();
                if !dz.iter().chain(&lambda_new).all(|v| v.is_finite()) {
                    regularization = (regularization * 10.0).max(1e-6);
                    continue;
                }
                let (alpha_max, mut alpha_dual, mut dzl, mut dzu) =
                    bound_steps(&z, &zl, &zu, &dz, mu);
                // The curvature test of the inertia-free interior-point method (Chiang &
                // Zavala 2016): the step must see the regularized Hessian as positive,
                // `dzᵀ (H + Σ + δI) dz ≥ 1e-8 |dz|²`; otherwise regularize and solve again.
                let mut curvature = 0.0;
                for (k, hk) in hessians.iter().enumerate() {
                    let d = &dz[k * nv..(k + 1) * nv];
                    for a in 0..nv {
                        let row: f64 = (0..nv).map(|b| hk[a * nv + b] * d[b]).sum();
                        curvature += d[a] * (row + (regularization + sigma[k * nv + a]) * d[a]);
                    }
                }
                if self.free() {
                    let dt = dz[nz - 1];
                    let cross: f64 = t_row.iter().zip(&dz).map(|(a, b)| a * b).sum();
                    curvature += 2.0 * dt * cross + (regularization + sigma[nz - 1]) * dt * dt;
                }
                let norm2: f64 = dz.iter().map(|d| d * d).sum();
                if curvature < 1e-8 * norm2 {
                    regularization = (regularization * 10.0).max(1e-4);
                    continue;
                }
                // Backtracking on the ℓ1 merit J + barrier + ρ |c|₁ (ρ never falls).
                rho = rho.max(2.0 * inf(&lambda_new) + 1.0);
                let l1 = |c: &[f64]| c.iter().map(|x| x.abs()).sum::<f64>();
                let merit0 = self.objective(&z, &eval) + barrier(&z, mu) + rho * l1(&c);
                let slope: f64 =
                    phi_grad.iter().zip(&dz).map(|(g, d)| g * d).sum::<f64>() - rho * l1(&c);
                if slope > 0.0 && inf(&c) <= opts.tolerance {
                    // Not a descent direction: the Hessian is not positive on the
                    // constraints' tangent space; regularize and try again.
                    regularization = (regularization * 10.0).max(1e-6);
                    continue;
                }
                let mut alpha = alpha_max;
                let mut corrected = false;
                for _ in 0..40 {
                    let trial: Vec<f64> = z.iter().zip(&dz).map(|(a, d)| a + alpha * d).collect();
                    if let Ok(te) = self.evaluate(&trial, false) {
                        let ct = self.constraints(&trial, &te);
                        let merit =
                            self.objective(&trial, &te) + barrier(&trial, mu) + rho * l1(&ct);
                        if merit <= merit0 + 1e-4 * alpha * slope.min(0.0)
                            || alpha < 1e-3 * alpha_max && merit < merit0
                        {
                            z = trial;
                            lambda = lambda_new.clone();
                            accepted = true;
                            break;
                        }
                        if !corrected && l1(&ct) >= l1(&c) {
                            // A second-order correction of the full step (the constraints'
                            // curvature would otherwise cut it short): the same system with
                            // the constraint part `α c(z) + c(z + α dz)`.
                            corrected = true;
                            let rc: Vec<f64> = (0..m).map(|i| -(alpha * c[i] + ct[i])).collect();
                            let rhs = kkt_solve(&rz, &rc);
                            let ds: Vec<f64> = rhs[..nz].to_vec();
                            let (amax, adual, sl, su) = bound_steps(&z, &zl, &zu, &ds, mu);
                            let trial: Vec<f64> =
                                z.iter().zip(&ds).map(|(a, d)| a + amax * d).collect();
                            if let Ok(te) = self.evaluate(&trial, false) {
                                let ct = self.constraints(&trial, &te);
                                let merit = self.objective(&trial, &te)
                                    + barrier(&trial, mu)
                                    + rho * l1(&ct);
                                if merit <= merit0 + 1e-4 * alpha * slope.min(0.0) {
                                    z = trial;
                                    lambda = rhs[nz..].to_vec();
                                    (alpha_dual, dzl, dzu) = (adual, sl, su);
                                    accepted = true;
                                    break;
                                }
                            }
                        }
                    }
                    alpha *= 0.5;
                }
                if accepted {
                    // The bound multipliers, kept within a factor 1e10 of μ / gap.
                    for &j in &bounded {
                        if self.lo[j].is_finite() {
                            let g = gap_lo(&z, j);
                            let v = zl[j] + alpha_dual * dzl[j];
                            zl[j] = v.clamp(mu / (1e10 * g), 1e10 * mu / g);
                        }
                        if self.hi[j].is_finite() {
                            let g = gap_hi(&z, j);
                            let v = zu[j] + alpha_dual * dzu[j];
                            zu[j] = v.clamp(mu / (1e10 * g), 1e10 * mu / g);
                        }
                    }
                    regularization *= 0.1;
                    if regularization < 1e-9 {
                        regularization = 0.0;
                    }
                    break;
                }
                regularization = (regularization * 10.0).max(1e-6);
            }
            if !accepted {
                break;
            }
            eval = self.evaluate(&z, true)?;
        }
        let (c, _, _, stationarity, complementarity) = residuals(&z, &eval, &lambda, &zl, &zu, 0.0);
        let t = self.duration(&z);
        Ok(Solution {
            converged,
            iterations,
            objective: self.objective(&z, &eval),
            max_constraint_violation: inf(&c),
            stationarity,
            complementarity,
            times: (0..n).map(|k| k as f64 * t * hf).collect(),
            states: (0..n).map(|k| z[k * nv..k * nv + nx].to_vec()).collect(),
            inputs: (0..n)
                .map(|k| z[k * nv + nx..(k + 1) * nv].to_vec())
                .collect(),
            multipliers: lambda.chunks(nx).take(n - 1).map(<[f64]>::to_vec).collect(),
        })
    }
}
