//! Steady circular motions: hands-free families, rider-held turns and their stability
//! (Basu-Mandal, Chatterjee & Papadopoulos 2007, "Hands-free circular motions of a benchmark
//! bicycle", Proc. R. Soc. A 463:1983–2003, §7–8).
//!
//! [`equations`] gives the torques that hold a steady turn as `T = s² a(lean, steer) +
//! g b(lean, steer)` (inverse dynamics); hands-free turns are the zero set of one scalar
//! function of lean and steer, traced by pseudo-arclength continuation in [`families`];
//! [`stability`] linearizes the reduced equations about each turn with exact Jacobians.
//!
//! Conventions are the crate's: lean and steer positive to the right, the reported motion
//! rolls the rear wheel forward (`rear_wheel_rate <= 0`), path radii are positive for turns
//! to the right (yaw rate positive) and the speed is that of the rear contact.
//!
//! ```
//! use bike_core::{Parameters, steady::SteadyTurns};
//! let turns = SteadyTurns::new(&Parameters::benchmark())?;
//! // A hands-free turn of the benchmark bicycle about 2.26 m in radius (Basu-Mandal et al.,
//! // Table 2, no. 2, mirrored to a right turn).
//! let t = turns.solve(2.2588798195, [0.3, 0.4])?;
//! assert!((t.rear_wheel_rate + 10.3899258905).abs() < 1e-8);
//! # Ok::<(), bike_core::BikeError>(())
//! ```

pub mod equations;
pub mod families;
pub mod stability;
pub mod torque_map;

pub use families::{
    End, FamilyEnd, FamilyHandlebar, FamilyOptions, SpecialKind, SpecialPoint, TurnFamily,
};
pub use torque_map::TorqueMap;

use crate::dynamics::{ContactForces, FullState, newton_euler};
use crate::error::{BikeError, InputError, NumericalError, ParameterError, StateError};
use crate::kinematics::coordinate::*;
use crate::kinematics::{Geometry, Handlebar};
use crate::parameters::Parameters;
use crate::scalar::C64;
use crate::units::wrap_angle;
use equations::{Coefficients, coefficients, hands_free_function, steady_pose};
use nalgebra::{Const, U1, Vector3};
use num_dual::{Derivative, DualNum, DualVec};
use serde::Serialize;

pub(crate) type D2 = DualVec<f64, Const<2>>;

/// One steady circular motion, rolling the rear wheel forward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyTurn {
    /// Lean, rad (positive right).
    pub lean: f64,
    /// Steer, rad (positive right).
    pub steer: f64,
    /// Pitch from the holonomic constraint, rad.
    pub pitch: f64,
    /// Handlebar side of the steer angle.
    pub handlebar: Handlebar,
    /// Rear wheel rate, rad/s (negative rolling forward).
    pub rear_wheel_rate: f64,
    /// Front wheel rate, rad/s (negative rolling forward with the handlebar forward).
    pub front_wheel_rate: f64,
    /// Yaw rate, rad/s (positive turning right).
    pub yaw_rate: f64,
    /// Forward speed of the rear contact, `-rR * rear_wheel_rate`, m/s.
    pub speed: f64,
    /// Rolling speed of the front contact along the front wheel's heading,
    /// `-rF * front_wheel_rate`, m/s (negative when the bicycle moves forward with the
    /// handlebar reversed).
    pub front_contact_speed: f64,
    /// Radius of the rear contact's path, m (positive turning right; infinite when straight).
    pub radius_rear_contact: f64,
    /// Radius of the rear wheel centre's path, m.
    pub radius_rear_wheel_centre: f64,
    /// Radius of the front contact's path, m.
    pub radius_front_contact: f64,
    /// Lean torque that holds the motion, N m (zero for hands-free turns, to solver
    /// tolerance).
    pub lean_torque: f64,
    /// Steer torque that holds the motion, N m.
    pub steer_torque: f64,
    /// The four non-trivial eigenvalues of the linearized reduced equations (the torques
    /// held fixed), 1/s, by decreasing real part; serialized as `[re, im]` pairs.
    #[serde(serialize_with = "pairs")]
    pub eigenvalues: [C64; 4],
    /// All four eigenvalues have negative real parts.
    pub stable: bool,
    /// Forces of the ground on the wheels (Newton–Euler), N, inertial axes at zero yaw.
    pub contact_forces: ContactForces,
    /// Friction coefficients the contacts need, `|horizontal| / |normal|`, `[rear, front]`
    /// (infinite where a wheel is not pressed on the ground).
    pub friction: [f64; 2],
    /// The full state of the motion at zero yaw, position and wheel angles (to start a
    /// simulation from, or to check with the equations of motion).
    #[serde(skip)]
    pub state: FullState,
}

