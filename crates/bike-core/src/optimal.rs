//! Optimal control by direct collocation: the torque history that carries a system from
//! given initial to given final conditions with the least effort `∫ Σ r_i u_i² dt`.
//!
//! Trapezoidal collocation on `N` equally spaced nodes over a fixed duration: the unknowns are
//! the states and inputs at the nodes, the constraints the defects
//! `x_{k+1} - x_k - h/2 (f_k + f_{k+1}) = 0` and the fixed boundary values, the objective the
//! trapezoidal sum of the effort. The Karush–Kuhn–Tucker conditions are solved by Newton's
//! method (sequential quadratic programming with the exact Hessian of the Lagrangian): each
//! step solves the sparse saddle-point system `[H Aᵀ; A 0]`, factored by faer's sparse LU with
//! the symbolic factorization made once, under a backtracking line search on the ℓ1 merit
//! function. Jacobians come from dual numbers (one direction per node variable) and the
//! Hessian of the multiplier-weighted dynamics from hyper-dual numbers (one pair of directions
//! at a time), so both are exact. The controls are piecewise linear between the nodes, as a
//! [`Signal::Table`](crate::simulate::Signal::Table) plays them back.

use crate::dynamics::{Method, NonlinearModel, reduced_accelerations};
use crate::error::{BikeError, InputError, NumericalError};
use crate::kinematics::{Geometry, coordinate::*};
use crate::scalar::Real;
use faer::Mat;
use faer::prelude::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, Triplet};
use num_dual::{Dual64, HyperDual64};
use rayon::prelude::*;

/// A control system `x' = f(x, u)` whose rates can be evaluated in any [`Real`] scalar (so
/// that their derivatives are exact).
pub trait ControlSystem: Sync {
    /// Number of states.
    fn state_size(&self) -> usize;
    /// Number of inputs.
    fn input_size(&self) -> usize;
    /// The rates `f(x, u)` (one per state).
    fn rates<T: Real>(&self, x: &[T], u: &[T]) -> Result<Vec<T>, BikeError>;

    /// For each variable of `[x, u]`, whether the rates may depend on it nonlinearly
    /// together with any variable; second derivatives involving the others are zero and are
    /// not evaluated. By default all.
    fn curved(&self) -> Vec<bool> {
        vec![true; self.state_size() + self.input_size()]
    }
}

/// A minimum-effort transfer problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Duration, s.
    pub duration: f64,
    /// Number of nodes (at least 10).
    pub nodes: usize,
    /// Initial value of each state, `None` where free.
    pub initial: Vec<Option<f64>>,
    /// Final value of each state, `None` where free.
    pub terminal: Vec<Option<f64>>,
    /// Effort weight `r_i` of each input (positive).
    pub input_weights: Vec<f64>,
    /// Starting guess of the states at the nodes (one row per node); `None`: linear between
    /// the boundary values (free ones held at the other end's value, or zero).
    pub guess: Option<Vec<Vec<f64>>>,
}

/// Options of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions {
    /// Most Newton iterations.
    pub max_iterations: usize,
    /// Converged when the stationarity residual `|∇J + Aᵀ λ|∞` and the constraint
    /// violation `|c|∞` are both below this.
    pub tolerance: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            max_iterations: 100,
            tolerance: 1e-8,
        }
    }
}

