//! Kinematics of the Whipple–Carvallo bicycle: orientations, points, velocities and
//! accelerations of the four bodies, for any lean and steer.
//!
//! Coordinates `q` (see [`coordinate`]) follow DESIGN §2: rear contact `x, y`; rear frame
//! orientation `R_B = Rz(yaw) Rx(lean) Ry(pitch)`; steer `delta` of the front frame about the
//! steer axis (positive turns the front wheel to the right); wheel angles about the axles.
//! Speeds `u` are the time derivatives of `q`. Everything is generic over
//! [`Real`] so that derivatives are exact.
//!
//! Reference configuration (all coordinates zero): rear contact at the origin, rear wheel
//! centre at `(0, 0, -rR)`, front wheel centre at `(w, 0, -rF)`, steer axis through
//! `(w + c, 0, 0)` along `s = (sin lam, 0, cos lam)` (pointing down), mass centres
//! `(xB, 0, zB)` and `(xH, 0, zH)`.

mod handlebar;
mod pitch;

pub use handlebar::Handlebar;
pub use pitch::*;

use crate::parameters::Parameters;
use crate::scalar::{Real, konst};
use nalgebra::{Matrix3, Vector3};

/// Indices of the generalized coordinates (and of their speeds) in `[T; 8]` arrays.
pub mod coordinate {
    /// Rear contact x (forward), m.
    pub const X: usize = 0;
    /// Rear contact y (right), m.
    pub const Y: usize = 1;
    /// Yaw of the rear frame about z, rad.
    pub const YAW: usize = 2;
    /// Lean (roll) of the rear frame, rad, positive to the right.
    pub const LEAN: usize = 3;
    /// Pitch of the rear frame, rad (zero in the reference configuration).
    pub const PITCH: usize = 4;
    /// Steer angle, rad, positive to the right.
    pub const STEER: usize = 5;
    /// Rear wheel angle relative to the rear frame, rad (decreasing when rolling forward).
    pub const REAR_WHEEL: usize = 6;
    /// Front wheel angle relative to the front frame, rad.
    pub const FRONT_WHEEL: usize = 7;
    /// Names, in index order.
    pub const NAMES: [&str; 8] = [
        "x",
        "y",
        "yaw",
        "lean",
        "pitch",
        "steer",
        "rear_wheel",
        "front_wheel",
    ];
}

/// Parameters of the benchmark set in the scalar type `T`, arranged for the kinematics.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy)]
pub struct Geometry<T: Real> {
    /// Rear wheel radius, m.
    pub rR: T,
    /// Front wheel radius, m.
    pub rF: T,
    /// Rear wheel centre in the reference configuration, m.
    pub rear_centre: Vector3<T>,
    /// Point where the steer axis meets the ground in the reference configuration, m.
    pub steer_point: Vector3<T>,
    /// Unit steer axis in rear-frame axes, pointing down: `(sin lam, 0, cos lam)`.
    pub steer_axis: Vector3<T>,
    /// Front wheel centre in the reference configuration, m.
    pub front_centre: Vector3<T>,
    /// Rear frame mass centre in the reference configuration, m.
    pub rear_frame_centre: Vector3<T>,
    /// Front frame mass centre in the reference configuration, m.
    pub front_frame_centre: Vector3<T>,
    /// Gravity, m/s².
    pub g: T,
    /// Masses `[mR, mB, mH, mF]`, kg.
    pub masses: [T; 4],
    /// Inertia tensors about the mass centres in reference axes, `[R, B, H, F]`, kg m².
    pub inertias: [Matrix3<T>; 4],
}

impl<T: Real> Geometry<T> {
    /// Arrange a parameter set (not validated here) in the scalar type `T`.
    pub fn new(p: &Parameters) -> Self {
        let k = konst::<T>;
        let (s, c) = p.lam.sin_cos();
        let diag =
            |a: f64, b: f64, cc: f64| Matrix3::from_diagonal(&Vector3::new(k(a), k(b), k(cc)));
        let xz = |xx: f64, yy: f64, zz: f64, xzv: f64| {
            Matrix3::new(
                k(xx),
                k(0.0),
                k(xzv),
                k(0.0),
                k(yy),
                k(0.0),
                k(xzv),
                k(0.0),
                k(zz),
            )
        };
        Geometry {
            rR: k(p.rR),
            rF: k(p.rF),
            rear_centre: Vector3::new(k(0.0), k(0.0), k(-p.rR)),
            steer_point: Vector3::new(k(p.w + p.c), k(0.0), k(0.0)),
            steer_axis: Vector3::new(k(s), k(0.0), k(c)),
            front_centre: Vector3::new(k(p.w), k(0.0), k(-p.rF)),
            rear_frame_centre: Vector3::new(k(p.xB), k(0.0), k(p.zB)),
            front_frame_centre: Vector3::new(k(p.xH), k(0.0), k(p.zH)),
            g: k(p.g),
            masses: [k(p.mR), k(p.mB), k(p.mH), k(p.mF)],
            inertias: [
                diag(p.IRxx, p.IRyy, p.IRxx),
                xz(p.IBxx, p.IByy, p.IBzz, p.IBxz),
                xz(p.IHxx, p.IHyy, p.IHzz, p.IHxz),
                diag(p.IFxx, p.IFyy, p.IFxx),
            ],
        }
    }
}

