//! Other parameter sets of the same bicycle, and derived geometry.
//!
//! - [`MooreParameters`]: Moore's (2012) set used by SymPy, PyDy and SymBRiM (`d1, d2, d3`,
//!   `l1..l4`, inertias in frames whose z axis is the steer axis); see
//!   `docs/conventions.md` and PyDy's Carvallo–Whipple example, whose numbers for the
//!   benchmark the tests reproduce.
//! - [`WholeBicycle`]: the quantities of the lean and steer equations notes (Papadopoulos):
//!   the whole bicycle (mass, mass centre, inertia about it), the front assembly (the same,
//!   plus its offset from the steer axis and inertias about that axis), the wheels (masses,
//!   inertias, angular momentum per unit speed).
//! - Derived geometry: trail from fork offset and head angle and back, mechanical trail.
//!
//! Each set converts back to the benchmark parameters exactly (to round-off).

#![allow(non_snake_case)] // the published symbols

use super::Parameters;
use crate::bodies::RigidBody;
use crate::error::ParameterError;
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// Rotation about y by `a` (columns are the rotated x, y, z axes in the benchmark axes).
pub(super) fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, k) = a.sin_cos();
    Matrix3::new(k, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, k)
}

/// The planar inertia tensor `[[xx, 0, xz], [0, yy, 0], [xz, 0, zz]]`.
pub(super) fn tensor(xx: f64, yy: f64, zz: f64, xz: f64) -> Matrix3<f64> {
    Matrix3::new(xx, 0.0, xz, 0.0, yy, 0.0, xz, 0.0, zz)
}

/// Moore's (2012) parameters of the Whipple–Carvallo bicycle, SI units.
///
/// Frames: `C` rear frame and `E` front frame, each the benchmark axes turned about y by the
/// steer axis tilt `lam` so that their 3-axis lies along the steer axis; `D`, `F` the wheels.
/// Lengths: `d1` rear wheel centre to the steer axis (perpendicular), `d3` front wheel centre
/// to the steer axis (perpendicular, the fork offset), `d2` along the steer axis between the
/// feet of those perpendiculars; `l1, l2` the rear frame's mass centre from the rear wheel
/// centre along `c1, c3`; `l3, l4` the front frame's from the front wheel centre along
/// `e1, e3`. Inertias about the mass centres in those frames.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MooreParameters {
    /// Front wheel radius, m.
    pub rf: f64,
    /// Rear wheel radius, m.
    pub rr: f64,
    /// Rear wheel centre to the steer axis, m.
    pub d1: f64,
    /// Along the steer axis, m.
    pub d2: f64,
    /// Front wheel centre to the steer axis (fork offset), m.
    pub d3: f64,
    /// Rear frame mass centre along `c1`, m.
    pub l1: f64,
    /// Rear frame mass centre along `c3`, m.
    pub l2: f64,
    /// Front frame mass centre along `e1`, m.
    pub l3: f64,
    /// Front frame mass centre along `e3`, m.
    pub l4: f64,
    /// Rear frame mass, kg.
    pub mc: f64,
    /// Rear wheel mass, kg.
    pub md: f64,
    /// Front frame mass, kg.
    pub me: f64,
    /// Front wheel mass, kg.
    pub mf: f64,
    /// Rear wheel diametral inertia, kg m².
    pub id11: f64,
    /// Rear wheel polar inertia, kg m².
    pub id22: f64,
    /// Front wheel diametral inertia, kg m².
    pub if11: f64,
    /// Front wheel polar inertia, kg m².
    pub if22: f64,
    /// Rear frame inertia in `C`, kg m².
    pub ic11: f64,
    /// Rear frame inertia in `C`, kg m².
    pub ic22: f64,
    /// Rear frame inertia in `C`, kg m².
    pub ic33: f64,
    /// Rear frame product of inertia in `C`, kg m².
    pub ic31: f64,
    /// Front frame inertia in `E`, kg m².
    pub ie11: f64,
    /// Front frame inertia in `E`, kg m².
    pub ie22: f64,
    /// Front frame inertia in `E`, kg m².
    pub ie33: f64,
    /// Front frame product of inertia in `E`, kg m².
    pub ie31: f64,
    /// Gravity, m/s².
    pub g: f64,
}

