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
//! in the tests. The contact forces follow from its accelerations in closed form
//! ([`accelerations_and_contact_forces`]), from the momentum balances of the whole bicycle
//! and of the front wheel about its axle.

use super::{DEPENDENT_SPEEDS, INDEPENDENT_SPEEDS};
use crate::error::{BikeError, StateError};
use crate::kinematics::coordinate;
use crate::kinematics::{Geometry, Motion, Pose, acceleration, motion};
use crate::numerics::linalg::solve3;
use crate::scalar::{Real, re};
use nalgebra::{Matrix3, Vector3};

/// Binds `$c`, the configuration part of Kane's equations at pose `$x` as a
/// [`ConfigurationRef`] to locals of the caller, so that the fast path keeps the parts where
/// it computes them (moving them into a [`Configuration`] cost the simulation a copy of 2 kB
/// per evaluation, and a closure over them a few per cent). Returns `None` from the caller
/// where the partition is singular.
macro_rules! configuration_ref {
    ($c:ident, $partition:expr, $geo:expr, $x:expr) => {
        let (n, lu) = speed_map($partition, $x)?;
        let parts = partial_velocities($x, &n);
        let inertia = WorldInertia::new($geo, $x);
        let mass = mass_matrix($geo, &parts, &inertia);
        let $c = ConfigurationRef {
            partition: $partition,
            n: &n,
            lu: &lu,
            parts: &parts,
            inertia: &inertia,
            mass: &mass,
        };
    };
}

/// Speeds `u` and accelerations `udot` at configuration `x` (consistent pitch) with
/// independent speeds `w` and torques `[T_phi, T_delta]`. `None` where the default speed
/// partition is singular (pivoting) or the reduced mass matrix is.
pub fn accelerations<T: Real>(
    geo: &Geometry<T>,
    x: &Pose<T>,
    w: [T; 3],
    torques: [T; 3],
) -> Option<([T; 8], [T; 8])> {
    accelerations_in(Partition::REAR_WHEEL, geo, x, w, torques)
}

/// A choice of the three independent speeds (lean and steer rates and one wheel rate); the
/// other five follow from the rolling constraints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Partition {
    /// Indices of the independent speeds (see [`coordinate`]).
    independent: [usize; 3],
    /// Indices of the dependent speeds: always x and y first (the structure
    /// [`DependentBlock`] uses), then three of yaw, pitch and the wheels.
    dependent: [usize; 5],
}

