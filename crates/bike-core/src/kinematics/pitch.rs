//! The holonomic constraint: pitch from lean and steer.
//!
//! The front contact Q is the lowest point of the front wheel, so its height is
//! `Q_z = -rR cos(lean) + e_z·R_B d(delta) + rF sqrt(1 - c²)`, with `d` the rear-to-front wheel
//! centre vector in rear-frame axes and `c = e_z·R_B R_s(delta) e_y` the vertical component of
//! the front axle. `Q_z = 0` fixes the pitch. Its derivative in pitch is closed form
//! (`d R_B / d pitch = R_B [e_y]×`), so Newton's method runs in any scalar type: it converges
//! in `f64` and then takes two more steps in `T`, which makes the derivative parts exact (the
//! implicit function theorem).

use super::{Geometry, e_y, e_z, rot_axis, rot_x, rot_y};
use crate::error::StateError;
use crate::roots::brent;
use crate::scalar::{Real, konst, re};

/// Height of the front contact (z, down positive; zero on the ground) and its derivative in
/// pitch, at `lean`, `pitch`, `steer` (rad).
pub fn front_contact_height<T: Real>(geo: &Geometry<T>, lean: T, pitch: T, steer: T) -> (T, T) {
    let rb = rot_x(lean) * rot_y(pitch);
    let rs = rot_axis(&geo.steer_axis, steer);
    let d = (geo.steer_point - geo.rear_centre) + rs * (geo.front_centre - geo.steer_point);
    let axle = rs * e_y::<T>();
    let ez = e_z::<T>();
    let row = rb.transpose() * ez; // e_zᵀ R_B as a column
    let c = row.dot(&axle);
    let root = (T::one() - c * c).sqrt();
    let f = -geo.rR * lean.cos() + row.dot(&d) + geo.rF * root;
    let ey = e_y::<T>();
    let dc = row.dot(&ey.cross(&axle));
    let df = row.dot(&ey.cross(&d)) - geo.rF * c * dc / root;
    (f, df)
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
    let g64 = Geometry::<f64> {
        rR: re(geo.rR),
        rF: re(geo.rF),
        rear_centre: geo.rear_centre.map(re),
        steer_point: geo.steer_point.map(re),
        steer_axis: geo.steer_axis.map(re),
        front_centre: geo.front_centre.map(re),
        rear_frame_centre: geo.rear_frame_centre.map(re),
        front_frame_centre: geo.front_frame_centre.map(re),
        g: re(geo.g),
        masses: geo.masses.map(re),
        inertias: geo.inertias.map(|m| m.map(re)),
    };
    let f = |th: f64| front_contact_height(&g64, l, th, s);
    let newton = |mut th: f64| -> Option<f64> {
        for _ in 0..50 {
            let (v, d) = f(th);
            if !v.is_finite() || !d.is_finite() || d == 0.0 {
                return None;
            }
            let step = v / d;
            th -= step;
            if step.abs() <= 1e-15 * (1.0 + th.abs()) {
                return Some(th);
            }
        }
        None
    };
    let scale = g64.rR + g64.rF;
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
        let (v, d) = front_contact_height(geo, lean, th, steer);
        th -= v / d;
    }
    Ok(th)
}
