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
        Ok((0..n)
            .map(|i| (self.start + i as f64 * self.step).min(self.stop))
            .collect())
    }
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
}