impl MooreParameters {
    /// Moore's set of a benchmark parameter set.
    ///
    /// ```
    /// let m = bike_core::parameters::MooreParameters::from_benchmark(
    ///     &bike_core::Parameters::benchmark(),
    /// );
    /// assert!((m.d1 - 0.9534570696121849).abs() < 1e-15);
    /// ```
    pub fn from_benchmark(p: &Parameters) -> Self {
        let (s, k) = p.lam.sin_cos();
        let d1 = k * (p.c + p.w - p.rR * p.lam.tan());
        let d3 = -k * (p.c - p.rF * p.lam.tan());
        let d2 = (p.rR + d1 * s - p.rF + d3 * s) / k;
        // A benchmark vector (x, z) in the frame turned by lam: (x k - z s, x s + z k).
        let turn = |x: f64, z: f64| (x * k - z * s, x * s + z * k);
        let (l1, l2) = turn(p.xB, p.zB + p.rR);
        let (l3, l4) = turn(p.xH - p.w, p.zH + p.rF);
        let r = rot_y(p.lam);
        let ic = r.transpose() * tensor(p.IBxx, p.IByy, p.IBzz, p.IBxz) * r;
        let ie = r.transpose() * tensor(p.IHxx, p.IHyy, p.IHzz, p.IHxz) * r;
        MooreParameters {
            rf: p.rF,
            rr: p.rR,
            d1,
            d2,
            d3,
            l1,
            l2,
            l3,
            l4,
            mc: p.mB,
            md: p.mR,
            me: p.mH,
            mf: p.mF,
            id11: p.IRxx,
            id22: p.IRyy,
            if11: p.IFxx,
            if22: p.IFyy,
            ic11: ic[(0, 0)],
            ic22: ic[(1, 1)],
            ic33: ic[(2, 2)],
            ic31: ic[(2, 0)],
            ie11: ie[(0, 0)],
            ie22: ie[(1, 1)],
            ie33: ie[(2, 2)],
            ie31: ie[(2, 0)],
            g: p.g,
        }
    }

    /// The steer axis tilt `lam` (rad) of this geometry: the root in `(-pi/2, pi/2)` of
    /// `d2 cos(lam) - (d1 + d3) sin(lam) = rr - rf` (both wheels on the ground upright).
    pub fn steer_axis_tilt(&self) -> Result<f64, ParameterError> {
        let (a, b, c) = (self.d2, self.d1 + self.d3, self.rr - self.rf);
        let r = a.hypot(b);
        let ratio = c / r;
        if !ratio.is_finite() || ratio.abs() > 1.0 {
            return Err(ParameterError::OutOfRange {
                field: "d2",
                value: self.d2,
                requirement: "|rr - rf| <= hypot(d2, d1 + d3), so that a steer axis tilt puts both wheels on the ground",
            });
        }
        // a cos(lam) - b sin(lam) = r cos(lam + phi0), phi0 = atan2(b, a).
        let phi0 = b.atan2(a);
        let lam = ratio.acos() - phi0;
        Ok(lam)
    }

    /// Back to the benchmark parameters (validated).
    pub fn to_benchmark(&self, name: Option<String>) -> Result<Parameters, ParameterError> {
        let lam = self.steer_axis_tilt()?;
        let (s, k) = lam.sin_cos();
        let c = self.rf * lam.tan() - self.d3 / k;
        let w = self.d1 / k + self.rr * lam.tan() - c;
        // Inverse of the turn: (l1 k + l2 s, -l1 s + l2 k).
        let back = |u: f64, v: f64| (u * k + v * s, -u * s + v * k);
        let (xB, zB) = back(self.l1, self.l2);
        let (xH, zH) = back(self.l3, self.l4);
        let r = rot_y(lam);
        let ib = r * tensor(self.ic11, self.ic22, self.ic33, self.ic31) * r.transpose();
        let ih = r * tensor(self.ie11, self.ie22, self.ie33, self.ie31) * r.transpose();
        let p = Parameters {
            name,
            w,
            c,
            lam,
            g: self.g,
            rR: self.rr,
            mR: self.md,
            IRxx: self.id11,
            IRyy: self.id22,
            xB,
            zB: zB - self.rr,
            mB: self.mc,
            IBxx: ib[(0, 0)],
            IByy: ib[(1, 1)],
            IBzz: ib[(2, 2)],
            IBxz: ib[(2, 0)],
            xH: xH + w,
            zH: zH - self.rf,
            mH: self.me,
            IHxx: ih[(0, 0)],
            IHyy: ih[(1, 1)],
            IHzz: ih[(2, 2)],
            IHxz: ih[(2, 0)],
            rF: self.rf,
            mF: self.mf,
            IFxx: self.if11,
            IFyy: self.if22,
        };
        p.validate()?;
        Ok(p)
    }
}

/// The lean and steer equations notes' description of a bicycle: the whole bicycle, the front
/// assembly (front frame and front wheel) and the wheels, benchmark axes (x forward, y right,
/// z down, origin at the rear contact), SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WholeBicycle {
    /// Wheelbase, m.
    pub w: f64,
    /// Trail, m.
    pub c: f64,
    /// Steer axis tilt from vertical, rad.
    pub lam: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// Total mass, kg.
    pub mT: f64,
    /// Total mass centre, x, m.
    pub xT: f64,
    /// Total mass centre, z, m.
    pub zT: f64,
    /// Total inertia about the total mass centre `[xx, yy, zz, xz]`, kg m².
    pub IT: [f64; 4],
    /// Front assembly mass, kg.
    pub mA: f64,
    /// Front assembly mass centre, x, m.
    pub xA: f64,
    /// Front assembly mass centre, z, m.
    pub zA: f64,
    /// Front assembly inertia about its mass centre `[xx, yy, zz, xz]`, kg m².
    pub IA: [f64; 4],
    /// Perpendicular distance of the front assembly mass centre ahead of the steer axis, m.
    pub uA: f64,
    /// Front assembly inertia about the steer axis, kg m².
    pub IAll: f64,
    /// Rear wheel radius, m.
    pub rR: f64,
    /// Front wheel radius, m.
    pub rF: f64,
    /// Wheel masses `[rear, front]`, kg.
    pub wheel_mass: [f64; 2],
    /// Wheel diametral inertias `[rear, front]`, kg m².
    pub wheel_diametral_inertia: [f64; 2],
    /// Wheel polar inertias `[rear, front]`, kg m².
    pub wheel_polar_inertia: [f64; 2],
    /// Wheel spin angular momentum per unit forward speed `[IRyy/rR, IFyy/rF]`, kg m.
    pub angular_momentum_per_speed: [f64; 2],
}

