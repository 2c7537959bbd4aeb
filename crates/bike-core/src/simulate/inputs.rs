//! The inputs of a simulation: torque signals ([`Signal`](super::Signal)), balance feedback
//! ([`Feedback`](super::Feedback)) and a speed-holding drive, the segments between the
//! signals' jumps, and the torques and their powers at a state.

use super::feedback::Feedback;
use super::signal::Signal;
use crate::error::InputError;
use nalgebra::Vector4;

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
}
