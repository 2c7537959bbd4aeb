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
//! [`NonlinearModel::monodromy`](crate::NonlinearModel::monodromy) integrates the variational equations instead (DOP853), the
//! check in the tests. Two multipliers are 1 (along the orbit, and across the energy levels)
//! and are reported first, not as stability.
//!
//! **From the Hopf point.** The first orbit of a branch starts from the normal form of
//! [`crate::hopf`]: `x(τ) = x0 + 2ρ Re(q e^{i(2πτ − π/2)})` with `ρ² = −α/(ω l1)` and
//! `T = 2π/ω`; later ones from the secant through the last two.

mod branch;
mod branch_points;
mod collocation;
mod condensed;
mod levels;
mod mesh;
mod orbit;
mod point;

pub use branch::{BranchEnd, BranchOptions, Continuation, EnergyDirection, OrbitBranch};
pub use branch_points::{BranchPoint, BranchPointKind};
pub use orbit::{CollocationOptions, PeriodicOrbit};
