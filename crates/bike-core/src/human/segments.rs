//! The 40 solids of Yeadon's (1990-ii) model from the 95 measurements, and the 11 segments
//! they make, placed and turned by the 21 joint angles, as yeadon 2.0.1 defines them
//! (`Human._define_torso_solids`, `_define_arm_solids`, `_define_leg_solids`,
//! `_define_segments`).
//!
//! The torso's solids `s0` … `s7` stack upward from the hip joint centre `Ls0`: `s0`, `s1`
//! make the pelvis `P`, `s2` the thorax `T`, `s3` … `s7` the chest-head `C` (`s7` the
//! semi-ellipsoid of the top of the head). The limbs' hang down from their proximal joint:
//! `a0`, `a1` the left upper arm `A1`, `a2` … `a6` the left forearm-hand `A2`, `b…` the
//! right arm `B1`, `B2`, `j0` … `j2` the left thigh `J1`, `j3` … `j8` the left shank-foot
//! `J2`, `k…` the right leg `K1`, `K2`. Each limb solid's bottom stadium is its distal one.
//!
//! Joints: the thorax sits on the top of the pelvis and the chest-head on the top of the
//! thorax; the shoulders are at `(±w/2, 0, h)` in the chest-head's frame (`w` the width of
//! the `Ls4` stadium, `h` the height of `s3`: the centres of the `Ls4` stadium's
//! semicircles); the hips at `(±(t + r)/2, 0, 0)` in the pelvis's frame (`t`, `r` of the
//! `Ls0` stadium; yeadon's code, where its documentation says `(±t, 0, 0)`); the elbows and
//! knees at the distal end of the upper arms and thighs. `+x` is the left side.

use super::configuration::{Configuration, JointAngle, euler_123};
use super::densities::BodyPart;
use super::measurements::{MeasurementKey, Measurements};
use super::solids::{Alignment, Formulas, Semiellipsoid, Shape, Stadium, StadiumSolid};
use crate::bodies::RigidBody;
use crate::error::ParameterError;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;
use std::ops::Range;

/// One of the 11 segments of Yeadon's model, named as yeadon names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentName {
    /// Pelvis (solids s0, s1).
    P,
    /// Thorax (s2).
    T,
    /// Chest-head (s3 … s7).
    C,
    /// Left upper arm (a0, a1).
    A1,
    /// Left forearm-hand (a2 … a6).
    A2,
    /// Right upper arm (b0, b1).
    B1,
    /// Right forearm-hand (b2 … b6).
    B2,
    /// Left thigh (j0 … j2).
    J1,
    /// Left shank-foot (j3 … j8).
    J2,
    /// Right thigh (k0 … k2).
    K1,
    /// Right shank-foot (k3 … k8).
    K2,
}

crate::named!(SegmentName, "human segment", [
    P => "P",
    T => "T",
    C => "C",
    A1 => "A1",
    A2 => "A2",
    B1 => "B1",
    B2 => "B2",
    J1 => "J1",
    J2 => "J2",
    K1 => "K1",
    K2 => "K2",
]);

impl SegmentName {
    /// What the segment is, as yeadon labels it (`Pelvis`, `Left upper arm`, …).
    pub fn description(self) -> &'static str {
        match self {
            SegmentName::P => "Pelvis",
            SegmentName::T => "Thorax",
            SegmentName::C => "Chest-head",
            SegmentName::A1 => "Left upper arm",
            SegmentName::A2 => "Left forearm-hand",
            SegmentName::B1 => "Right upper arm",
            SegmentName::B2 => "Right forearm-hand",
            SegmentName::J1 => "Left thigh",
            SegmentName::J2 => "Left shank-foot",
            SegmentName::K1 => "Right thigh",
            SegmentName::K2 => "Right shank-foot",
        }
    }
}

