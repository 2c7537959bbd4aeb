//! The fast path: Kane's equations in the three independent speeds.
//!
//! Used where speed matters (simulation, continuation). With the independent speeds
//! `w = [lean_rate, steer_rate, rear_wheel_rate]`, the rolling constraints give every speed as
//! `u = N(q) w` and every acceleration as `udot = N wdot + udot0`. Projecting the Newton–Euler
//! balances of the four bodies on the partial velocities (columns of `N`) eliminates every
//! interaction force and leaves the 3×3 system
//!
//! `Σ_b [m_b V_bᵀ V_b + Ω_bᵀ I_b Ω_b] wdot = Σ_b V_bᵀ m_b (g - a_b0) + Ω_bᵀ (τ_b - I_b α_b0 - ω_b × I_b ω_b)`,
//!
//! with `V_b`, `Ω_b` the partial linear and angular velocities of body `b` and `a_b0`, `α_b0`
//! its accelerations at `wdot = 0`. It is a third derivation, checked against the other two
//! in the tests; it does not compute contact forces.

use super::{DEPENDENT_SPEEDS, INDEPENDENT_SPEEDS};
use crate::kinematics::coordinate;
use crate::kinematics::{Geometry, Motion, Pose, acceleration, motion};
use crate::linalg::solve3;
use crate::scalar::Real;
use nalgebra::{Matrix3, Vector3};

/// Speeds `u` and accelerations `udot` at configuration `x` (consistent pitch) with
/// independent speeds `w` and torques `[T_phi, T_delta]`. `None` where the default speed
/// partition is singular (pivoting) or the reduced mass matrix is.
pub fn accelerations<T: Real>(
    geo: &Geometry<T>,
    x: &Pose<T>,
    w: [T; 3],
    torques: [T; 2],
) -> Option<([T; 8], [T; 8])> {
    accelerations_in(Partition::REAR_WHEEL, geo, x, w, torques)
}

/// A choice of the three independent speeds (lean and steer rates and one wheel rate); the
/// other five follow from the rolling constraints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Partition {
    /// Indices of the independent speeds (see [`coordinate`]).
    pub independent: [usize; 3],
    /// Indices of the dependent speeds.
    pub dependent: [usize; 5],
}

impl Partition {
    /// The default: lean, steer and rear wheel rates independent.
    pub const REAR_WHEEL: Partition = Partition {
        independent: INDEPENDENT_SPEEDS,
        dependent: DEPENDENT_SPEEDS,
    };
    /// Lean, steer and front wheel rates independent: regular where the rear wheel pivots
    /// about its contact (where [`Partition::REAR_WHEEL`] is singular), singular where the
    /// front wheel does.
    pub const FRONT_WHEEL: Partition = Partition {
        independent: [coordinate::LEAN, coordinate::STEER, coordinate::FRONT_WHEEL],
        dependent: [
            coordinate::X,
            coordinate::Y,
            coordinate::YAW,
            coordinate::PITCH,
            coordinate::REAR_WHEEL,
        ],
    };
}

