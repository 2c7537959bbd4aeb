//! Input torques for simulations: signals of time and linear state feedback.

use crate::error::InputError;
use nalgebra::{Matrix2x4, Vector4};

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

/// Linear state feedback `[T_phi, T_delta] = -K [lean, steer - steer0, lean_rate, steer_rate]`.
#[derive(Debug, Clone, PartialEq)]
pub enum Feedback {
    /// One gain `K` (2×4) about the steer reference `steer0` (0, or pi for a reversed
    /// handlebar), rad.
    Fixed {
        /// The gain, N m per rad and N m s per rad.
        gain: Matrix2x4<f64>,
        /// Steer reference, rad.
        steer0: f64,
    },
    /// Gains scheduled in forward speed, about steer 0.
    Scheduled(crate::control::GainSchedule),
}

impl Feedback {
    /// The steer reference, rad.
    pub fn steer0(&self) -> f64 {
        match self {
            Feedback::Fixed { steer0, .. } => *steer0,
            Feedback::Scheduled(_) => 0.0,
        }
    }

    /// The gain at forward speed `speed` (m/s).
    pub fn gain(&self, speed: f64) -> Matrix2x4<f64> {
        match self {
            Feedback::Fixed { gain, .. } => *gain,
            Feedback::Scheduled(s) => s.gain(speed),
        }
    }
}

/// A speed-holding drive: the drive torque `clamp(gain (speed - v), -max_torque, max_torque)`
/// added to the drive signal, `v` the forward speed of the rear contact (a motor that brings
/// a slow rider up to speed and holds it there).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cruise {
    /// The speed to hold, m/s.
    pub speed: f64,
    /// Drive torque per unit speed error, N m s/m.
    pub gain: f64,
    /// Largest drive or braking torque, N m.
    pub max_torque: f64,
}

impl Cruise {
    /// Gain 20 N m s/m and at most 15 N m at the wheel: about 0.5 m/s² on the benchmark
    /// bicycle at full torque, settling with a time constant of 1.5 s.
    pub fn new(speed: f64) -> Self {
        Cruise {
            speed,
            gain: 20.0,
            max_torque: 15.0,
        }
    }

    /// The drive torque at forward speed `v` (m/s), N m.
    pub fn torque(&self, v: f64) -> f64 {
        (self.gain * (self.speed - v)).clamp(-self.max_torque, self.max_torque)
    }

    fn validate(&self) -> Result<(), InputError> {
        if self.speed.is_finite()
            && self.gain.is_finite()
            && self.gain >= 0.0
            && self.max_torque.is_finite()
            && self.max_torque >= 0.0
        {
            Ok(())
        } else {
            Err(InputError::InvalidOption {
                reason: format!(
                    "the cruise speed must be finite and its gain and largest torque finite \
                     and non-negative, got speed {} m/s, gain {} N m s/m, largest torque {} N m",
                    self.speed, self.gain, self.max_torque
                ),
            })
        }
    }
}

/// The inputs of a simulation: torque signals plus optional linear state feedback
/// ([`Feedback`]), which adds to the lean and steer torque signals, and an optional
/// speed-holding drive ([`Cruise`]), which adds to the drive torque signal.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Inputs {
    /// Lean torque signal `T_phi(t)`, N m.
    pub lean: Signal,
    /// Steer torque signal `T_delta(t)`, N m.
    pub steer: Signal,
    /// Drive torque signal `T_d(t)` on the rear wheel, N m (positive drives forward, negative
    /// brakes; see [`Torques::drive`](crate::Torques::drive)).
    pub drive: Signal,
    /// Balance feedback, if any.
    pub feedback: Option<Feedback>,
    /// Speed-holding drive, if any.
    pub cruise: Option<Cruise>,
}

