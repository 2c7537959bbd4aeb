//! The holonomic constraint: pitch from lean and steer.
//!
//! The front contact Q is the lowest point of the front wheel, so its height is
//! `Q_z = -rR cos(lean) + e_z·R_B d(delta) + rF sqrt(1 - c²)`, with `d` the rear-to-front wheel
//! centre vector in rear-frame axes and `c = e_z·R_B R_s(delta) e_y` the vertical component of
//! the front axle. `Q_z = 0` fixes the pitch. Its derivative in pitch is closed form
//! (`d R_B / d pitch = R_B [e_y]×`), so Newton's method runs in any scalar type: it converges
//! in `f64` and then takes two more steps in `T`, which makes the derivative parts exact (the
//! implicit function theorem).

use super::{Geometry, e_y, rot_axis};
use crate::error::StateError;
use crate::numerics::roots::brent;
use crate::scalar::{Real, konst, re};

/// The lean- and steer-dependent parts of the holonomic constraint, computed once for a
/// pitch solve: with `d` the rear-to-front wheel centre vector and `a` the front axle, both in
/// rear-frame axes at the given steer,
/// `Q_z(pitch) = -rR cos(lean) + sin(lean) d_y + cos(lean) (cos(pitch) d_z - sin(pitch) d_x)
/// + rF sqrt(1 - c²)`, `c = sin(lean) a_y + cos(lean) (cos(pitch) a_z - sin(pitch) a_x)`.
#[derive(Debug, Clone, Copy)]
struct Constraint<T: Real> {
    r_r: T,
    r_f: T,
    sin_lean: T,
    cos_lean: T,
    d: [T; 3],
    a: [T; 3],
}

impl<T: Real> Constraint<T> {
    fn new(geo: &Geometry<T>, lean: T, steer: T) -> Self {
        Self::with_rotation(geo, lean, steer).0
    }

    /// The constraint and the steer rotation it used.
    fn with_rotation(geo: &Geometry<T>, lean: T, steer: T) -> (Self, nalgebra::Matrix3<T>) {
        let rs = rot_axis(&geo.steer_axis, steer);
        let d = (geo.steer_point - geo.rear_centre) + rs * (geo.front_centre - geo.steer_point);
        let a = rs * e_y::<T>();
        let (sin_lean, cos_lean) = lean.sin_cos();
        let constraint = Constraint {
            r_r: geo.rR,
            r_f: geo.rF,
            sin_lean,
            cos_lean,
            d: [d.x, d.y, d.z],
            a: [a.x, a.y, a.z],
        };
        (constraint, rs)
    }

    fn re(&self) -> Constraint<f64> {
        Constraint {
            r_r: re(self.r_r),
            r_f: re(self.r_f),
            sin_lean: re(self.sin_lean),
            cos_lean: re(self.cos_lean),
            d: self.d.map(re),
            a: self.a.map(re),
        }
    }

    /// Height and its derivative in pitch.
    fn eval(&self, pitch: T) -> (T, T) {
        let (s, c) = pitch.sin_cos();
        self.eval_sin_cos(s, c)
    }

    /// [`eval`](Self::eval) from the sine and cosine of the pitch.
    fn eval_sin_cos(&self, s: T, c: T) -> (T, T) {
        let [dx, dy, dz] = self.d;
        let [ax, ay, az] = self.a;
        let vertical = self.sin_lean * ay + self.cos_lean * (c * az - s * ax);
        let d_vertical = self.cos_lean * (-(s * az) - c * ax);
        let root = (T::one() - vertical * vertical).sqrt();
        let f = -(self.r_r * self.cos_lean)
            + self.sin_lean * dy
            + self.cos_lean * (c * dz - s * dx)
            + self.r_f * root;
        let df = self.cos_lean * (-(s * dz) - c * dx) - self.r_f * vertical * d_vertical / root;
        (f, df)
    }
}

/// Height of the front contact (z, down positive; zero on the ground) and its derivative in
/// pitch, at `lean`, `pitch`, `steer` (rad).
pub fn front_contact_height<T: Real>(geo: &Geometry<T>, lean: T, pitch: T, steer: T) -> (T, T) {
    Constraint::new(geo, lean, steer).eval(pitch)
}

