//! A side view of a bicycle to scale, for drawings: the wheels, the steer axis and its ground
//! point, the trail, the four mass centres and their inertia ellipses, and the frame — the
//! tubes, fork and rider of a [`Design`], or a schematic frame for a bare parameter set.
//!
//! Coordinates are the benchmark axes in the plane of symmetry, `(x, z)` in m, x forward, z
//! down (above the ground z is negative), origin at the rear contact.

use super::Design;
use super::solids::Shape;
use crate::error::ParameterError;
use crate::parameters::Parameters;
use serde::Serialize;

/// A circle `(x, z, radius)`, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Circle {
    /// Centre, m.
    pub centre: [f64; 2],
    /// Radius, m.
    pub radius: f64,
}

/// A line segment of a body, m.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Segment {
    /// The body it belongs to: `B` rear frame (and rider), `H` front frame.
    pub body: &'static str,
    /// What it is (`chainstay`, `fork`, `rider`, …).
    pub part: &'static str,
    /// Its ends, m.
    pub ends: [[f64; 2]; 2],
}

/// A body's mass centre and its ellipse of inertia in the plane of symmetry: the uniform
/// elliptic lamina of the same mass with the same in-plane moments, semi-axes `2 k` for the
/// radii of gyration `k` about the perpendicular principal axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MassCentre {
    /// `R`, `B`, `H` or `F`.
    pub body: &'static str,
    /// Mass, kg.
    pub mass: f64,
    /// Position, m.
    pub centre: [f64; 2],
    /// Semi-axes of the ellipse of inertia `[along the first principal axis, across]`, m
    /// (zero for a point mass).
    pub semi_axes: [f64; 2],
    /// Angle of its first axis from x, turning towards -z (up), rad.
    pub angle: f64,
}

/// A drawing of a bicycle seen from its right side.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SideView {
    /// Rear and front wheel.
    pub wheels: [Circle; 2],
    /// The steer axis from its ground point up to the top of the front assembly, m.
    pub steer_axis: [[f64; 2]; 2],
    /// The trail, from the front contact to the steer axis's ground point, m.
    pub trail: [[f64; 2]; 2],
    /// The frame, fork and rider.
    pub segments: Vec<Segment>,
    /// The rider's head, where there is a rider.
    pub head: Option<Circle>,
    /// The four mass centres with their ellipses of inertia.
    pub mass_centres: Vec<MassCentre>,
}

/// The ellipse of inertia of a planar tensor `[[ixx, ixz], [ixz, izz]]` of mass `m`: semi-axes
/// (the longer first) and the angle of the longer one (see [`MassCentre`]).
fn ellipse(m: f64, ixx: f64, izz: f64, ixz: f64) -> ([f64; 2], f64) {
    if m <= 0.0 {
        return ([0.0, 0.0], 0.0);
    }
    // The in-plane direction `(cos a, sin a)` (from x towards +z) about which the moment
    // `d^T I d` is largest, and that moment; the other principal moment is the trace less it.
    let a = 0.5 * (2.0 * ixz).atan2(ixx - izz);
    let (sa, ca) = a.sin_cos();
    let largest = ixx * ca * ca + izz * sa * sa + 2.0 * ixz * sa * ca;
    let smallest = ixx + izz - largest;
    // A lamina's moment about an in-plane axis is m (its semi-axis across that axis)² / 4:
    // the largest moment is about the short axis, so the long semi-axis lies across it.
    let k = |i: f64| 2.0 * (i.max(0.0) / m).sqrt();
    let long_angle = a + std::f64::consts::FRAC_PI_2;
    // As an angle turning towards -z (up), in (-pi/2, pi/2].
    let up = (-long_angle).rem_euclid(std::f64::consts::PI);
    let up = if up > std::f64::consts::FRAC_PI_2 {
        up - std::f64::consts::PI
    } else {
        up
    };
    ([k(largest), k(smallest)], up)
}

impl SideView {
    /// The schematic view of a parameter set: wheels, steer axis and trail, a frame from the
    /// rear axle to the steer axis and a fork down to the front axle, the mass centres.
    pub fn of_parameters(p: &Parameters) -> Self {
        let (s, k) = p.lam.sin_cos();
        let ground = [p.w + p.c, 0.0];
        let on_axis = |d: f64| [ground[0] - s * d, -k * d];
        let front_axle = [p.w, -p.rF];
        let rear_axle = [0.0, -p.rR];
        // The front axle's perpendicular foot on the axis, and a head above it.
        let foot = (front_axle[0] - ground[0]) * -s + front_axle[1] * -k;
        let top = foot + 0.6 * p.rF.max(p.rR).max(0.2);
        let head = on_axis(top);
        let crown = on_axis(foot + 0.3 * p.rF.max(0.1));
        let segments = vec![
            Segment {
                body: "B",
                part: "frame",
                ends: [rear_axle, crown],
            },
            Segment {
                body: "B",
                part: "frame",
                ends: [rear_axle, [p.xB, p.zB]],
            },
            Segment {
                body: "H",
                part: "fork",
                ends: [crown, front_axle],
            },
            Segment {
                body: "H",
                part: "steerer",
                ends: [crown, head],
            },
        ];
        Self::assemble(p, segments, None, head)
    }