fn pairs<S: serde::Serializer>(v: &[C64; 4], s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&v.map(|l| [l.re, l.im]), s)
}

/// Steady turns of one bicycle.
#[derive(Debug, Clone)]
pub struct SteadyTurns {
    parameters: Parameters,
    geometry: Geometry<f64>,
    g: f64,
}

fn not_converged(what: &'static str) -> BikeError {
    NumericalError::Singular { system: what }.into()
}

impl SteadyTurns {
    /// Validate the parameters.
    pub fn new(p: &Parameters) -> Result<Self, ParameterError> {
        p.validate()?;
        Ok(SteadyTurns {
            parameters: p.clone(),
            geometry: Geometry::new(p),
            g: p.g,
        })
    }

    /// The same bicycle under gravity `g` (m/s², `>= 0`); `0` is the zero-gravity limit in
    /// which hands-free turns are isolated points (point K of Basu-Mandal et al.).
    pub fn with_gravity(mut self, g: f64) -> Result<Self, InputError> {
        if !g.is_finite() || g < 0.0 {
            return Err(InputError::InvalidOption {
                reason: format!("gravity must be a finite number >= 0, got {g}"),
            });
        }
        self.g = g;
        Ok(self)
    }

    /// Gravity used, m/s².
    pub fn gravity(&self) -> f64 {
        self.g
    }

    /// The parameters.
    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// The geometry in `f64`.
    pub fn geometry(&self) -> &Geometry<f64> {
        &self.geometry
    }

    /// Torque coefficients at lean and steer (rad), see [`equations`].
    pub fn coefficients(&self, lean: f64, steer: f64) -> Result<Coefficients<f64>, StateError> {
        for (field, value) in [("lean", lean), ("steer", steer)] {
            if !value.is_finite() {
                return Err(StateError::NonFinite { field, value });
            }
        }
        coefficients(&self.geometry, lean, steer, 0.0)
    }

    /// The steady turn at lean and steer (rad) and speed scale `s` (m/s, see
    /// [`equations::Coefficients::n`]; its sign sets the direction of motion), with the
    /// torques that hold it, contact forces and stability.
    pub fn turn_at(&self, lean: f64, steer: f64, s: f64) -> Result<SteadyTurn, BikeError> {
        if !s.is_finite() {
            return Err(StateError::NonFinite {
                field: "speed_scale",
                value: s,
            }
            .into());
        }
        let c = self.coefficients(lean, steer)?;
        self.describe(lean, steer, &c, s)
    }

    /// The hands-free turn through a point of the hands-free curve (`lean`, `steer` where
    /// [`equations::hands_free_function`] vanishes), rolling the rear wheel forward. Errors
    /// where the speed it needs is imaginary.
    pub fn hands_free_turn(&self, lean: f64, steer: f64) -> Result<SteadyTurn, BikeError> {
        let c = self.coefficients(lean, steer)?;
        let s2 = c.hands_free_s2(self.g);
        if !s2.is_finite() || s2 < 0.0 {
            return Err(InputError::InvalidOption {
                reason: format!(
                    "no hands-free turn at lean {lean} rad, steer {steer} rad: it needs speed-scale squared {s2} m²/s²"
                ),
            }
            .into());
        }
        let s = forward_scale(&c, s2.sqrt());
        self.describe(lean, steer, &c, s)
    }