impl Partition {
    /// Indices of the independent speeds (see [`coordinate`]).
    pub fn independent(&self) -> [usize; 3] {
        self.independent
    }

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
#[inline(always)]
pub fn accelerations_in<T: Real>(
    partition: Partition,
    geo: &Geometry<T>,
    x: &Pose<T>,
    w: [T; 3],
    torques: [T; 3],
) -> Option<([T; 8], [T; 8])> {
    configuration_ref!(c, partition, geo, x);
    let s = c.solve(geo, x, w, torques)?;
    Some((s.u, s.udot))
}

/// The forces of the ground on the wheels, `[rear at P, front at Q]` (N, inertial axes, z
/// down).
pub type WheelForces<T> = [Vector3<T>; 2];

/// Speeds, accelerations and the forces of the ground on the wheels `[rear at P, front at
/// Q]` (N, inertial axes, z down), the forces from the accelerations in closed form
/// ([`contact_forces`]), the bodies' accelerations assembled from what the fast path already
/// has (the accelerations at `wdot = 0` and the partial velocities).
#[inline(always)]
pub fn accelerations_and_contact_forces<T: Real>(
    geo: &Geometry<T>,
    x: &Pose<T>,
    w: [T; 3],
    torques: [T; 3],
) -> Option<([T; 8], [T; 8], WheelForces<T>)> {
    configuration_ref!(c, Partition::REAR_WHEEL, geo, x);
    let s = c.solve(geo, x, w, torques)?;
    let mut acc = s.acc0;
    for b in 0..4 {
        for r in 0..3 {
            acc.centres[b] += c.parts[r].centres[b] * s.wdot[r];
            acc.alpha[b] += c.parts[r].omega[b] * s.wdot[r];
        }
    }
    let forces = balance(geo, x, &s.m, &acc, c.inertia, torques);
    Some((s.u, s.udot, forces))
}

/// The forces of the ground on the wheels `[rear at P, front at Q]` (N, inertial axes, z
/// down) at configuration `x` with speeds `u` and accelerations `udot` (any that satisfy
/// the constraints: Kane's, Newton–Euler's or Lagrange's), in closed form.
///
/// With every body's acceleration known, the momentum balance of the whole bicycle gives the
/// sum of the two forces, `F_P + F_Q = Σ_b m_b (a_b - g)`, and its moment balance about P
/// gives `(Q - P) × F_Q = Σ_b [(c_b - P) × m_b (a_b - g) + I_b α_b + ω_b × I_b ω_b] - Σ_b τ_b`
/// (the steer torque is internal and cancels; the lean torque acts on the ground). That fixes
/// `F_Q` but for its component along `Q - P`, which the front wheel's moment balance about
/// its axle supplies: the hub transmits no moment about the axle, so `((Q - c_F) × F_Q)·a_F`
/// is the axle component of `I_F α_F + ω_F × I_F ω_F`. Checked against the Newton–Euler
/// formulation, which solves for the forces together with the accelerations, in the tests.
pub fn contact_forces<T: Real>(
    geo: &Geometry<T>,
    x: &Pose<T>,
    u: &[T; 8],
    udot: &[T; 8],
    torques: [T; 3],
) -> WheelForces<T> {
    let m = motion(x, u);
    let acc = acceleration(geo, x, &m, u, udot);
    balance(geo, x, &m, &acc, &WorldInertia::new(geo, x), torques)
}

/// [`contact_forces`] from the bodies' motion and accelerations.
#[inline(always)]
fn balance<T: Real>(
    geo: &Geometry<T>,
    x: &Pose<T>,
    m: &Motion<T>,
    acc: &crate::kinematics::Acceleration<T>,
    inertia: &WorldInertia<T>,
    torques: [T; 3],
) -> WheelForces<T> {
    let gravity = Vector3::new(T::zero(), T::zero(), geo.g);
    let centres = [
        x.rear_centre,
        x.rear_frame_centre,
        x.front_frame_centre,
        x.front_centre,
    ];
    let applied = super::applied_torques(x, torques);
    let (p, q) = (x.rear_contact, x.front_contact);
    let mut total = Vector3::zeros();
    let mut moment = Vector3::zeros();
    let mut front_wheel_moment = Vector3::zeros();
    for b in 0..4 {
        let net = (acc.centres[b] - gravity) * geo.masses[b];
        let om = m.omega[b];
        let spin = inertia.apply(b, &acc.alpha[b]) + om.cross(&inertia.apply(b, &om));
        total += net;
        moment += (centres[b] - p).cross(&net) + spin - applied[b];
        if b == 3 {
            front_wheel_moment = spin - applied[b];
        }
    }
    let d = q - p;
    let across = moment.cross(&d) / d.dot(&d);
    let radius = q - x.front_centre;
    let axle = x.front_axle;
    let along = (front_wheel_moment.dot(&axle) - radius.cross(&across).dot(&axle))
        / radius.cross(&d).dot(&axle);
    let front = across + d * along;
    [total - front, front]
}

/// What the fast path computes at one state beyond the configuration, kept for the contact
/// forces.
struct Solution<T: Real> {
    u: [T; 8],
    udot: [T; 8],
    wdot: [T; 3],
    m: Motion<T>,
    acc0: crate::kinematics::Acceleration<T>,
}

/// What Kane's equations need of a configuration alone, before any speed: the speed map
/// `N` (`u = N w`) with the factored dependent block of the constraints, the partial
/// velocities (the motion of each body per independent speed), the world inertias and the
/// generalized mass matrix `M_rs = Σ_b m_b v_r·v_s + ω_r·(I_b ω_s)`.
///
/// The accelerations are computed from it and the speeds and torques
/// ([`accelerations`](Self::accelerations)). Where only speeds and torques vary (the
/// derivatives along them), it can be computed once in `f64` and [lifted](Self::lift) to
/// the dual numbers: its own derivatives along those directions are zero.
#[derive(Debug, Clone, Copy)]
pub struct Configuration<T: Real> {
    partition: Partition,
    n: [[T; 3]; 8],
    lu: DependentBlock<T>,
    parts: [Motion<T>; 3],
    inertia: WorldInertia<T>,
    mass: [T; 9],
}

impl<T: Real> Configuration<T> {
    /// The configuration part at pose `x` (consistent pitch) for the independent speeds of
    /// `partition`; `None` where the partition is singular.
    pub fn new(partition: Partition, geo: &Geometry<T>, x: &Pose<T>) -> Option<Self> {
        let (n, lu) = speed_map(partition, x)?;
        let parts = partial_velocities(x, &n);
        let inertia = WorldInertia::new(geo, x);
        let mass = mass_matrix(geo, &parts, &inertia);
        Some(Configuration {
            partition,
            n,
            lu,
            parts,
            inertia,
            mass,
        })
    }