/// The solution, or the solver's last iterate when it did not converge.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Whether both residuals fell below the tolerance.
    pub converged: bool,
    /// Newton iterations made.
    pub iterations: usize,
    /// The objective `Σ_k w_k Σ_i r_i u_{k,i}²` (trapezoidal weights `w_k`).
    pub objective: f64,
    /// Largest |constraint| (defects and boundary values).
    pub max_constraint_violation: f64,
    /// Largest |∇J + Aᵀ λ|: first-order optimality.
    pub stationarity: f64,
    /// Node times, s.
    pub times: Vec<f64>,
    /// States at the nodes.
    pub states: Vec<Vec<f64>>,
    /// Inputs at the nodes.
    pub inputs: Vec<Vec<f64>>,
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
        let d: Vec<Dual64> = (0..nv)
            .map(|i| {
                let v = Dual64::from(z[i]);
                if i == j { v.derivative() } else { v }
            })
            .collect();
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
    let mut h = vec![0.0; nv * nv];
    let curved = s.curved();
    for a in 0..nv {
        for b in a..nv {
            if !(curved[a] && curved[b]) {
                continue;
            }
            let d: Vec<HyperDual64> = (0..nv)
                .map(|i| {
                    HyperDual64::new(
                        z[i],
                        if i == a { 1.0 } else { 0.0 },
                        if i == b { 1.0 } else { 0.0 },
                        0.0,
                    )
                })
                .collect();
            let r = s.rates(&d[..nx], &d[nx..])?;
            let v: f64 = r.iter().zip(mu).map(|(ri, m)| ri.eps1eps2 * m).sum();
            h[a * nv + b] = v;
            h[b * nv + a] = v;
        }
    }
    Ok(h)
}

impl Problem {
    fn validate(&self, nx: usize, nu: usize) -> Result<(), InputError> {
        let bad = |reason: String| Err(InputError::InvalidOption { reason });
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
        if self.initial.len() != nx || self.terminal.len() != nx {
            return bad(format!(
                "boundary conditions for {nx} states, got {} initial and {} final",
                self.initial.len(),
                self.terminal.len()
            ));
        }
        if self.input_weights.len() != nu
            || self.input_weights.iter().any(|r| r.is_nan() || *r <= 0.0)
        {
            return bad(format!(
                "{nu} positive input weights, got {:?}",
                self.input_weights
            ));
        }
        let values = self.initial.iter().chain(&self.terminal).flatten();
        if let Some(v) = values.clone().find(|v| !v.is_finite()) {
            return bad(format!("boundary values must be finite, got {v}"));
        }
        if let Some(g) = &self.guess {
            if g.len() != self.nodes || g.iter().any(|r| r.len() != nx) {
                return bad(format!(
                    "the guess must have {} rows of {nx} states",
                    self.nodes
                ));
            }
        }
        Ok(())
    }

    /// Trapezoidal weight of node `k`, s.
    fn weight(&self, k: usize) -> f64 {
        let h = self.duration / (self.nodes - 1) as f64;
        if k == 0 || k == self.nodes - 1 {
            0.5 * h
        } else {
            h
        }
    }
}

