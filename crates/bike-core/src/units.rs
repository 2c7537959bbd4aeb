//! Quantities as people type them: angles in radians (the library's unit) or degrees.
//!
//! Frame builders give head and seat angles in degrees, so every angle a user types may carry
//! a unit: `1.27`, `1.27rad`, `73deg`, `73 deg` or `73°` ([`parse_angle`]); a number without a
//! unit is radians, as everywhere in the library and its files.

use crate::error::InputError;

/// An angle in radians from text with an optional unit: `rad` (the default), `deg` or `°`.
///
/// ```
/// use bike_core::units::parse_angle;
/// assert_eq!(parse_angle("0.5").unwrap(), 0.5);
/// assert_eq!(parse_angle("0.5rad").unwrap(), 0.5);
/// assert_eq!(parse_angle("90deg").unwrap(), std::f64::consts::FRAC_PI_2);
/// assert_eq!(parse_angle(" -45 ° ").unwrap(), -std::f64::consts::FRAC_PI_4);
/// assert!(parse_angle("73 degrees").is_err() && parse_angle("nan").is_err());
/// ```
pub fn parse_angle(text: &str) -> Result<f64, InputError> {
    let t = text.trim();
    let (number, degrees) = if let Some(n) = t.strip_suffix("deg") {
        (n, true)
    } else if let Some(n) = t.strip_suffix('°') {
        (n, true)
    } else if let Some(n) = t.strip_suffix("rad") {
        (n, false)
    } else {
        (t, false)
    };
    match number.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(if degrees { x.to_radians() } else { x }),
        _ => Err(InputError::InvalidAngle {
            text: text.to_string(),
        }),
    }
}

/// Whether `text` gives its angle in degrees (`deg` or `°`).
pub fn in_degrees(text: &str) -> bool {
    let t = text.trim();
    t.ends_with("deg") || t.ends_with('°')
}

/// Degrees of an angle given in radians, rounded to 12 significant digits for display (so
/// that `73deg` read in and shown again is `73`, not `73.00000000000001`).
///
/// ```
/// let r = bike_core::units::parse_angle("73deg").unwrap();
/// assert_eq!(bike_core::units::degrees(r), 73.0);
/// ```
pub fn degrees(radians: f64) -> f64 {
    let d = radians.to_degrees();
    if d == 0.0 || !d.is_finite() {
        return d;
    }
    let scale = 10f64.powi(11 - d.abs().log10().floor() as i32);
    (d * scale).round() / scale
}

/// A grid `START:STOP:STEP` whose three parts may each carry an angle unit (`68deg:75deg:1deg`),
/// in radians. Grids without units are the caller's units.
pub fn parse_angle_grid(text: &str) -> Result<[f64; 3], InputError> {
    let parts: Vec<&str> = text.split(':').collect();
    let bad = || InputError::InvalidGrid {
        reason: format!(
            "expected START:STOP:STEP (each a number, optionally with deg), got `{text}`"
        ),
    };
    if parts.len() != 3 {
        return Err(bad());
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(&parts) {
        *o = parse_angle(p).map_err(|_| bad())?;
    }
    Ok(out)
}

/// Wrap an angle into `(-pi, pi]`.
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let mut w = a % TAU;
    if w > PI {
        w -= TAU;
    } else if w <= -PI {
        w += TAU;
    }
    w
}