    /// The pose and the configuration part at yaw and position `[x, y, yaw]` (m, rad), lean
    /// `lean` and steer `steer` (rad), for [`Partition::REAR_WHEEL`]: the pitch from the
    /// holonomic constraint ([`crate::kinematics::pitch`], Newton from `pitch_guess`, rad),
    /// wheel angles zero (nothing depends on them). Errors where there is no contact or the
    /// partition is singular.
    pub fn rear_wheel(
        geo: &Geometry<T>,
        position: [T; 3],
        lean: T,
        steer: T,
        pitch_guess: f64,
    ) -> Result<(Pose<T>, Self), BikeError> {
        let zero = T::zero();
        let theta = crate::kinematics::pitch(geo, lean, steer, pitch_guess)?;
        let [x, y, yaw] = position;
        let q = [x, y, yaw, lean, theta, steer, zero, zero];
        let p = crate::kinematics::pose(geo, &q);
        let c = Configuration::new(Partition::REAR_WHEEL, geo, &p).ok_or(
            StateError::SingularPartition {
                lean: re(lean),
                steer: re(steer),
                pitch: re(theta),
            },
        )?;
        Ok((p, c))
    }

    /// The generalized mass matrix `M_rs` of the independent speeds (row-major 3×3, kg m²
    /// and kg m as the speeds' units give): the kinetic energy is `½ wᵀ M w`.
    pub fn mass_matrix(&self) -> &[T; 9] {
        &self.mass
    }

    /// The same in the scalar type `U` (each number mapped by `lift`).
    pub fn lift<U: Real>(&self, lift: impl Fn(T) -> U + Copy) -> Configuration<U> {
        let motion = |m: &Motion<T>| Motion {
            lean_frame: m.lean_frame.map(lift),
            omega: m.omega.map(|v| v.map(lift)),
            rear_contact: m.rear_contact.map(lift),
            rear_centre: m.rear_centre.map(lift),
            steer_point: m.steer_point.map(lift),
            centres: m.centres.map(|v| v.map(lift)),
        };
        Configuration {
            partition: self.partition,
            n: self.n.map(|row| row.map(lift)),
            lu: DependentBlock {
                lu: self.lu.lu.map(lift),
                perm: self.lu.perm,
                rear: self.lu.rear.map(|row| row.map(lift)),
            },
            parts: [
                motion(&self.parts[0]),
                motion(&self.parts[1]),
                motion(&self.parts[2]),
            ],
            inertia: WorldInertia {
                frames: self.inertia.frames.map(|f| f.map(lift)),
                axles: self.inertia.axles.map(|a| a.map(lift)),
                wheels: self.inertia.wheels.map(|(a, b)| (lift(a), lift(b))),
            },
            mass: self.mass.map(lift),
        }
    }