impl Inputs {
    /// Check the signals ([`Signal::validate`]) and that the feedback gains are finite.
    pub fn validate(&self) -> Result<(), InputError> {
        self.lean.validate()?;
        self.steer.validate()?;
        self.drive.validate()?;
        match &self.feedback {
            Some(Feedback::Fixed { gain, steer0 })
                if !(gain.iter().all(|x| x.is_finite()) && steer0.is_finite()) =>
            {
                return Err(InputError::InvalidOption {
                    reason: format!("feedback gains must be finite, got {gain}"),
                });
            }
            Some(Feedback::Scheduled(s)) => s.validate()?,
            _ => {}
        }
        if let Some(c) = &self.cruise {
            c.validate()?;
        }
        Ok(())
    }

    /// No torque at all: every signal the constant zero and no feedback (a hands-free run,
    /// whose energy is conserved).
    pub fn is_hands_free(&self) -> bool {
        let zero = Signal::Constant(0.0);
        self.lean == zero
            && self.steer == zero
            && self.drive == zero
            && self.feedback.is_none()
            && self.cruise.is_none()
    }

    /// The integration segments of `[0, duration]` (s) between the signals' breakpoints,
    /// in order. Within a segment `(a, b)` the signals are smooth; evaluate them at
    /// [`segment_time`] so that the end `b` sees the value from the left.
    pub fn segments(&self, duration: f64) -> Vec<(f64, f64)> {
        let mut cuts: Vec<f64> = self
            .lean
            .breakpoints()
            .into_iter()
            .chain(self.steer.breakpoints())
            .chain(self.drive.breakpoints())
            .filter(|t| *t > 0.0 && *t < duration)
            .collect();
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let mut out = Vec::with_capacity(cuts.len() + 1);
        let mut a = 0.0;
        for b in cuts.into_iter().chain([duration]) {
            if b > a {
                out.push((a, b));
                a = b;
            }
        }
        out
    }

    /// Torques `[T_phi, T_delta, T_d]` at time `t` (s) for coordinates `q` and speeds `u`
    /// (the feedback reads lean, steer, their rates and, when scheduled, the forward speed
    /// `speed`, m/s, which the cruise drive reads too), from the signals, the feedback and
    /// the cruise drive (N m).
    pub fn torques(&self, t: f64, q: &[f64; 8], u: &[f64; 8], speed: f64) -> [f64; 3] {
        use crate::kinematics::coordinate::*;
        let mut tau = [self.lean.at(t), self.steer.at(t), self.drive.at(t)];
        if let Some(feedback) = &self.feedback {
            let x = Vector4::new(q[LEAN], q[STEER] - feedback.steer0(), u[LEAN], u[STEER]);
            let f = feedback.gain(speed) * x;
            tau[0] -= f[0];
            tau[1] -= f[1];
        }
        if let Some(c) = &self.cruise {
            tau[2] += c.torque(speed);
        }
        tau
    }

    /// The powers `[T_phi lean_rate, T_delta steer_rate, -T_d rear_wheel_rate]` (W) of the
    /// input torques at speeds `u` (rad/s), the rates of the work each does (the lean
    /// torque's reaction is on the ground, the steer and drive torques' reactions on the rear
    /// frame, so each pair's power is its torque times the relative rate).
    pub fn powers(tau: &[f64; 3], u: &[f64; 8]) -> [f64; 3] {
        use crate::kinematics::coordinate::*;
        [tau[0] * u[LEAN], tau[1] * u[STEER], -tau[2] * u[REAR_WHEEL]]
    }
}