/// Rotation about x by `a`.
pub fn rot_x<T: Real>(a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos();
    let (o, l) = (T::zero(), T::one());
    Matrix3::new(l, o, o, o, c, -s, o, s, c)
}

/// Rotation about y by `a`.
pub fn rot_y<T: Real>(a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos();
    let (o, l) = (T::zero(), T::one());
    Matrix3::new(c, o, s, o, l, o, -s, o, c)
}

/// Rotation about z by `a`.
pub fn rot_z<T: Real>(a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos();
    let (o, l) = (T::zero(), T::one());
    Matrix3::new(c, -s, o, s, c, o, o, o, l)
}

/// Rotation by `a` about the unit axis `k` (Rodrigues).
pub fn rot_axis<T: Real>(k: &Vector3<T>, a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos();
    // `I + sin K + (1 - cos) K²` with `K² = k kᵀ - I` for a unit `k`.
    let v = T::one() - c;
    let (x, y, z) = (k.x, k.y, k.z);
    let (xv, yv, zv) = (x * v, y * v, z * v);
    Matrix3::new(
        c + x * xv,
        y * xv - z * s,
        z * xv + y * s,
        x * yv + z * s,
        c + y * yv,
        z * yv - x * s,
        x * zv - y * s,
        y * zv + x * s,
        c + z * zv,
    )
}

/// Cross-product matrix: `skew(a) b = a × b`.
pub fn skew<T: Real>(a: &Vector3<T>) -> Matrix3<T> {
    let o = T::zero();
    Matrix3::new(o, -a.z, a.y, a.z, o, -a.x, -a.y, a.x, o)
}

fn e_y<T: Real>() -> Vector3<T> {
    Vector3::new(T::zero(), T::one(), T::zero())
}
fn e_z<T: Real>() -> Vector3<T> {
    Vector3::new(T::zero(), T::zero(), T::one())
}

/// Orientations and points of the bicycle at one configuration (inertial axes).
#[derive(Debug, Clone, Copy)]
pub struct Pose<T: Real> {
    /// Yaw rotation `Rz(yaw)`.
    pub yaw_frame: Matrix3<T>,
    /// Yaw-lean frame `Rz(yaw) Rx(lean)` (the rear wheel centre is fixed in it).
    pub lean_frame: Matrix3<T>,
    /// Rear frame orientation `R_B`.
    pub rear_frame: Matrix3<T>,
    /// Front frame orientation `R_H = R_B R_s(delta)`.
    pub front_frame: Matrix3<T>,
    /// Lean axis `Rz e_x`.
    pub lean_axis: Vector3<T>,
    /// Pitch axis `Rz Rx e_y`.
    pub pitch_axis: Vector3<T>,
    /// Steer axis `R_B s` (unit, pointing down in the reference configuration).
    pub steer_axis: Vector3<T>,
    /// Rear axle `R_B e_y`.
    pub rear_axle: Vector3<T>,
    /// Front axle `R_H e_y`.
    pub front_axle: Vector3<T>,
    /// Rear contact point P (z = 0).
    pub rear_contact: Vector3<T>,
    /// Rear wheel centre.
    pub rear_centre: Vector3<T>,
    /// Point of the steer axis that meets the ground in the reference configuration.
    pub steer_point: Vector3<T>,
    /// Front wheel centre.
    pub front_centre: Vector3<T>,
    /// Front contact point Q (its z is the holonomic constraint).
    pub front_contact: Vector3<T>,
    /// Unit vector from the front wheel centre towards Q (in the wheel plane).
    pub front_down: Vector3<T>,
    /// Length of `e_z - (a_F·e_z) a_F` before normalization (`sqrt(1 - (a_F·e_z)²)`).
    pub front_down_norm: T,
    /// Rear frame mass centre.
    pub rear_frame_centre: Vector3<T>,
    /// Front frame mass centre.
    pub front_frame_centre: Vector3<T>,
}