    /// Speeds `u` and accelerations `udot` with independent speeds `w` and torques
    /// `[T_phi, T_delta, T_d]` at this configuration of pose `x` (the one it was made at, in
    /// the same scalar type); `None` where the generalized mass matrix is singular.
    pub fn accelerations(
        &self,
        geo: &Geometry<T>,
        x: &Pose<T>,
        w: [T; 3],
        torques: [T; 3],
    ) -> Option<([T; 8], [T; 8])> {
        let c = ConfigurationRef {
            partition: self.partition,
            n: &self.n,
            lu: &self.lu,
            parts: &self.parts,
            inertia: &self.inertia,
            mass: &self.mass,
        };
        let s = c.solve(geo, x, w, torques)?;
        Some((s.u, s.udot))
    }
}

/// A [`Configuration`] by reference (see `configuration_ref!`).
#[derive(Clone, Copy)]
struct ConfigurationRef<'a, T: Real> {
    partition: Partition,
    n: &'a [[T; 3]; 8],
    lu: &'a DependentBlock<T>,
    parts: &'a [Motion<T>; 3],
    inertia: &'a WorldInertia<T>,
    mass: &'a [T; 9],
}

impl<T: Real> ConfigurationRef<'_, T> {
    /// The speed part of Kane's equations: speeds, accelerations at `wdot = 0`, the
    /// generalized forces and the solve for `wdot`.
    #[inline(always)]
    fn solve(
        &self,
        geo: &Geometry<T>,
        x: &Pose<T>,
        w: [T; 3],
        torques: [T; 3],
    ) -> Option<Solution<T>> {
        let (n, partition, parts) = (self.n, self.partition, self.parts);
        let zero = [T::zero(); 8];
        let u: [T; 8] = std::array::from_fn(|k| n[k][0] * w[0] + n[k][1] * w[1] + n[k][2] * w[2]);
        let m = motion(x, &u);
        // Accelerations at wdot = 0: the dependent accelerations cancel the constraint bias.
        let bias = acceleration(geo, x, &m, &u, &zero);
        let b0 = self.lu.solve(bias.constraints.map(|c| -c));
        let mut udot0 = zero;
        for (i, &d) in partition.dependent.iter().enumerate() {
            udot0[d] = b0[i];
        }
        // Accelerations at wdot = 0, the dependent part udot0 included: the accelerations
        // are affine in udot with the partial velocities as coefficients, so the udot0 part
        // is the motion with speeds udot0.
        let acc0 = {
            let extra = motion(x, &udot0);
            let mut a = bias;
            for b in 0..4 {
                a.centres[b] += extra.centres[b];
                a.alpha[b] += extra.omega[b];
            }
            a
        };
        let gravity = Vector3::new(T::zero(), T::zero(), geo.g);
        let applied = super::applied_torques(x, torques);
        let mut fr = [T::zero(); 3];
        let terms = BodyTerms {
            geo,
            acc0: &acc0,
            omega: &m.omega,
            parts,
            inertia: self.inertia,
            applied: &applied,
            gravity,
        };
        terms.add::<0>(&mut fr);
        terms.add::<1>(&mut fr);
        terms.add::<2>(&mut fr);
        terms.add::<3>(&mut fr);
        let wdot = solve3(self.mass, &fr)?;
        let udot: [T; 8] = std::array::from_fn(|k| {
            udot0[k] + n[k][0] * wdot[0] + n[k][1] * wdot[1] + n[k][2] * wdot[2]
        });
        Some(Solution {
            u,
            udot,
            wdot,
            m,
            acc0,
        })
    }
}

