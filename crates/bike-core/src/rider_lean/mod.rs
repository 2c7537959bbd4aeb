//! Moore's (2012) leaning-rider bicycle: the Whipple bicycle with the rider's upper body
//! hinged to the rear frame.
//!
//! J. K. Moore (2012), *Human Control of a Bicycle*, doctoral dissertation, University of
//! California, Davis, chapter "Extensions of the Whipple Model", section "Leaning rider
//! extension" (<https://moorepants.github.io/dissertation/extensions.html#leaning-rider-extension>;
//! its Autolev derivation is `src/extensions/lean/RiderLean.al` of the repository
//! moorepants/dissertation): a rigid upper body G leans relative to the rear frame C about an
//! axis fixed in C (angle `q9`, here `theta`), driven by a lean torque `T9` and resisted by a
//! passive stiffness `k9` and damping `c9`. BicycleParameters 1.5.2 implements it as
//! `MooreRiderLean2012Model` with the parameter set `MooreRiderLean2012ParameterSet`, whose
//! keys, states and inputs this module uses.
//!
//! - [`MooreRiderLean2012`]: the parameter set, read from and written to BicycleParameters'
//!   YAML files, with the bodies it describes ([`LeaningBody`]) and the benchmark set of the
//!   bicycle with the lean locked ([`MooreRiderLean2012::locked`]);
//! - [`RiderLeanModel`]: the linear model in roll, steer and rider lean in closed form
//!   ([`lean_matrices`]), and BicycleParameters' 12-state form
//!   ([`RiderLeanModel::state_space`]);
//! - [`RiderLeanNonlinear`]: the nonlinear model by Lagrange's equations, generic over the
//!   scalar ([`rider_lean_accelerations`]), and its exact linearization by dual numbers;
//! - [`LeanEigenSweep`]: eigenvalues against speed with the weave, capsize, caster and lean
//!   modes, and the critical speeds ([`LeanCriticalSpeeds`]);
//! - [`RiderLeanModel::lean_torque_lqr`]: balance by the lean torque alone, an LQR on the
//!   linear model (hands free).
//!
//! ```
//! use bike_core::rider_lean::{MooreRiderLean2012, RiderLeanModel};
//! use bike_core::LinearModel;
//! let p = MooreRiderLean2012::browser_jason();
//! let model = RiderLeanModel::new(&p)?;
//! // With the lean locked, the Whipple model of the bicycle carrying the whole rider.
//! let whipple = LinearModel::new(&p.locked()?)?;
//! assert!((model.locked().matrices.m - whipple.matrices.m).amax() < 1e-12);
//! # Ok::<(), bike_core::BikeError>(())
//! ```
//!
//! # Parameters
//!
//! Moore's set ([`MooreRiderLean2012`], one field per key with its meaning and unit) is the
//! Whipple bicycle in Moore's parameterization ([`MooreParameters`](crate::MooreParameters):
//! the frames C and E have their 3-axis along the steer axis) and the upper body G: the hinge
//! `d4` from the rear wheel centre along the rear frame's downward axis, G's mass centre `l5`
//! forward and `l6` down from the hinge, its mass `mg` and inertias `ig11, ig22, ig33, ig31`
//! in the frame G, which upright is the benchmark frame (the dissertation's `body212` rotation
//! by `-lam` of C, whose pitch upright is the steer axis tilt `lam`). So the hinge axis,
//! fixed in C, is upright the horizontal line along the direction of travel through
//! `(0, 0, d4 - rr)` of the benchmark axes (origin at the rear contact, z down), and G's mass
//! centre is at `(l5, 0, d4 - rr + l6)` ([`MooreRiderLean2012::rider`]). With the lean locked
//! G is part of the rear frame, and [`MooreRiderLean2012::locked`] is the benchmark set of that
//! bicycle (`B = C + G`).
//!
//! # The linear model
//!
//! ## Equations
//!
//! Coordinates `q = [phi, delta, theta]`: the rear frame's lean (roll) `phi` (Moore's `q4`),
//! the steer `delta` (`q7`) and the rider's lean `theta` relative to the rear frame (`q9`),
//! rad; inputs `f = [T4, T7, T9]`: the roll torque on the rear frame (reaction on the
//! ground), the steer torque between rear and front frames and the lean torque between the
//! rear frame and the upper body, N m. About upright straight running at the forward speed
//! `v` of the rear contact (m/s):
//!
//! ```text
//! M q'' + (v C1 + C9) q' + (g K0 + v² K2 + K9) q = f,   C9 = c9 e3 e3ᵀ,  K9 = k9 e3 e3ᵀ,
//! ```
//!
//! `M`, `C1`, `K0`, `K2` 3×3 (units as the benchmark's: kg m², kg m, kg m, kg). Their lean
//! and steer blocks with the lean locked are Meijaard et al. (2007), appendix A, for the
//! bicycle whose rear frame carries the upper body; the matrices here are built as the
//! Whipple matrices of the bicycle *without* the upper body
//! ([`canonical_matrices`](crate::canonical_matrices)) plus the upper body's part, derived as
//! follows.
//!
//! ## Derivation of the upper body's part
//!
//! Benchmark axes (x forward, y right, z down) travelling with the rear contact. To first
//! order the rear frame turns by the small rotation `(phi, 0, psi)` (its pitch is of second
//! order), and the rolling constraints give the yaw rate `psi' = (v delta + c delta') cos(lam)
//! / w` (the linearized benchmark bicycle of Meijaard et al. 2007; `w` wheelbase, `c` trail,
//! `lam` steer axis tilt). The upper body, hinged about the unit axis `a` through the point
//! `P` (both fixed in the rear frame), turns by `(phi, 0, psi) + theta a`. With `r` its mass
//! centre (from the rear contact), `d = r - P`, `mu = c cos(lam) / w` and `k = cos(lam) / w`,
//! its angular velocity and the velocity of its mass centre are, to first order,
//!
//! ```text
//! omega = Σ_j omega_j q_j',        v_G = v e_x + v psi e_y + Σ_j v_j q_j',
//! omega_phi = e_x,  omega_delta = mu e_z,        omega_theta = a,
//! v_phi = e_x × r,  v_delta = mu e_z × r,        v_theta = a × d,
//! ```
//!
//! and the accelerations, to first order (`v` constant, `psi` from the constraint),
//!
//! ```text
//! alpha = Σ_j omega_j q_j'' + v k delta' e_z,
//! a_G   = Σ_j v_j q_j'' + v (mu e_y + k e_z × r) delta' + v² k delta e_y.
//! ```
//!
//! Kane's equations (the generalized inertia forces `m a_G·v_i + (I alpha)·omega_i`, `I` the
//! inertia about the mass centre; `omega × I omega` is of second order, the body not
//! spinning) then give the upper body's part of the matrices:
//!
//! ```text
//! M_ij     = m v_i·v_j + omega_i·I omega_j                      (all i, j),
//! C1_i,δ   = m v_i·(mu e_y + k e_z × r) + k omega_i·I e_z,       C1_i,φ = C1_i,θ = 0,
//! K2_i,δ   = m k v_i·e_y,                                        K2_i,φ = K2_i,θ = 0.
//! ```
//!
//! Gravity's part is the Hessian of the potential `V = -m g z_G` (z down) at upright, `g K0 =
//! ∂²V/∂q²`: the height to second order in `phi` and `theta` (the body turned by `theta`
//! about the hinge, then with the rear frame by `phi` about the ground line), and the rear
//! frame's pitch, of second order in `phi` and `delta` (the holonomic constraint), which
//! lowers a point of the rear frame by `x` times the pitch: the terms in `mu mT xT` of
//! Meijaard's `SA` (A18) in `K0` are this pitch for the whole bicycle. So
//!
//! ```text
//! K0_φφ = m r_z,   K0_φδ = -mu m r_x,   K0_δδ = -mu m r_x sin(lam),
//! K0_φθ = m (a_x d_z - a_z d_x),   K0_θθ = m (d_z - a_z (a·d)),   K0_δθ = 0,
//! ```
//!
//! symmetric. For the lean and steer rows and columns these are the rear frame's terms of
//! Meijaard's appendix for a body attached to it (its matrices are affine in the rear frame's
//! mass geometry), so the locked model is the benchmark model of the combined rear frame; the
//! `theta` row and column are new. With Moore's hinge (`a = e_x`, `P = (0, 0, d4 - rr)`,
//! `d = (l5, 0, l6)`) the new entries are
//!
//! ```text
//! M_θθ = mg l6² + ig11,   M_φθ = mg r_z l6 + ig11,   M_δθ = mu (ig31 - mg l5 l6),
//! C1_θδ = -mu mg l6 + k (ig31 - mg l5 l6),   K2_θδ = -k mg l6,   K0_φθ = K0_θθ = mg l6.
//! ```
//!
//! ## State space
//!
//! [`RiderLeanModel::state_space`] adds the kinematic rows of BicycleParameters'
//! `MooreRiderLean2012Model`: states `[q1, q2, q3, q4, q6, q7, q8, q9, u4, u6, u7, u9]` (rear
//! contact x and y, yaw, roll, rear wheel angle, steer, front wheel angle, rider lean, and
//! the rates `u4, u6, u7, u9` of roll, rear wheel, steer and rider lean), linearized at
//! `u6 = -v / rr`:
//!
//! ```text
//! q1' = -rr u6,   q2' = v q3,   q3' = (v q7 + c u7) cos(lam) / w,   q8' = (rr / rf) u6,
//! q4' = u4,  q6' = u6,  q7' = u7,  q9' = u9,   u6' = 0,
//! [u4', u7', u9'] = -M⁻¹ (K(v) [q4, q7, q9] + C(v) [u4, u7, u9]) + M⁻¹ [T4, T7, T9],
//! ```
//!
//! (the rear contact moves at `-rr (u5 + u6)` along the heading; the front wheel centre moves
//! forward as fast as the rear's, so `rf (u5 + u8) = rr (u5 + u6)`; the pitch rate `u5` is of
//! second order).
//!
//! # The nonlinear model
//!
//! Coordinates `q = [x, y, yaw, lean, pitch, steer, rear_wheel, front_wheel, theta]`: the
//! Whipple bicycle's eight ([`crate::kinematics::coordinate`]; its rear frame is Moore's C,
//! without the upper body) and the rider's lean `theta` (Moore's `q9`) of the upper body G
//! relative to the rear frame, about the hinge axis fixed in the rear frame
//! ([`LeaningBody`]). Speeds `u = q'`.
//!
//! The dynamics are Lagrange's equations with the rolling constraints adjoined by
//! multipliers, as [`crate::dynamics::lagrange`] writes them for the Whipple bicycle, with the
//! upper body's energies added:
//!
//! ```text
//! R_G = R_B R_a(theta),   P = C_R + R_B (P0 - C_R0),   G = P + R_G (G0 - P0),
//! omega_G = omega_B + theta' R_B a,
//! v_P = v_CR + omega_B × (P - C_R),   v_G = v_P + omega_G × (G - P),
//! T_G = ½ m_G |v_G|² + ½ (R_Gᵀ omega_G)ᵀ I_G (R_Gᵀ omega_G),   V_G = -m_G g G_z,
//! ```
//!
//! (`R_B` the rear frame's orientation, `C_R` the rear wheel centre, `P` a point of the hinge,
//! `a` its axis in rear-frame axes, the subscript 0 for the reference configuration, `I_G`
//! about the mass centre in reference axes), and the hinge's potential `½ k9 theta²`. The
//! mass matrix `∂²T/∂u²`, the terms `(∂²T/∂u∂q) u`, the gradients `∂(T - V)/∂q` and `Ȧ u`
//! come from automatic differentiation (num-dual); then
//! `[M Aᵀ; A 0] [u'; -λ] = [Q - h; -Ȧ u]` with the generalized forces `Q`: `T4` on the lean,
//! `T7` on the steer, `T9 - k9 theta - c9 theta'` on `theta` (Moore's torques: the roll torque
//! on the rear frame, reaction on the ground; the steer torque between the frames; the lean
//! torque between the rear frame and the upper body). The constraints do not involve
//! `theta`.
//!
//! This derivation shares nothing with the closed form ([`lean_matrices`]) but the Whipple
//! bicycle's kinematics and energies; its linearization by dual numbers about upright
//! straight running ([`RiderLeanNonlinear::linearize`]) reproduces it.
//!
//! # Eigenvalues, modes and critical speeds
//!
//! The six eigenvalues at a speed are the roots of the characteristic sextic
//! `det(M s² + C(v) s + K(v))` ([`RiderLeanModel::characteristic_polynomial`]). As the
//! Whipple model's tracker does for its quartic ([`crate::eigen`]), the branches are followed
//! across speed by factoring the sextic into three real quadratics `s² + p s + q`, by Newton's
//! method started from the factors at the previous speeds (a Bairstow-type iteration in six
//! unknowns), so that each complex pair stays exactly conjugate and each real root exactly
//! real; where the factorization is ambiguous or fails (two roots of different factors meet),
//! the step falls back to a Schur decomposition of the reduced `A(v)` matched to the
//! predicted branch values, and a step that still swaps branches is followed in finer steps.
//!
//! ## Modes
//!
//! The upper body adds a mode, *lean*, to the weave, capsize and caster modes of the Whipple
//! bicycle (Meijaard et al. 2007, §5). With a free hinge (`k9 = 0`) it is the upper body
//! falling as an inverted pendulum (a real eigenvalue of about 7 1/s for Jason on the
//! Browser, unstable at every speed) and its stable counterpart; with a stiff, damped hinge
//! it is a fast and a slow real eigenvalue (Moore 2012, the figures of the leaning-rider
//! section). The branches
//! are labelled from the bicycle with the lean locked ([`RiderLeanModel::locked`]): its
//! eigenvalues, followed and labelled by the Whipple tracker on the same speeds, are matched
//! at the speed of largest magnitude to four of the six branches (the assignment of least
//! total squared distance), which take their modes; the other two branches are the lean
//! mode. Where two branches of different modes form a complex pair, both members carry the
//! merged label ([`LeanMode::CasterLean`], …), as [`crate::Mode`] does for the Whipple model.
//!
//! ## Critical speeds
//!
//! [`LeanEigenSweep::critical_speeds`] brackets every sign change of a branch's real part
//! between samples, follows the branch through the bracket by Newton's method on the sextic
//! in steps of at most 0.01 m/s, and refines the crossing by Brent's method on the real part
//! of the root so followed, to 1e-13 m/s. The weave speed is the lowest at which the weave
//! mode becomes stable, the capsize speed the lowest at which the capsize mode becomes
//! unstable, whatever the lean mode does (with a free hinge the bicycle is never stable).
//!
//! # Balance by the lean torque alone
//!
//! Moore (2012) finds that lean control has much less authority than steer control.
//! [`RiderLeanModel::lean_torque_lqr`] designs the linear-quadratic regulator `T9 = -K x` on
//! the six states of roll, steer and rider lean with the roll and steer torques zero, by the
//! sign-function solution of the Riccati equation ([`care_general`](crate::control::care_general)).

mod control;
mod eigen;
mod linear;
mod nonlinear;
mod parameters;

pub use eigen::{LeanCriticalSpeeds, LeanEigenSweep, LeanMode, LeanStabilityChange};
pub use linear::{INPUT_NAMES, LeanMatrices, RiderLeanModel, STATE_NAMES, lean_matrices};
pub use nonlinear::{LeanLinearization, RIDER_LEAN, RiderLeanNonlinear, rider_lean_accelerations};
pub use parameters::{
    LeaningBody, MooreRiderLean2012, RIDER_LEAN_KEYS, RIDER_LEAN_PARAMETERIZATION,
};
