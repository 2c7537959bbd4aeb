//! A bicycle and rider from the dimensions a frame builder uses: wheel sizes, wheelbase, head
//! angle, fork offset, seat tube, head tube, chainstays, bottom bracket drop, handlebar, and
//! the rider's height and mass. The four rigid bodies are built from [`solids`](super::solids)
//! and reduced to the benchmark parameters (Meijaard et al. 2007), as Moore (2006) does for
//! measured bicycles.
//!
//! Layout, in the benchmark axes (x forward, z down, origin at the rear contact): rear axle at
//! `(0, -rR)`, front axle at `(w, -rF)`; the steer axis meets the ground at the trail ahead of
//! the front contact, `c = (rF sin(lam) - offset) / cos(lam)` with `lam = pi/2 - head_angle`.
//! The frame is thin tubes: chainstays (rear axle to bottom bracket), seat tube, seat stays,
//! top tube (seat tube top to head tube top), down tube (bottom bracket to head tube bottom)
//! and the head tube. The front frame is the fork (blades from the crown to the axle and the
//! steerer in the head tube), stem and handlebar. Wheels are a torus (rim and tyre) and a
//! point hub. The rider, rigid with the rear frame, is a sphere (head), a box (trunk) and
//! cylinders (arms and legs), with segment masses as fractions of the body mass (Dempster's
//! proportions) and lengths as fractions of the height.

use super::solids::{Body, Shape, Solid};
use crate::error::ParameterError;
use crate::parameters::Parameters;

/// The dimensions a sweep can vary (`bike sweep --vary NAME=...`), SI units and radians:
/// see [`Design::set`].
pub const DESIGN_KEYS: [&str; 8] = [
    "trail",
    "head_angle",
    "wheelbase",
    "front_wheel_diameter",
    "fork_offset",
    "chainstay",
    "rider_mass",
    "rider_height",
];

/// Unit of each of [`DESIGN_KEYS`]: `m`, `rad` (`head_angle`) or `kg` (`rider_mass`).
pub fn design_unit(key: &str) -> Option<&'static str> {
    Some(match key {
        "head_angle" => "rad",
        "rider_mass" => "kg",
        k if DESIGN_KEYS.contains(&k) => "m",
        _ => return None,
    })
}

/// A bicycle and rider by their dimensions, SI units and radians. Serialized with the field
/// names below (unknown names are rejected).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Wheelbase, m.
    pub wheelbase: f64,
    /// Head tube angle from the horizontal, rad.
    pub head_angle: f64,
    /// Fork offset (rake): the front axle's perpendicular distance ahead of the steer axis, m.
    pub fork_offset: f64,
    /// Rear wheel outer diameter (with tyre), m.
    pub rear_wheel_diameter: f64,
    /// Front wheel outer diameter (with tyre), m.
    pub front_wheel_diameter: f64,
    /// Tyre cross-section diameter, m.
    pub tyre_width: f64,
    /// Chainstay length (rear axle to bottom bracket), m.
    pub chainstay: f64,
    /// Bottom bracket drop below the rear axle, m.
    pub bottom_bracket_drop: f64,
    /// Seat tube angle from the horizontal, rad.
    pub seat_tube_angle: f64,
    /// Seat tube length from the bottom bracket, m.
    pub seat_tube_length: f64,
    /// Head tube length along the steer axis, m.
    pub head_tube_length: f64,
    /// Fork length along the steer axis from the axle's perpendicular foot to the crown, m.
    pub fork_length: f64,
    /// Handlebar position from the head tube top: `[forward, up]`, m.
    pub handlebar: [f64; 2],
    /// Handlebar width, m.
    pub handlebar_width: f64,
    /// Frame tube mass per length, kg/m.
    pub tube_density: f64,
    /// Frame tube radius, m.
    pub tube_radius: f64,
    /// Fork mass (blades and steerer), kg.
    pub fork_mass: f64,
    /// Stem and handlebar mass, kg.
    pub handlebar_mass: f64,
    /// Rim and tyre mass of each wheel `[rear, front]`, kg.
    pub rim_mass: [f64; 2],
    /// Hub (and cassette) mass of each wheel `[rear, front]`, kg.
    pub hub_mass: [f64; 2],
    /// Rider height, m (0 for a riderless bicycle).
    pub rider_height: f64,
    /// Rider mass, kg (0 for a riderless bicycle).
    pub rider_mass: f64,
    /// Gravity, m/s².
    pub g: f64,
}