/// The partial velocities: the motion of every body with the speeds `N[:, r]`, for each
/// independent speed `r`.
#[inline(always)]
fn partial_velocities<T: Real>(x: &Pose<T>, n: &[[T; 3]; 8]) -> [Motion<T>; 3] {
    // Written out rather than by `array::from_fn`, which moves each motion through
    // temporaries: a tenth of a simulation's instructions were those copies.
    let column = |r: usize| -> [T; 8] { std::array::from_fn(|k| n[k][r]) };
    [
        motion(x, &column(0)),
        motion(x, &column(1)),
        motion(x, &column(2)),
    ]
}

/// The generalized mass matrix `M_rs = Σ_b m_b v_r·v_s + ω_r·(I_b ω_s)` (row-major).
#[inline(always)]
fn mass_matrix<T: Real>(
    geo: &Geometry<T>,
    parts: &[Motion<T>; 3],
    inertia: &WorldInertia<T>,
) -> [T; 9] {
    let mut mass = [T::zero(); 9];
    mass_terms::<T, 0>(geo, parts, inertia, &mut mass);
    mass_terms::<T, 1>(geo, parts, inertia, &mut mass);
    mass_terms::<T, 2>(geo, parts, inertia, &mut mass);
    mass_terms::<T, 3>(geo, parts, inertia, &mut mass);
    for r in 1..3 {
        for s in 0..r {
            mass[r * 3 + s] = mass[s * 3 + r];
        }
    }
    mass
}

/// What body `B` adds to the generalized mass matrix, `M_rs += m v_r·v_s + ω_r·(I ω_s)`
/// (upper triangle), with `v_r`, `ω_r` its partial velocities. The body index is a constant
/// parameter, so that the per-body choices (its inertia operator, its array entries) are
/// made when compiling.
#[inline(always)]
fn mass_terms<T: Real, const B: usize>(
    geo: &Geometry<T>,
    parts: &[Motion<T>; 3],
    inertia: &WorldInertia<T>,
    mr: &mut [T; 9],
) {
    let mass = geo.masses[B];
    let iw = [
        inertia.apply(B, &parts[0].omega[B]),
        inertia.apply(B, &parts[1].omega[B]),
        inertia.apply(B, &parts[2].omega[B]),
    ];
    for r in 0..3 {
        let (v, o) = (parts[r].centres[B], parts[r].omega[B]);
        for s in r..3 {
            mr[r * 3 + s] += v.dot(&parts[s].centres[B]) * mass + o.dot(&iw[s]);
        }
    }
}

/// What each body adds to the generalized active and inertia forces at `wdot = 0`,
/// `f_r += v_r·(m (g - a₀)) + ω_r·(τ - I α₀ - ω × I ω)`, with `v_r`, `ω_r` the partial
/// velocities. The body index is a constant parameter (see [`mass_terms`]).
struct BodyTerms<'a, T: Real> {
    geo: &'a Geometry<T>,
    acc0: &'a crate::kinematics::Acceleration<T>,
    omega: &'a [Vector3<T>; 4],
    parts: &'a [Motion<T>; 3],
    inertia: &'a WorldInertia<T>,
    applied: &'a [Vector3<T>; 4],
    gravity: Vector3<T>,
}

impl<T: Real> BodyTerms<'_, T> {
    #[inline(always)]
    fn add<const B: usize>(&self, fr: &mut [T; 3]) {
        let apply = |v: &Vector3<T>| self.inertia.apply(B, v);
        let mass = self.geo.masses[B];
        let (a0, al0) = (self.acc0.centres[B], self.acc0.alpha[B]);
        let om = self.omega[B];
        let force = (self.gravity - a0) * mass;
        let moment = self.applied[B] - apply(&al0) - om.cross(&apply(&om));
        for (r, f) in fr.iter_mut().enumerate() {
            let (v, o) = (self.parts[r].centres[B], self.parts[r].omega[B]);
            *f += v.dot(&force) + o.dot(&moment);
        }
    }
}