    fn describe(
        &self,
        lean: f64,
        steer: f64,
        c: &Coefficients<f64>,
        s: f64,
    ) -> Result<SteadyTurn, BikeError> {
        let geo = &self.geometry;
        let u: [f64; 8] = c.n.map(|v| v * s);
        let [lean_torque, steer_torque] = c.torques(s * s, self.g);
        let x = steady_pose(geo, lean, c.pitch, steer);
        let mut g_geo = *geo;
        g_geo.g = self.g;
        let (_, forces) =
            newton_euler::accelerations(&g_geo, &x, &u, [lean_torque, steer_torque, 0.0])
                .ok_or_else(|| not_converged("Newton-Euler system of the steady turn"))?;
        let friction = forces.map(|f| {
            let horizontal = f.x.hypot(f.y);
            if f.z < 0.0 {
                horizontal / -f.z
            } else {
                f64::INFINITY
            }
        });
        let yaw = u[YAW];
        let radius = |p: &Vector3<f64>| -> f64 {
            let r = p - x.rear_contact;
            let v = Vector3::new(u[X] - yaw * r.y, u[Y] + yaw * r.x, 0.0);
            if yaw == 0.0 {
                f64::INFINITY
            } else {
                v.norm() / yaw
            }
        };
        let (j, _) = stability::jacobian(
            &g_geo,
            lean,
            steer,
            c.pitch,
            &u,
            [lean_torque, steer_torque],
        )
        .ok_or_else(|| not_converged("linearized reduced equations of the steady turn"))?;
        let eigenvalues = stability::nontrivial_eigenvalues(&j)
            .ok_or_else(|| not_converged("eigenvalue problem of the steady turn"))?;
        Ok(SteadyTurn {
            lean,
            steer,
            pitch: c.pitch,
            handlebar: Handlebar::of(steer),
            yaw_rate: yaw,
            rear_wheel_rate: u[REAR_WHEEL],
            front_wheel_rate: u[FRONT_WHEEL],
            speed: -geo.rR * u[REAR_WHEEL],
            front_contact_speed: -geo.rF * u[FRONT_WHEEL],
            radius_rear_contact: radius(&x.rear_contact),
            radius_rear_wheel_centre: radius(&x.rear_centre),
            radius_front_contact: radius(&x.front_contact),
            lean_torque,
            steer_torque,
            contact_forces: ContactForces {
                rear: [forces[0].x, forces[0].y, forces[0].z],
                front: [forces[1].x, forces[1].y, forces[1].z],
            },
            friction,
            eigenvalues,
            stable: eigenvalues.iter().all(|l| l.re < 0.0),
            state: FullState {
                q: [0.0, 0.0, 0.0, lean, c.pitch, steer, 0.0, 0.0],
                u,
            },
        })
    }

    /// Hands-free function `h`, its gradient in `(lean, steer)` and the coefficients, exact
    /// (dual numbers).
    pub(crate) fn curve(
        &self,
        p: [f64; 2],
        pitch_guess: f64,
    ) -> Result<(f64, [f64; 2], Coefficients<f64>), StateError> {
        let (_, [_, steer], c) = self.dual_at(p, pitch_guess)?;
        let (h, dh) = gradient(&hands_free_function(&c, steer));
        Ok((h, dh, real_part(&c)))
    }

    /// The lifted geometry, lean and steer seeded for the gradient in `(lean, steer)`, and the
    /// coefficients there in dual numbers (pitch on the branch nearest `pitch_guess`).
    fn dual_at(&self, p: [f64; 2], pitch_guess: f64) -> Result<DualAt, StateError> {
        let seed = |x: f64, i: usize| D2::new(x, Derivative::derivative_generic(Const::<2>, U1, i));
        let gd = self.geometry.lift(D2::from);
        let (l, s) = (seed(p[0], 0), seed(p[1], 1));
        let c = coefficients(&gd, l, s, pitch_guess)?;
        Ok((gd, [l, s], c))
    }