impl Design {
    /// A road bicycle (56 cm frame, 700×25c wheels) with a 1.80 m, 75 kg rider in the drops
    /// position of a typical endurance fit. Dimensions are typical catalogue values.
    pub fn road_bike() -> Self {
        Design {
            wheelbase: 0.99,
            head_angle: 73f64.to_radians(),
            fork_offset: 0.045,
            rear_wheel_diameter: 0.672,
            front_wheel_diameter: 0.672,
            tyre_width: 0.025,
            chainstay: 0.41,
            bottom_bracket_drop: 0.07,
            seat_tube_angle: 73.5f64.to_radians(),
            seat_tube_length: 0.56,
            head_tube_length: 0.16,
            fork_length: 0.37,
            handlebar: [0.10, 0.02],
            handlebar_width: 0.42,
            tube_density: 0.9,
            tube_radius: 0.017,
            fork_mass: 0.6,
            handlebar_mass: 0.5,
            rim_mass: [0.9, 0.8],
            hub_mass: [0.5, 0.15],
            rider_height: 1.80,
            rider_mass: 75.0,
            g: 9.81,
        }
    }

    /// A design by preset name (`road-bike`), the presets built from their geometry.
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "road-bike" => Some(Self::road_bike()),
            _ => None,
        }
    }

    /// Steer axis tilt from vertical `pi/2 - head_angle`, rad.
    pub fn steer_axis_tilt(&self) -> f64 {
        std::f64::consts::FRAC_PI_2 - self.head_angle
    }

    /// Trail from the fork offset and head angle, m.
    pub fn trail(&self) -> f64 {
        crate::parameters::trail_from_offset(
            self.front_wheel_diameter / 2.0,
            self.steer_axis_tilt(),
            self.fork_offset,
        )
    }

    /// The same design with the fork offset that gives `trail` (m).
    pub fn with_trail(mut self, trail: f64) -> Self {
        self.fork_offset = crate::parameters::offset_from_trail(
            self.front_wheel_diameter / 2.0,
            self.steer_axis_tilt(),
            trail,
        );
        self
    }

    /// The same design with a front wheel of outer diameter `diameter` (m): the rim and tyre
    /// mass scales with the diameter (as in Moore 2006, where mass and inertia grow with the
    /// wheel) and the fork offset changes so that the trail stays the same.
    pub fn with_front_wheel_diameter(self, diameter: f64) -> Self {
        let trail = self.trail();
        let scale = diameter / self.front_wheel_diameter;
        Design {
            front_wheel_diameter: diameter,
            rim_mass: [self.rim_mass[0], self.rim_mass[1] * scale],
            ..self
        }
        .with_trail(trail)
    }

    /// The design with one dimension of [`DESIGN_KEYS`] set: `trail` (m, through the fork
    /// offset), `head_angle` (rad from horizontal, the trail kept), `wheelbase` (m),
    /// `front_wheel_diameter` (m, see [`Design::with_front_wheel_diameter`]), `fork_offset`
    /// (m), `chainstay` (m), `rider_mass` (kg), `rider_height` (m).
    ///
    /// An unknown key is an [`InputError::UnknownName`](crate::error::InputError); a value
    /// that makes the design invalid (not finite, a negative rider mass, …) the
    /// [`ParameterError`] of [`Design::bodies`].
    pub fn set(self, key: &str, value: f64) -> Result<Self, crate::error::BikeError> {
        let Some(&field) = DESIGN_KEYS.iter().find(|k| **k == key) else {
            return Err(crate::error::InputError::UnknownName {
                what: "geometric name",
                name: key.to_string(),
                known: DESIGN_KEYS.join(", "),
            }
            .into());
        };
        if !value.is_finite() {
            return Err(ParameterError::NonFinite { field, value }.into());
        }
        let design = match key {
            "trail" => self.with_trail(value),
            "head_angle" => {
                let trail = self.trail();
                Design {
                    head_angle: value,
                    ..self
                }
                .with_trail(trail)
            }
            "wheelbase" => Design {
                wheelbase: value,
                ..self
            },
            "front_wheel_diameter" => self.with_front_wheel_diameter(value),
            "fork_offset" => Design {
                fork_offset: value,
                ..self
            },
            "chainstay" => Design {
                chainstay: value,
                ..self
            },
            "rider_mass" => Design {
                rider_mass: value,
                ..self
            },
            "rider_height" => Design {
                rider_height: value,
                ..self
            },
            _ => unreachable!("`{key}` is one of DESIGN_KEYS, each handled above"),
        };
        design.check()?;
        Ok(design)
    }

    fn check(&self) -> Result<(), ParameterError> {
        let positive = [
            ("wheelbase", self.wheelbase),
            ("head_angle", self.head_angle),
            ("rear_wheel_diameter", self.rear_wheel_diameter),
            ("front_wheel_diameter", self.front_wheel_diameter),
            ("tyre_width", self.tyre_width),
            ("chainstay", self.chainstay),
            ("seat_tube_angle", self.seat_tube_angle),
            ("seat_tube_length", self.seat_tube_length),
            ("head_tube_length", self.head_tube_length),
            ("fork_length", self.fork_length),
            ("tube_density", self.tube_density),
            ("tube_radius", self.tube_radius),
            ("fork_mass", self.fork_mass),
            ("g", self.g),
        ];
        for (field, value) in positive {
            if !value.is_finite() {
                return Err(ParameterError::NonFinite { field, value });
            }
            if value <= 0.0 {
                return Err(ParameterError::NotPositive { field, value });
            }
        }
        for (field, value) in [
            ("fork_offset", self.fork_offset),
            ("bottom_bracket_drop", self.bottom_bracket_drop),
            ("handlebar_width", self.handlebar_width),
            ("handlebar_mass", self.handlebar_mass),
            ("rider_height", self.rider_height),
            ("rider_mass", self.rider_mass),
            ("handlebar[0]", self.handlebar[0]),
            ("handlebar[1]", self.handlebar[1]),
        ]
        .into_iter()
        .chain(self.rim_mass.map(|m| ("rim_mass", m)))
        .chain(self.hub_mass.map(|m| ("hub_mass", m)))
        {
            if !value.is_finite() {
                return Err(ParameterError::NonFinite { field, value });
            }
        }
        for (field, value) in [
            ("handlebar_mass", self.handlebar_mass),
            ("rider_height", self.rider_height),
            ("rider_mass", self.rider_mass),
        ]
        .into_iter()
        .chain(self.rim_mass.map(|m| ("rim_mass", m)))
        .chain(self.hub_mass.map(|m| ("hub_mass", m)))
        {
            if value < 0.0 {
                return Err(ParameterError::Negative { field, value });
            }
        }
        if self.head_angle >= std::f64::consts::PI || self.seat_tube_angle >= std::f64::consts::PI {
            return Err(ParameterError::OutOfRange {
                field: "head_angle",
                value: self.head_angle,
                requirement: "head and seat tube angles in (0, pi)",
            });
        }
        if self.bottom_bracket_drop.abs() >= self.chainstay {
            return Err(ParameterError::OutOfRange {
                field: "bottom_bracket_drop",
                value: self.bottom_bracket_drop,
                requirement: "|drop| < chainstay, so that the chainstays reach the bottom bracket",
            });
        }
        if self.tyre_width >= self.rear_wheel_diameter.min(self.front_wheel_diameter) / 2.0 {
            return Err(ParameterError::OutOfRange {
                field: "tyre_width",
                value: self.tyre_width,
                requirement: "smaller than the wheel radius",
            });
        }
        Ok(())
    }

    /// The four bodies `[rear wheel, rear frame with rider, front frame, front wheel]`.
    pub fn bodies(&self) -> Result<[Body; 4], ParameterError> {
        self.check()?;
        let (r_r, r_f) = (
            self.rear_wheel_diameter / 2.0,
            self.front_wheel_diameter / 2.0,
        );
        let lam = self.steer_axis_tilt();
        let (s, k) = lam.sin_cos();
        let w = self.wheelbase;
        let c = self.trail();
        // Points (x, z), z down.
        let rear_axle = [0.0, -r_r];
        let front_axle = [w, -r_f];
        // Steer axis: through (w + c, 0), unit direction up and back (-s, -k).
        let on_axis = |d: f64| [w + c - s * d, -k * d];
        // Foot of the perpendicular from the front axle on the axis.
        let foot = (front_axle[0] - (w + c)) * -s + front_axle[1] * -k;
        let crown = on_axis(foot + self.fork_length);
        let head_top = on_axis(foot + self.fork_length + self.head_tube_length);
        let drop = self.bottom_bracket_drop;
        let bb = [(self.chainstay.powi(2) - drop * drop).sqrt(), -r_r + drop];
        let (ss, sc) = self.seat_tube_angle.sin_cos();
        let seat_top = [
            bb[0] - sc * self.seat_tube_length,
            bb[1] - ss * self.seat_tube_length,
        ];
        let bar = [
            head_top[0] + self.handlebar[0],
            head_top[1] - self.handlebar[1],
        ];
        let tube = |a: [f64; 2], b: [f64; 2], density: f64, radius: f64| -> Solid {
            let length = (b[0] - a[0]).hypot(b[1] - a[1]);
            Solid::along(a, b, density * length, |length| Shape::Tube {
                radius,
                length,
            })
        };
        let frame_tube = |a, b| tube(a, b, self.tube_density, self.tube_radius);
        let mut rear = Body {
            parts: vec![
                frame_tube(rear_axle, bb),
                frame_tube(bb, seat_top),
                frame_tube(seat_top, rear_axle),
                frame_tube(seat_top, head_top),
                frame_tube(bb, crown),
                frame_tube(crown, head_top),
            ],
        };
        // Chainstays and seat stays are pairs: double their tubes' masses.
        for i in [0, 2] {
            rear.parts[i].mass *= 2.0;
        }
        if self.rider_mass > 0.0 && self.rider_height > 0.0 {
            rear.parts
                .extend(rider(self.rider_height, self.rider_mass, seat_top, bb, bar));
        }
        // Fork: the blade line from the crown to the axle, and the steerer in the head tube.
        let blade_length = (front_axle[0] - crown[0]).hypot(front_axle[1] - crown[1]);
        let steerer = self.head_tube_length;
        let fork_density = self.fork_mass / (blade_length + steerer);
        let front = Body {
            parts: vec![
                tube(crown, front_axle, fork_density, self.tube_radius),
                tube(crown, head_top, fork_density, self.tube_radius),
                Solid {
                    shape: Shape::Box {
                        edges: [0.03, self.handlebar_width, 0.03],
                    },
                    mass: self.handlebar_mass,
                    centre: bar,
                    angle: 0.0,
                },
            ],
        };
        let wheel = |axle: [f64; 2], radius: f64, i: usize| Body {
            parts: vec![
                Solid {
                    shape: Shape::Torus {
                        major: radius - self.tyre_width / 2.0,
                        minor: self.tyre_width / 2.0,
                    },
                    mass: self.rim_mass[i],
                    centre: axle,
                    angle: 0.0,
                },
                Solid {
                    shape: Shape::Point,
                    mass: self.hub_mass[i],
                    centre: axle,
                    angle: 0.0,
                },
            ],
        };
        Ok([
            wheel(rear_axle, r_r, 0),
            rear,
            front,
            wheel(front_axle, r_f, 1),
        ])
    }

    /// The benchmark parameters of this design (validated).
    pub fn parameters(&self, name: Option<String>) -> Result<Parameters, ParameterError> {
        let [rw, b, h, fw] = self.bodies()?.map(|body| body.rigid_body());
        let (ib, ih, irw, ifw) = (b.inertia, h.inertia, rw.inertia, fw.inertia);
        let (xb, zb) = (b.centre.x, b.centre.z);
        let (xh, zh) = (h.centre.x, h.centre.z);
        let p = Parameters {
            name,
            w: self.wheelbase,
            c: self.trail(),
            lam: self.steer_axis_tilt(),
            g: self.g,
            rR: self.rear_wheel_diameter / 2.0,
            mR: rw.mass,
            IRxx: irw[(0, 0)],
            IRyy: irw[(1, 1)],
            xB: xb,
            zB: zb,
            mB: b.mass,
            IBxx: ib[(0, 0)],
            IByy: ib[(1, 1)],
            IBzz: ib[(2, 2)],
            IBxz: ib[(0, 2)],
            xH: xh,
            zH: zh,
            mH: h.mass,
            IHxx: ih[(0, 0)],
            IHyy: ih[(1, 1)],
            IHzz: ih[(2, 2)],
            IHxz: ih[(0, 2)],
            rF: self.front_wheel_diameter / 2.0,
            mF: fw.mass,
            IFxx: ifw[(0, 0)],
            IFyy: ifw[(1, 1)],
        };
        p.validate()?;
        Ok(p)
    }
}