/// The map `N` (8×3) from independent to all speeds, `u = N w`, and the factored dependent
/// block of the constraint matrix. `None` at a singular partition.
#[inline(always)]
fn speed_map<T: Real>(
    partition: Partition,
    x: &Pose<T>,
) -> Option<([[T; 3]; 8], DependentBlock<T>)> {
    let a = constraint_columns(x);
    let block = DependentBlock::new(&a, &partition.dependent)?;
    // Dependent speeds per independent speed: A_d C = -A_i.
    let mut n = [[T::zero(); 3]; 8];
    for (j, &c) in partition.independent.iter().enumerate() {
        let col = block.solve(a[c].map(|v| -v));
        n[c][j] = T::one();
        for (i, &d) in partition.dependent.iter().enumerate() {
            n[d][j] = col[i];
        }
    }
    Some((n, block))
}

/// All speeds `u` from the independent ones `w` at configuration `x` (the rolling
/// constraints solved through the default partition); `None` where it is singular.
#[inline(always)]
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
#[inline(always)]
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

/// World inertia tensors of the four bodies at a pose. The frames' are `R I Rᵀ`, formed as
/// the six entries of a symmetric matrix from the body-axis tensor's four (the frames are
/// symmetric about their `xz` planes: `I = Ixx x xᵀ + Iyy y yᵀ + Izz z zᵀ + Ixz (x zᵀ + z xᵀ)`
/// with `x, y, z` the columns of `R`); the wheels are axisymmetric, so theirs is
/// `Ixx 1 + (Iyy - Ixx) a aᵀ` with `a` the axle, applied without forming the matrix.
#[derive(Debug, Clone, Copy)]
struct WorldInertia<T: Real> {
    /// `[xx, yy, zz, xy, xz, yz]` of the rear and front frames.
    frames: [[T; 6]; 2],
    axles: [Vector3<T>; 2],
    wheels: [(T, T); 2],
}

impl<T: Real> WorldInertia<T> {
    #[inline(always)]
    fn new(geo: &Geometry<T>, x: &Pose<T>) -> Self {
        let world = |r: &Matrix3<T>, i: &Matrix3<T>| -> [T; 6] {
            let (ixx, iyy, izz, ixz) = (i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 2)]);
            let entry = |a: usize, b: usize| {
                let (x, y, z) = (r.column(0), r.column(1), r.column(2));
                ixx * x[a] * x[b]
                    + iyy * y[a] * y[b]
                    + izz * z[a] * z[b]
                    + ixz * (x[a] * z[b] + z[a] * x[b])
            };
            [
                entry(0, 0),
                entry(1, 1),
                entry(2, 2),
                entry(0, 1),
                entry(0, 2),
                entry(1, 2),
            ]
        };
        let wheel = |i: &Matrix3<T>| (i[(0, 0)], i[(1, 1)] - i[(0, 0)]);
        WorldInertia {
            frames: [
                world(&x.rear_frame, &geo.inertias[1]),
                world(&x.front_frame, &geo.inertias[2]),
            ],
            axles: [x.rear_axle, x.front_axle],
            wheels: [wheel(&geo.inertias[0]), wheel(&geo.inertias[3])],
        }
    }

    /// `I_b v` for body `b` of `[R, B, H, F]`.
    #[inline(always)]
    fn apply(&self, b: usize, v: &Vector3<T>) -> Vector3<T> {
        match b {
            1 | 2 => {
                let [xx, yy, zz, xy, xz, yz] = self.frames[b - 1];
                Vector3::new(
                    xx * v.x + xy * v.y + xz * v.z,
                    xy * v.x + yy * v.y + yz * v.z,
                    xz * v.x + yz * v.y + zz * v.z,
                )
            }
            _ => {
                let k = if b == 0 { 0 } else { 1 };
                let (ixx, d) = self.wheels[k];
                let axle = self.axles[k];
                v * ixx + axle * (d * axle.dot(v))
            }
        }
    }
}

