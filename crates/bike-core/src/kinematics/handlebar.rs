//! Which way the handlebar points.

use crate::units::wrap_angle;
use serde::Serialize;

/// Which way the front assembly points: the handlebar forward (steer near 0) or reversed
/// (steer near pi, the same bicycle with its front assembly turned around). Straight running
/// has one equilibrium of each; a steady turn or a state lies on one side or the other.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Handlebar {
    /// Steer 0 (`|steer| < pi/2`).
    #[default]
    Forward,
    /// Steer pi (`|steer| >= pi/2`).
    Reversed,
}

crate::named!(Handlebar, "handlebar", [Forward => "forward", Reversed => "reversed"]);

impl Handlebar {
    /// The steer angle of straight running with this handlebar, rad.
    pub fn steer(self) -> f64 {
        match self {
            Handlebar::Forward => 0.0,
            Handlebar::Reversed => std::f64::consts::PI,
        }
    }

    /// The side of a steer angle (rad): forward where `|steer| < pi/2` once wrapped into
    /// `(-pi, pi]`.
    pub fn of(steer: f64) -> Self {
        if wrap_angle(steer).abs() < std::f64::consts::FRAC_PI_2 {
            Handlebar::Forward
        } else {
            Handlebar::Reversed
        }
    }
}
