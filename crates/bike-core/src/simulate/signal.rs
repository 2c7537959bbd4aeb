//! Torque signals of time: constants, steps, ramps, pulses, sines and tables read from CSV,
//! with the breakpoints where they jump, parsed from the forms the shells take.

use crate::error::InputError;

/// A torque signal of time, N m.
#[derive(Debug, Clone, PartialEq)]
pub enum Signal {
    /// Constant value.
    Constant(f64),
    /// `value` from `start` on (zero before).
    Step {
        /// Switch-on time, s.
        start: f64,
        /// Value, N m.
        value: f64,
    },
    /// Linear from zero at `start` to `value` at `end`, then held.
    Ramp {
        /// Start, s.
        start: f64,
        /// End, s.
        end: f64,
        /// Final value, N m.
        value: f64,
    },
    /// `value` during `[start, start + duration)`, zero otherwise.
    Pulse {
        /// Start, s.
        start: f64,
        /// Length, s.
        duration: f64,
        /// Value, N m.
        value: f64,
    },
    /// `amplitude sin(2 pi frequency t + phase)`.
    Sine {
        /// Amplitude, N m.
        amplitude: f64,
        /// Frequency, Hz.
        frequency: f64,
        /// Phase, rad.
        phase: f64,
    },
    /// Linear interpolation in a table of `(time, value)` pairs with increasing times; held
    /// constant outside it.
    Table(Vec<(f64, f64)>),
}

impl Default for Signal {
    fn default() -> Self {
        Signal::Constant(0.0)
    }
}

impl Signal {
    /// Times (s) where the signal or its slope jumps: a step's start, a ramp's start and
    /// end, a pulse's edges, a table's rows. An integrator must not step across them
    /// (from a state at rest it would take steps long enough to miss a pulse entirely).
    ///
    /// ```
    /// use bike_core::simulate::Signal;
    /// let s: Signal = "pulse:1:0.1:2".parse().unwrap();
    /// assert_eq!(s.breakpoints(), vec![1.0, 1.1]);
    /// ```
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Signal::Constant(_) | Signal::Sine { .. } => Vec::new(),
            Signal::Step { start, .. } => vec![*start],
            Signal::Ramp { start, end, .. } => vec![*start, *end],
            Signal::Pulse {
                start, duration, ..
            } => vec![*start, start + duration],
            Signal::Table(rows) => rows.iter().map(|r| r.0).collect(),
        }
    }

    /// Value at time `t` (s), N m.
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(v) => *v,
            Signal::Step { start, value } => {
                if t >= *start {
                    *value
                } else {
                    0.0
                }
            }
            Signal::Ramp { start, end, value } => {
                if t <= *start {
                    0.0
                } else if t >= *end {
                    *value
                } else {
                    value * (t - start) / (end - start)
                }
            }
            Signal::Pulse {
                start,
                duration,
                value,
            } => {
                if t >= *start && t < start + duration {
                    *value
                } else {
                    0.0
                }
            }
            Signal::Sine {
                amplitude,
                frequency,
                phase,
            } => amplitude * (2.0 * std::f64::consts::PI * frequency * t + phase).sin(),
            Signal::Table(rows) => {
                let i = rows.partition_point(|(ti, _)| *ti <= t);
                match i {
                    0 => rows.first().map(|r| r.1).unwrap_or(0.0),
                    i if i == rows.len() => rows.last().map(|r| r.1).unwrap_or(0.0),
                    i => {
                        let (t0, v0) = rows[i - 1];
                        let (t1, v1) = rows[i];
                        v0 + (v1 - v0) * (t - t0) / (t1 - t0)
                    }
                }
            }
        }
    }

    /// Check that the signal can be integrated: every number finite, a ramp that ends
    /// after it starts, a pulse of positive finite length, a table with rows at strictly
    /// increasing times. The parsers ([`str::parse`], [`Signal::from_csv`]) and the
    /// simulations check it, so a signal built in Rust is held to the same rules.
    ///
    /// ```
    /// use bike_core::Signal;
    /// assert!(Signal::Constant(f64::NAN).validate().is_err());
    /// assert!(Signal::Ramp { start: 2.0, end: 1.0, value: 1.0 }.validate().is_err());
    /// assert!(Signal::Table(vec![(0.0, 1.0), (0.0, 2.0)]).validate().is_err());
    /// assert!(Signal::Table(vec![(0.0, 1.0), (1.0, 2.0)]).validate().is_ok());
    /// ```
    pub fn validate(&self) -> Result<(), InputError> {
        let bad = |reason: String| Err(InputError::InvalidSignal { reason });
        let numbers: Vec<f64> = match self {
            Signal::Constant(v) => vec![*v],
            Signal::Step { start, value } => vec![*start, *value],
            Signal::Ramp { start, end, value } => vec![*start, *end, *value],
            Signal::Pulse {
                start,
                duration,
                value,
            } => vec![*start, *duration, *value, start + duration],
            Signal::Sine {
                amplitude,
                frequency,
                phase,
            } => vec![*amplitude, *frequency, *phase],
            Signal::Table(rows) => rows.iter().flat_map(|r| [r.0, r.1]).collect(),
        };
        if let Some(x) = numbers.iter().find(|x| !x.is_finite()) {
            return bad(format!("every number must be finite, got {x}"));
        }
        match self {
            Signal::Ramp { start, end, .. } if end <= start => bad(format!(
                "a ramp must end after it starts (start {start} s, end {end} s)"
            )),
            Signal::Pulse { duration, .. } if *duration <= 0.0 => bad(format!(
                "a pulse must last a positive time, got {duration} s"
            )),
            Signal::Table(rows) if rows.is_empty() => bad("the table has no rows".into()),
            Signal::Table(rows) => match rows.windows(2).position(|w| w[1].0 <= w[0].0) {
                Some(i) => bad(format!(
                    "table times must increase: row {} at {} s follows {} s",
                    i + 2,
                    rows[i + 1].0,
                    rows[i].0
                )),
                None => Ok(()),
            },
            _ => Ok(()),
        }
    }

    /// A table from CSV text: two columns `time,value` (s, N m), an optional header line.
    pub fn from_csv(text: &str) -> Result<Self, InputError> {
        let bad = |reason: String| InputError::InvalidSignal { reason };
        let mut rows: Vec<(f64, f64)> = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let parsed = (cells.len() == 2)
                .then(|| (cells[0].parse::<f64>(), cells[1].parse::<f64>()))
                .and_then(|(a, b)| Some((a.ok()?, b.ok()?)));
            match parsed {
                Some((t, v)) if t.is_finite() && v.is_finite() => {
                    if rows.last().is_some_and(|r| r.0 >= t) {
                        return Err(bad(format!("line {}: times must increase", i + 1)));
                    }
                    rows.push((t, v));
                }
                None if rows.is_empty() && i == 0 => continue, // header
                _ => {
                    return Err(bad(format!(
                        "line {}: expected `time,value`, got `{line}`",
                        i + 1
                    )));
                }
            }
        }
        let table = Signal::Table(rows);
        table.validate()?;
        Ok(table)
    }
}