    /// The view of a design: its tubes, fork, handlebar and rider as built.
    pub fn of_design(d: &Design) -> Result<Self, ParameterError> {
        let p = d.parameters(None)?;
        let [_, rear, front, _] = d.bodies()?;
        let mut segments = Vec::new();
        let mut head = None;
        let mut top = [p.w + p.c, 0.0];
        for (body, parts) in [("B", &rear.parts), ("H", &front.parts)] {
            for (i, solid) in parts.iter().enumerate() {
                let half = |length: f64| {
                    let (s, c) = solid.angle.sin_cos();
                    let d = [0.5 * length * c, -0.5 * length * s];
                    [
                        [solid.centre[0] - d[0], solid.centre[1] - d[1]],
                        [solid.centre[0] + d[0], solid.centre[1] + d[1]],
                    ]
                };
                let part = match (body, i) {
                    ("B", 0) => "chainstay",
                    ("B", 1) => "seat tube",
                    ("B", 2) => "seat stay",
                    ("B", 3) => "top tube",
                    ("B", 4) => "down tube",
                    ("B", 5) => "head tube",
                    ("B", _) => "rider",
                    ("H", 0) => "fork",
                    ("H", 1) => "steerer",
                    _ => "handlebar",
                };
                match solid.shape {
                    Shape::Tube { length, .. } | Shape::Cylinder { length, .. } => {
                        let ends = half(length);
                        if part == "steerer" {
                            top = if ends[0][1] < ends[1][1] {
                                ends[0]
                            } else {
                                ends[1]
                            };
                        }
                        segments.push(Segment { body, part, ends });
                    }
                    Shape::Box { edges } => segments.push(Segment {
                        body,
                        part,
                        ends: half(edges[0]),
                    }),
                    Shape::Sphere { radius } => {
                        head = Some(Circle {
                            centre: solid.centre,
                            radius,
                        })
                    }
                    Shape::Torus { .. } | Shape::Point => {}
                }
            }
        }
        Ok(Self::assemble(&p, segments, head, top))
    }

    fn assemble(
        p: &Parameters,
        segments: Vec<Segment>,
        head: Option<Circle>,
        top: [f64; 2],
    ) -> Self {
        let ground = [p.w + p.c, 0.0];
        let centre = |body, mass, centre: [f64; 2], ixx: f64, izz: f64, ixz: f64| {
            let (semi_axes, angle) = ellipse(mass, ixx, izz, ixz);
            MassCentre {
                body,
                mass,
                centre,
                semi_axes,
                angle,
            }
        };
        SideView {
            wheels: [
                Circle {
                    centre: [0.0, -p.rR],
                    radius: p.rR,
                },
                Circle {
                    centre: [p.w, -p.rF],
                    radius: p.rF,
                },
            ],
            steer_axis: [ground, top],
            trail: [[p.w, 0.0], ground],
            segments,
            head,
            mass_centres: vec![
                centre("R", p.mR, [0.0, -p.rR], p.IRxx, p.IRxx, 0.0),
                centre("B", p.mB, [p.xB, p.zB], p.IBxx, p.IBzz, p.IBxz),
                centre("H", p.mH, [p.xH, p.zH], p.IHxx, p.IHzz, p.IHxz),
                centre("F", p.mF, [p.w, -p.rF], p.IFxx, p.IFxx, 0.0),
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The steer axis meets the ground the trail ahead of the front contact, and runs at the
    /// tilt `lam` from vertical; the wheels touch the ground.
    #[test]
    fn the_axis_and_trail_are_the_parameters() {
        let p = Parameters::benchmark();
        for view in [
            SideView::of_parameters(&p),
            SideView::of_design(&Design::road_bike()).unwrap(),
        ] {
            let [g, t] = view.steer_axis;
            assert_eq!(g[1], 0.0);
            let tilt = (g[0] - t[0]).atan2(-t[1]);
            let expect = if view.head.is_some() {
                Design::road_bike().steer_axis_tilt()
            } else {
                p.lam
            };
            assert!((tilt - expect).abs() < 1e-9, "{tilt} {expect}");
            for w in view.wheels {
                assert!((w.centre[1] + w.radius).abs() < 1e-15);
            }
            assert!((view.trail[1][0] - view.trail[0][0]) > 0.0);
        }
    }

    /// The ellipse of a lamina: a uniform ellipse of semi-axes (a, b) along x and z has
    /// `Ixx = m b² / 4`, `Izz = m a² / 4`; turning it turns the ellipse.
    #[test]
    fn ellipses_of_laminas_are_recovered() {
        let (m, a, b) = (2.0, 0.5, 0.2);
        let (axes, angle) = ellipse(m, m * b * b / 4.0, m * a * a / 4.0, 0.0);
        assert!(
            (axes[0] - a).abs() < 1e-15 && (axes[1] - b).abs() < 1e-15,
            "{axes:?}"
        );
        assert!(angle.abs() < 1e-15);
        // Turned by t towards -z (up): tensor R diag R^T in x, z.
        let t = 0.4f64;
        let (ixx0, izz0) = (m * b * b / 4.0, m * a * a / 4.0);
        // Direction of the long axis (cos t, -sin t): the moment about an axis along
        // direction d is d^T I d for the planar block.
        let (c, s) = (t.cos(), -t.sin());
        let ixx = ixx0 * c * c + izz0 * s * s;
        let izz = ixx0 * s * s + izz0 * c * c;
        let ixz = (ixx0 - izz0) * s * c;
        let (axes, angle) = ellipse(m, ixx, izz, ixz);
        assert!(
            (axes[0] - a).abs() < 1e-12 && (axes[1] - b).abs() < 1e-12,
            "{axes:?}"
        );
        let d = (angle - t).rem_euclid(std::f64::consts::PI);
        assert!(
            d < 1e-12 || (std::f64::consts::PI - d) < 1e-12,
            "{angle} vs {t}"
        );
    }
}