/// The dependent block `A_d` of the rolling constraints, solved by its structure. The rows
/// are the rear contact's x and y velocity and the front contact's x, y and z velocity; the x
/// and y rates enter both horizontal pairs with unit coefficients and nothing else. Taking
/// the rear rows from the front rows leaves three equations in the three other dependent
/// speeds (a 3×3 system, factored once by Gaussian elimination with partial pivoting), after
/// which the rear rows give the x and y rates. `det A_d` equals the 3×3 determinant, so both
/// are singular together.
#[derive(Debug, Clone, Copy)]
struct DependentBlock<T: Real> {
    /// LU factors of the row-permuted reduced 3×3 block, row-major (unit lower part below).
    lu: [T; 9],
    /// Row permutation.
    perm: [usize; 3],
    /// Coefficients of the three other dependent speeds in the two rear rows.
    rear: [[T; 3]; 2],
}

impl<T: Real> DependentBlock<T> {
    #[inline(always)]
    fn new(a: &[[T; 5]; 8], dependent: &[usize; 5]) -> Option<Self> {
        use crate::kinematics::coordinate::{X, Y};
        use crate::scalar::re;
        debug_assert!(dependent[0] == X && dependent[1] == Y);
        let others = [dependent[2], dependent[3], dependent[4]];
        let mut m: [T; 9] = std::array::from_fn(|k| {
            let (r, c) = (k / 3, others[k % 3]);
            if r < 2 {
                a[c][2 + r] - a[c][r]
            } else {
                a[c][4]
            }
        });
        let row =
            |m: &[T; 9], i: usize| (0..3).map(|j| re(m[3 * i + j]).powi(2)).sum::<f64>().sqrt();
        let scale = row(&m, 0) * row(&m, 1) * row(&m, 2);
        let mut perm = [0, 1, 2];
        let mut det = 1.0;
        for col in 0..3 {
            let p = (col..3)
                .max_by(|&x, &y| {
                    re(m[3 * x + col])
                        .abs()
                        .total_cmp(&re(m[3 * y + col]).abs())
                })
                .unwrap_or(col);
            if p != col {
                for j in 0..3 {
                    m.swap(3 * col + j, 3 * p + j);
                }
                perm.swap(col, p);
            }
            let pivot = m[3 * col + col];
            det *= re(pivot);
            if re(pivot) == 0.0 || re(pivot).is_nan() {
                return None;
            }
            let inv = pivot.recip();
            for r in col + 1..3 {
                let f = m[3 * r + col] * inv;
                m[3 * r + col] = f;
                for j in col + 1..3 {
                    let v = m[3 * col + j];
                    m[3 * r + j] -= f * v;
                }
            }
        }
        if det.abs() <= 1e-14 * scale {
            return None;
        }
        Some(DependentBlock {
            lu: m,
            perm,
            rear: [0, 1].map(|r| others.map(|c| a[c][r])),
        })
    }

    /// The dependent speeds `z` (in the partition's order) with `A_d z = r`.
    #[inline(always)]
    fn solve(&self, r: [T; 5]) -> [T; 5] {
        let reduced = [r[2] - r[0], r[3] - r[1], r[4]];
        let m = &self.lu;
        let mut z: [T; 3] = self.perm.map(|p| reduced[p]);
        for i in 1..3 {
            for j in 0..i {
                let v = z[j];
                z[i] -= m[3 * i + j] * v;
            }
        }
        for i in (0..3).rev() {
            for j in i + 1..3 {
                let v = z[j];
                z[i] -= m[3 * i + j] * v;
            }
            z[i] /= m[3 * i + i];
        }
        let rear = |k: usize| {
            r[k] - (self.rear[k][0] * z[0] + self.rear[k][1] * z[1] + self.rear[k][2] * z[2])
        };
        [rear(0), rear(1), z[0], z[1], z[2]]
    }
}