/// A solid of the model, placed: its shape, density and where it is.
///
/// Its frame has its origin at the centre of its bottom face (`z = 0` of its shape), and
/// is its segment's frame shifted along the segment's z axis; the solid extends from
/// `origin` along `orientation`'s z axis (up the torso, up the limbs from their distal
/// end) to [`top`](Solid::top). For drawing: the bottom and top stadia (or the head's base)
/// are centred on `origin` and `top()`, their long axis along the frame's x (or y,
/// [`Alignment`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    /// yeadon's label (`s0`, `a3`, `k8`).
    pub label: &'static str,
    /// yeadon's name for it (`hip joint centre`, `maximum forearm perimeter`).
    pub name: &'static str,
    /// The shape and its dimensions.
    pub shape: Shape,
    /// The part of the body whose density it has.
    pub part: BodyPart,
    /// Density, kg/m³ (scaled to the measured mass, when there is one).
    pub density: f64,
    /// Centre of the bottom face in the global frame, m.
    pub origin: Vector3<f64>,
    /// Rotation from the solid's frame to the global frame (its segment's).
    pub orientation: Matrix3<f64>,
    /// Mass (kg), mass centre (m) and inertia about it (kg m²) in the solid's frame.
    pub local: RigidBody,
    /// Mass (kg), mass centre (m) and inertia about it (kg m²) in the global frame.
    pub body: RigidBody,
}

impl Solid {
    /// Centre of the top face (the head's apex) in the global frame, m.
    pub fn top(&self) -> Vector3<f64> {
        self.origin + self.orientation * Vector3::new(0.0, 0.0, self.shape.height())
    }
}

/// A segment of the model: a rigid group of solids turned by one joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Which segment.
    pub name: SegmentName,
    /// The joint centre it turns about, in the global frame (yeadon's `Segment.pos`), m.
    pub origin: Vector3<f64>,
    /// The centre of its far end (the top of the torso's segments, the bottom of the
    /// limbs'), in the global frame (yeadon's `Segment.end_pos`), m.
    pub end: Vector3<f64>,
    /// Rotation from the segment's frame to the global frame (yeadon's `Segment.rot_mat`).
    pub orientation: Matrix3<f64>,
    /// Its solids, as indices into [`Human::solids`](super::Human::solids).
    pub solids: Range<usize>,
    /// Mass (kg), mass centre (m, from `origin`) and inertia about it (kg m²) in the
    /// segment's frame (yeadon's `rel_center_of_mass`, `rel_inertia`).
    pub local: RigidBody,
    /// Mass (kg), mass centre (m) and inertia about it (kg m²) in the global frame.
    pub body: RigidBody,
}

/// A stadium whose measurements describe none (its perimeter over its width outside
/// `(2, π)`, which makes its radius or thickness negative), set to a circle as yeadon sets
/// it: of the measured perimeter (or, for the `Ls4` stadium of depth and width, of diameter
/// the width).
#[derive(Debug, Clone, PartialEq)]
pub struct StadiumCorrection {
    /// The level (`La4: wrist joint centre`).
    pub level: &'static str,
    /// The measured perimeter (m; for `Ls4`, the perimeter of the depth and width).
    pub perimeter: f64,
    /// The measured width, m.
    pub width: f64,
    /// The radius the measurements give, m.
    pub radius: f64,
    /// The thickness the measurements give, m.
    pub thickness: f64,
    /// The circle used instead.
    pub circle: Stadium,
}

impl std::fmt::Display for StadiumCorrection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "stadium {}: perimeter {} m over width {} m is {}, not between 2 and π (radius {} m, thickness {} m); set to a circle of radius {} m",
            self.level,
            self.perimeter,
            self.width,
            self.perimeter / self.width,
            self.radius,
            self.thickness,
            self.circle.radius
        )
    }
}

/// A solid before it is placed: its shape and the part whose density it has.
#[derive(Debug, Clone, Copy)]
pub(super) struct Unplaced {
    pub label: &'static str,
    pub name: &'static str,
    pub shape: Shape,
    pub part: BodyPart,
}

/// Which solids make each segment (indices into the 40), in [`SegmentName`]'s order, and
/// whether they stack up (`+z`) from the segment's origin or hang down.
const SEGMENTS: [(SegmentName, Range<usize>, bool); 11] = [
    (SegmentName::P, 0..2, true),
    (SegmentName::T, 2..3, true),
    (SegmentName::C, 3..8, true),
    (SegmentName::A1, 8..10, false),
    (SegmentName::A2, 10..15, false),
    (SegmentName::B1, 15..17, false),
    (SegmentName::B2, 17..22, false),
    (SegmentName::J1, 22..25, false),
    (SegmentName::J2, 25..31, false),
    (SegmentName::K1, 31..34, false),
    (SegmentName::K2, 34..40, false),
];

/// Builds the stadia and solids of one person, recording the stadia set to circles.
struct Builder<'a> {
    m: &'a Measurements,
    corrections: Vec<StadiumCorrection>,
}

