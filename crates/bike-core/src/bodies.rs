//! Rigid bodies: a mass, its mass centre and its inertia tensor about the mass centre, in the
//! benchmark axes (x forward, y right, z down, origin at the rear contact; kg, m, kg m²).
//!
//! [`RigidBody`] carries the operations every model of the bicycle needs: the inertia about
//! another point by the parallel-axis theorem, `I_P = I + m (|d|² 1 − d dᵀ)` with `d` from
//! `P` to the mass centre; a body turned about the origin, `I' = R I Rᵀ`; a composite of
//! several bodies (masses added, the mass centre their weighted mean, the inertia the sum of
//! the parts' inertias moved to it); and the remainder of a composite once parts are taken
//! out, its inverse. The four bodies of the benchmark bicycle
//! ([`Parameters::bodies`](crate::Parameters::bodies)), the whole bicycle and its front
//! assembly of the benchmark paper's appendix, the bodies built from simple solids
//! ([`geometry`](crate::geometry)) and the principal parameter sets all use them.

use crate::scalar::{Real, re};
use nalgebra::{Matrix3, Vector3};

/// A rigid body: mass (kg), mass centre (m) and inertia tensor about the mass centre (kg m²),
/// in the benchmark axes.
///
/// Generic over the scalar ([`Real`]: `f64`, the default, or a dual number), so that the
/// mass geometry of a bicycle can be differentiated with respect to its parameters.
///
/// ```
/// use bike_core::RigidBody;
/// use bike_core::nalgebra::Vector3;
/// // Two 1 kg point masses 2 m apart along x: the composite's centre is midway and its
/// // inertia about it is 2 × 1 kg × (1 m)² about y and z.
/// let a = RigidBody::point(1.0, Vector3::new(0.0, 0.0, 0.0));
/// let b = RigidBody::point(1.0, Vector3::new(2.0, 0.0, 0.0));
/// let both = RigidBody::combine(&[a, b]);
/// assert_eq!(both.centre, Vector3::new(1.0, 0.0, 0.0));
/// assert_eq!([both.inertia[(0, 0)], both.inertia[(1, 1)], both.inertia[(2, 2)]], [0.0, 2.0, 2.0]);
/// // Taking one out gives the other back.
/// let rest = both.without(&[a]);
/// assert!((rest.centre - b.centre).norm() < 1e-15 && rest.inertia.norm() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody<T: Real = f64> {
    /// Mass, kg.
    pub mass: T,
    /// Mass centre, m.
    pub centre: Vector3<T>,
    /// Inertia tensor about the mass centre, kg m².
    pub inertia: Matrix3<T>,
}

/// The parallel-axis term `m (|d|² 1 − d dᵀ)` of a mass `m` (kg) at offset `d` (m): what its
/// inertia gains about a point `d` away from it.
pub fn parallel_axis<T: Real>(mass: T, d: &Vector3<T>) -> Matrix3<T> {
    let dd = d.x * d.x + d.y * d.y + d.z * d.z;
    (Matrix3::identity() * dd - d * d.transpose()) * mass
}

/// `Σ f(part)` over the parts, starting from zero.
fn sum_of<T: Real>(parts: &[RigidBody<T>], f: impl Fn(&RigidBody<T>) -> T) -> T {
    parts.iter().fold(T::zero(), |acc, p| acc + f(p))
}

impl<T: Real> RigidBody<T> {
    /// A body of `mass` (kg) at `centre` (m) with `inertia` (kg m²) about its centre.
    pub fn new(mass: T, centre: Vector3<T>, inertia: Matrix3<T>) -> Self {
        RigidBody {
            mass,
            centre,
            inertia,
        }
    }

    /// A point mass (kg) at `centre` (m).
    pub fn point(mass: T, centre: Vector3<T>) -> Self {
        RigidBody::new(mass, centre, Matrix3::zeros())
    }