/// [`accelerations`] with the independent speeds `w` of `partition`.
pub fn accelerations_in<T: Real>(
    partition: Partition,
    geo: &Geometry<T>,
    x: &Pose<T>,
    w: [T; 3],
    torques: [T; 2],
) -> Option<([T; 8], [T; 8])> {
    let zero = [T::zero(); 8];
    let (n, lu) = speed_map(partition, x)?;
    let u: [T; 8] = std::array::from_fn(|k| n[k][0] * w[0] + n[k][1] * w[1] + n[k][2] * w[2]);
    let m = motion(x, &u);
    // Accelerations at wdot = 0: the dependent accelerations cancel the constraint bias.
    let bias = acceleration(geo, x, &m, &u, &zero);
    let mut b0 = [bias.constraints.map(|c| -c)];
    lu.solve_many(&mut b0);
    let [b0] = b0;
    let mut udot0 = zero;
    for (i, &d) in partition.dependent.iter().enumerate() {
        udot0[d] = b0[i];
    }
    // Partial velocities of each body per independent speed: the motion with speeds N[:, r].
    let parts: [Motion<T>; 3] =
        std::array::from_fn(|r| motion(x, &std::array::from_fn(|k| n[k][r])));
    // Accelerations at wdot = 0, the dependent part udot0 included.
    let acc0 = acceleration(geo, x, &m, &u, &udot0);
    // World inertia of the frames; the wheels are axisymmetric, so theirs is
    // `Ixx 1 + (Iyy - Ixx) a aᵀ` with `a` the axle, applied without forming the matrix.
    let frame_inertia = |r: &Matrix3<T>, i: &Matrix3<T>| r * i * r.transpose();
    let inertia_b = frame_inertia(&x.rear_frame, &geo.inertias[1]);
    let inertia_h = frame_inertia(&x.front_frame, &geo.inertias[2]);
    let apply = |b: usize, v: &Vector3<T>| -> Vector3<T> {
        match b {
            1 => inertia_b * v,
            2 => inertia_h * v,
            _ => {
                let (axle, i) = if b == 0 {
                    (x.rear_axle, &geo.inertias[0])
                } else {
                    (x.front_axle, &geo.inertias[3])
                };
                let (ixx, iyy) = (i[(0, 0)], i[(1, 1)]);
                v * ixx + axle * ((iyy - ixx) * axle.dot(v))
            }
        }
    };
    let gravity = Vector3::new(T::zero(), T::zero(), geo.g);
    let applied = super::applied_torques(x, torques);
    let mut mr = [T::zero(); 9];
    let mut fr = [T::zero(); 3];
    for b in 0..4 {
        let mass = geo.masses[b];
        let (a0, al0) = (acc0.centres[b], acc0.alpha[b]);
        let om = m.omega[b];
        let force = (gravity - a0) * mass;
        let moment = applied[b] - apply(b, &al0) - om.cross(&apply(b, &om));
        let iw: [Vector3<T>; 3] = std::array::from_fn(|s| apply(b, &parts[s].omega[b]));
        for r in 0..3 {
            let (v, o) = (parts[r].centres[b], parts[r].omega[b]);
            fr[r] += v.dot(&force) + o.dot(&moment);
            for s in 0..3 {
                mr[r * 3 + s] += v.dot(&parts[s].centres[b]) * mass + o.dot(&iw[s]);
            }
        }
    }
    let wdot = solve3(&mr, &fr)?;
    let udot: [T; 8] = std::array::from_fn(|k| {
        udot0[k] + n[k][0] * wdot[0] + n[k][1] * wdot[1] + n[k][2] * wdot[2]
    });
    Some((u, udot))
}

/// The map `N` (8×3) from independent to all speeds, `u = N w`, and the LU factors of the
/// dependent block of the constraint matrix. `None` at a singular partition.
fn speed_map<T: Real>(partition: Partition, x: &Pose<T>) -> Option<([[T; 3]; 8], Lu5<T>)> {
    let a = constraint_columns(x);
    // Dependent speeds per independent speed: A_d C = -A_i (one LU, three right-hand sides).
    let mut ad = [T::zero(); 25];
    for r in 0..5 {
        for (j, &c) in partition.dependent.iter().enumerate() {
            ad[r * 5 + j] = a[c][r];
        }
    }
    let lu = Lu5::new(ad)?;
    let mut n = [[T::zero(); 3]; 8];
    let mut rhs: [[T; 5]; 3] = std::array::from_fn(|j| a[partition.independent[j]].map(|v| -v));
    lu.solve_many(&mut rhs);
    for (j, &c) in partition.independent.iter().enumerate() {
        n[c][j] = T::one();
        for (i, &d) in partition.dependent.iter().enumerate() {
            n[d][j] = rhs[j][i];
        }
    }
    Some((n, lu))
}

/// All speeds `u` from the independent ones `w` at configuration `x` (the rolling
/// constraints solved through the default partition); `None` where it is singular.
pub fn speeds<T: Real>(x: &Pose<T>, w: [T; 3]) -> Option<[T; 8]> {
    let (n, _) = speed_map(Partition::REAR_WHEEL, x)?;
    Some(std::array::from_fn(|k| {
        n[k][0] * w[0] + n[k][1] * w[1] + n[k][2] * w[2]
    }))
}

