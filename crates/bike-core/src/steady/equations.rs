//! The inverse dynamics of steady turns (the reasoning is in the steady module docs and
//! `docs/conventions.md`).
//!
//! In a steady circular motion lean, steer and pitch are constant and every speed is the
//! speed scale `s` times the null vector `n(lean, steer)` of the rolling constraints with zero
//! lean, steer and pitch rates (the rear contact velocity then turns with the yaw rate, which
//! gives the only accelerations: `x'' = -yaw' y'`, `y'' = yaw' x'`). All inertial forces are
//! therefore `s²` times a function of the configuration, and gravity forces `g` times
//! another, so the lean and steer torques that hold the motion are
//!
//! `T_phi = s² a_phi + g b_phi`,  `T_delta = s² a_delta + g b_delta`.
//!
//! They are found here by the principle of virtual power: the inertial and gravity forces of
//! the four bodies projected on a virtual motion `v` allowed by the constraints must balance
//! the power of the torques, `T_phi v_lean + T_delta v_steer`. Virtual motions with unit lean
//! rate and with unit steer rate give the two torques; the motion `n` itself (zero lean and
//! steer rates) gives the propulsion equation, which holds identically (no force can do work
//! on a motion whose energy is constant): it is returned as a check.
//!
//! `n` is the generalized cross product of the four horizontal rolling constraints in the five
//! steady speeds `[x', y', yaw', rear_wheel', front_wheel']`, scaled to lengths (yaw rate by
//! the wheelbase, wheel rates by their radii) and normalized; being polynomial in the
//! constraint matrix before normalization it is smooth and has no sign ambiguity, and it stays
//! regular where the rear (or the front) wheel pivots about its contact.
//!
//! Everything is generic over [`Real`], so Newton's method and the stability analysis get
//! exact derivatives from dual numbers.

use crate::kinematics::coordinate::*;
use crate::kinematics::{Geometry, Motion, Pose, acceleration, constraint_matrix, motion, pose};
use crate::numerics::linalg::solve_in_place;
use crate::scalar::{Real, re};
use nalgebra::Vector3;

/// The five speeds of a steady turn.
pub(crate) const STEADY_SPEEDS: [usize; 5] = [X, Y, YAW, REAR_WHEEL, FRONT_WHEEL];

/// The torque coefficients of the steady turns at one lean and steer.
#[derive(Debug, Clone, Copy)]
pub struct Coefficients<T: Real> {
    /// Pitch from the holonomic constraint, rad.
    pub pitch: T,
    /// Speeds of the steady motion per unit speed scale `s` (order of
    /// [`coordinate`](crate::kinematics::coordinate)); `u = s n`. With the yaw rate scaled by
    /// the wheelbase and the wheel rates by their radii, `n` has unit length.
    pub n: [T; 8],
    /// `[a_phi, a_delta]`: lean and steer torques per unit `s²` without gravity, kg.
    pub a: [T; 2],
    /// `[b_phi, b_delta]`: lean and steer torques per unit `g` without motion, kg m.
    pub b: [T; 2],
    /// Generalized force along `n` itself, `[per s², per g]`; identically zero (the
    /// propulsion equation of a steady turn holds by itself).
    pub propulsion: [T; 2],
}

impl<T: Real> Coefficients<T> {
    /// The torques `[T_phi, T_delta]` (N m) at speed-scale squared `s2` (m²/s²) and gravity
    /// `g` (m/s²).
    pub fn torques(&self, s2: T, g: T) -> [T; 2] {
        [
            s2 * self.a[0] + g * self.b[0],
            s2 * self.a[1] + g * self.b[1],
        ]
    }

    /// `a_phi b_delta - a_delta b_phi`: zero where a hands-free steady turn exists at some
    /// speed (real or imaginary).
    pub fn hands_free_determinant(&self) -> T {
        self.a[0] * self.b[1] - self.a[1] * self.b[0]
    }

    /// The speed-scale squared `s²` (m²/s²) of the hands-free turn at this configuration,
    /// `-g (a·b)/(a·a)` (exact where [`Self::hands_free_determinant`] vanishes).
    pub fn hands_free_s2(&self, g: T) -> T {
        -(g * (self.a[0] * self.b[0] + self.a[1] * self.b[1]))
            / (self.a[0] * self.a[0] + self.a[1] * self.a[1])
    }
}

