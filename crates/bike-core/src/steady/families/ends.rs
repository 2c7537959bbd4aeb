//! The ends of a family, classified as Basu-Mandal et al. (2007) name them: capsize
//! bifurcations (B, C), static equilibria (A), flat limits (E, F, radius extrapolated) and the
//! others.

use super::*;

impl SteadyTurns {
    pub(super) fn plain_end(&self, n: &Node, reason: FamilyEnd) -> End {
        End {
            label: "?".into(),
            reason,
            lean: n.p[0],
            steer: n.p[1],
            speed: self.hands_free_turn(n.p[0], n.p[1]).ok().map(|t| t.speed),
            radius_rear_wheel_centre: None,
        }
    }

    pub(super) fn capsize_end(&self, n: &Node) -> End {
        let reversed = Handlebar::of(n.p[1]) == Handlebar::Reversed;
        End {
            label: if reversed { "C" } else { "B" }.into(),
            reason: FamilyEnd::CapsizeBifurcation,
            lean: 0.0,
            steer: if reversed { PI } else { 0.0 },
            speed: self.capsize_speed(reversed).ok().flatten(),
            radius_rear_wheel_centre: None,
        }
    }

    /// Radius of the rear wheel centre's path at a static equilibrium (the limit of the
    /// motion at vanishing speed: the geometry of the rolling directions alone).
    pub(super) fn static_radius(&self, a: [f64; 2]) -> Option<f64> {
        self.curvature_with_gradient(a).map(|(k, _, _)| 1.0 / k)
    }

    /// The flat end, with the radius extrapolated to `|lean| = pi/2` by a quadratic in the
    /// distance to the flat limit through the last points.
    pub(super) fn flat_end(&self, nodes: &[Node]) -> End {
        let last = nodes.last().expect("nodes");
        let reversed = Handlebar::of(last.p[1]) == Handlebar::Reversed;
        let sample: Vec<(f64, f64)> = nodes
            .iter()
            .rev()
            .take(40)
            .filter_map(|n| {
                let t = self.hands_free_turn(n.p[0], n.p[1]).ok()?;
                Some((FRAC_PI_2 - n.p[0].abs(), t.radius_rear_wheel_centre))
            })
            .collect();
        let radius = quadratic_at_zero(&sample);
        End {
            label: if reversed { "E" } else { "F" }.into(),
            reason: FamilyEnd::FlatLimit,
            lean: FRAC_PI_2.copysign(last.p[0]),
            steer: if reversed {
                PI.copysign(last.p[1])
            } else {
                0.0
            },
            speed: None,
            radius_rear_wheel_centre: radius,
        }
    }
}

/// Value at zero of the least-squares quadratic through `(x, y)` samples.
fn quadratic_at_zero(samples: &[(f64, f64)]) -> Option<f64> {
    if samples.len() < 3 {
        return None;
    }
    let mut ata = nalgebra::Matrix3::<f64>::zeros();
    let mut aty = nalgebra::Vector3::<f64>::zeros();
    for &(x, y) in samples {
        let row = nalgebra::Vector3::new(1.0, x, x * x);
        ata += row * row.transpose();
        aty += row * y;
    }
    ata.lu().solve(&aty).map(|c| c[0]).filter(|v| v.is_finite())
}