fn measurement_error(key: String, reason: String) -> ParameterError {
    ParameterError::HumanMeasurement {
        key,
        location: String::new(),
        reason,
    }
}

impl Builder<'_> {
    fn get(&self, key: MeasurementKey) -> f64 {
        self.m[key]
    }

    /// A stadium of perimeter `p` and width `w` (yeadon's `'perimwidth'`):
    /// `t = (πw − p)/(2π − 4)`, `r = (p − 2w)/(2π − 4)`; a circle of perimeter `p` when `r`
    /// or `t` is negative.
    fn perimeter_width(
        &mut self,
        level: &'static str,
        p: MeasurementKey,
        w: MeasurementKey,
    ) -> Result<Stadium, ParameterError> {
        let (perimeter, width) = (self.get(p), self.get(w));
        self.stadium(
            level,
            perimeter,
            width,
            &format!("{p}, {w}"),
            perimeter / (2.0 * PI),
        )
    }

    fn stadium(
        &mut self,
        level: &'static str,
        perimeter: f64,
        width: f64,
        keys: &str,
        circle_radius: f64,
    ) -> Result<Stadium, ParameterError> {
        let thickness = (PI * width - perimeter) / (2.0 * PI - 4.0);
        let radius = (perimeter - 2.0 * width) / (2.0 * PI - 4.0);
        if radius == 0.0 {
            return Err(measurement_error(
                keys.to_string(),
                format!(
                    "the stadium {level} has perimeter {perimeter} m, twice its width {width} m: it would be a line"
                ),
            ));
        }
        if radius < 0.0 || thickness < 0.0 {
            let circle = Stadium::circle(circle_radius);
            self.corrections.push(StadiumCorrection {
                level,
                perimeter,
                width,
                radius,
                thickness,
                circle,
            });
            return Ok(circle);
        }
        Ok(Stadium { radius, thickness })
    }

    /// A circle of perimeter `p` (yeadon's `'perimeter'`).
    fn circle(&self, p: MeasurementKey) -> Stadium {
        Stadium::circle(self.get(p) / (2.0 * PI))
    }
}

/// A solid's height from the lengths, or an error naming them.
fn height(value: f64, keys: &str, solid: &str, expression: &str) -> Result<f64, ParameterError> {
    if value > 0.0 {
        Ok(value)
    } else {
        Err(measurement_error(
            keys.to_string(),
            format!(
                "the solid {solid} would have height {expression} = {value} m; the lengths must grow along the body"
            ),
        ))
    }
}

fn stadium_solid(
    label: &'static str,
    name: &'static str,
    part: BodyPart,
    bottom: Stadium,
    top: Stadium,
    height: f64,
    alignment: Alignment,
) -> Unplaced {
    Unplaced {
        label,
        name,
        shape: Shape::Stadium(StadiumSolid {
            bottom,
            top,
            height,
            alignment,
        }),
        part,
    }
}

/// The solids of one person before they are placed, and where the limbs join the torso.
#[derive(Debug, Clone)]
pub(super) struct Solids {
    /// The 40 solids, in the order of [`SEGMENTS`].
    pub unplaced: Vec<Unplaced>,
    /// The stadia set to circles.
    pub corrections: Vec<StadiumCorrection>,
    /// The left shoulder in the chest-head's frame (m): half the width of the Ls4 stadium,
    /// and the height of s3 (the right shoulder is its mirror image).
    pub shoulder: Vector3<f64>,
    /// The left hip in the pelvis's frame (m): `((t + r)/2, 0, 0)` of the Ls0 stadium.
    pub hip: Vector3<f64>,
}