    /// A body symmetric about the x-z plane (the bicycle's plane of symmetry): mass (kg),
    /// mass centre `(x, 0, z)` (m) and the inertia `[xx, yy, zz, xz]` (kg m²) of the tensor
    /// `[[xx, 0, xz], [0, yy, 0], [xz, 0, zz]]`.
    pub fn planar(mass: T, x: T, z: T, [xx, yy, zz, xz]: [T; 4]) -> Self {
        let o = T::zero();
        RigidBody::new(
            mass,
            Vector3::new(x, o, z),
            Matrix3::new(xx, o, xz, o, yy, o, xz, o, zz),
        )
    }

    /// The inertia's entries `[xx, yy, zz, xz]` (kg m²), as [`planar`](Self::planar) takes
    /// them.
    pub fn planar_inertia(&self) -> [T; 4] {
        let i = &self.inertia;
        [i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 2)]]
    }

    /// The inertia tensor about `point` (m), kg m²: [`parallel_axis`] of the offset from
    /// `point` to the mass centre added to the central inertia.
    pub fn inertia_about(&self, point: &Vector3<T>) -> Matrix3<T> {
        self.inertia + parallel_axis(self.mass, &(self.centre - point))
    }

    /// The moment of inertia about the line through `point` (m) along the unit vector
    /// `axis`, kg m².
    pub fn moment_about_line(&self, point: &Vector3<T>, axis: &Vector3<T>) -> T {
        axis.dot(&(self.inertia_about(point) * axis))
    }

    /// This body moved by `offset` (m): the mass centre `c + d`, the same inertia.
    pub fn moved(&self, offset: &Vector3<T>) -> Self {
        RigidBody::new(self.mass, self.centre + offset, self.inertia)
    }

    /// This body turned about the origin by `rotation` (the matrix that takes a vector's
    /// components in the body's present axes to its components after the turn): the mass
    /// centre `R c`, the inertia `R I Rᵀ`.
    pub fn turned(&self, rotation: &Matrix3<T>) -> Self {
        RigidBody::new(
            self.mass,
            rotation * self.centre,
            rotation * self.inertia * rotation.transpose(),
        )
    }

    /// The composite of `parts` moving as one: the sum of the masses, the mass-weighted mean
    /// of the centres (the origin for a massless composite), and the sum of the parts'
    /// inertias about it.
    pub fn combine(parts: &[RigidBody<T>]) -> Self {
        let mass = sum_of(parts, |p| p.mass);
        let centre = if re(mass) == 0.0 {
            Vector3::zeros()
        } else {
            Vector3::new(
                sum_of(parts, |p| p.mass * p.centre.x) / mass,
                sum_of(parts, |p| p.mass * p.centre.y) / mass,
                sum_of(parts, |p| p.mass * p.centre.z) / mass,
            )
        };
        let inertia = parts.iter().fold(Matrix3::zeros(), |acc, p| {
            acc + p.inertia + parallel_axis(p.mass, &(p.centre - centre))
        });
        RigidBody::new(mass, centre, inertia)
    }

    /// What remains of this composite once `parts` are taken out: the body `r` with
    /// `combine([r, parts…]) = self`. Its mass is this mass less the parts' (its centre the
    /// origin where nothing is left).
    pub fn without(&self, parts: &[RigidBody<T>]) -> Self {
        let mass = self.mass - sum_of(parts, |p| p.mass);
        let parts_moment = parts
            .iter()
            .fold(Vector3::zeros(), |acc, p| acc + p.centre * p.mass);
        let moment = self.centre * self.mass - parts_moment;
        let centre = if re(mass) == 0.0 {
            Vector3::zeros()
        } else {
            moment / mass
        };
        // The composite's inertia about its centre is the sum of every part's about it.
        let mut inertia = self.inertia - parallel_axis(mass, &(centre - self.centre));
        for p in parts {
            inertia -= p.inertia + parallel_axis(p.mass, &(p.centre - self.centre));
        }
        RigidBody::new(mass, centre, inertia)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Matrix3<f64>, b: &Matrix3<f64>) -> bool {
        (a - b).norm() <= 1e-13 * (1.0 + b.norm())
    }

    /// A uniform rod of mass m and length L along x: `m L²/12` about its centre across it and
    /// `m L²/3` about an end (the closed forms), by the parallel-axis theorem.
    #[test]
    fn the_parallel_axis_theorem_gives_the_rod_about_its_end() {
        let (m, l) = (2.0f64, 1.5f64);
        let across = m * l * l / 12.0;
        let rod = RigidBody::new(
            m,
            Vector3::new(l / 2.0, 0.0, 0.0),
            Matrix3::from_diagonal(&Vector3::new(0.0, across, across)),
        );
        let end = rod.inertia_about(&Vector3::zeros());
        assert!((end[(1, 1)] - m * l * l / 3.0).abs() < 1e-15);
        assert!((end[(2, 2)] - m * l * l / 3.0).abs() < 1e-15);
        assert_eq!(end[(0, 0)], 0.0);
        // About the line through the end along z: the same; along x: nothing.
        let z = Vector3::z();
        assert!((rod.moment_about_line(&Vector3::zeros(), &z) - m * l * l / 3.0).abs() < 1e-15);
        assert_eq!(rod.moment_about_line(&Vector3::zeros(), &Vector3::x()), 0.0);
    }

    /// A point mass off both axes in the x-z plane: the products of inertia about the
    /// origin are `-m x z` (the tensor's sign).
    #[test]
    fn a_point_mass_has_the_tensor_s_products() {
        let p = RigidBody::point(3.0, Vector3::new(0.5, 0.0, -2.0));
        let i = p.inertia_about(&Vector3::zeros());
        let want = Matrix3::new(12.0, 0.0, 3.0, 0.0, 12.75, 0.0, 3.0, 0.0, 0.75);
        assert!(close(&i, &want), "{i}");
    }

    /// A body turned about the origin keeps its moment about any line turned with it, and
    /// moving it shifts its mass centre only.
    #[test]
    fn turned_and_moved_bodies_keep_their_moments() {
        let a = RigidBody::<f64>::new(
            2.0,
            Vector3::new(0.3, -0.2, 0.9),
            Matrix3::new(0.4, 0.02, -0.05, 0.02, 0.5, 0.01, -0.05, 0.01, 0.2),
        );
        let (s, c) = 0.7f64.sin_cos();
        let r = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
            * Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.6, -0.8, 0.0, 0.8, 0.6);
        let t = a.turned(&r);
        let (p, u) = (Vector3::new(0.1, 0.5, -0.3), Vector3::new(0.6, 0.0, 0.8));
        let before = a.moment_about_line(&p, &u);
        let after = t.moment_about_line(&(r * p), &(r * u));
        assert!((before - after).abs() < 1e-14);
        let d = Vector3::new(1.0, 2.0, 3.0);
        let m = a.moved(&d);
        assert_eq!((m.centre, m.inertia), (a.centre + d, a.inertia));
    }

    /// Combining is associative up to round-off, the composite about any point is the sum of
    /// the parts about it, and taking parts out undoes the combination.
    #[test]
    fn composites_add_and_remainders_subtract() {
        let a = RigidBody::<f64>::planar(2.0, 0.3, -0.9, [0.4, 0.5, 0.2, 0.05]);
        let b = RigidBody::planar(1.5, 1.0, -0.4, [0.1, 0.2, 0.15, -0.02]);
        let c = RigidBody::point(0.7, Vector3::new(-0.2, 0.1, -0.3));
        let all = RigidBody::combine(&[a, b, c]);
        let nested = RigidBody::combine(&[RigidBody::combine(&[a, b]), c]);
        assert!((all.mass - 4.2).abs() < 1e-15);
        assert!((all.centre - nested.centre).norm() < 1e-15);
        assert!(close(&all.inertia, &nested.inertia));
        let p = Vector3::new(0.9, -0.3, 0.2);
        let sum = a.inertia_about(&p) + b.inertia_about(&p) + c.inertia_about(&p);
        assert!(close(&all.inertia_about(&p), &sum));
        let rest = all.without(&[b, c]);
        assert!((rest.mass - a.mass).abs() < 1e-14);
        assert!((rest.centre - a.centre).norm() < 1e-14);
        assert!(close(&rest.inertia, &a.inertia), "{}", rest.inertia);
        // A massless composite sits at the origin with no inertia.
        let none = RigidBody::combine(&[]);
        assert_eq!(
            (none.mass, none.centre, none.inertia),
            (0.0, Vector3::zeros(), Matrix3::zeros())
        );
    }
}
