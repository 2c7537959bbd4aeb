//! Balance feedback for simulations: linear state feedback with one gain or gains scheduled
//! in speed, and the controllers the shells name (none, LQR, the riding-support schedule,
//! user gains).

use crate::error::InputError;
use nalgebra::Matrix2x4;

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
    /// The feedback for [`Inputs::feedback`](super::Inputs::feedback): none, the user gains, the LQR gain designed on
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controllers_parse() {
        assert_eq!("lqr".parse::<Controller>().unwrap(), Controller::Lqr);
        let g: Controller = "gains:1,2,3,4,5,6,7,8".parse().unwrap();
        assert_eq!(
            g,
            Controller::Gains(Matrix2x4::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0))
        );
        assert!("gains:1,2".parse::<Controller>().is_err());
        assert!("pid".parse::<Controller>().is_err());
    }
}
