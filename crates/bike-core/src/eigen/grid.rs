//! Evenly spaced speed grids `START:STOP:STEP`, as the command line and the sweeps take them.

use crate::error::InputError;

/// An evenly spaced speed grid `start:stop:step` (m/s), inclusive of `stop` when it lies on
/// the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedGrid {
    /// First speed, m/s.
    pub start: f64,
    /// Last speed (inclusive, up to round-off), m/s.
    pub stop: f64,
    /// Spacing, m/s, positive.
    pub step: f64,
}

impl SpeedGrid {
    /// Largest number of speeds a grid may hold.
    pub const MAX_POINTS: usize = 10_000_000;

    /// The speeds `start + i step` for `i = 0, 1, …` up to `stop` (within `1e-9 step`).
    pub fn speeds(&self) -> Result<Vec<f64>, InputError> {
        let bad = |reason: String| InputError::InvalidSpeedGrid { reason };
        for (name, x) in [
            ("start", self.start),
            ("stop", self.stop),
            ("step", self.step),
        ] {
            if !x.is_finite() {
                return Err(bad(format!("{name} must be finite, got {x}")));
            }
        }
        if self.step <= 0.0 {
            return Err(bad(format!("step must be positive, got {}", self.step)));
        }
        if self.stop < self.start {
            return Err(bad(format!(
                "stop {} is below start {}",
                self.stop, self.start
            )));
        }
        let intervals = ((self.stop - self.start) / self.step + 1e-9).floor();
        if intervals + 1.0 > Self::MAX_POINTS as f64 {
            return Err(bad(format!(
                "{} speeds is more than the limit of {}",
                intervals + 1.0,
                Self::MAX_POINTS
            )));
        }
        let n = intervals as usize + 1;
        // As typed: `start + i step` computed in the decimals of `start` and `step` where
        // both have few (-0.35:0.35:0.07 gives -0.21, not -0.20999999999999996).
        if let Some(grid) = decimal_grid(self.start, self.step, n) {
            return Ok(grid.into_iter().map(|x| x.min(self.stop)).collect());
        }
        Ok((0..n)
            .map(|i| (self.start + i as f64 * self.step).min(self.stop))
            .collect())
    }
}

/// `x` as `m × 10^-d` with integer `m` (|m| < 2^53) and `d` the number of decimals of its
/// shortest round-trip form (at most 15), if it has one.
fn decimal(x: f64) -> Option<(i64, u32)> {
    let text = x.to_string();
    let (whole, fraction) = text.split_once('.').unwrap_or((&text, ""));
    let d = u32::try_from(fraction.len()).ok().filter(|d| *d <= 15)?;
    let m: i64 = format!("{whole}{fraction}").parse().ok()?;
    (m.unsigned_abs() < 1 << 53).then_some((m, d))
}

/// The grid `start + i step`, `i < n`, computed in integers of the decimals of `start` and
/// `step`: `(a + i s) / 10^d`, one correctly rounded division, the double nearest the decimal
/// value (the one its text parses to). `None` where either has no short decimal form or the
/// integers would leave the doubles' exact range.
fn decimal_grid(start: f64, step: f64, n: usize) -> Option<Vec<f64>> {
    let ((a, da), (s, ds)) = (decimal(start)?, decimal(step)?);
    let d = da.max(ds);
    let a = a.checked_mul(10i64.checked_pow(d - da)?)?;
    let s = s.checked_mul(10i64.checked_pow(d - ds)?)?;
    let last = a.checked_add(s.checked_mul(i64::try_from(n).ok()?)?)?;
    if last.unsigned_abs() >= 1 << 53 {
        return None;
    }
    let scale = 10f64.powi(d as i32);
    Some((0..n as i64).map(|i| (a + i * s) as f64 / scale).collect())
}

impl std::str::FromStr for SpeedGrid {
    type Err = InputError;

    /// Parse `START:STOP:STEP` (m/s), e.g. `0:10:0.01`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = s.split(':').collect();
        let bad = || InputError::InvalidSpeedGrid {
            reason: format!("expected START:STOP:STEP in m/s, got `{s}`"),
        };
        if parts.len() != 3 {
            return Err(bad());
        }
        let num = |x: &str| x.trim().parse::<f64>().map_err(|_| bad());
        let grid = SpeedGrid {
            start: num(parts[0])?,
            stop: num(parts[1])?,
            step: num(parts[2])?,
        };
        grid.speeds()?;
        Ok(grid)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_grid_parsing() {
        let g: SpeedGrid = "0:10:0.01".parse().unwrap();
        let s = g.speeds().unwrap();
        assert_eq!(s.len(), 1001);
        assert_eq!(s[1000], 10.0);
        assert!("0:10".parse::<SpeedGrid>().is_err());
        assert!("0:10:0".parse::<SpeedGrid>().is_err());
        assert!("5:1:0.1".parse::<SpeedGrid>().is_err());
        assert!("0:nan:0.1".parse::<SpeedGrid>().is_err());
        assert!("0:1e9:1e-9".parse::<SpeedGrid>().is_err());
    }

    /// The decimal text of `m × 10^-3`, written from the integer (not through a float).
    fn text(m: i64) -> String {
        let sign = if m < 0 { "-" } else { "" };
        format!("{sign}{}.{:03}", m.abs() / 1000, m.abs() % 1000)
    }

    /// Grid points are the numbers as people type them: each equals what its own decimal
    /// text parses to, for grids of one to three decimals over a range of starts and steps
    /// (where `start + i step` in doubles misses by an ulp or more, as in -0.35:0.35:0.07).
    #[test]
    fn grid_points_are_the_decimals_typed() {
        let g: SpeedGrid = "-0.35:0.35:0.07".parse().unwrap();
        let v = g.speeds().unwrap();
        assert_eq!(v[2], -0.21);
        assert_eq!(v[5], 0.0);
        assert_eq!(*v.last().unwrap(), 0.35);
        let mut naive_misses = 0;
        for start in (-3000i64..3000).step_by(137) {
            for step in [1i64, 7, 10, 25, 70, 130, 600] {
                let grid = SpeedGrid {
                    start: text(start).parse().unwrap(),
                    stop: text(start + 40 * step).parse().unwrap(),
                    step: text(step).parse().unwrap(),
                };
                let values = grid.speeds().unwrap();
                assert_eq!(values.len(), 41, "{grid:?}");
                for (i, v) in values.iter().enumerate() {
                    let want: f64 = text(start + i as i64 * step).parse().unwrap();
                    assert_eq!(*v, want, "{grid:?} point {i}");
                    naive_misses += usize::from(grid.start + i as f64 * grid.step != want);
                }
            }
        }
        // The naive sum misses often, so this compares something.
        assert!(naive_misses > 100, "{naive_misses}");
    }
}
