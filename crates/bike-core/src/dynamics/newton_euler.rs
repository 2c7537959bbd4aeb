//! Newton–Euler equations of motion with contact forces (Basu-Mandal, Chatterjee &
//! Papadopoulos 2007, §5).
//!
//! Momentum and angular momentum balances of the four bodies (rear wheel R, rear frame B,
//! front frame H, front wheel F) with unknown interaction forces: ground contact forces at P
//! and Q (3 each), hub forces (3 each) and hub torques normal to the axles (2 each) between
//! the wheels and their frames, and the steer-joint force (3) and torque normal to the steer
//! axis (2). Together with the accelerations `udot` (8) and the five acceleration-level rolling
//! constraints these form one dense 29×29 linear system, solved by Gaussian elimination.
//! Body accelerations come from the rigid-body acceleration relations of
//! [`crate::kinematics::acceleration`].

use crate::kinematics::{Geometry, Pose, acceleration, body, constraint_matrix, motion, skew};
use crate::linalg::solve_in_place;
use crate::scalar::Real;
use nalgebra::{Matrix3, Vector3};

/// Number of unknowns: 8 accelerations, 6 contact forces, 15 joint force and torque
/// components.
const N: usize = 29;

/// Accelerations `udot` and the contact forces on the rear and front wheels (from the
/// ground, inertial axes, N) at state `(q, u)` with lean torque `torques[0]` (on the rear
/// frame about the lean axis) and steer torque `torques[1]` (on the front frame about the
/// steer axis, reaction on the rear frame). `None` when the system is singular.
pub fn accelerations<T: Real>(
    geo: &Geometry<T>,
    x: &Pose<T>,
    u: &[T; 8],
    torques: [T; 2],
) -> Option<([T; 8], [Vector3<T>; 2])> {
    let zero = [T::zero(); 8];
    let m = motion(x, u);
    // Affine in udot: the bias (udot = 0) and, per speed, the velocity Jacobian columns.
    let bias = acceleration(geo, x, &m, u, &zero);
    let columns: Vec<_> = (0..8)
        .map(|k| {
            let mut e = zero;
            e[k] = T::one();
            motion(x, &e)
        })
        .collect();
    let a = constraint_matrix(x);
    let orient = [x.rear_frame, x.rear_frame, x.front_frame, x.front_frame];
    let inertia: Vec<Matrix3<T>> = (0..4)
        .map(|i| orient[i] * geo.inertias[i] * orient[i].transpose())
        .collect();

    let mut lhs = vec![T::zero(); N * N];
    let mut rhs = vec![T::zero(); N];
    // Column offsets of the force unknowns.
    const FP: usize = 8; // ground on rear wheel
    const FQ: usize = 11; // ground on front wheel
    const F1: usize = 14; // rear wheel on rear frame, at the rear hub
    const T1: usize = 17; // (2) rear wheel on rear frame, normal to the axle
    const F2: usize = 19; // front frame on rear frame, at the steer point
    const T2: usize = 22; // (2) front frame on rear frame, normal to the steer axis
    const F3: usize = 24; // front wheel on front frame, at the front hub
    const T3: usize = 27; // (2) front wheel on front frame, normal to the axle
    let t1_axes = [
        x.rear_frame.column(0).into_owned(),
        x.rear_frame.column(2).into_owned(),
    ];
    let t2_axes = {
        let e1 = x.rear_axle;
        [e1, x.steer_axis.cross(&e1)]
    };
    let t3_axes = [
        x.front_frame.column(0).into_owned(),
        x.front_frame.column(2).into_owned(),
    ];

    let mut put3 = |row: usize, col: usize, m3: &Matrix3<T>, sign: T| {
        for i in 0..3 {
            for j in 0..3 {
                lhs[(row + i) * N + col + j] += m3[(i, j)] * sign;
            }
        }
    };
    let ident = Matrix3::<T>::identity();
    let one = T::one();
    let minus = -T::one();
    // Linear momentum rows 0..12 (R, B, H, F), angular rows 12..24.
    let lin = |b: usize| 3 * b;
    let ang = |b: usize| 12 + 3 * b;
    // Force couplings. R: -F1 + FP ; B: +F1 + F2 ; H: -F2 + F3 ; F: -F3 + FQ.
    put3(lin(body::R), FP, &ident, minus);
    put3(lin(body::R), F1, &ident, one);
    put3(lin(body::B), F1, &ident, minus);
    put3(lin(body::B), F2, &ident, minus);
    put3(lin(body::H), F2, &ident, one);
    put3(lin(body::H), F3, &ident, minus);
    put3(lin(body::F), F3, &ident, one);
    put3(lin(body::F), FQ, &ident, minus);
    // Moments about each mass centre (written as "inertial terms - moments = 0").
    let gb = x.rear_frame_centre;
    let gh = x.front_frame_centre;
    put3(
        ang(body::R),
        FP,
        &skew(&(x.rear_contact - x.rear_centre)),
        minus,
    );
    put3(ang(body::B), F1, &skew(&(x.rear_centre - gb)), minus);
    put3(ang(body::B), F2, &skew(&(x.steer_point - gb)), minus);
    put3(ang(body::H), F2, &skew(&(x.steer_point - gh)), one);
    put3(ang(body::H), F3, &skew(&(x.front_centre - gh)), minus);
    put3(
        ang(body::F),
        FQ,
        &skew(&(x.front_contact - x.front_centre)),
        minus,
    );
    for (k, axis) in t1_axes.iter().enumerate() {
        for i in 0..3 {
            lhs[(ang(body::R) + i) * N + T1 + k] += axis[i];
            lhs[(ang(body::B) + i) * N + T1 + k] -= axis[i];
        }
    }
    for (k, axis) in t2_axes.iter().enumerate() {
        for i in 0..3 {
            lhs[(ang(body::B) + i) * N + T2 + k] -= axis[i];
            lhs[(ang(body::H) + i) * N + T2 + k] += axis[i];
        }
    }
    for (k, axis) in t3_axes.iter().enumerate() {
        for i in 0..3 {
            lhs[(ang(body::H) + i) * N + T3 + k] -= axis[i];
            lhs[(ang(body::F) + i) * N + T3 + k] += axis[i];
        }
    }
    // Inertial terms: m (J udot + b) and I (Jw udot + bw) + ω × I ω.
    for b in 0..4 {
        let mass = geo.masses[b];
        for (k, col) in columns.iter().enumerate() {
            let jv = col.centres[b] * mass;
            let jw = inertia[b] * col.omega[b];
            for i in 0..3 {
                lhs[(lin(b) + i) * N + k] += jv[i];
                lhs[(ang(b) + i) * N + k] += jw[i];
            }
        }
        let w = m.omega[b];
        let gravity = Vector3::new(T::zero(), T::zero(), geo.g * mass);
        let lin_rhs = gravity - bias.centres[b] * mass;
        let ang_rhs = -(inertia[b] * bias.alpha[b] + w.cross(&(inertia[b] * w)));
        for i in 0..3 {
            rhs[lin(b) + i] += lin_rhs[i];
            rhs[ang(b) + i] += ang_rhs[i];
        }
    }
    // Applied torques: lean torque on B about the lean axis; steer torque on H, reaction on B.
    let lean_torque = x.lean_axis * torques[0];
    let steer_torque = x.steer_axis * torques[1];
    for i in 0..3 {
        rhs[ang(body::B) + i] += lean_torque[i] - steer_torque[i];
        rhs[ang(body::H) + i] += steer_torque[i];
    }
    // Rolling constraints at acceleration level: A udot = -bias.
    for r in 0..5 {
        for k in 0..8 {
            lhs[(24 + r) * N + k] = a[r][k];
        }
        rhs[24 + r] = -bias.constraints[r];
    }
    solve_in_place(&mut lhs, &mut rhs, N)?;
    let udot = std::array::from_fn(|k| rhs[k]);
    let rear = Vector3::new(rhs[FP], rhs[FP + 1], rhs[FP + 2]);
    let front = Vector3::new(rhs[FQ], rhs[FQ + 1], rhs[FQ + 2]);
    Some((udot, [rear, front]))
}