impl<T: Real> Pose<T> {
    /// The same pose in a scalar type `U` that extends `T` (constant derivative parts), so
    /// that a pose computed once can be reused by differentiations with respect to speeds.
    pub fn lift<U: Real>(&self, lift: impl Fn(T) -> U + Copy) -> Pose<U> {
        Pose {
            yaw_frame: self.yaw_frame.map(lift),
            lean_frame: self.lean_frame.map(lift),
            rear_frame: self.rear_frame.map(lift),
            front_frame: self.front_frame.map(lift),
            lean_axis: self.lean_axis.map(lift),
            pitch_axis: self.pitch_axis.map(lift),
            steer_axis: self.steer_axis.map(lift),
            rear_axle: self.rear_axle.map(lift),
            front_axle: self.front_axle.map(lift),
            rear_contact: self.rear_contact.map(lift),
            rear_centre: self.rear_centre.map(lift),
            steer_point: self.steer_point.map(lift),
            front_centre: self.front_centre.map(lift),
            front_contact: self.front_contact.map(lift),
            front_down: self.front_down.map(lift),
            front_down_norm: lift(self.front_down_norm),
            rear_frame_centre: self.rear_frame_centre.map(lift),
            front_frame_centre: self.front_frame_centre.map(lift),
        }
    }
}

impl<T: Real> Geometry<T> {
    /// The same geometry in a scalar type `U` that extends `T`.
    pub fn lift<U: Real>(&self, lift: impl Fn(T) -> U + Copy) -> Geometry<U> {
        Geometry {
            rR: lift(self.rR),
            rF: lift(self.rF),
            rear_centre: self.rear_centre.map(lift),
            steer_point: self.steer_point.map(lift),
            steer_axis: self.steer_axis.map(lift),
            front_centre: self.front_centre.map(lift),
            rear_frame_centre: self.rear_frame_centre.map(lift),
            front_frame_centre: self.front_frame_centre.map(lift),
            g: lift(self.g),
            masses: self.masses.map(lift),
            inertias: self.inertias.map(|m| m.map(lift)),
        }
    }
}

/// Orientations and points at configuration `q`.
pub fn pose<T: Real>(geo: &Geometry<T>, q: &[T; 8]) -> Pose<T> {
    use coordinate::*;
    let steer = rot_axis(&geo.steer_axis, q[STEER]);
    pose_from(geo, q, q[LEAN].sin_cos(), q[PITCH].sin_cos(), &steer)
}

/// [`pose`] from the sines and cosines of lean and pitch and the steer rotation, where a
/// pitch solve has computed them ([`PitchSolution`]).
#[inline(always)]
pub(crate) fn pose_from<T: Real>(
    geo: &Geometry<T>,
    q: &[T; 8],
    (sl, cl): (T, T),
    (sp, cp): (T, T),
    steer: &Matrix3<T>,
) -> Pose<T> {
    use coordinate::*;
    // The frames are written out from the sines and cosines (the products of elementary
    // rotations, without multiplying by their zeros and ones), and the axes are their
    // columns: this is the innermost function of every evaluation.
    let (sy, cy) = q[YAW].sin_cos();
    let o = T::zero();
    let yaw_frame = Matrix3::new(cy, -sy, o, sy, cy, o, o, o, T::one());
    // Rz(yaw) Rx(lean).
    let lean_frame = Matrix3::new(cy, -(sy * cl), sy * sl, sy, cy * cl, -(cy * sl), o, sl, cl);
    let (l0, l1, l2) = (
        lean_frame.column(0).into_owned(),
        lean_frame.column(1).into_owned(),
        lean_frame.column(2).into_owned(),
    );
    // Rz Rx Ry(pitch): the columns 0 and 2 turn about column 1.
    let r0 = l0 * cp - l2 * sp;
    let r2 = l0 * sp + l2 * cp;
    let rear_frame = Matrix3::from_columns(&[r0, l1, r2]);
    let front_frame = rear_frame * steer;
    let rear_contact = Vector3::new(q[X], q[Y], T::zero());
    let rear_centre = rear_contact + l2 * geo.rear_centre.z;
    let rear_body = |r: &Vector3<T>| rear_centre + rear_frame * (r - geo.rear_centre);
    let steer_point = rear_body(&geo.steer_point);
    let front_body = |r: &Vector3<T>| steer_point + front_frame * (r - geo.steer_point);
    let front_centre = front_body(&geo.front_centre);
    let front_axle = front_frame.column(1).into_owned();
    let c = front_axle.z;
    let m = e_z::<T>() - front_axle * c;
    let front_down_norm = (T::one() - c * c).sqrt();
    let front_down = m / front_down_norm;
    Pose {
        yaw_frame,
        lean_frame,
        rear_frame,
        front_frame,
        lean_axis: Vector3::new(cy, sy, o),
        pitch_axis: l1,
        steer_axis: r0 * geo.steer_axis.x + r2 * geo.steer_axis.z,
        rear_axle: l1,
        front_axle,
        rear_contact,
        rear_centre,
        steer_point,
        front_centre,
        front_contact: front_centre + front_down * geo.rF,
        front_down,
        front_down_norm,
        rear_frame_centre: rear_body(&geo.rear_frame_centre),
        front_frame_centre: front_body(&geo.front_frame_centre),
    }
}

