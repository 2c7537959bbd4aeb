//! Simple solids with closed-form inertias, placed in the bicycle's plane of symmetry, and
//! their combination into rigid bodies ([`RigidBody::combine`]: the parallel-axis theorem).
//!
//! Axes are the benchmark's (x forward, y right, z down, origin at the rear contact). Every
//! solid lies symmetric about the x-z plane: its centre has `y = 0` and its own axis turns in
//! that plane, so each body's inertia has the benchmark's planar form
//! `[[xx, 0, xz], [0, yy, 0], [xz, 0, zz]]`.

use crate::bodies::RigidBody;
use nalgebra::{Matrix3, Vector3};

/// The shape of a solid, with its dimensions (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A point mass.
    Point,
    /// A thin-walled tube of `radius` and `length` along its axis.
    Tube {
        /// Mean wall radius, m.
        radius: f64,
        /// Length, m.
        length: f64,
    },
    /// A solid cylinder of `radius` and `length` along its axis.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length, m.
        length: f64,
    },
    /// A thin torus (a wheel's rim and tyre): centre-line radius `major`, tube radius
    /// `minor`, its axis along y (the wheel's axle).
    Torus {
        /// Radius of the centre line, m.
        major: f64,
        /// Radius of the tube, m.
        minor: f64,
    },
    /// A solid box with edges `[along the axis, along y, across]`.
    Box {
        /// Edge lengths `[axial, lateral, transverse]`, m.
        edges: [f64; 3],
    },
    /// A solid sphere.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
}

/// A solid of uniform density: shape, mass, centre and the angle of its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solid {
    /// The shape.
    pub shape: Shape,
    /// Mass, kg.
    pub mass: f64,
    /// Centre `(x, z)` in the plane of symmetry, m.
    pub centre: [f64; 2],
    /// Angle of the solid's axis from the x axis, turning towards -z (up), rad: 0 is a
    /// horizontal axis, pi/2 a vertical one.
    pub angle: f64,
}

impl Shape {
    /// Principal moments of inertia per unit mass about the centre, `[axial, lateral (y),
    /// transverse]`, m² (the axial direction is the solid's axis; for the torus, the wheel's
    /// plane diameters come first and last and its axle is y).
    pub fn moments_per_mass(&self) -> [f64; 3] {
        match *self {
            Shape::Point => [0.0; 3],
            Shape::Tube {
                radius: r,
                length: l,
            } => {
                let t = r * r / 2.0 + l * l / 12.0;
                [r * r, t, t]
            }
            Shape::Cylinder {
                radius: r,
                length: l,
            } => {
                let t = r * r / 4.0 + l * l / 12.0;
                [r * r / 2.0, t, t]
            }
            Shape::Torus { major: a, minor: b } => {
                let diametral = a * a / 2.0 + 5.0 * b * b / 8.0;
                [diametral, a * a + 3.0 * b * b / 4.0, diametral]
            }
            Shape::Box { edges: [a, b, c] } => [
                (b * b + c * c) / 12.0,
                (a * a + c * c) / 12.0,
                (a * a + b * b) / 12.0,
            ],
            Shape::Sphere { radius: r } => [0.4 * r * r; 3],
        }
    }
}

impl Solid {
    /// A solid of `mass` (kg) whose axis runs from `a` to `b` (`(x, z)`, m), centred
    /// between them; `shape` makes its shape from the length `|b - a|`.
    pub fn along(a: [f64; 2], b: [f64; 2], mass: f64, shape: impl FnOnce(f64) -> Shape) -> Self {
        let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
        Solid {
            shape: shape(dx.hypot(dz)),
            mass,
            centre: [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0],
            angle: (-dz).atan2(dx),
        }
    }

    /// The solid as a rigid body: its mass at its centre `(x, 0, z)` with its
    /// [`central_inertia`](Self::central_inertia).
    pub fn rigid_body(&self) -> RigidBody {
        RigidBody::new(
            self.mass,
            Vector3::new(self.centre[0], 0.0, self.centre[1]),
            self.central_inertia(),
        )
    }

    /// Inertia about the solid's own centre in the benchmark axes, kg m².
    pub fn central_inertia(&self) -> Matrix3<f64> {
        let [a, l, t] = self.shape.moments_per_mass().map(|k| k * self.mass);
        // Axial direction (cos, 0, -sin) and transverse (sin, 0, cos) in the x-z plane.
        let (s, c) = self.angle.sin_cos();
        let axial = Vector3::new(c, 0.0, -s);
        let transverse = Vector3::new(s, 0.0, c);
        let lateral = Vector3::new(0.0, 1.0, 0.0);
        axial * axial.transpose() * a
            + lateral * lateral.transpose() * l
            + transverse * transverse.transpose() * t
    }
}

/// A rigid body made of solids.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Body {
    /// Its parts.
    pub parts: Vec<Solid>,
}