/// The rider's segments: trunk from the hip (above the saddle) towards the handlebar, head on
/// top, arms from the shoulders to the handlebar, legs from the hip to the bottom bracket.
/// Dempster's mass fractions: head 0.081, trunk 0.497, each arm 0.050, each leg 0.161.
fn rider(height: f64, mass: f64, seat: [f64; 2], bb: [f64; 2], bar: [f64; 2]) -> Vec<Solid> {
    let hip = [seat[0], seat[1] - 0.05];
    let trunk_length = 0.30 * height;
    // Trunk leaning forward towards the handlebar: its top a trunk length from the hip, in
    // the direction of the handlebar raised by the arms' reach.
    let (dx, dz) = (bar[0] - hip[0], bar[1] - hip[1]);
    let reach = dx.hypot(dz);
    let arm_length = 0.33 * height;
    // Shoulder: on the circle of the trunk about the hip and of the arm about the bar (the
    // upper intersection); straight-armed if they do not meet.
    let shoulder = if reach < trunk_length + arm_length && reach > (trunk_length - arm_length).abs()
    {
        let a = (trunk_length.powi(2) - arm_length.powi(2) + reach * reach) / (2.0 * reach);
        let hgt = (trunk_length.powi(2) - a * a).max(0.0).sqrt();
        let (ux, uz) = (dx / reach, dz / reach);
        // Perpendicular pointing up (negative z).
        let (px, pz) = if -ux < 0.0 { (uz, -ux) } else { (-uz, ux) };
        [hip[0] + a * ux + hgt * px, hip[1] + a * uz + hgt * pz]
    } else {
        [
            hip[0] + trunk_length * dx / reach,
            hip[1] + trunk_length * dz / reach,
        ]
    };
    let segment = |a: [f64; 2], b: [f64; 2], m: f64, radius: f64| {
        Solid::along(a, b, m, |length| Shape::Cylinder { radius, length })
    };
    let (tx, tz) = (shoulder[0] - hip[0], shoulder[1] - hip[1]);
    let head_radius = 0.065 * height;
    let head = [
        shoulder[0] + (head_radius * 1.3) * tx / trunk_length,
        shoulder[1] + (head_radius * 1.3) * tz / trunk_length,
    ];
    let mut parts = vec![
        Solid::along(hip, shoulder, 0.497 * mass, |length| Shape::Box {
            edges: [length, 0.19 * height, 0.11 * height],
        }),
        Solid {
            shape: Shape::Sphere {
                radius: head_radius,
            },
            mass: 0.081 * mass,
            centre: head,
            angle: 0.0,
        },
    ];
    // Both arms and both legs lie in the plane of symmetry in this model (their lateral
    // offsets are neglected), so each pair is one segment of twice the mass.
    parts.push(segment(
        shoulder,
        bar,
        2.0 * 0.050 * mass,
        0.04 * height / 1.8,
    ));
    parts.push(segment(hip, bb, 2.0 * 0.161 * mass, 0.07 * height / 1.8));
    parts
}