/// Pitch (rad) at which the front wheel touches the ground with its lowest point, for the
/// given lean and steer, on the branch nearest `guess` (use `0.0`, or the last value).
///
/// Errors with [`StateError::NoContact`] where no such configuration exists: lean at or
/// beyond the flat limit `|lean| >= pi/2`, a front wheel lying flat, or no root.
pub fn pitch<T: Real>(geo: &Geometry<T>, lean: T, steer: T, guess: f64) -> Result<T, StateError> {
    check_angles(re(lean), re(steer))?;
    let constraint = Constraint::new(geo, lean, steer);
    let root = solve(&constraint.re(), re(lean), re(steer), guess, None)?;
    // Two Newton steps in T from the converged root carry exact derivatives (nothing to carry
    // in f64).
    let mut th: T = konst(root.pitch);
    if std::any::TypeId::of::<T>() == std::any::TypeId::of::<f64>() {
        return Ok(th);
    }
    for _ in 0..2 {
        let (v, d) = constraint.eval(th);
        th -= v / d;
    }
    Ok(th)
}

/// A pitch solved in `f64` with the sines and cosines met on the way, so that the pose at it
/// needs no more of them (the simulation's innermost loop).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PitchSolution {
    /// Pitch, rad.
    pub pitch: f64,
    /// `(sin, cos)` of the pitch.
    pub pitch_sin_cos: (f64, f64),
    /// `(sin, cos)` of the lean.
    pub lean_sin_cos: (f64, f64),
    /// Rotation of the front frame relative to the rear frame by the steer.
    pub steer_rotation: nalgebra::Matrix3<f64>,
}

/// A starting pitch (rad) with its sine and cosine.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PitchGuess {
    /// Pitch, rad.
    pub pitch: f64,
    /// `(sin, cos)` of the pitch.
    pub sin_cos: (f64, f64),
}

impl PitchGuess {
    /// A guess from the pitch alone (its sine and cosine computed).
    pub fn new(pitch: f64) -> Self {
        PitchGuess {
            pitch,
            sin_cos: pitch.sin_cos(),
        }
    }

    /// The pitch of a solution as the next guess.
    pub fn from_solution(p: &PitchSolution) -> Self {
        PitchGuess {
            pitch: p.pitch,
            sin_cos: p.pitch_sin_cos,
        }
    }
}

/// [`pitch`] in `f64`, with its [`PitchSolution`]; Newton's method starts from `guess`, the
/// last solution in a simulation, whose sine and cosine it reuses (one `sin_cos` fewer).
#[inline(always)]
pub(crate) fn pitch_solution(
    geo: &Geometry<f64>,
    lean: f64,
    steer: f64,
    guess: &PitchGuess,
) -> Result<PitchSolution, StateError> {
    check_angles(lean, steer)?;
    let (constraint, steer_rotation) = Constraint::with_rotation(geo, lean, steer);
    let root = solve(&constraint, lean, steer, guess.pitch, Some(guess.sin_cos))?;
    Ok(PitchSolution {
        pitch: root.pitch,
        pitch_sin_cos: (root.sin, root.cos),
        lean_sin_cos: (constraint.sin_lean, constraint.cos_lean),
        steer_rotation,
    })
}

fn no_contact(lean: f64, steer: f64, reason: &'static str) -> StateError {
    StateError::NoContact {
        lean,
        steer,
        reason,
    }
}

fn check_angles(lean: f64, steer: f64) -> Result<(), StateError> {
    if !lean.is_finite() || !steer.is_finite() {
        return Err(no_contact(lean, steer, "lean and steer must be finite"));
    }
    if lean.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(no_contact(
            lean,
            steer,
            "the rear wheel lies flat (|lean| >= pi/2)",
        ));
    }
    Ok(())
}

/// A root of the constraint with the sine and cosine of it.
struct Root {
    pitch: f64,
    sin: f64,
    cos: f64,
}

/// `(sin x, cos x)` by their Taylor series, for `|x| <= 1e-3` (the truncation errors,
/// `x⁷/5040` and `x⁶/720`, are below 1e-20).
fn small_sin_cos(x: f64) -> (f64, f64) {
    let x2 = x * x;
    (
        x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0)),
        1.0 - x2 / 2.0 * (1.0 - x2 / 12.0),
    )
}