impl WholeBicycle {
    /// The notes' quantities of a benchmark parameter set: the whole bicycle and the front
    /// assembly as rigid bodies ([`Parameters::whole_bicycle`],
    /// [`Parameters::front_assembly`]), and the assembly about the steer axis.
    pub fn from_benchmark(p: &Parameters) -> Self {
        let total = p.whole_bicycle();
        let front = p.front_assembly();
        let (uA, IAll) = (p.front_assembly_offset(), p.front_assembly_steer_inertia());
        WholeBicycle {
            w: p.w,
            c: p.c,
            lam: p.lam,
            g: p.g,
            mT: total.mass,
            xT: total.centre.x,
            zT: total.centre.z,
            IT: total.planar_inertia(),
            mA: front.mass,
            xA: front.centre.x,
            zA: front.centre.z,
            IA: front.planar_inertia(),
            uA,
            IAll,
            rR: p.rR,
            rF: p.rF,
            wheel_mass: [p.mR, p.mF],
            wheel_diametral_inertia: [p.IRxx, p.IFxx],
            wheel_polar_inertia: [p.IRyy, p.IFyy],
            angular_momentum_per_speed: [p.IRyy / p.rR, p.IFyy / p.rF],
        }
    }

    /// Back to the benchmark parameters (validated): the front frame is the front assembly
    /// less its wheel, the rear frame the whole bicycle less the front assembly and the rear
    /// wheel. `uA`, `IAll` and the angular momenta are derived and not read.
    pub fn to_benchmark(&self, name: Option<String>) -> Result<Parameters, ParameterError> {
        let [mR, mF] = self.wheel_mass;
        let [IRxx, IFxx] = self.wheel_diametral_inertia;
        let [IRyy, IFyy] = self.wheel_polar_inertia;
        let rear_wheel = RigidBody::planar(mR, 0.0, -self.rR, [IRxx, IRyy, IRxx, 0.0]);
        let front_wheel = RigidBody::planar(mF, self.w, -self.rF, [IFxx, IFyy, IFxx, 0.0]);
        let assembly = RigidBody::planar(self.mA, self.xA, self.zA, self.IA);
        let total = RigidBody::planar(self.mT, self.xT, self.zT, self.IT);
        let front_frame = assembly.without(&[front_wheel]);
        let rear_frame = total.without(&[rear_wheel, assembly]);
        let (mH, xH, zH, IH) = (
            front_frame.mass,
            front_frame.centre.x,
            front_frame.centre.z,
            front_frame.planar_inertia(),
        );
        let (mB, xB, zB, IB) = (
            rear_frame.mass,
            rear_frame.centre.x,
            rear_frame.centre.z,
            rear_frame.planar_inertia(),
        );
        let p = Parameters {
            name,
            w: self.w,
            c: self.c,
            lam: self.lam,
            g: self.g,
            rR: self.rR,
            mR,
            IRxx,
            IRyy,
            xB,
            zB,
            mB,
            IBxx: IB[0],
            IByy: IB[1],
            IBzz: IB[2],
            IBxz: IB[3],
            xH,
            zH,
            mH,
            IHxx: IH[0],
            IHyy: IH[1],
            IHzz: IH[2],
            IHxz: IH[3],
            rF: self.rF,
            mF,
            IFxx,
            IFyy,
        };
        p.validate()?;
        Ok(p)
    }
}

/// Trail (m) of a front wheel of radius `rF` (m) with fork offset `offset` (m, perpendicular
/// distance of the wheel centre ahead of the steer axis) and steer axis tilt `lam` (rad, from
/// vertical; head angle `pi/2 - lam`): `c = (rF sin(lam) - offset) / cos(lam)`.
pub fn trail_from_offset(rF: f64, lam: f64, offset: f64) -> f64 {
    (rF * lam.sin() - offset) / lam.cos()
}

/// Fork offset (m) giving trail `c` (m): `rF sin(lam) - c cos(lam)` (the inverse of
/// [`trail_from_offset`]; Moore's `d3`).
pub fn offset_from_trail(rF: f64, lam: f64, c: f64) -> f64 {
    rF * lam.sin() - c * lam.cos()
}

/// Mechanical (normal) trail, the trail measured perpendicular to the steer axis: `c cos(lam)`, m.
pub fn mechanical_trail(c: f64, lam: f64) -> f64 {
    c * lam.cos()
}