/// Solve `problem` for `system`.
pub fn solve<S: ControlSystem>(
    system: &S,
    problem: &Problem,
    opts: &SolverOptions,
) -> Result<Solution, BikeError> {
    let (nx, nu) = (system.state_size(), system.input_size());
    problem.validate(nx, nu)?;
    let nv = nx + nu;
    let n = problem.nodes;
    let h = problem.duration / (n - 1) as f64;
    let nz = n * nv;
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
    let m = (n - 1) * nx + fixed.len();

    // The starting point.
    let mut z = vec![0.0; nz];
    for k in 0..n {
        let s = k as f64 / (n - 1) as f64;
        for i in 0..nx {
            z[k * nv + i] = match &problem.guess {
                Some(g) => g[k][i],
                None => {
                    let a = problem.initial[i].or(problem.terminal[i]).unwrap_or(0.0);
                    let b = problem.terminal[i].or(problem.initial[i]).unwrap_or(0.0);
                    a + (b - a) * s
                }
            };
        }
    }
    let mut lambda = vec![0.0; m];
    let objective = |z: &[f64]| -> f64 {
        (0..n)
            .map(|k| {
                problem.weight(k)
                    * (0..nu)
                        .map(|i| problem.input_weights[i] * z[k * nv + nx + i].powi(2))
                        .sum::<f64>()
            })
            .sum()
    };
    let gradient = |z: &[f64]| -> Vec<f64> {
        let mut g = vec![0.0; nz];
        for k in 0..n {
            for i in 0..nu {
                let j = k * nv + nx + i;
                g[j] = 2.0 * problem.weight(k) * problem.input_weights[i] * z[j];
            }
        }
        g
    };
    // Rates and Jacobians at every node, in parallel.
    let linearize = |z: &[f64]| -> Result<Vec<NodeLinearization>, BikeError> {
        (0..n)
            .into_par_iter()
            .map(|k| node_jacobian(system, &z[k * nv..(k + 1) * nv]))
            .collect()
    };
    let constraints = |z: &[f64], nodes: &[NodeLinearization]| -> Vec<f64> {
        let mut c = Vec::with_capacity(m);
        for k in 0..n - 1 {
            for i in 0..nx {
                c.push(
                    z[(k + 1) * nv + i]
                        - z[k * nv + i]
                        - 0.5 * h * (nodes[k].0[i] + nodes[k + 1].0[i]),
                );
            }
        }
        c.extend(fixed.iter().map(|&(j, v)| z[j] - v));
        c
    };
    let rates_only = |z: &[f64]| -> Result<Vec<NodeLinearization>, BikeError> {
        (0..n)
            .into_par_iter()
            .map(|k| {
                let zk = &z[k * nv..(k + 1) * nv];
                Ok((system.rates(&zk[..nx], &zk[nx..])?, Vec::new()))
            })
            .collect()
    };
    // Aᵀ λ.
    let transpose_times = |nodes: &[NodeLinearization], lambda: &[f64]| -> Vec<f64> {
        let mut out = vec![0.0; nz];
        for k in 0..n - 1 {
            let l = &lambda[k * nx..(k + 1) * nx];
            for i in 0..nx {
                out[(k + 1) * nv + i] += l[i];
                out[k * nv + i] -= l[i];
            }
            for (node, jac) in [(k, &nodes[k].1), (k + 1, &nodes[k + 1].1)] {
                for i in 0..nx {
                    for j in 0..nv {
                        out[node * nv + j] -= 0.5 * h * l[i] * jac[i * nv + j];
                    }
                }
            }
        }
        for (r, &(j, _)) in fixed.iter().enumerate() {
            out[j] += lambda[(n - 1) * nx + r];
        }
        out
    };
    let inf = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let singular = || NumericalError::Singular {
        system: "KKT system of the optimal control problem",
    };

    let mut symbolic: Option<SymbolicLu<usize>> = None;
    let mut nodes = linearize(&z)?;
    let mut iterations = 0;
    let mut converged = false;
    let mut regularization = 0.0;
    // The constraints, the objective's gradient and the stationarity residual |∇J + Aᵀλ|∞.
    let residuals = |z: &[f64], nodes: &[NodeLinearization], lambda: &[f64]| {
        let c = constraints(z, nodes);
        let grad = gradient(z);
        let at_l = transpose_times(nodes, lambda);
        let stationarity = grad
            .iter()
            .zip(&at_l)
            .fold(0.0f64, |m, (g, a)| m.max((g + a).abs()));
        (c, grad, stationarity)
    };
    loop {
        let (c, grad, stationarity) = residuals(&z, &nodes, &lambda);
        if stationarity <= opts.tolerance && inf(&c) <= opts.tolerance {
            converged = true;
            break;
        }
        if iterations >= opts.max_iterations {
            break;
        }
        iterations += 1;
        // Node Hessians of the multiplier-weighted dynamics: node k carries
        // -h/2 (λ_{k-1} + λ_k) of the defects on both sides.
        let hessians: Vec<Vec<f64>> = (0..n)
            .into_par_iter()
            .map(|k| {
                let mu: Vec<f64> = (0..nx)
                    .map(|i| {
                        let before = if k > 0 { lambda[(k - 1) * nx + i] } else { 0.0 };
                        let after = if k < n - 1 { lambda[k * nx + i] } else { 0.0 };
                        -0.5 * h * (before + after)
                    })
                    .collect();
                node_hessian(system, &z[k * nv..(k + 1) * nv], &mu)
            })
            .collect::<Result<_, _>>()?;
        let mut accepted = false;
        for _attempt in 0..8 {
            // The KKT matrix [H + δI, Aᵀ; A, 0] as triplets (a fixed pattern: every node
            // block and every Jacobian entry is written, zero or not, so the symbolic
            // factorization is reused).
            let size = nz + m;
            let mut t: Vec<Triplet<usize, usize, f64>> = Vec::new();
            for k in 0..n {
                let hk = &hessians[k];
                for a in 0..nv {
                    for b in 0..nv {
                        let mut v = hk[a * nv + b];
                        if a == b {
                            v += regularization;
                            if a >= nx {
                                v += 2.0 * problem.weight(k) * problem.input_weights[a - nx];
                            }
                        }
                        t.push(Triplet::new(k * nv + a, k * nv + b, v));
                    }
                }
            }
            let mut push_a = |row: usize, col: usize, v: f64| {
                t.push(Triplet::new(nz + row, col, v));
                t.push(Triplet::new(col, nz + row, v));
            };
            for k in 0..n - 1 {
                for i in 0..nx {
                    let row = k * nx + i;
                    for (node, jac, sign) in [(k, &nodes[k].1, -1.0), (k + 1, &nodes[k + 1].1, 1.0)]
                    {
                        for j in 0..nv {
                            let mut v = -0.5 * h * jac[i * nv + j];
                            if j == i {
                                v += sign;
                            }
                            push_a(row, node * nv + j, v);
                        }
                    }
                }
            }
            for (r, &(j, _)) in fixed.iter().enumerate() {
                push_a((n - 1) * nx + r, j, 1.0);
            }
            let kkt = SparseColMat::<usize, f64>::try_new_from_triplets(size, size, &t)
                .map_err(|_| singular())?;
            if symbolic.is_none() {
                symbolic = Some(SymbolicLu::try_new(kkt.symbolic()).map_err(|_| singular())?);
            }
            let lu = Lu::try_new_with_symbolic(symbolic.clone().expect("made above"), kkt.as_ref())
                .map_err(|_| singular())?;
            let mut rhs =
                Mat::<f64>::from_fn(size, 1, |i, _| if i < nz { -grad[i] } else { -c[i - nz] });
            lu.solve_in_place(rhs.as_mut());
            let dz: Vec<f64> = (0..nz).map(|i| rhs[(i, 0)]).collect();
            let lambda_new: Vec<f64> = (0..m).map(|i| rhs[(nz + i, 0)]).collect();
            if !dz.iter().chain(&lambda_new).all(|v| v.is_finite()) {
                regularization = (regularization * 10.0).max(1e-6);
                continue;
            }
            // Backtracking on the ℓ1 merit J + ρ |c|₁.
            let rho = 2.0 * inf(&lambda_new) + 1.0;
            let l1 = |c: &[f64]| c.iter().map(|x| x.abs()).sum::<f64>();
            let merit0 = objective(&z) + rho * l1(&c);
            let slope: f64 = grad.iter().zip(&dz).map(|(g, d)| g * d).sum::<f64>() - rho * l1(&c);
            if slope > 0.0 && inf(&c) <= opts.tolerance {
                // Not a descent direction: the Hessian is not positive on the constraints'
                // tangent space; regularize and try again.
                regularization = (regularization * 10.0).max(1e-6);
                continue;
            }
            let mut alpha = 1.0;
            for _ in 0..30 {
                let trial: Vec<f64> = z.iter().zip(&dz).map(|(a, d)| a + alpha * d).collect();
                if let Ok(tn) = rates_only(&trial) {
                    let ct = constraints(&trial, &tn);
                    let merit = objective(&trial) + rho * l1(&ct);
                    if merit <= merit0 + 1e-4 * alpha * slope.min(0.0)
                        || alpha < 1e-3 && merit < merit0
                    {
                        z = trial;
                        lambda = lambda_new.clone();
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if accepted {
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
        nodes = linearize(&z)?;
    }
    let (c, _, stationarity) = residuals(&z, &nodes, &lambda);
    Ok(Solution {
        converged,
        iterations,
        objective: objective(&z),
        max_constraint_violation: inf(&c),
        stationarity,
        times: (0..n).map(|k| k as f64 * h).collect(),
        states: (0..n).map(|k| z[k * nv..k * nv + nx].to_vec()).collect(),
        inputs: (0..n)
            .map(|k| z[k * nv + nx..(k + 1) * nv].to_vec())
            .collect(),
    })
}

/// The nonlinear bicycle steered by a steer torque: states `[x, y, yaw, lean, steer,
/// lean_rate, steer_rate, rear_wheel_rate]` (m, rad, rad/s), input `[T_delta]` (N m); pitch
/// and dependent speeds from the constraints, accelerations by Kane's equations.
pub struct SteerControlled<'a> {
    model: &'a NonlinearModel,
}

impl<'a> SteerControlled<'a> {
    /// The steer-controlled system of `model`.
    pub fn new(model: &'a NonlinearModel) -> Self {
        SteerControlled { model }
    }
}

impl ControlSystem for SteerControlled<'_> {
    fn state_size(&self) -> usize {
        8
    }
    fn input_size(&self) -> usize {
        1
    }
    fn rates<T: Real>(&self, x: &[T], u: &[T]) -> Result<Vec<T>, BikeError> {
        let p = self.model.parameters();
        let geo: Geometry<T> = self.model.geometry().lift(T::from);
        let z = T::from(0.0);
        let (_, speeds, udot) = reduced_accelerations(
            p,
            &geo,
            Method::Kane,
            [x[0], x[1], x[2], x[3], x[4], z, z],
            [x[5], x[6], x[7]],
            [z, u[0], z],
            0.0,
        )?;
        Ok(vec![
            speeds[X],
            speeds[Y],
            speeds[YAW],
            speeds[LEAN],
            speeds[STEER],
            udot[LEAN],
            udot[STEER],
            udot[REAR_WHEEL],
        ])
    }

    fn curved(&self) -> Vec<bool> {
        // The rates do not depend on the position x, y at all.
        vec![false, false, true, true, true, true, true, true, true]
    }
}

/// The lane change: from upright straight running at `speed` (m/s) along x to upright
/// straight running shifted `shift` (m, positive right) after `length` (m) of travel
/// (duration `length / speed`), on `nodes` nodes, with the least steer effort `∫ T_delta²`.
/// The final x and speed are free.
///
/// ```
/// use bike_core::optimal::{SolverOptions, lane_change};
/// use bike_core::{NonlinearModel, Parameters};
/// let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
/// let s = lane_change(&bike, 5.0, 1.0, 18.0, 40, &SolverOptions::default()).unwrap();
/// assert!(s.converged && s.stationarity < 1e-8);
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
    if !(speed.is_finite() && speed > 0.0) {
        return Err(InputError::InvalidSpeed { speed }.into());
    }
    if !(shift.is_finite() && length.is_finite() && length > 0.0) {
        return Err(InputError::InvalidOption {
            reason: format!(
                "the shift must be finite and the length positive, got {shift} m and {length} m"
            ),
        }
        .into());
    }
    let w = -speed / model.parameters().rR;
    let problem = Problem {
        duration: length / speed,
        nodes,
        initial: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, w].map(Some).to_vec(),
        terminal: vec![
            None,
            Some(shift),
            Some(0.0),
            Some(0.0),
            Some(0.0),
            Some(0.0),
            Some(0.0),
            None,
        ],
        input_weights: vec![1.0],
        guess: Some(
            (0..nodes)
                .map(|k| {
                    let s = k as f64 / (nodes - 1) as f64;
                    vec![length * s, shift * s, 0.0, 0.0, 0.0, 0.0, 0.0, w]
                })
                .collect(),
        ),
    };
    solve(&SteerControlled::new(model), &problem, opts)
}

/// The nodes of a [`SteerControlled`] solution as a [`Trajectory`](crate::simulate::Trajectory)
/// (pitch and dependent speeds completed, energy and speed at each node, the steer torque as
/// the input, no contact forces), for files and plots.
pub fn nodes_trajectory(
    model: &NonlinearModel,
    solution: &Solution,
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
        out.inputs.push([0.0, u[0], 0.0]);
        out.work.push([0.0; 3]);
    }
    Ok(out)
}