impl Body {
    /// The body as one rigid body ([`RigidBody::combine`] of its parts).
    pub fn rigid_body(&self) -> RigidBody {
        let parts: Vec<RigidBody> = self.parts.iter().map(Solid::rigid_body).collect();
        RigidBody::combine(&parts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Inertia about the centre by numerical quadrature of the shape's mass distribution,
    /// in the solid's own axes (axial = x, lateral = y, transverse = z): an independent check
    /// of the closed forms.
    fn quadrature(shape: Shape) -> [f64; 3] {
        let n = 200;
        let mid = |i: usize, a: f64, b: f64| a + (b - a) * (i as f64 + 0.5) / n as f64;
        // Sum of (weight, point) over the body, normalized to unit mass.
        let mut samples: Vec<(f64, [f64; 3])> = Vec::new();
        match shape {
            Shape::Tube { radius, length } => {
                for i in 0..n {
                    for j in 0..n {
                        let x = mid(i, -length / 2.0, length / 2.0);
                        let th = mid(j, 0.0, std::f64::consts::TAU);
                        samples.push((1.0, [x, radius * th.cos(), radius * th.sin()]));
                    }
                }
            }
            Shape::Cylinder { radius, length } => {
                for i in 0..n {
                    for j in 0..n {
                        for k in 0..8 {
                            let x = mid(i, -length / 2.0, length / 2.0);
                            let r = mid(j, 0.0, radius);
                            let th = (k as f64 + 0.5) * std::f64::consts::TAU / 8.0;
                            samples.push((r, [x, r * th.cos(), r * th.sin()]));
                        }
                    }
                }
            }
            Shape::Torus { major, minor } => {
                // Wheel in the x-z plane, axle along y; tube cross-section sampled in polar
                // coordinates, weighted by the Jacobian (major + rho cos(psi)) rho.
                for i in 0..n {
                    for j in 0..40 {
                        for k in 0..40 {
                            let th = mid(i, 0.0, std::f64::consts::TAU);
                            let rho = (j as f64 + 0.5) * minor / 40.0;
                            let psi = (k as f64 + 0.5) * std::f64::consts::TAU / 40.0;
                            let big = major + rho * psi.cos();
                            samples.push((
                                big * rho,
                                [big * th.cos(), rho * psi.sin(), big * th.sin()],
                            ));
                        }
                    }
                }
            }
            _ => unreachable!(),
        }
        let total: f64 = samples.iter().map(|s| s.0).sum();
        let moment = |f: &dyn Fn(&[f64; 3]) -> f64| {
            samples.iter().map(|(w, p)| w * f(p)).sum::<f64>() / total
        };
        [
            moment(&|p| p[1] * p[1] + p[2] * p[2]),
            moment(&|p| p[0] * p[0] + p[2] * p[2]),
            moment(&|p| p[0] * p[0] + p[1] * p[1]),
        ]
    }

    #[test]
    fn closed_forms_agree_with_quadrature() {
        for shape in [
            Shape::Tube {
                radius: 0.02,
                length: 0.6,
            },
            Shape::Cylinder {
                radius: 0.1,
                length: 0.4,
            },
            Shape::Torus {
                major: 0.33,
                minor: 0.02,
            },
        ] {
            let q = quadrature(shape);
            let c = shape.moments_per_mass();
            for k in 0..3 {
                // Midpoint rules with 200 (and 40) nodes: 1e-4 relative is their accuracy.
                assert!(
                    (q[k] - c[k]).abs() < 1e-4 * c[k],
                    "{shape:?} moment {k}: quadrature {} closed form {}",
                    q[k],
                    c[k]
                );
            }
        }
    }

    #[test]
    fn tilted_solid_and_composite_against_hand_sums() {
        // A rod (thin tube of vanishing radius) of 2 kg and 1 m tilted 30° up, centred at
        // (0.5, -0.5): I about its centre is m L²/12 across the rod.
        let rod = Solid {
            shape: Shape::Tube {
                radius: 0.0,
                length: 1.0,
            },
            mass: 2.0,
            centre: [0.5, -0.5],
            angle: 30f64.to_radians(),
        };
        let i = rod.central_inertia();
        let k = 2.0 / 12.0;
        let (s, c) = 30f64.to_radians().sin_cos();
        // Direction (c, 0, -s): I = k (1 - u uᵀ).
        assert!((i[(0, 0)] - k * (1.0 - c * c)).abs() < 1e-15);
        assert!((i[(2, 2)] - k * (1.0 - s * s)).abs() < 1e-15);
        assert!((i[(0, 2)] - k * c * s).abs() < 1e-15);
        assert!((i[(1, 1)] - k).abs() < 1e-15);
        // With a 1 kg point mass at the origin: centre (1/3, -1/3), and the inertia is the
        // hand sum of both about it.
        let body = Body {
            parts: vec![
                rod,
                Solid {
                    shape: Shape::Point,
                    mass: 1.0,
                    centre: [0.0, 0.0],
                    angle: 0.0,
                },
            ],
        };
        let whole = body.rigid_body();
        let (x, z) = (whole.centre.x, whole.centre.z);
        assert!((x - 1.0 / 3.0).abs() < 1e-15 && (z + 1.0 / 3.0).abs() < 1e-15);
        let total = whole.inertia;
        // Rod centre offset (1/6, -1/6), point offset (-1/3, 1/3).
        let yy = k + 2.0 * (2.0 / 36.0) + 1.0 * (2.0 / 9.0);
        let xx = i[(0, 0)] + 2.0 / 36.0 + 1.0 / 9.0;
        let xz = i[(0, 2)] - 2.0 * (1.0 / 6.0) * (-1.0 / 6.0) - (-1.0 / 3.0) * (1.0 / 3.0);
        assert!((total[(1, 1)] - yy).abs() < 1e-14);
        assert!((total[(0, 0)] - xx).abs() < 1e-14);
        assert!((total[(0, 2)] - xz).abs() < 1e-14);
    }
}
