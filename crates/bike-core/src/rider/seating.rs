//! The rider's posture on a bicycle: hips on the saddle, feet on the bottom bracket, hands on
//! the grips.
//!
//! The seating of Moore's BicycleParameters (`rider.py`, after Moore 2012, ch. "Physical
//! parameters"): the pelvis' origin in Yeadon's model (the middle of the hip joints' level,
//! the bottom of the `Ls0` stadium) sits at the top of the seat post, `lsp + lst` up the seat
//! tube from the bottom bracket; each foot's heel level on the bottom bracket's centre (in the
//! sagittal plane; the model has no cranks); the base of each thumb on its grip, `whb/2` to
//! either side of the middle plane, at the distances `LhbR` and `LhbF` from the rear and front
//! hubs; the elbows' hinge axes horizontal, which closes the arm's one redundant freedom. The
//! torso's forward lean (`somersault`) is the configuration's, not solved for.
//!
//! Ten equations in ten unknowns: the hip and knee angles, the shoulder's three angles and the
//! elbow's, and the grip point in the side view (two coordinates each from the rear and the
//! front hub). The system falls apart into three blocks that each have a closed form (two
//! links reaching a point, for the leg and the arm; two circles meeting, for the grip); the
//! closed forms are the start of Newton's method on the whole system, with its exact Jacobian
//! by dual numbers, which ends where every residual is at rounding level. A rider who cannot
//! reach is told so with the distance by which they fall short, before any solving.
//!
//! Frames: the benchmark frame (`x` forward, `y` right, `z` down, origin at the rear contact
//! point, Meijaard et al. 2007) and Yeadon's (`x` to the rider's left, `y` backward, `z` up,
//! origin at the pelvis), turned into each other by `ROT = [[0,−1,0],[−1,0,0],[0,0,−1]]`:
//! `p_benchmark = O + ROT p_yeadon`, with `O` the seat point.

use crate::error::ParameterError;
use crate::human::euler_123;
use crate::scalar::Real;
use nalgebra::SVector;
use nalgebra::{Matrix3, Vector3};
use num_dual::{DualVec64, jacobian};

/// The lengths of a rider that the seating uses (m): Yeadon's measurements, the left and
/// right limbs averaged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// `Lj3L`: hip joint to knee, m.
    pub hip_to_knee: f64,
    /// `Lj5L`: hip joint to ankle, m.
    pub hip_to_ankle: f64,
    /// `Lj6L`: ankle to heel level, m.
    pub ankle_to_heel: f64,
    /// `Ls4L`: hip joint level to shoulder joint level, m.
    pub hip_to_shoulder: f64,
    /// `Ls4w`: the shoulders' width (the two shoulder joints are `Ls4w` apart), m.
    pub shoulder_width: f64,
    /// `La2L`: shoulder joint to elbow, m.
    pub shoulder_to_elbow: f64,
    /// `La4L`: shoulder joint to wrist, m.
    pub shoulder_to_wrist: f64,
    /// `La5L`: wrist to the base of the thumb, m.
    pub wrist_to_thumb: f64,
}

/// The bicycle's side of the seating: BicycleParameters' rider measurements (`lcs, hbb, lsp,
/// lst, lamst, whb, LhbR, LhbF`) and the benchmark's `w, rR, rF`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeatGeometry {
    /// `lcs`: chain stay length, rear hub centre to bottom bracket centre, m.
    pub lcs: f64,
    /// `hbb`: bottom bracket height above the ground, m.
    pub hbb: f64,
    /// `lsp`: seat post length (out of the seat tube), m.
    pub lsp: f64,
    /// `lst`: seat tube length (bottom bracket to the top of the tube), m.
    pub lst: f64,
    /// `lamst`: seat tube angle from the horizontal, rad.
    pub lamst: f64,
    /// `whb`: handlebar width, grip to grip, m.
    pub whb: f64,
    /// `LhbR`: rear hub centre to a grip, m.
    pub lhb_r: f64,
    /// `LhbF`: front hub centre to a grip, m.
    pub lhb_f: f64,
    /// `w`: wheelbase, m.
    pub w: f64,
    /// `rR`: rear wheel radius, m.
    pub r_r: f64,
    /// `rF`: front wheel radius, m.
    pub r_f: f64,
}

/// The keys of [`SeatGeometry`] as BicycleParameters' measurement files spell them.
pub const SEAT_KEYS: [&str; 8] = ["lcs", "hbb", "lsp", "lst", "lamst", "whb", "LhbR", "LhbF"];