    /// Newton's method for two equations `f(lean, steer) = 0` given with their Jacobian rows.
    pub(crate) fn newton2(
        &self,
        mut p: [f64; 2],
        f: impl Fn([f64; 2]) -> Option<([f64; 2], [[f64; 2]; 2])>,
    ) -> Option<[f64; 2]> {
        for _ in 0..40 {
            let (r, j) = f(p)?;
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if !det.is_finite() || det == 0.0 {
                return None;
            }
            let dx = (r[0] * j[1][1] - r[1] * j[0][1]) / det;
            let dy = (r[1] * j[0][0] - r[0] * j[1][0]) / det;
            // Damp steps larger than 0.2 rad.
            let len = dx.hypot(dy);
            let k = if len > 0.2 { 0.2 / len } else { 1.0 };
            p = [p[0] - k * dx, wrap_angle(p[1] - k * dy)];
            if len < 1e-14 {
                return Some(p);
            }
        }
        let (r, _) = f(p)?;
        (r[0].abs() < 1e-10 && r[1].abs() < 1e-10).then_some(p)
    }

    /// Signed curvature (1/m, positive to the right) of the rear wheel centre's path for the
    /// direction that rolls the rear wheel forward, with its gradient in `(lean, steer)`
    /// (dual numbers); smooth through straight running, where the radius is infinite.
    pub(crate) fn curvature_with_gradient(
        &self,
        p: [f64; 2],
    ) -> Option<(f64, [f64; 2], Coefficients<D2>)> {
        let (gd, [l, s], c) = self.dual_at(p, 0.0).ok()?;
        let x = steady_pose(&gd, l, c.pitch, s);
        let r = x.rear_centre - x.rear_contact;
        let n = &c.n;
        let vx = n[X] - n[YAW] * r.y;
        let vy = n[Y] + n[YAW] * r.x;
        let curvature = n[YAW] / (vx * vx + vy * vy).sqrt() * forward_sign(n[REAR_WHEEL].re);
        let (k, dk) = gradient(&curvature);
        Some((k, dk, c))
    }

    /// The hands-free turn whose rear wheel centre runs on a circle of `radius` (m, positive
    /// to the right), by Newton's method from `guess = [lean, steer]` (rad).
    pub fn solve(&self, radius: f64, guess: [f64; 2]) -> Result<SteadyTurn, BikeError> {
        check_radius_and_guess(radius, guess)?;
        if self.g == 0.0 {
            return Err(InputError::InvalidOption {
                reason: "with zero gravity the hands-free turns are isolated points: use solve_zero_gravity".into(),
            }
            .into());
        }
        // Curvature form: 1/R is smooth through straight running.
        let p = self
            .newton2(guess, |p| {
                let (h, dh, _) = self.curve(p, 0.0).ok()?;
                let (k, dk, _) = self.curvature_with_gradient(p)?;
                Some(([h, k * radius - 1.0], [dh, [dk[0] * radius, dk[1] * radius]]))
            })
            .ok_or(NumericalError::NoConvergence {
                    what: "hands-free steady turn of this radius",
                    hint: " from these guesses; try other guesses, or none to look the turn up on the families",
                })?;
        self.hands_free_turn(p[0], p[1])
    }

    /// With zero gravity: the hands-free turn (`a_phi = a_delta = 0`, any speed) nearest
    /// `guess = [lean, steer]` (rad), moving at rear contact speed `speed` (m/s).
    pub fn solve_zero_gravity(&self, guess: [f64; 2], speed: f64) -> Result<SteadyTurn, BikeError> {
        if !speed.is_finite() || speed <= 0.0 {
            return Err(InputError::InvalidSpeed { speed }.into());
        }
        let p = self
            .zero_gravity_point(guess)
            .ok_or(NumericalError::NoConvergence {
                what: "zero-gravity steady turn",
                hint: "; try other guesses",
            })?;
        let c = self.coefficients(p[0], p[1])?;
        let s = scale_for_speed(&c, speed, self.geometry.rR);
        let mut zero_g = self.clone();
        zero_g.g = 0.0;
        zero_g.describe(p[0], p[1], &c, s)
    }

    /// The point where the inertial torques `a / sin(steer)` both vanish, by Newton.
    pub(crate) fn zero_gravity_point(&self, guess: [f64; 2]) -> Option<[f64; 2]> {
        self.newton2(guess, |p| {
            let (_, [_, s], c) = self.dual_at(p, 0.0).ok()?;
            Some(split([c.a[0] / s.sin(), c.a[1] / s.sin()]))
        })
    }