/// Columns of the constraint matrix `A(q)` (one per speed), from the rigid-body motion that
/// each speed alone produces: every point turns about the axis of that speed through a point
/// of the chain (P for yaw and lean, the rear wheel centre for pitch, the steer point for
/// steer), or the wheel spins alone.
fn constraint_columns<T: Real>(x: &Pose<T>) -> [[T; 5]; 8] {
    use crate::kinematics::coordinate::*;
    let o = Vector3::<T>::zeros();
    let (p, cr, s, cf, q) = (
        x.rear_contact,
        x.rear_centre,
        x.steer_point,
        x.front_centre,
        x.front_contact,
    );
    // Material velocity of the rear and front wheels at their contacts for a rotation `w`
    // about an axis through `c` applied to the listed bodies.
    let rot = |w: Vector3<T>, c: Vector3<T>, rear: bool, front: bool| -> [T; 5] {
        let vr = if rear { w.cross(&(p - c)) } else { o };
        let vf = if front { w.cross(&(q - c)) } else { o };
        [vr.x, vr.y, vf.x, vf.y, vf.z]
    };
    let spin = |w: Vector3<T>, c: Vector3<T>, at: Vector3<T>, rear: bool| -> [T; 5] {
        let v = w.cross(&(at - c));
        if rear {
            [v.x, v.y, T::zero(), T::zero(), T::zero()]
        } else {
            [T::zero(), T::zero(), v.x, v.y, v.z]
        }
    };
    let mut cols = [[T::zero(); 5]; 8];
    // Translation of the whole bicycle.
    cols[X] = [T::one(), T::zero(), T::one(), T::zero(), T::zero()];
    cols[Y] = [T::zero(), T::one(), T::zero(), T::one(), T::zero()];
    let ez = Vector3::new(T::zero(), T::zero(), T::one());
    cols[YAW] = rot(ez, p, true, true);
    cols[LEAN] = rot(x.lean_axis, p, true, true);
    cols[PITCH] = rot(x.pitch_axis, cr, true, true);
    cols[STEER] = rot(x.steer_axis, s, false, true);
    cols[REAR_WHEEL] = spin(x.rear_axle, cr, p, true);
    cols[FRONT_WHEEL] = spin(x.front_axle, cf, q, false);
    cols
}

/// LU factors of a 5×5 matrix with partial pivoting, for several right-hand sides.
struct Lu5<T: Real> {
    lu: [T; 25],
    perm: [usize; 5],
}

impl<T: Real> Lu5<T> {
    fn new(mut a: [T; 25]) -> Option<Self> {
        use crate::scalar::re;
        let scale = a.iter().map(|x| re(*x).abs()).fold(0.0, f64::max);
        let mut perm = [0, 1, 2, 3, 4];
        for col in 0..5 {
            let (p, best) = (col..5)
                .map(|r| (r, re(a[r * 5 + col]).abs()))
                .fold((col, -1.0), |b, x| if x.1 > b.1 { x } else { b });
            if best.is_nan() || best <= 1e-14 * scale {
                return None;
            }
            if p != col {
                for j in 0..5 {
                    a.swap(col * 5 + j, p * 5 + j);
                }
                perm.swap(col, p);
            }
            let inv = a[col * 5 + col].recip();
            for r in col + 1..5 {
                let f = a[r * 5 + col] * inv;
                a[r * 5 + col] = f;
                for j in col + 1..5 {
                    let v = a[col * 5 + j];
                    a[r * 5 + j] -= f * v;
                }
            }
        }
        Some(Lu5 { lu: a, perm })
    }

    /// Solve for several right-hand sides at once.
    fn solve_many<const K: usize>(&self, b: &mut [[T; 5]; K]) {
        for rhs in b.iter_mut() {
            *rhs = std::array::from_fn(|i| rhs[self.perm[i]]);
        }
        for i in 0..5 {
            for j in 0..i {
                let l = self.lu[i * 5 + j];
                for rhs in b.iter_mut() {
                    let v = rhs[j];
                    rhs[i] -= l * v;
                }
            }
        }
        for i in (0..5).rev() {
            for j in i + 1..5 {
                let u = self.lu[i * 5 + j];
                for rhs in b.iter_mut() {
                    let v = rhs[j];
                    rhs[i] -= u * v;
                }
            }
            let d = self.lu[i * 5 + i].recip();
            for rhs in b.iter_mut() {
                rhs[i] *= d;
            }
        }
    }
}