/// Newton's method on the constraint from `th` (with its sine and cosine, if known);
/// returns the root and whether the height there is at round-off. The sine and cosine follow
/// the iterate by rotations through the (small) steps.
#[inline(always)]
fn newton(c64: &Constraint<f64>, mut th: f64, sin_cos: Option<(f64, f64)>) -> Option<(Root, bool)> {
    let scale = c64.r_r + c64.r_f;
    let mut last_step = f64::INFINITY;
    let (mut sin, mut cos) = sin_cos.unwrap_or_else(|| th.sin_cos());
    for _ in 0..50 {
        let (v, d) = c64.eval_sin_cos(sin, cos);
        if !v.is_finite() || !d.is_finite() || d == 0.0 {
            return None;
        }
        let step = v / d;
        th -= step;
        if step.abs() <= 1e-3 {
            let (ds, dc) = small_sin_cos(step);
            (sin, cos) = (sin * dc - cos * ds, cos * dc + sin * ds);
        } else {
            (sin, cos) = th.sin_cos();
        }
        // Converged when the step is at round-off; or when, in quadratic convergence
        // (`step ≈ K last²`), the error left after it, `K step² ≈ step³ / last²`, is at
        // round-off; or when it has stopped shrinking once small: near the flat limit
        // `d` is small and the height's round-off keeps the step above 1e-15.
        let round_off = 1e-16 * (1.0 + th.abs());
        let tiny = step.abs() <= 10.0 * round_off;
        let quadratic = step.abs() <= 1e-7
            && step.abs() <= 1e-2 * last_step
            && step.abs().powi(3) <= round_off * last_step * last_step;
        let stalled = step.abs() < 1e-9 && step.abs() >= 0.5 * last_step;
        if tiny || quadratic || stalled {
            let small = tiny || quadratic || v.abs() <= 1e-12 * scale;
            let ok = small && th.abs() < std::f64::consts::PI;
            return Some((
                Root {
                    pitch: th,
                    sin,
                    cos,
                },
                ok,
            ));
        }
        last_step = step.abs();
    }
    None
}

/// Newton's method from `guess`, on the branch nearest it; else a scan of `(-pi, pi)`.
#[inline(always)]
fn solve(
    c64: &Constraint<f64>,
    lean: f64,
    steer: f64,
    guess: f64,
    guess_sin_cos: Option<(f64, f64)>,
) -> Result<Root, StateError> {
    if let Some((root, true)) = newton(c64, guess, guess_sin_cos) {
        if (root.pitch - guess).abs() < 1.0 {
            return Ok(root);
        }
    }
    scan(c64, lean, steer, guess)
}

/// The roots of the constraint bracketed on a scan of `(-pi, pi)`, the one nearest `guess`
/// (where Newton's method from the guess fails or leaves its branch).
#[cold]
#[inline(never)]
fn scan(c64: &Constraint<f64>, lean: f64, steer: f64, guess: f64) -> Result<Root, StateError> {
    let f = |th: f64| c64.eval(th);
    let scale = c64.r_r + c64.r_f;
    let accept = |th: f64| {
        let (v, d) = f(th);
        th.abs() < std::f64::consts::PI && v.abs() <= 1e-12 * scale && d.is_finite()
    };
    // Bracket the roots on a scan of (-pi, pi) and keep the one nearest the guess.
    let n = 256;
    let grid: Vec<f64> = (0..=n)
        .map(|i| -std::f64::consts::PI + 2.0 * std::f64::consts::PI * i as f64 / n as f64)
        .collect();
    let mut best: Option<Root> = None;
    for w in grid.windows(2) {
        let (a, b) = (f(w[0]).0, f(w[1]).0);
        if a.is_finite() && b.is_finite() && (a > 0.0) != (b > 0.0) {
            if let Some((r, _)) =
                brent(|t| f(t).0, w[0], w[1], 1e-15).and_then(|t| newton(c64, t, None))
            {
                let nearer = best
                    .as_ref()
                    .is_none_or(|b| (r.pitch - guess).abs() < (b.pitch - guess).abs());
                if accept(r.pitch) && nearer {
                    best = Some(r);
                }
            }
        }
    }
    best.ok_or_else(|| no_contact(lean, steer, "no pitch puts the front wheel on the ground"))
}
