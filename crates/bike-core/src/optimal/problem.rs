//! An optimal control problem: the duration (fixed or free), the nodes, the boundary
//! values, the effort and time weights, the bounds and the collocation rule; the solver's
//! options and its solution.

use crate::error::InputError;
pub use crate::numerics::interior_point::SolverEnd;

/// How the states are carried from node to node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Collocation {
    /// `x_{k+1} - x_k - h/2 (f_k + f_{k+1}) = 0`: second order.
    #[default]
    Trapezoidal,
    /// `x_{k+1} - x_k - h f_{k+1} = 0`: first order (opty's default).
    BackwardEuler,
}

crate::named!(Collocation, "collocation", [Trapezoidal => "trapezoidal", BackwardEuler => "backward-euler"]);

impl Collocation {
    /// The weights `(a, b)` of `f_k` and `f_{k+1}` in the defect.
    pub(super) fn weights(self) -> (f64, f64) {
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

impl Problem {
    pub(super) fn validate(
        &self,
        names: &[String],
        nx: usize,
        nu: usize,
    ) -> Result<(), InputError> {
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

impl Solution {
    /// Whether every residual fell below the tolerance.
    pub fn converged(&self) -> bool {
        self.end == SolverEnd::Converged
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
    /// How the solver ended ([`SolverEnd::Converged`]: every residual below the tolerance).
    pub end: SolverEnd,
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