/// The joint angles the seating solves (rad, Yeadon's names and signs); the right side is the
/// mirror of the left (`PK1extension = PJ1extension`, `CB1abduction = −CA1adduction`, …).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeatedAngles {
    /// `PJ1extension`: the hip (thigh against pelvis), rad.
    pub hip_extension: f64,
    /// `J1J2flexion`: the knee, rad.
    pub knee_flexion: f64,
    /// `CA1extension`: the shoulder's extension, rad.
    pub shoulder_extension: f64,
    /// `CA1adduction`: the shoulder's adduction, rad.
    pub shoulder_adduction: f64,
    /// `CA1rotation`: the upper arm's rotation, rad.
    pub shoulder_rotation: f64,
    /// `A1A2extension`: the elbow, rad.
    pub elbow_extension: f64,
}

impl SeatedAngles {
    /// The 21 configuration entries this sets, Yeadon's names with their values (rad): the
    /// six solved and the right side's mirror of them.
    pub fn configuration_entries(&self) -> [(&'static str, f64); 12] {
        [
            ("PJ1extension", self.hip_extension),
            ("J1J2flexion", self.knee_flexion),
            ("CA1extension", self.shoulder_extension),
            ("CA1adduction", self.shoulder_adduction),
            ("CA1rotation", self.shoulder_rotation),
            ("A1A2extension", self.elbow_extension),
            ("PK1extension", self.hip_extension),
            ("K1K2flexion", self.knee_flexion),
            ("CB1extension", self.shoulder_extension),
            ("CB1abduction", -self.shoulder_adduction),
            ("CB1rotation", -self.shoulder_rotation),
            ("B1B2extension", self.elbow_extension),
        ]
    }
}

/// The points of a seating, in the benchmark frame (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeatPoints {
    /// The seat point `O`, where Yeadon's origin is put: `lsp + lst` up the seat tube.
    pub seat: Vector3<f64>,
    /// The bottom bracket's centre.
    pub bottom_bracket: Vector3<f64>,
    /// The left grip (`y = −whb/2`).
    pub left_grip: Vector3<f64>,
    /// The right grip (`y = +whb/2`).
    pub right_grip: Vector3<f64>,
}

/// A solved seating: the points, the angles, and the largest residual of the ten equations
/// at the solution (m or, for the elbow axis, a direction cosine).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seating {
    /// The points on the bicycle.
    pub points: SeatPoints,
    /// The solved joint angles.
    pub angles: SeatedAngles,
    /// `max |r_i|` of the ten constraint residuals at the solution.
    pub residual: f64,
    /// Newton steps taken from the closed-form start.
    pub newton_steps: usize,
}

/// `ROT`: benchmark coordinates of a vector given in Yeadon's frame, and back (it is its own
/// inverse).
pub fn yeadon_to_benchmark() -> Matrix3<f64> {
    Matrix3::new(0.0, -1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -1.0)
}

/// Rotation about x by `a` (Yeadon's `R_x`).
fn rot_x<T: Real>(a: T) -> Matrix3<T> {
    euler_123([a, T::zero(), T::zero()])
}

/// What the residuals need, in Yeadon's frame: the targets and the lengths.
struct Targets {
    somersault: f64,
    /// The bottom bracket relative to the seat point, `(y, z)` in Yeadon's frame.
    bottom_bracket: [f64; 2],
    /// The grip's sagittal coordinates relative to the hubs, and the handlebar data.
    geometry: SeatGeometry,
    reach: Reach,
    seat: Vector3<f64>,
}

/// The ten residuals, unknowns `[PJ1extension, J1J2flexion, CA1extension, CA1adduction,
/// CA1rotation, A1A2extension, α_y, α_z, β_y, β_z]` with `α`, `β` the grip relative to the
/// front and the rear hub in Yeadon's sagittal axes.
fn residuals<T: Real>(t: &Targets, x: &[T; 10]) -> [T; 10] {
    let r = &t.reach;
    let g = &t.geometry;
    let p = T::from(t.somersault);
    let lf = |v: f64| T::from(v);
    // Leg: thigh and shank-foot in the sagittal plane.
    let a_leg = lf(r.hip_to_knee);
    let b_leg = lf(r.hip_to_ankle + r.ankle_to_heel - r.hip_to_knee);
    let th = p + x[0];
    let sh = th + x[1];
    let foot_y = a_leg * th.sin() + b_leg * sh.sin();
    let foot_z = -(a_leg * th.cos()) - b_leg * sh.cos();
    // Grip: the same point at LhbF from the front hub and LhbR from the rear hub.
    let q = lf(g.whb * g.whb / 4.0);
    let (ay, az, by, bz) = (x[6], x[7], x[8], x[9]);
    // Arm.
    let rp = rot_x(p);
    let shoulder = rp * Vector3::new(lf(r.shoulder_width / 2.0), T::zero(), lf(r.hip_to_shoulder));
    let ra1 = rp * euler_123([x[2], x[3], x[4]]);
    let upper = lf(r.shoulder_to_elbow);
    let fore = lf(r.shoulder_to_wrist + r.wrist_to_thumb - r.shoulder_to_elbow);
    let elbow = shoulder + ra1 * Vector3::new(T::zero(), T::zero(), -upper);
    let hand = elbow + ra1 * rot_x(x[5]) * Vector3::new(T::zero(), T::zero(), -fore);
    [
        -(foot_y - lf(t.bottom_bracket[0])),
        -(foot_z - lf(t.bottom_bracket[1])),
        (ay * ay + az * az + q).sqrt() - lf(g.lhb_f),
        (by * by + bz * bz + q).sqrt() - lf(g.lhb_r),
        ay - by - lf(g.w),
        az - bz + lf(g.r_f - g.r_r),
        hand[0] - lf(g.whb / 2.0),
        hand[1] - (by + lf(t.seat[0])),
        hand[2] - (bz + lf(g.r_r + t.seat[2])),
        ra1[(2, 0)],
    ]
}