/// The time at which to evaluate the signals for a right-hand side at `t` in the segment
/// `(a, b)`: `t` itself, except at the segment's end, which takes the value from the left
/// (the signals are right-continuous, so `b` itself already belongs to the next segment).
pub fn segment_time(t: f64, (a, b): (f64, f64)) -> f64 {
    if t >= b && b > a && b > 0.0 && b.is_finite() {
        // The double just below b (b > 0: one less in the bit pattern).
        f64::from_bits(b.to_bits() - 1)
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_split_at_the_signals_jumps() {
        let inputs = Inputs {
            steer: "pulse:1:0.1:2".parse().unwrap(),
            lean: "step:3:1".parse().unwrap(),
            drive: "ramp:2:4:1".parse().unwrap(),
            ..Default::default()
        };
        assert_eq!(
            inputs.segments(5.0),
            vec![
                (0.0, 1.0),
                (1.0, 1.1),
                (1.1, 2.0),
                (2.0, 3.0),
                (3.0, 4.0),
                (4.0, 5.0)
            ]
        );
        assert_eq!(inputs.segments(0.5), vec![(0.0, 0.5)]);
        // The end of a segment sees the signal from the left, its start from the right.
        let (a, b) = (1.0, 1.1);
        assert_eq!(inputs.steer.at(segment_time(b, (a, b))), 2.0);
        assert_eq!(inputs.steer.at(segment_time(a, (a, b))), 2.0);
        assert_eq!(inputs.steer.at(segment_time(a, (0.0, a))), 0.0);
        assert_eq!(inputs.steer.at(b), 0.0);
        // A pulse must end at a finite time.
        assert!("pulse:1e308:1e308:1".parse::<Signal>().is_err());
    }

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
        assert_eq!("lqr".parse::<Controller>().unwrap(), Controller::Lqr);
        let g: Controller = "gains:1,2,3,4,5,6,7,8".parse().unwrap();
        assert_eq!(
            g,
            Controller::Gains(Matrix2x4::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0))
        );
        assert!("gains:1,2".parse::<Controller>().is_err());
        assert!("pid".parse::<Controller>().is_err());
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

/// Which balance controller closes the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Controller {
    /// Hands free: no feedback.
    None,
    /// LQR designed on the linear model at the initial forward speed (`Q = I`, `R = I`).
    Lqr,
    /// LQR steer control scheduled in forward speed
    /// ([`GainSchedule::riding_support`](crate::control::GainSchedule::riding_support)).
    Scheduled,
    /// User gains `K` (2×4, row-major `k11..k14, k21..k24`).
    Gains(Matrix2x4<f64>),
}

impl std::str::FromStr for Controller {
    type Err = InputError;

    /// `none`, `lqr`, `scheduled`, or `gains:K11,K12,K13,K14,K21,K22,K23,K24`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || InputError::InvalidController {
            reason: format!(
                "expected none, lqr, scheduled or gains:K11,K12,K13,K14,K21,K22,K23,K24, got `{s}`"
            ),
        };
        match s {
            "none" => Ok(Controller::None),
            "lqr" => Ok(Controller::Lqr),
            "scheduled" => Ok(Controller::Scheduled),
            _ => {
                let rest = s.strip_prefix("gains:").ok_or_else(bad)?;
                let k: Vec<f64> = rest
                    .split(',')
                    .map(|x| x.trim().parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| bad())?;
                if k.len() != 8 || k.iter().any(|x| !x.is_finite()) {
                    return Err(bad());
                }
                Ok(Controller::Gains(Matrix2x4::from_row_slice(&k)))
            }
        }
    }
}

impl Controller {
    /// The feedback for [`Inputs::feedback`]: none, the user gains, the LQR gain designed on
    /// `model` at `speed` (m/s) with `Q = I`, `R = I` about steer 0, or the riding-support
    /// schedule of steer gains over speed.
    pub fn feedback(
        &self,
        model: &crate::linear::LinearModel,
        speed: f64,
    ) -> Result<Option<Feedback>, crate::error::BikeError> {
        Ok(match self {
            Controller::None => None,
            Controller::Gains(k) => Some(Feedback::Fixed {
                gain: *k,
                steer0: 0.0,
            }),
            Controller::Lqr => Some(Feedback::Fixed {
                gain: model.lqr(
                    speed,
                    &nalgebra::Matrix4::identity(),
                    &nalgebra::Matrix2::identity(),
                )?,
                steer0: 0.0,
            }),
            Controller::Scheduled => Some(Feedback::Scheduled(
                crate::control::GainSchedule::riding_support(model)?,
            )),
        })
    }
}