/// Angular velocities and point velocities at one state (inertial axes).
#[derive(Debug, Clone, Copy)]
pub struct Motion<T: Real> {
    /// Angular velocity of the yaw-lean frame.
    pub lean_frame: Vector3<T>,
    /// Angular velocities `[R, B, H, F]` (rear wheel, rear frame, front frame, front wheel).
    pub omega: [Vector3<T>; 4],
    /// Velocity of the rear contact point P (a geometric point).
    pub rear_contact: Vector3<T>,
    /// Velocity of the rear wheel centre.
    pub rear_centre: Vector3<T>,
    /// Velocity of the steer point.
    pub steer_point: Vector3<T>,
    /// Velocities of the mass centres `[R, B, H, F]`.
    pub centres: [Vector3<T>; 4],
}

/// Body indices in `[R, B, H, F]` arrays.
pub mod body {
    /// Rear wheel.
    pub const R: usize = 0;
    /// Rear frame (with rider).
    pub const B: usize = 1;
    /// Front frame (fork and handlebar).
    pub const H: usize = 2;
    /// Front wheel.
    pub const F: usize = 3;
}

/// Velocities at pose `x` with speeds `u` (linear in `u`).
#[inline(always)]
pub fn motion<T: Real>(x: &Pose<T>, u: &[T; 8]) -> Motion<T> {
    use coordinate::*;
    let lean_frame = e_z::<T>() * u[YAW] + x.lean_axis * u[LEAN];
    let omega_b = lean_frame + x.pitch_axis * u[PITCH];
    let omega_h = omega_b + x.steer_axis * u[STEER];
    let omega_r = omega_b + x.rear_axle * u[REAR_WHEEL];
    let omega_f = omega_h + x.front_axle * u[FRONT_WHEEL];
    let rear_contact = Vector3::new(u[X], u[Y], T::zero());
    let rear_centre = rear_contact + lean_frame.cross(&(x.rear_centre - x.rear_contact));
    let steer_point = rear_centre + omega_b.cross(&(x.steer_point - x.rear_centre));
    let gb = rear_centre + omega_b.cross(&(x.rear_frame_centre - x.rear_centre));
    let gh = steer_point + omega_h.cross(&(x.front_frame_centre - x.steer_point));
    let cf = steer_point + omega_h.cross(&(x.front_centre - x.steer_point));
    Motion {
        lean_frame,
        omega: [omega_r, omega_b, omega_h, omega_f],
        rear_contact,
        rear_centre,
        steer_point,
        centres: [rear_centre, gb, gh, cf],
    }
}

/// The five rolling constraints as velocities of the wheels' material points at the contacts:
/// rear `x, y`, front `x, y, z` (the front `z` row is the time derivative of the holonomic
/// constraint). All vanish for a consistent motion; they are linear in `u`: `A(q) u`.
pub fn contact_velocities<T: Real>(x: &Pose<T>, m: &Motion<T>) -> [T; 5] {
    let rear = m.centres[body::R] + m.omega[body::R].cross(&(x.rear_contact - x.rear_centre));
    let front = m.centres[body::F] + m.omega[body::F].cross(&(x.front_contact - x.front_centre));
    [rear.x, rear.y, front.x, front.y, front.z]
}