impl std::str::FromStr for Signal {
    type Err = InputError;

    /// `VALUE`, `step:START:VALUE`, `ramp:START:END:VALUE`, `pulse:START:DURATION:VALUE`,
    /// `sine:AMPLITUDE:FREQUENCY[:PHASE]` (s, N m, Hz, rad or degrees with `deg`). Tables come
    /// from [`Signal::from_csv`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || InputError::InvalidSignal {
            reason: format!(
                "expected VALUE, step:START:VALUE, ramp:START:END:VALUE, pulse:START:DURATION:VALUE or sine:AMPLITUDE:FREQUENCY[:PHASE], got `{s}`"
            ),
        };
        let parts: Vec<&str> = s.split(':').map(str::trim).collect();
        // A sine's phase is an angle, in radians or degrees (`sine:1:0.5:90deg`).
        let nums: Result<Vec<f64>, _> = parts[1..]
            .iter()
            .enumerate()
            .map(|(i, x)| {
                if parts[0] == "sine" && i == 2 {
                    crate::units::parse_angle(x).map_err(|_| ())
                } else {
                    x.parse::<f64>().map_err(|_| ())
                }
            })
            .collect();
        let nums = nums.map_err(|_| bad())?;
        if nums.iter().any(|x| !x.is_finite()) {
            return Err(bad());
        }
        let signal = match (parts[0], nums.as_slice()) {
            (v, []) => Signal::Constant(
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(bad)?,
            ),
            ("step", [start, value]) => Signal::Step {
                start: *start,
                value: *value,
            },
            ("ramp", [start, end, value]) if end > start => Signal::Ramp {
                start: *start,
                end: *end,
                value: *value,
            },
            ("pulse", [start, duration, value])
                if *duration > 0.0 && (start + duration).is_finite() =>
            {
                Signal::Pulse {
                    start: *start,
                    duration: *duration,
                    value: *value,
                }
            }
            ("sine", [amplitude, frequency]) => Signal::Sine {
                amplitude: *amplitude,
                frequency: *frequency,
                phase: 0.0,
            },
            ("sine", [amplitude, frequency, phase]) => Signal::Sine {
                amplitude: *amplitude,
                frequency: *frequency,
                phase: *phase,
            },
            _ => return Err(bad()),
        };
        signal.validate()?;
        Ok(signal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_parse_and_evaluate() {
        assert_eq!("1.5".parse::<Signal>().unwrap().at(3.0), 1.5);
        let s: Signal = "step:1:2".parse().unwrap();
        assert_eq!((s.at(0.5), s.at(1.0)), (0.0, 2.0));
        let r: Signal = "ramp:1:3:4".parse().unwrap();
        assert_eq!((r.at(0.0), r.at(2.0), r.at(5.0)), (0.0, 2.0, 4.0));
        let p: Signal = "pulse:1:0.5:3".parse().unwrap();
        assert_eq!((p.at(0.9), p.at(1.2), p.at(1.5)), (0.0, 3.0, 0.0));
        let w: Signal = "sine:2:0.25".parse().unwrap();
        assert!((w.at(1.0) - 2.0).abs() < 1e-15);
        for bad in [
            "",
            "fast",
            "step:1",
            "ramp:3:1:1",
            "pulse:0:-1:1",
            "sine:1:nan",
            "cosine:1:1",
        ] {
            assert!(bad.parse::<Signal>().is_err(), "{bad}");
        }
        let t = Signal::from_csv("time,value\n0,0\n1,2\n3,2\n").unwrap();
        assert_eq!(
            (t.at(-1.0), t.at(0.5), t.at(2.0), t.at(9.0)),
            (0.0, 1.0, 2.0, 2.0)
        );
        assert!(Signal::from_csv("0,1\n0,2\n").is_err());
        assert!(Signal::from_csv("t,v\n").is_err());
        assert!(Signal::from_csv("0,1\nx,2\n").is_err());
    }
}