    /// The static equilibrium (`b_phi = b_delta = 0`) nearest `guess`, by Newton.
    pub(crate) fn static_point(&self, guess: [f64; 2]) -> Option<[f64; 2]> {
        self.newton2(guess, |p| Some(split(self.dual_at(p, 0.0).ok()?.2.b)))
    }

    /// Capsize speed of straight running with the handlebar forward (`reversed = false`) or
    /// reversed: where the linearized stiffness `g K0 + v² K2` is singular, m/s (`None` when
    /// no real speed makes it so).
    pub fn capsize_speed(&self, reversed: bool) -> Result<Option<f64>, BikeError> {
        use crate::kinematics::Handlebar;
        let model = crate::dynamics::NonlinearModel::new(&self.parameters)?;
        let h = if reversed {
            Handlebar::Reversed
        } else {
            Handlebar::Forward
        };
        let m = model
            .linearize(0.0, h, crate::dynamics::Formulation::NewtonEuler)?
            .matrices;
        let g = self.g;
        let det = |v2: f64| (m.k0 * g + m.k2 * v2).determinant();
        // det is linear in v² (the first column of K2 vanishes).
        let (d0, d1) = (det(0.0), det(1.0));
        let v2 = -d0 / (d1 - d0);
        Ok((v2.is_finite() && v2 > 0.0).then(|| v2.sqrt()))
    }
}

/// The lifted geometry, `[lean, steer]` seeded for the gradient, and the coefficients there.
type DualAt = (Geometry<D2>, [D2; 2], Coefficients<D2>);

/// Real parts of dual coefficients.
fn real_part(c: &Coefficients<D2>) -> Coefficients<f64> {
    Coefficients {
        pitch: c.pitch.re,
        n: c.n.map(|v| v.re),
        a: c.a.map(|v| v.re),
        b: c.b.map(|v| v.re),
        propulsion: c.propulsion.map(|v| v.re),
    }
}

/// Value and gradient in `(lean, steer)` of a dual number.
fn gradient(v: &D2) -> (f64, [f64; 2]) {
    let d = v.eps.unwrap_generic(Const::<2>, U1);
    (v.re, [d[0], d[1]])
}

/// Values and Jacobian rows of two dual functions.
fn split(f: [D2; 2]) -> ([f64; 2], [[f64; 2]; 2]) {
    let ((v0, r0), (v1, r1)) = (gradient(&f[0]), gradient(&f[1]));
    ([v0, v1], [r0, r1])
}

/// The sign of the speed scale that rolls the rear wheel forward, from the rear wheel's share
/// `n[REAR_WHEEL]` of the steady motion (rolling forward is a negative rate).
fn forward_sign(rear_share: f64) -> f64 {
    if rear_share > 0.0 { -1.0 } else { 1.0 }
}

/// The speed scale `s` (of either sign) that rolls the rear wheel forward at magnitude `s`.
pub(crate) fn forward_scale(c: &Coefficients<f64>, s: f64) -> f64 {
    forward_sign(c.n[REAR_WHEEL]) * s
}

/// The speed scale at which the rear contact rolls forward at `speed` (m/s).
pub(crate) fn scale_for_speed(c: &Coefficients<f64>, speed: f64, r_r: f64) -> f64 {
    -speed / (c.n[REAR_WHEEL] * r_r)
}

/// Radius (m) and guesses must be finite, the radius nonzero.
fn check_radius_and_guess(radius: f64, guess: [f64; 2]) -> Result<(), BikeError> {
    for (field, value) in [
        ("radius", radius),
        ("lean_guess", guess[0]),
        ("steer_guess", guess[1]),
    ] {
        if !value.is_finite() {
            return Err(StateError::NonFinite { field, value }.into());
        }
    }
    if radius == 0.0 {
        return Err(InputError::InvalidOption {
            reason: "radius must be nonzero".into(),
        }
        .into());
    }
    Ok(())
}