/// Length scales of the speeds (so that scaled speeds are all m/s): 1 for translations and
/// the frame angles, the wheelbase for yaw, the wheel radii for the wheels.
fn lengths<T: Real>(geo: &Geometry<T>) -> [T; 8] {
    let one = T::one();
    let mut l = [one; 8];
    l[YAW] = geo.front_centre.x;
    l[REAR_WHEEL] = geo.rR;
    l[FRONT_WHEEL] = geo.rF;
    l
}

fn det3<T: Real>(m: [[T; 3]; 3]) -> T {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

fn det4<T: Real>(m: [[T; 4]; 4]) -> T {
    let minor = |skip: usize| -> [[T; 3]; 3] {
        std::array::from_fn(|i| {
            let cols: [usize; 3] = std::array::from_fn(|j| if j < skip { j } else { j + 1 });
            std::array::from_fn(|j| m[i + 1][cols[j]])
        })
    };
    (0..4).fold(T::zero(), |acc, k| {
        let term = m[0][k] * det3(minor(k));
        if k % 2 == 0 { acc + term } else { acc - term }
    })
}

/// Pose at yaw, position and wheel angles zero.
pub(crate) fn steady_pose<T: Real>(geo: &Geometry<T>, lean: T, pitch: T, steer: T) -> Pose<T> {
    let z = T::zero();
    let mut q = [z; 8];
    q[LEAN] = lean;
    q[PITCH] = pitch;
    q[STEER] = steer;
    pose(geo, &q)
}

/// The unit null vector `n` (scaled speeds) of the steady rolling constraints at pose `x`,
/// returned in physical speeds. `None` where the constraints lose rank.
pub(crate) fn steady_speeds<T: Real>(geo: &Geometry<T>, x: &Pose<T>) -> Option<[T; 8]> {
    let a = constraint_matrix(x);
    let l = lengths(geo);
    // Rows: rear x, rear y, front x, front y (the front z row vanishes for these speeds).
    let m: [[T; 5]; 4] = std::array::from_fn(|r| {
        std::array::from_fn(|j| a[r][STEADY_SPEEDS[j]] / l[STEADY_SPEEDS[j]])
    });
    let n: [T; 5] = std::array::from_fn(|k| {
        let sub: [[T; 4]; 4] =
            std::array::from_fn(|r| std::array::from_fn(|j| m[r][if j < k { j } else { j + 1 }]));
        let d = det4(sub);
        if k % 2 == 0 { d } else { -d }
    });
    let norm = n.iter().fold(T::zero(), |s, v| s + *v * *v).sqrt();
    if !re(norm).is_finite() || re(norm) <= 0.0 {
        return None;
    }
    let mut u = [T::zero(); 8];
    for (j, &c) in STEADY_SPEEDS.iter().enumerate() {
        u[c] = n[j] / norm / l[c];
    }
    Some(u)
}

/// The constraint-consistent virtual motion with unit rate of coordinate `c` (lean or steer)
/// and the smallest (scaled) other speeds.
fn unit_motion<T: Real>(geo: &Geometry<T>, x: &Pose<T>, c: usize) -> Option<[T; 8]> {
    const OTHERS: [usize; 6] = [X, Y, YAW, PITCH, REAR_WHEEL, FRONT_WHEEL];
    let a = constraint_matrix(x);
    let l = lengths(geo);
    // Minimum-norm solution of A_o v_o = -A_c: v_o = A_oᵀ (A_o A_oᵀ)⁻¹ (-A_c).
    let ao: [[T; 6]; 5] =
        std::array::from_fn(|r| std::array::from_fn(|j| a[r][OTHERS[j]] / l[OTHERS[j]]));
    let mut gram = vec![T::zero(); 25];
    for i in 0..5 {
        for k in 0..5 {
            gram[i * 5 + k] = (0..6).fold(T::zero(), |s, j| s + ao[i][j] * ao[k][j]);
        }
    }
    let mut y: Vec<T> = (0..5).map(|r| -a[r][c]).collect();
    solve_in_place(&mut gram, &mut y, 5)?;
    let mut v = [T::zero(); 8];
    v[c] = T::one();
    for (j, &o) in OTHERS.iter().enumerate() {
        v[o] = (0..5).fold(T::zero(), |s, i| s + ao[i][j] * y[i]) / l[o];
    }
    Some(v)
}

/// Inertia of body `b` (world axes) applied to `v`.
fn inertia_times<T: Real>(geo: &Geometry<T>, x: &Pose<T>, b: usize, v: &Vector3<T>) -> Vector3<T> {
    match b {
        1 | 2 => {
            let r = if b == 1 {
                &x.rear_frame
            } else {
                &x.front_frame
            };
            r * (geo.inertias[b] * (r.transpose() * v))
        }
        _ => {
            // Axisymmetric wheels: `Ixx 1 + (Iyy - Ixx) a aᵀ` with `a` the axle.
            let axle = if b == 0 { x.rear_axle } else { x.front_axle };
            let (ixx, iyy) = (geo.inertias[b][(0, 0)], geo.inertias[b][(1, 1)]);
            v * ixx + axle * ((iyy - ixx) * axle.dot(v))
        }
    }
}

/// Generalized inertial force (per unit `s²`) and gravity force (per unit `g`) along the
/// virtual motion `part`, for the steady motion `m` with accelerations `acc`.
fn generalized_forces<T: Real>(
    geo: &Geometry<T>,
    x: &Pose<T>,
    m: &Motion<T>,
    acc: &crate::kinematics::Acceleration<T>,
    part: &Motion<T>,
) -> [T; 2] {
    let mut inertial = T::zero();
    let mut gravity = T::zero();
    for b in 0..4 {
        let mass = geo.masses[b];
        let om = m.omega[b];
        let moment =
            inertia_times(geo, x, b, &acc.alpha[b]) + om.cross(&inertia_times(geo, x, b, &om));
        inertial -= part.centres[b].dot(&acc.centres[b]) * mass + part.omega[b].dot(&moment);
        // Gravity along +z (z down).
        gravity += part.centres[b].z * mass;
    }
    [inertial, gravity]
}

/// The torque coefficients at `lean`, `steer` (rad) with the given pitch (rad) that satisfies
/// the holonomic constraint. `None` where the constraints lose rank.
pub fn coefficients_at<T: Real>(
    geo: &Geometry<T>,
    lean: T,
    steer: T,
    pitch: T,
) -> Option<Coefficients<T>> {
    let x = steady_pose(geo, lean, pitch, steer);
    let n = steady_speeds(geo, &x)?;
    let mut ndot = [T::zero(); 8];
    ndot[X] = -(n[YAW] * n[Y]);
    ndot[Y] = n[YAW] * n[X];
    let m = motion(&x, &n);
    let acc = acceleration(geo, &x, &m, &n, &ndot);
    let v_lean = unit_motion(geo, &x, LEAN)?;
    let v_steer = unit_motion(geo, &x, STEER)?;
    let f_lean = generalized_forces(geo, &x, &m, &acc, &motion(&x, &v_lean));
    let f_steer = generalized_forces(geo, &x, &m, &acc, &motion(&x, &v_steer));
    let propulsion = generalized_forces(geo, &x, &m, &acc, &m);
    // Balance: T_phi + s² F_inertial + g F_gravity = 0 along the unit lean motion.
    Some(Coefficients {
        pitch,
        n,
        a: [-f_lean[0], -f_steer[0]],
        b: [-f_lean[1], -f_steer[1]],
        propulsion,
    })
}

/// [`coefficients_at`] with the pitch solved from the holonomic constraint (branch nearest
/// `pitch_guess`).
pub fn coefficients<T: Real>(
    geo: &Geometry<T>,
    lean: T,
    steer: T,
    pitch_guess: f64,
) -> Result<Coefficients<T>, crate::error::StateError> {
    let pitch = crate::kinematics::pitch(geo, lean, steer, pitch_guess)?;
    coefficients_at(geo, lean, steer, pitch).ok_or(crate::error::StateError::NoContact {
        lean: re(lean),
        steer: re(steer),
        reason: "the rolling constraints lose rank (a wheel lies flat)",
    })
}

/// The scalar whose zero set holds every hands-free steady turn:
/// `(a_phi b_delta - a_delta b_phi) / sin(steer)`. The division removes the trivial zeros of
/// straight running with the front wheel in the frame's plane (`steer = 0` or `pi`, where
/// every inertial torque vanishes), which would otherwise fill two whole lines of the torus.
pub fn hands_free_function<T: Real>(c: &Coefficients<T>, steer: T) -> T {
    c.hands_free_determinant() / steer.sin()
}