fn short(what: &str, distance: f64, reach: f64, qualifier: &str) -> ParameterError {
    ParameterError::Seating {
        reason: format!(
            "the rider cannot reach {what}: {distance:.4} m away, {qualifier} {reach:.4} m \
             (short by {:.4} m)",
            (distance - reach).abs()
        ),
    }
}

/// Two links of lengths `a` and `b` (`b` turned by `bend` from `a`) reaching the point at
/// distance `d`: `cos bend = (d² − a² − b²)/(2ab)` (clamped: reach is checked before).
fn bend(a: f64, b: f64, d: f64) -> f64 {
    ((d * d - a * a - b * b) / (2.0 * a * b))
        .clamp(-1.0, 1.0)
        .acos()
}

/// Seat a rider of these lengths and torso lean `somersault` (rad) on a bicycle of this
/// geometry: the closed forms of the three blocks, then Newton's method on all ten equations
/// with the exact Jacobian.
///
/// Errors when the rider cannot reach the bottom bracket or the grips (with the distance and
/// the reach), when the handlebar measurements do not meet (`LhbR` and `LhbF` circles that
/// do not intersect), or when Newton's method does not bring the residuals to `1e-12`.
pub fn seat(
    reach: &Reach,
    geometry: &SeatGeometry,
    somersault: f64,
) -> Result<Seating, ParameterError> {
    let g = geometry;
    let bad = |reason: String| ParameterError::Seating { reason };
    // Points in the benchmark frame.
    let rise = g.r_r - g.hbb;
    if g.lcs <= rise.abs() {
        return Err(bad(format!(
            "the chain stay `lcs` = {} m is shorter than the rear hub's height above the bottom \
             bracket ({} m)",
            g.lcs,
            rise.abs()
        )));
    }
    let x_bb = (g.lcs * g.lcs - rise * rise).sqrt();
    let bottom_bracket = Vector3::new(x_bb, 0.0, -g.hbb);
    let l_s = g.lsp + g.lst;
    let seat = bottom_bracket - l_s * Vector3::new(g.lamst.cos(), 0.0, g.lamst.sin());
    // The grip: two circles in the side view about the hubs.
    let half = g.whb / 2.0;
    for (key, l) in [("LhbR", g.lhb_r), ("LhbF", g.lhb_f)] {
        if l <= half {
            return Err(bad(format!(
                "`{key}` = {l} m is not longer than half the handlebar width `whb`/2 = {half} m"
            )));
        }
    }
    let rho_r = (g.lhb_r * g.lhb_r - half * half).sqrt();
    let rho_f = (g.lhb_f * g.lhb_f - half * half).sqrt();
    let (p0x, p0z) = (0.0, -g.r_r);
    let (dx, dz) = (g.w, g.r_r - g.r_f);
    let d = dx.hypot(dz);
    let (ex, ez) = (dx / d, dz / d);
    let along = (rho_r * rho_r - rho_f * rho_f + d * d) / (2.0 * d);
    let h2 = rho_r * rho_r - along * along;
    if h2 <= 0.0 {
        return Err(bad(format!(
            "the grips' distances from the hubs (`LhbR` = {} m, `LhbF` = {} m) and the \
             wheelbase {} m do not meet in a point",
            g.lhb_r, g.lhb_f, g.w
        )));
    }
    let h = h2.sqrt();
    // The normal pointing up (z down).
    let (gx, gz) = (p0x + along * ex + h * ez, p0z + along * ez - h * ex);
    let left_grip = Vector3::new(gx, -half, gz);
    let right_grip = Vector3::new(gx, half, gz);
    let rot = yeadon_to_benchmark();
    let bb_y = rot * (bottom_bracket - seat);
    let grip_y = rot * (left_grip - seat);

    // The leg's closed form.
    let a = reach.hip_to_knee;
    let b = reach.hip_to_ankle + reach.ankle_to_heel - reach.hip_to_knee;
    if l_s > a + b {
        return Err(short(
            "the bottom bracket from the saddle",
            l_s,
            a + b,
            "the leg reaches",
        ));
    }
    if l_s < (a - b).abs() {
        return Err(short(
            "down to the bottom bracket so close to the saddle",
            l_s,
            (a - b).abs(),
            "the folded leg spans",
        ));
    }
    let knee = bend(a, b, l_s);
    let toward = bb_y[1].atan2(-bb_y[2]);
    let thigh = toward - (b * knee.sin()).atan2(a + b * knee.cos());
    let hip = thigh - somersault;

    // The arm's closed form.
    let rp = rot_x(somersault);
    let shoulder = rp * Vector3::new(reach.shoulder_width / 2.0, 0.0, reach.hip_to_shoulder);
    let v = grip_y - shoulder;
    let dist = v.norm();
    let ua = reach.shoulder_to_elbow;
    let fa = reach.shoulder_to_wrist + reach.wrist_to_thumb - reach.shoulder_to_elbow;
    if dist > ua + fa {
        return Err(short("the grips", dist, ua + fa, "the arm reaches"));
    }
    if dist < (ua - fa).abs() {
        return Err(short(
            "grips so close to the shoulder",
            dist,
            (ua - fa).abs(),
            "the folded arm spans",
        ));
    }
    let elbow = -bend(ua, fa, dist);
    let axis = Vector3::z().cross(&v);
    if axis.norm() < 1e-9 * dist {
        return Err(bad(
            "the grip is straight above or below the shoulder: the elbow's axis is not defined"
                .into(),
        ));
    }
    let n = axis.normalize();
    let hv = v / dist;
    let m = n.cross(&hv);
    let delta = -(fa * elbow.sin()).atan2(ua + fa * elbow.cos());
    let u = delta.cos() * hv + delta.sin() * m;
    let ra1 = Matrix3::from_columns(&[n, n.cross(&u), -u]);
    let mm = rp.transpose() * ra1;
    let ext = (-mm[(1, 2)]).atan2(mm[(2, 2)]);
    let add = mm[(0, 2)].clamp(-1.0, 1.0).asin();
    let rotn = (-mm[(0, 1)]).atan2(mm[(0, 0)]);

    let targets = Targets {
        somersault,
        bottom_bracket: [bb_y[1], bb_y[2]],
        geometry: *g,
        reach: *reach,
        seat,
    };
    let mut x = [
        hip,
        knee,
        ext,
        add,
        rotn,
        elbow,
        -(gx - g.w),
        -(gz + g.r_f),
        -gx,
        -(gz + g.r_r),
    ];
    let norm = |r: &[f64; 10]| r.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut r = residuals(&targets, &x);
    let mut steps = 0;
    const TOLERANCE: f64 = 1e-12;
    while norm(&r) > 1e-15 && steps < 8 {
        let (f, jac) = jacobian(
            |xs: SVector<DualVec64<nalgebra::Const<10>>, 10>| {
                let arr: [DualVec64<nalgebra::Const<10>>; 10] = xs.into();
                SVector::from(residuals(&targets, &arr))
            },
            &SVector::from(x),
        );
        let mut jm: Vec<f64> = (0..10)
            .flat_map(|i| (0..10).map(move |j| (i, j)))
            .map(|(i, j)| jac[(i, j)])
            .collect();
        let mut rhs: Vec<f64> = f.iter().map(|v| -v).collect();
        if crate::numerics::linalg::solve_in_place(&mut jm, &mut rhs, 10).is_none() {
            break;
        }
        for i in 0..10 {
            x[i] += rhs[i];
        }
        steps += 1;
        let next = residuals(&targets, &x);
        let better = norm(&next) < norm(&r);
        r = next;
        if !better {
            break;
        }
    }
    let residual = norm(&r);
    if residual > TOLERANCE {
        return Err(bad(format!(
            "the seating equations do not close: largest residual {residual:e} after {steps} \
             Newton steps"
        )));
    }
    Ok(Seating {
        points: SeatPoints {
            seat,
            bottom_bracket,
            left_grip,
            right_grip,
        },
        angles: SeatedAngles {
            hip_extension: x[0],
            knee_flexion: x[1],
            shoulder_extension: x[2],
            shoulder_adduction: x[3],
            shoulder_rotation: x[4],
            elbow_extension: x[5],
        },
        residual,
        newton_steps: steps,
    })
}