/// The 40 solids of the measurements `m` (already averaged, for a symmetric model), in the
/// order of [`SEGMENTS`], the stadia set to circles, and the shoulders and hips.
pub(super) fn solids(m: &Measurements, formulas: Formulas) -> Result<Solids, ParameterError> {
    use MeasurementKey::*;
    let mut b = Builder {
        m,
        corrections: Vec::new(),
    };
    let mut out = Vec::with_capacity(40);
    let ml = Alignment::Mediolateral;

    // Torso.
    let ls = [
        b.perimeter_width("Ls0: hip joint centre", Ls0p, Ls0w)?,
        b.perimeter_width("Ls1: umbilicus", Ls1p, Ls1w)?,
        b.perimeter_width("Ls2: lowest front rib", Ls2p, Ls2w)?,
        b.perimeter_width("Ls3: nipple", Ls3p, Ls3w)?,
    ];
    // Ls4 from its depth and width (yeadon's 'depthwidth'): the perimeter 2w + (π − 2)d,
    // and a circle of diameter w when that gives no stadium.
    let (d4, w4) = (b.get(Ls4d), b.get(Ls4w));
    let ls4 = b.stadium(
        "Ls4: shoulder joint centre",
        2.0 * w4 + (PI - 2.0) * d4,
        w4,
        "Ls4d, Ls4w",
        0.5 * w4,
    )?;
    // The acromion from Ls4, as Yeadon's ISEG program sets it: radius 0.57 r₄, the
    // shoulders' width kept.
    let r5 = 0.57 * ls4.radius;
    let ls5 = Stadium {
        radius: r5,
        thickness: ls4.width() / 2.0 - r5,
    };
    let (neck, ls6, ls7) = (b.circle(Ls5p), b.circle(Ls6p), b.circle(Ls7p));
    let l = |k| m[k];
    let heights = [
        height(l(Ls1L), "Ls1L", "s0", "Ls1L")?,
        height(l(Ls2L) - l(Ls1L), "Ls2L, Ls1L", "s1", "Ls2L − Ls1L")?,
        height(l(Ls3L) - l(Ls2L), "Ls3L, Ls2L", "s2", "Ls3L − Ls2L")?,
        height(l(Ls4L) - l(Ls3L), "Ls4L, Ls3L", "s3", "Ls4L − Ls3L")?,
        height(l(Ls5L) - l(Ls4L), "Ls5L, Ls4L", "s4", "Ls5L − Ls4L")?,
        height(l(Ls6L), "Ls6L", "s5", "Ls6L")?,
        height(l(Ls7L) - l(Ls6L), "Ls7L, Ls6L", "s6", "Ls7L − Ls6L")?,
        height(l(Ls8L) - l(Ls7L), "Ls8L, Ls7L", "s7", "Ls8L − Ls7L")?,
    ];
    use BodyPart::*;
    let torso = [
        ("s0", "hip joint centre", AbdomenPelvis, ls[0], ls[1]),
        ("s1", "umbilicus", AbdomenPelvis, ls[1], ls[2]),
        ("s2", "lowest front rib", Thorax, ls[2], ls[3]),
        ("s3", "nipple", Thorax, ls[3], ls4),
        ("s4", "shoulder joint centre", Shoulders, ls4, ls5),
        ("s5", "acromion", HeadNeck, neck, ls6),
        ("s6", "beneath nose", HeadNeck, ls6, ls7),
    ];
    for (i, (label, name, part, bottom, top)) in torso.into_iter().enumerate() {
        out.push(stadium_solid(
            label, name, part, bottom, top, heights[i], ml,
        ));
    }
    out.push(Unplaced {
        label: "s7",
        name: "above ear",
        shape: Shape::Semiellipsoid(Semiellipsoid {
            radius: l(Ls7p) / (2.0 * PI),
            height: heights[7],
        }),
        part: HeadNeck,
    });

    // Arms: the stadia from the shoulder (level 0) to the fingernails (7); solid i between
    // levels i + 1 (its bottom) and i.
    const ARM_NAMES: [&str; 7] = [
        "shoulder joint centre",
        "mid-arm",
        "elbow joint centre",
        "maximum forearm perimeter",
        "wrist joint centre",
        "base of thumb",
        "knuckles",
    ];
    const ARM_PARTS: [BodyPart; 7] = [UpperArm, UpperArm, Forearm, Forearm, Hand, Hand, Hand];
    let left_arm = [
        b.circle(La0p),
        b.circle(La1p),
        b.circle(La2p),
        b.circle(La3p),
        b.perimeter_width("La4: wrist joint centre", La4p, La4w)?,
        b.perimeter_width("La5: base of thumb", La5p, La5w)?,
        b.perimeter_width("La6: knuckles", La6p, La6w)?,
        b.perimeter_width("La7: fingernails", La7p, La7w)?,
    ];
    let right_arm = match formulas {
        // yeadon 2.0.1 builds the right arm's solids from the left arm's stadia.
        Formulas::Yeadon => left_arm,
        Formulas::Exact => [
            b.circle(Lb0p),
            b.circle(Lb1p),
            b.circle(Lb2p),
            b.circle(Lb3p),
            b.perimeter_width("Lb4: wrist joint centre", Lb4p, Lb4w)?,
            b.perimeter_width("Lb5: base of thumb", Lb5p, Lb5w)?,
            b.perimeter_width("Lb6: knuckles", Lb6p, Lb6w)?,
            b.perimeter_width("Lb7: fingernails", Lb7p, Lb7w)?,
        ],
    };
    for (labels, stadia, [l2, l3, l4, l5, l6, l7]) in [
        (
            ["a0", "a1", "a2", "a3", "a4", "a5", "a6"],
            left_arm,
            [La2L, La3L, La4L, La5L, La6L, La7L],
        ),
        (
            ["b0", "b1", "b2", "b3", "b4", "b5", "b6"],
            right_arm,
            [Lb2L, Lb3L, Lb4L, Lb5L, Lb6L, Lb7L],
        ),
    ] {
        let half = l(l2) * 0.5;
        let hs = [
            height(half, &format!("{l2}"), labels[0], &format!("{l2}/2"))?,
            height(
                l(l2) - half,
                &format!("{l2}"),
                labels[1],
                &format!("{l2}/2"),
            )?,
            height(
                l(l3) - l(l2),
                &format!("{l3}, {l2}"),
                labels[2],
                &format!("{l3} − {l2}"),
            )?,
            height(
                l(l4) - l(l3),
                &format!("{l4}, {l3}"),
                labels[3],
                &format!("{l4} − {l3}"),
            )?,
            height(l(l5), &format!("{l5}"), labels[4], &format!("{l5}"))?,
            height(
                l(l6) - l(l5),
                &format!("{l6}, {l5}"),
                labels[5],
                &format!("{l6} − {l5}"),
            )?,
            height(
                l(l7) - l(l6),
                &format!("{l7}, {l6}"),
                labels[6],
                &format!("{l7} − {l6}"),
            )?,
        ];
        for i in 0..7 {
            out.push(stadium_solid(
                labels[i],
                ARM_NAMES[i],
                ARM_PARTS[i],
                stadia[i + 1],
                stadia[i],
                hs[i],
                ml,
            ));
        }
    }

    // Legs: the stadia from the hip (level 0) to the toe nails (9); the hip's circle from
    // the Ls0 stadium, of radius sqrt(|r w|)/2.
    const LEG_NAMES: [&str; 9] = [
        "hip joint centre",
        "crotch",
        "mid-thigh",
        "knee joint centre",
        "maximum calf perimeter",
        "ankle joint centre",
        "heel",
        "arch",
        "ball",
    ];
    const LEG_PARTS: [BodyPart; 9] = [
        Thigh, Thigh, Thigh, LowerLeg, LowerLeg, Foot, Foot, Foot, Foot,
    ];
    let hip = Stadium::circle(0.5 * (ls[0].radius * ls[0].width()).abs().sqrt());
    type LegKeys = [MeasurementKey; 19];
    let legs: [([&'static str; 9], [&'static str; 3], LegKeys); 2] = [
        (
            ["j0", "j1", "j2", "j3", "j4", "j5", "j6", "j7", "j8"],
            ["Lj6: heel", "Lj8: ball", "Lj9: toe nails"],
            [
                Lj1p, Lj2p, Lj3p, Lj4p, Lj5p, Lj6p, Lj6d, Lj7p, Lj8p, Lj8w, Lj9p, Lj9w, Lj1L, Lj3L,
                Lj4L, Lj5L, Lj6L, Lj8L, Lj9L,
            ],
        ),
        (
            ["k0", "k1", "k2", "k3", "k4", "k5", "k6", "k7", "k8"],
            ["Lk6: heel", "Lk8: ball", "Lk9: toe nails"],
            [
                Lk1p, Lk2p, Lk3p, Lk4p, Lk5p, Lk6p, Lk6d, Lk7p, Lk8p, Lk8w, Lk9p, Lk9w, Lk1L, Lk3L,
                Lk4L, Lk5L, Lk6L, Lk8L, Lk9L,
            ],
        ),
    ];
    for (labels, levels, k) in legs {
        let [
            p1,
            p2,
            p3,
            p4,
            p5,
            p6,
            d6,
            p7,
            p8,
            w8,
            p9,
            w9,
            l1,
            l3,
            l4,
            l5,
            l6,
            l8,
            l9,
        ] = k;
        let stadia = [
            hip,
            b.circle(p1),
            b.circle(p2),
            b.circle(p3),
            b.circle(p4),
            b.circle(p5),
            b.perimeter_width(levels[0], p6, d6)?,
            b.circle(p7),
            b.perimeter_width(levels[1], p8, w8)?,
            b.perimeter_width(levels[2], p9, w9)?,
        ];
        let knee_mid = (l(l3) + l(l1)) * 0.5;
        let arch = (l(l8) + l(l6)) * 0.5;
        let hs = [
            height(l(l1), &format!("{l1}"), labels[0], &format!("{l1}"))?,
            height(
                knee_mid - l(l1),
                &format!("{l3}, {l1}"),
                labels[1],
                &format!("({l3} − {l1})/2"),
            )?,
            height(
                l(l3) - knee_mid,
                &format!("{l3}, {l1}"),
                labels[2],
                &format!("({l3} − {l1})/2"),
            )?,
            height(
                l(l4) - l(l3),
                &format!("{l4}, {l3}"),
                labels[3],
                &format!("{l4} − {l3}"),
            )?,
            height(
                l(l5) - l(l4),
                &format!("{l5}, {l4}"),
                labels[4],
                &format!("{l5} − {l4}"),
            )?,
            height(l(l6), &format!("{l6}"), labels[5], &format!("{l6}"))?,
            height(
                arch - l(l6),
                &format!("{l8}, {l6}"),
                labels[6],
                &format!("({l8} − {l6})/2"),
            )?,
            height(
                l(l8) - arch,
                &format!("{l8}, {l6}"),
                labels[7],
                &format!("({l8} − {l6})/2"),
            )?,
            height(
                l(l9) - l(l8),
                &format!("{l9}, {l8}"),
                labels[8],
                &format!("{l9} − {l8}"),
            )?,
        ];
        for i in 0..9 {
            // The heel (level 6) is the one stadium with its long axis front to back.
            let alignment = if i == 5 || i == 6 {
                Alignment::Anteroposterior
            } else {
                ml
            };
            out.push(stadium_solid(
                labels[i],
                LEG_NAMES[i],
                LEG_PARTS[i],
                stadia[i + 1],
                stadia[i],
                hs[i],
                alignment,
            ));
        }
    }
    Ok(Solids {
        unplaced: out,
        corrections: b.corrections,
        shoulder: Vector3::new(ls4.width() / 2.0, 0.0, heights[3]),
        hip: Vector3::new((ls[0].thickness + ls[0].radius) / 2.0, 0.0, 0.0),
    })
}

