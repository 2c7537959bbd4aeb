//! The four rigid bodies of a parameter set: rear wheel `R`, rear frame `B` (with the rider),
//! front frame `H` (fork and handlebar) and front wheel `F`, in the benchmark axes.

#![allow(non_snake_case)] // the published symbols

use super::Parameters;
use crate::bodies::RigidBody;
use crate::scalar::Real;
use nalgebra::Vector3;

impl<T: Real> Parameters<T> {
    /// The rear wheel `R`: mass `mR` at its centre `(0, 0, -rR)`, diametral moment `IRxx`
    /// (about x and z) and polar moment `IRyy`.
    pub fn rear_wheel(&self) -> RigidBody<T> {
        RigidBody::planar(
            self.mR,
            T::zero(),
            -self.rR,
            [self.IRxx, self.IRyy, self.IRxx, T::zero()],
        )
    }

    /// The rear frame `B` (with the rider): mass `mB` at `(xB, 0, zB)`, inertia `IB*`.
    pub fn rear_frame(&self) -> RigidBody<T> {
        RigidBody::planar(
            self.mB,
            self.xB,
            self.zB,
            [self.IBxx, self.IByy, self.IBzz, self.IBxz],
        )
    }

    /// This set with `body` (in the benchmark axes: m, kg, kg m²) added to the rear frame
    /// `B`, the two moving as one: `mB`, `xB`, `zB` and `IB*` of the composite
    /// ([`RigidBody::combine`]), its products `xy`, `yz` and its `y` dropped (they vanish for a
    /// body symmetric about the bicycle's middle plane). How BicycleParameters adds a rider
    /// (`inertia.combine_bike_rider`).
    pub fn with_rear_frame_addition(&self, body: &RigidBody<f64>) -> Self {
        let k = |v: f64| T::from(v);
        let added = RigidBody::new(k(body.mass), body.centre.map(k), body.inertia.map(k));
        let b = RigidBody::combine(&[self.rear_frame(), added]);
        let [xx, yy, zz, xz] = b.planar_inertia();
        let mut p = self.clone();
        p.mB = b.mass;
        p.xB = b.centre.x;
        p.zB = b.centre.z;
        p.IBxx = xx;
        p.IByy = yy;
        p.IBzz = zz;
        p.IBxz = xz;
        p
    }

    /// The front frame `H` (fork and handlebar): mass `mH` at `(xH, 0, zH)`, inertia `IH*`.
    pub fn front_frame(&self) -> RigidBody<T> {
        RigidBody::planar(
            self.mH,
            self.xH,
            self.zH,
            [self.IHxx, self.IHyy, self.IHzz, self.IHxz],
        )
    }

    /// The front wheel `F`: mass `mF` at its centre `(w, 0, -rF)`, diametral moment `IFxx`
    /// and polar moment `IFyy`.
    pub fn front_wheel(&self) -> RigidBody<T> {
        RigidBody::planar(
            self.mF,
            self.w,
            -self.rF,
            [self.IFxx, self.IFyy, self.IFxx, T::zero()],
        )
    }

    /// The four bodies `[R, B, H, F]`.
    ///
    /// ```
    /// use bike_core::{Parameters, RigidBody};
    /// let p = Parameters::benchmark();
    /// let whole = RigidBody::combine(&p.bodies());
    /// assert_eq!(whole.mass, 94.0); // 2 + 85 + 4 + 3 kg
    /// ```
    pub fn bodies(&self) -> [RigidBody<T>; 4] {
        [
            self.rear_wheel(),
            self.rear_frame(),
            self.front_frame(),
            self.front_wheel(),
        ]
    }

    /// The whole bicycle `T = R + B + H + F` as one body (Meijaard et al. 2007, eqs. A1–A6).
    pub fn whole_bicycle(&self) -> RigidBody<T> {
        RigidBody::combine(&self.bodies())
    }

    /// The front assembly `A = H + F`, what turns with the handlebar, as one body (eqs.
    /// A9–A11).
    pub fn front_assembly(&self) -> RigidBody<T> {
        RigidBody::combine(&[self.front_frame(), self.front_wheel()])
    }

    /// The steer axis: its point on the ground, `(w + c, 0, 0)` (m), and its unit direction
    /// `(sin lam, 0, cos lam)`, down along the axis.
    pub fn steer_axis(&self) -> (Vector3<T>, Vector3<T>) {
        let (s, k) = self.lam.sin_cos();
        (
            Vector3::new(self.w + self.c, T::zero(), T::zero()),
            Vector3::new(s, T::zero(), k),
        )
    }

    /// The perpendicular distance of the front assembly's mass centre ahead of the steer
    /// axis, `uA = (xA − w − c) cos(lam) − zA sin(lam)`, m (eq. A12).
    pub fn front_assembly_offset(&self) -> T {
        let a = self.front_assembly();
        let (s, k) = self.lam.sin_cos();
        (a.centre.x - self.w - self.c) * k - a.centre.z * s
    }

    /// The front assembly's moment of inertia about the steer axis, `IAλλ`, kg m² (eq. A13).
    pub fn front_assembly_steer_inertia(&self) -> T {
        let (point, axis) = self.steer_axis();
        self.front_assembly().moment_about_line(&point, &axis)
    }
}
