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
use crate::roots::brent;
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
        let rs = rot_axis(&geo.steer_axis, steer);
        let d = (geo.steer_point - geo.rear_centre) + rs * (geo.front_centre - geo.steer_point);
        let a = rs * e_y::<T>();
        let (sin_lean, cos_lean) = lean.sin_cos();
        Constraint {
            r_r: geo.rR,
            r_f: geo.rF,
            sin_lean,
            cos_lean,
            d: [d.x, d.y, d.z],
            a: [a.x, a.y, a.z],
        }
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
    let (l, s) = (re(lean), re(steer));
    let no_contact = |reason: &'static str| StateError::NoContact {
        lean: l,
        steer: s,
        reason,
    };
    if !l.is_finite() || !s.is_finite() {
        return Err(no_contact("lean and steer must be finite"));
    }
    if l.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(no_contact("the rear wheel lies flat (|lean| >= pi/2)"));
    }
    let constraint = Constraint::new(geo, lean, steer);
    let c64 = constraint.re();
    let f = |th: f64| c64.eval(th);
    let newton = |mut th: f64| -> Option<f64> {
        let mut last_step = f64::INFINITY;
        for _ in 0..50 {
            let (v, d) = f(th);
            if !v.is_finite() || !d.is_finite() || d == 0.0 {
                return None;
            }
            let step = v / d;
            th -= step;
            // Converged when the step is at round-off, or has stopped shrinking once small:
            // near the flat limit `d` is small and the height's round-off keeps the step
            // above 1e-15.
            let stalled = step.abs() < 1e-9 && step.abs() >= 0.5 * last_step;
            if step.abs() <= 1e-15 * (1.0 + th.abs()) || stalled {
                return Some(th);
            }
            last_step = step.abs();
        }
        None
    };
    let scale = c64.r_r + c64.r_f;
    let accept = |th: f64| {
        let (v, d) = f(th);
        th.abs() < std::f64::consts::PI && v.abs() <= 1e-12 * scale && d.is_finite()
    };
    let root = match newton(guess).filter(|t| accept(*t) && (t - guess).abs() < 1.0) {
        Some(t) => t,
        None => {
            // Bracket the roots on a scan of (-pi, pi) and keep the one nearest the guess.
            let n = 256;
            let grid: Vec<f64> = (0..=n)
                .map(|i| -std::f64::consts::PI + 2.0 * std::f64::consts::PI * i as f64 / n as f64)
                .collect();
            let mut best: Option<f64> = None;
            for w in grid.windows(2) {
                let (a, b) = (f(w[0]).0, f(w[1]).0);
                if a.is_finite() && b.is_finite() && (a > 0.0) != (b > 0.0) {
                    if let Some(r) = brent(|t| f(t).0, w[0], w[1], 1e-15).and_then(newton) {
                        if accept(r) && best.is_none_or(|b| (r - guess).abs() < (b - guess).abs()) {
                            best = Some(r);
                        }
                    }
                }
            }
            best.ok_or_else(|| no_contact("no pitch puts the front wheel on the ground"))?
        }
    };
    // Two Newton steps in T from the converged root carry exact derivatives.
    let mut th: T = konst(root);
    for _ in 0..2 {
        let (v, d) = constraint.eval(th);
        th -= v / d;
    }
    Ok(th)
}