/// An inertia `I` of a frame turned by `r` (local to global), in the global frame:
/// `R I Rᵀ`, or yeadon 2.0.1's `Rᵀ I R` ([`Formulas`]).
fn turned(r: &Matrix3<f64>, inertia: &Matrix3<f64>, formulas: Formulas) -> Matrix3<f64> {
    match formulas {
        Formulas::Exact => r * inertia * r.transpose(),
        Formulas::Yeadon => r.transpose() * inertia * r,
    }
}

/// What every segment is placed with: the solids, their densities and the formulas.
struct Placer<'a> {
    unplaced: &'a [Unplaced],
    densities: &'a [f64; 10],
    formulas: Formulas,
}

impl Placer<'_> {
    /// Place the solids of the `i`-th segment of [`SEGMENTS`] at `origin` (m) turned by
    /// `r`, stacked up its z axis or hanging down it; the placed solids go to `out`.
    fn place(
        &self,
        i: usize,
        origin: Vector3<f64>,
        r: Matrix3<f64>,
        out: &mut Vec<Solid>,
    ) -> Segment {
        let (name, range, up) = SEGMENTS[i].clone();
        let formulas = self.formulas;
        let mut parts = [RigidBody::point(0.0, Vector3::zeros()); 9];
        let mut z = 0.0;
        for (k, u) in self.unplaced[range.clone()].iter().enumerate() {
            let h = u.shape.height();
            // The bottom of the solid along the segment's z axis.
            let bottom = if up { z } else { z - h };
            z = if up { z + h } else { z - h };
            let density = self.densities[u.part as usize];
            let local = u.shape.body(density, formulas);
            let offset = Vector3::new(0.0, 0.0, bottom);
            parts[k] = RigidBody::new(local.mass, local.centre + offset, local.inertia);
            let solid_origin = origin + r * offset;
            out.push(Solid {
                label: u.label,
                name: u.name,
                shape: u.shape,
                part: u.part,
                density,
                origin: solid_origin,
                orientation: r,
                local,
                body: RigidBody::new(
                    local.mass,
                    solid_origin + r * local.centre,
                    turned(&r, &local.inertia, formulas),
                ),
            });
        }
        let local = RigidBody::combine(&parts[..range.len()]);
        Segment {
            name,
            origin,
            end: origin + r * Vector3::new(0.0, 0.0, z),
            orientation: r,
            solids: range,
            local,
            body: RigidBody::new(
                local.mass,
                origin + r * local.centre,
                turned(&r, &local.inertia, formulas),
            ),
        }
    }
}