/// The 5×8 constraint matrix `A(q)` (row-major), with `A(q) u` = [`contact_velocities`].
pub fn constraint_matrix<T: Real>(x: &Pose<T>) -> [[T; 8]; 5] {
    let mut a = [[T::zero(); 8]; 5];
    for k in 0..8 {
        let mut e = [T::zero(); 8];
        e[k] = T::one();
        let c = contact_velocities(x, &motion(x, &e));
        for (row, value) in a.iter_mut().zip(c) {
            row[k] = value;
        }
    }
    a
}

/// Angular and linear accelerations at one state, and the acceleration-level constraints.
#[derive(Debug, Clone, Copy)]
pub struct Acceleration<T: Real> {
    /// Angular accelerations `[R, B, H, F]`.
    pub alpha: [Vector3<T>; 4],
    /// Accelerations of the mass centres `[R, B, H, F]`.
    pub centres: [Vector3<T>; 4],
    /// Time derivatives of [`contact_velocities`].
    pub constraints: [T; 5],
}

/// Accelerations by the rigid-body relations `a = a_ref + α × r + ω × (ω × r)` along the
/// kinematic chain, given speeds `u` and their rates `udot` (affine in `udot`).
#[inline(always)]
pub fn acceleration<T: Real>(
    geo: &Geometry<T>,
    x: &Pose<T>,
    m: &Motion<T>,
    u: &[T; 8],
    udot: &[T; 8],
) -> Acceleration<T> {
    use coordinate::*;
    let ez = e_z::<T>();
    let [omega_r, omega_b, omega_h, omega_f] = m.omega;
    let omega_yaw = ez * u[YAW];
    // Rates of the body-fixed axes.
    let d_lean_axis = omega_yaw.cross(&x.lean_axis);
    let d_pitch_axis = m.lean_frame.cross(&x.pitch_axis);
    let d_steer_axis = omega_b.cross(&x.steer_axis);
    let d_rear_axle = omega_b.cross(&x.rear_axle);
    let d_front_axle = omega_h.cross(&x.front_axle);
    let alpha_a = ez * udot[YAW] + x.lean_axis * udot[LEAN] + d_lean_axis * u[LEAN];
    let alpha_b = alpha_a + x.pitch_axis * udot[PITCH] + d_pitch_axis * u[PITCH];
    let alpha_h = alpha_b + x.steer_axis * udot[STEER] + d_steer_axis * u[STEER];
    let alpha_r = alpha_b + x.rear_axle * udot[REAR_WHEEL] + d_rear_axle * u[REAR_WHEEL];
    let alpha_f = alpha_h + x.front_axle * udot[FRONT_WHEEL] + d_front_axle * u[FRONT_WHEEL];
    let point = |a_ref: Vector3<T>, alpha: &Vector3<T>, omega: &Vector3<T>, r: Vector3<T>| {
        a_ref + alpha.cross(&r) + omega.cross(&omega.cross(&r))
    };
    let a_p = Vector3::new(udot[X], udot[Y], T::zero());
    let a_cr = point(a_p, &alpha_a, &m.lean_frame, x.rear_centre - x.rear_contact);
    let a_s = point(a_cr, &alpha_b, &omega_b, x.steer_point - x.rear_centre);
    let a_gb = point(
        a_cr,
        &alpha_b,
        &omega_b,
        x.rear_frame_centre - x.rear_centre,
    );
    let a_gh = point(
        a_s,
        &alpha_h,
        &omega_h,
        x.front_frame_centre - x.steer_point,
    );
    let a_cf = point(a_s, &alpha_h, &omega_h, x.front_centre - x.steer_point);
    // Rear contact: d/dt [v_CR + ω_R × (P - C_R)], with d/dt (P - C_R) = v_P - v_CR.
    let rp = x.rear_contact - x.rear_centre;
    let rear = a_cr + alpha_r.cross(&rp) + omega_r.cross(&(m.rear_contact - m.rear_centre));
    // Front contact: Q - C_F = rF n, n = (e_z - c a)/|e_z - c a|, c = a·e_z, a the axle.
    let c = x.front_axle.z;
    let dc = d_front_axle.z;
    let dm = -(x.front_axle * dc + d_front_axle * c);
    let n = x.front_down;
    let dn = (dm - n * n.dot(&dm)) / x.front_down_norm;
    let rq = x.front_contact - x.front_centre;
    let front = a_cf + alpha_f.cross(&rq) + omega_f.cross(&(dn * geo.rF));
    Acceleration {
        alpha: [alpha_r, alpha_b, alpha_h, alpha_f],
        centres: [a_cr, a_gb, a_gh, a_cf],
        constraints: [rear.x, rear.y, front.x, front.y, front.z],
    }
}
