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

mod manoeuvre;
mod nlp;
mod path;
mod problem;
mod steer_controlled;
mod system;
mod transcription;

pub use manoeuvre::{
    Manoeuvre, ManoeuvreObjective, ManoeuvreSettings, lane_change, lane_change_problem,
    lane_change_with, nodes_trajectory, path_following,
};
pub use nlp::{Entry, Nlp};
pub use path::{Path, PathTracking};
pub use problem::{Collocation, Problem, Solution, SolverEnd, SolverOptions};
pub use steer_controlled::{STATE_NAMES, SteerControlled};
pub use system::{
    ControlSystem, NoRunningCost, NodeLinearization, RunningCost, node_hessian, node_jacobian,
};
pub use transcription::{solve, solve_with};