/// The placed solids and the segments of `body` (from [`solids`]) in the configuration
/// `cfg`, with the densities `densities` (kg/m³, by [`BodyPart`]).
pub(super) fn assemble(
    body: &Solids,
    cfg: &Configuration,
    densities: &[f64; 10],
    formulas: Formulas,
) -> (Vec<Solid>, Vec<Segment>) {
    use JointAngle::*;
    let a = |angle: JointAngle| cfg[angle];
    let mut solids = Vec::with_capacity(40);
    let mut segments: Vec<Segment> = Vec::with_capacity(11);
    let placer = Placer {
        unplaced: &body.unplaced,
        densities,
        formulas,
    };
    let place = |i: usize, origin: Vector3<f64>, r: Matrix3<f64>, solids: &mut Vec<Solid>| {
        placer.place(i, origin, r, solids)
    };
    let r_p = euler_123([a(Somersault), a(Tilt), a(Twist)]);
    let p = place(0, Vector3::zeros(), r_p, &mut solids);
    let r_t = r_p * euler_123([a(PTsagittalFlexion), a(PTbending), 0.0]);
    let t = place(1, p.end, r_t, &mut solids);
    let r_c = r_t * euler_123([a(TCsagittalSpinalFlexion), 0.0, a(TCspinalTorsion)]);
    let c = place(2, t.end, r_c, &mut solids);
    // The shoulders: the centres of the semicircles of the Ls4 stadium, the top of s3.
    let s = body.shoulder;
    let shoulder = |side: f64| c.origin + r_c * Vector3::new(side * s.x, s.y, s.z);
    let r_a1 = r_c * euler_123([a(CA1extension), a(CA1adduction), a(CA1rotation)]);
    let a1 = place(3, shoulder(1.0), r_a1, &mut solids);
    let r_a2 = r_a1 * euler_123([a(A1A2extension), 0.0, 0.0]);
    let a2 = place(4, a1.end, r_a2, &mut solids);
    let r_b1 = r_c * euler_123([a(CB1extension), a(CB1abduction), a(CB1rotation)]);
    let b1 = place(5, shoulder(-1.0), r_b1, &mut solids);
    let r_b2 = r_b1 * euler_123([a(B1B2extension), 0.0, 0.0]);
    let b2 = place(6, b1.end, r_b2, &mut solids);
    // The hips: (±(t + r)/2, 0, 0) of the Ls0 stadium in the pelvis's frame.
    let hip = body.hip.x;
    let r_j1 = r_p * euler_123([a(PJ1extension), a(PJ1adduction), 0.0]);
    let j1 = place(
        7,
        p.origin + r_p * Vector3::new(hip, 0.0, 0.0),
        r_j1,
        &mut solids,
    );
    let r_j2 = r_j1 * euler_123([a(J1J2flexion), 0.0, 0.0]);
    let j2 = place(8, j1.end, r_j2, &mut solids);
    let r_k1 = r_p * euler_123([a(PK1extension), a(PK1abduction), 0.0]);
    let k1 = place(
        9,
        p.origin + r_p * Vector3::new(-hip, 0.0, 0.0),
        r_k1,
        &mut solids,
    );
    let r_k2 = r_k1 * euler_123([a(K1K2flexion), 0.0, 0.0]);
    let k2 = place(10, k1.end, r_k2, &mut solids);
    segments.extend([p, t, c, a1, a2, b1, b2, j1, j2, k1, k2]);
    (solids, segments)
}
