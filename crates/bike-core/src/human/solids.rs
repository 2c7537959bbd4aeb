//! The solids of Yeadon's (1990-ii) model and their mass geometry in closed form: the
//! *stadium solid*, lofted between two parallel stadia, and the semi-ellipsoid of the top
//! of the head.
//!
//! A *stadium* is a rectangle of length `2t` and width `2r` with a semicircle of radius `r`
//! on each short side: radius `r`, thickness `t` (a circle when `t = 0`), perimeter
//! `4t + 2πr`, width `2t + 2r` along its long axis, depth `2r` across it. A stadium solid of
//! height `h` has the stadium `(r₀, t₀)` at its bottom (`z = 0` of its frame) and `(r₁, t₁)`
//! at its top (`z = h`), both linear in between; its long axis is the frame's x (a
//! mediolateral solid) or y (anteroposterior: the heels). With `ζ = z/h`,
//! `r = r₀ + (r₁ − r₀) ζ`, `t = t₀ + (t₁ − t₀) ζ`, the cross-section has area
//! `A = 4rt + πr²` and second moments `∫x² dA = 4rt³/3 + πr²t² + 8r³t/3 + πr⁴/4` (along the
//! long axis) and `∫y² dA = 4tr³/3 + πr⁴/4`, so that, for density `D`,
//!
//! - mass `m = D h ∫A dζ`, mass centre `z̄ = h ∫ζA dζ / ∫A dζ`;
//! - `Iz = D h ∫(∫x² dA + ∫y² dA) dζ`, `Ix = D h ∫∫y² dA dζ + D h³ ∫(ζ − ζ̄)² A dζ`,
//!   `Iy = D h ∫∫x² dA dζ + D h³ ∫(ζ − ζ̄)² A dζ`, about the mass centre.
//!
//! These are Yeadon's closed forms (1990-ii, Appendix): his `F1(a, b) … F5(a, b)` are the
//! integrals of `(1 + aζ)(1 + bζ)`, `ζ(1 + aζ)(1 + bζ)`, `ζ²(1 + aζ)(1 + bζ)`,
//! `(1 + aζ)(1 + bζ)³` and `(1 + aζ)²(1 + bζ)²` over `[0, 1]` with `a = (r₁ − r₀)/r₀`,
//! `b = (t₁ − t₀)/t₀`; here the same polynomials are integrated with `r` and `t` themselves
//! as the factors, `r₀t₀F1(a, b) = ∫rt dζ` and so on, which needs no division by `t₀` (the
//! reason yeadon swaps the stadia of a solid whose bottom is a circle).
//!
//! The semi-ellipsoid of base radius `r` and height `h`: `m = (2/3)πD r²h`, `z̄ = 3h/8`,
//! `Iz = (4/15)πD r⁴h`, `Ix = Iy = πD[(2/15) r²h (r² + h²) − (3/32) r²h³]`.

use crate::bodies::RigidBody;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// Which mass geometry of the solids and segments: yeadon 2.0.1's, or that of the shapes.
///
/// yeadon 2.0.1 departs from the exact mass geometry of its own shapes in three places,
/// and builds the right arm from the left arm's stadia; [`Yeadon`](Formulas::Yeadon)
/// reproduces all four, so that the results agree with yeadon's (and BicycleParameters')
/// to rounding, and [`Exact`](Formulas::Exact), the default, corrects them:
///
/// 1. a stadium solid's `Ix` (about the axis across its long axis): yeadon's (and the
///    formula its tests transcribe from Yeadon 1990-ii) has `4r₀t₀³F4(a, b)/3`, the
///    rectangle's second moment *along* the long axis, where the shape's is `4r₀³t₀F4(b, a)/3`
///    (`∫4tr³/3 dζ`, across it); `Iy` and `Iz` are the shape's;
/// 2. a stadium solid between two circles (a truncated cone: the upper arms, forearms,
///    thighs and shanks) has its mass centre at `h − z̄`, measured from the wrong end
///    (yeadon swaps the stadia when the bottom one is a circle, and undoes the swap only
///    when the new bottom one is not);
/// 3. a solid's and a segment's inertia in the global frame is `Rᵀ I R` where the frame's
///    rotation `R` (local to global, as it places the mass centres) gives `R I Rᵀ`: the
///    inertias of turned segments are turned the opposite way, so that their products of
///    inertia have the wrong sign (a rigid rotation of the whole body does not rotate its
///    inertia);
/// 4. the right arm's stadia are the left arm's (`La0p` … `La7w`; its lengths are the right
///    arm's), which only matters when the limbs are not averaged (`symmetric` off).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Formulas {
    /// As yeadon 2.0.1 computes them, with its four departures (for agreement with yeadon
    /// and BicycleParameters).
    Yeadon,
    /// The exact mass geometry of the shapes, turned with their segments, and the right
    /// arm's own stadia (the default).
    #[default]
    Exact,
}

crate::named!(Formulas, "formulas", [Yeadon => "yeadon", Exact => "exact"]);

/// A stadium: radius `r` (m) of its semicircular ends and thickness `t` (m), half the length
/// of its straight sides (zero for a circle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stadium {
    /// Radius of the semicircles, m.
    pub radius: f64,
    /// Half the length of the straight sides, m.
    pub thickness: f64,
}

impl Stadium {
    /// A circle of radius `radius` (m).
    pub fn circle(radius: f64) -> Self {
        Stadium {
            radius,
            thickness: 0.0,
        }
    }

    /// Perimeter `4t + 2πr`, m.
    pub fn perimeter(&self) -> f64 {
        4.0 * self.thickness + 2.0 * PI * self.radius
    }

    /// Width along the long axis, `2t + 2r`, m.
    pub fn width(&self) -> f64 {
        2.0 * self.thickness + 2.0 * self.radius
    }

    /// Depth across the long axis, `2r`, m.
    pub fn depth(&self) -> f64 {
        2.0 * self.radius
    }

    /// Area `4rt + πr²`, m².
    pub fn area(&self) -> f64 {
        4.0 * self.radius * self.thickness + PI * self.radius * self.radius
    }
}

/// The direction of a stadium solid's long axis in its frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Alignment {
    /// Along x (side to side, mediolateral): the torso, hands and feet but the heels.
    Mediolateral,
    /// Along y (front to back, anteroposterior): the heels (yeadon's `'AP'`).
    Anteroposterior,
}

/// A stadium solid: the loft of height `height` (m) from the stadium `bottom` (at `z = 0` of
/// its frame) to `top` (at `z = height`), long axis along `alignment`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StadiumSolid {
    /// The stadium at `z = 0`.
    pub bottom: Stadium,
    /// The stadium at `z = height`.
    pub top: Stadium,
    /// Height, m.
    pub height: f64,
    /// The long axis: x or y of the solid's frame.
    pub alignment: Alignment,
}

/// A semi-ellipsoid with a circular base of radius `radius` (m) at `z = 0` of its frame
/// and its apex at `z = height` (m): the top of the head (yeadon's solid `s7`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Semiellipsoid {
    /// Radius of the base, m.
    pub radius: f64,
    /// Height, m.
    pub height: f64,
}

/// A solid of the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A stadium solid (39 of the 40).
    Stadium(StadiumSolid),
    /// The semi-ellipsoid of the head.
    Semiellipsoid(Semiellipsoid),
}

/// A polynomial in `ζ` of degree at most 4, by its coefficients.
#[derive(Clone, Copy)]
struct Poly([f64; 5]);

impl Poly {
    /// `c0 + c1 ζ`.
    fn linear(c0: f64, c1: f64) -> Self {
        Poly([c0, c1, 0.0, 0.0, 0.0])
    }

    /// `∫₀¹ ζᵏ p(ζ) dζ`.
    fn moment(&self, k: usize) -> f64 {
        let mut s = 0.0;
        for (i, c) in self.0.iter().enumerate() {
            s += c / (i + k + 1) as f64;
        }
        s
    }
}

impl std::ops::Mul for Poly {
    type Output = Poly;
    /// The product, of degree at most 4 (the products of this module never exceed it).
    fn mul(self, other: Poly) -> Poly {
        let mut c = [0.0; 5];
        for (i, a) in self.0.iter().enumerate() {
            for (j, b) in other.0.iter().enumerate() {
                if i + j < 5 {
                    c[i + j] += a * b;
                }
            }
        }
        Poly(c)
    }
}

impl std::ops::Add for Poly {
    type Output = Poly;
    fn add(self, other: Poly) -> Poly {
        let mut c = self.0;
        for (ci, o) in c.iter_mut().zip(other.0) {
            *ci += o;
        }
        Poly(c)
    }
}

impl std::ops::Mul<Poly> for f64 {
    type Output = Poly;
    fn mul(self, p: Poly) -> Poly {
        Poly(p.0.map(|c| self * c))
    }
}

impl StadiumSolid {
    /// Volume `h ∫A dζ`, m³.
    pub fn volume(&self) -> f64 {
        let (r, t) = self.profiles();
        self.height * (4.0 * (r * t) + PI * (r * r)).moment(0)
    }

    /// `r(ζ)` and `t(ζ)`.
    fn profiles(&self) -> (Poly, Poly) {
        let (b, u) = (self.bottom, self.top);
        (
            Poly::linear(b.radius, u.radius - b.radius),
            Poly::linear(b.thickness, u.thickness - b.thickness),
        )
    }

    /// The solid of density `density` (kg/m³) in its frame (origin at the bottom stadium's
    /// centre, z toward the top): mass (kg), mass centre `(0, 0, z̄)` (m) and the principal
    /// inertia about it (kg m²), by the closed forms of the module, with yeadon's `Ix` and
    /// cone mass centre for [`Formulas::Yeadon`].
    pub fn body(&self, density: f64, formulas: Formulas) -> RigidBody {
        let h = self.height;
        let (r, t) = self.profiles();
        let area = 4.0 * (r * t) + PI * (r * r);
        let (a0, a1, a2) = (area.moment(0), area.moment(1), area.moment(2));
        let mass = density * h * a0;
        let zeta = a1 / a0;
        // ∫(ζ − ζ̄)² A dζ, the spread along the axis about the mass centre.
        let spread = a2 - zeta * a1;
        let r3 = r * r * r;
        let t3 = t * t * t;
        let along = (4.0 / 3.0) * (r * t3)
            + PI * (r * r * t * t)
            + (8.0 / 3.0) * (r3 * t)
            + (PI / 4.0) * (r3 * r);
        let across = match formulas {
            Formulas::Exact => (4.0 / 3.0) * (t * r3) + (PI / 4.0) * (r3 * r),
            // yeadon 2.0.1 (`StadiumSolid.calc_rel_properties`): `4 r0 t0³ F4(a, b) / 3`.
            Formulas::Yeadon => (4.0 / 3.0) * (r * t3) + (PI / 4.0) * (r3 * r),
        };
        let axial = density * h * h * h * spread;
        let ix = density * h * across.moment(0) + axial;
        let iy = density * h * along.moment(0) + axial;
        let iz = density * h * (along + across_exact(r, t)).moment(0);
        let mut z = h * zeta;
        if formulas == Formulas::Yeadon && self.bottom.thickness == 0.0 && self.top.thickness == 0.0
        {
            // yeadon 2.0.1 measures a truncated cone's mass centre from its top.
            z = h - z;
        }
        let (ix, iy) = match self.alignment {
            Alignment::Mediolateral => (ix, iy),
            Alignment::Anteroposterior => (iy, ix),
        };
        RigidBody::new(
            mass,
            Vector3::new(0.0, 0.0, z),
            Matrix3::from_diagonal(&Vector3::new(ix, iy, iz)),
        )
    }
}

/// `∫y² dA` of the stadium `(r, t)`: `4tr³/3 + πr⁴/4`.
fn across_exact(r: Poly, t: Poly) -> Poly {
    let r3 = r * r * r;
    (4.0 / 3.0) * (t * r3) + (PI / 4.0) * (r3 * r)
}

impl Semiellipsoid {
    /// Volume `(2/3)π r² h`, m³.
    pub fn volume(&self) -> f64 {
        2.0 / 3.0 * PI * self.radius * self.radius * self.height
    }

    /// The semi-ellipsoid of density `density` (kg/m³) in its frame (origin at the centre
    /// of its base, z toward the apex): mass (kg), mass centre `(0, 0, 3h/8)` (m) and the
    /// principal inertia about it (kg m²).
    pub fn body(&self, density: f64) -> RigidBody {
        let (r, h) = (self.radius, self.height);
        let mass = density * self.volume();
        let iz = density * 4.0 / 15.0 * PI * r.powi(4) * h;
        let ixy = density
            * PI
            * (2.0 / 15.0 * r * r * h * (r * r + h * h) - 3.0 / 32.0 * r * r * h.powi(3));
        RigidBody::new(
            mass,
            Vector3::new(0.0, 0.0, 3.0 / 8.0 * h),
            Matrix3::from_diagonal(&Vector3::new(ixy, ixy, iz)),
        )
    }
}

impl Shape {
    /// Height along the solid's z axis, m.
    pub fn height(&self) -> f64 {
        match self {
            Shape::Stadium(s) => s.height,
            Shape::Semiellipsoid(s) => s.height,
        }
    }

    /// Volume, m³.
    pub fn volume(&self) -> f64 {
        match self {
            Shape::Stadium(s) => s.volume(),
            Shape::Semiellipsoid(s) => s.volume(),
        }
    }

    /// The solid of density `density` (kg/m³) in its own frame ([`StadiumSolid::body`],
    /// [`Semiellipsoid::body`]).
    pub fn body(&self, density: f64, formulas: Formulas) -> RigidBody {
        match self {
            Shape::Stadium(s) => s.body(density, formulas),
            Shape::Semiellipsoid(s) => s.body(density),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gauss–Legendre points and weights of order `n` on `[a, b]`, by Newton's method on the
    /// Legendre polynomial `P_n` from Chebyshev starting points.
    fn gauss_legendre(n: usize, a: f64, b: f64) -> Vec<(f64, f64)> {
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                // P_n(x) and P_n'(x) by the three-term recurrence.
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            out.push((0.5 * (b - a) * x + 0.5 * (a + b), 0.5 * (b - a) * w));
        }
        out
    }

    /// Mass, first moments and second moments `∫ x_i x_j dm` of a density over a solid
    /// given as slices: for each height `z` (weight `wz`), the points `(x, y)` and weights
    /// of its cross-section.
    struct Moments {
        m: f64,
        first: Vector3<f64>,
        second: Matrix3<f64>,
    }

    impl Moments {
        fn add(&mut self, p: Vector3<f64>, w: f64) {
            self.m += w;
            self.first += p * w;
            self.second += p * p.transpose() * w;
        }

        /// The mass, mass centre and inertia about it.
        fn body(&self) -> RigidBody {
            let c = self.first / self.m;
            let central = self.second / self.m - c * c.transpose();
            let inertia = (Matrix3::identity() * central.trace() - central) * self.m;
            RigidBody::new(self.m, c, inertia)
        }
    }

    /// The stadium solid by quadrature of its shape: Gauss–Legendre over the height (the
    /// integrands are polynomials of degree at most 6 in z), over the rectangle's x and y,
    /// and over each semicircular cap in polar angle (x = t + r sin θ, half-height r cos θ,
    /// smooth in θ), all of high enough order to be exact to rounding.
    fn stadium_by_quadrature(s: &StadiumSolid, density: f64) -> RigidBody {
        let mut q = Moments {
            m: 0.0,
            first: Vector3::zeros(),
            second: Matrix3::zeros(),
        };
        for (z, wz) in gauss_legendre(8, 0.0, s.height) {
            let f = z / s.height;
            let r = s.bottom.radius + (s.top.radius - s.bottom.radius) * f;
            let t = s.bottom.thickness + (s.top.thickness - s.bottom.thickness) * f;
            let mut point = |x: f64, y: f64, w: f64| {
                let p = match s.alignment {
                    Alignment::Mediolateral => Vector3::new(x, y, z),
                    Alignment::Anteroposterior => Vector3::new(-y, x, z),
                };
                q.add(p, density * wz * w);
            };
            if t > 0.0 {
                for (x, wx) in gauss_legendre(6, -t, t) {
                    for (y, wy) in gauss_legendre(6, -r, r) {
                        point(x, y, wx * wy);
                    }
                }
            }
            for (theta, wt) in gauss_legendre(40, 0.0, PI / 2.0) {
                let (half, dx) = (r * theta.cos(), r * theta.cos());
                for (u, wu) in gauss_legendre(6, -1.0, 1.0) {
                    let y = half * u;
                    let w = wt * dx * wu * half;
                    point(t + r * theta.sin(), y, w);
                    point(-t - r * theta.sin(), y, w);
                }
            }
        }
        q.body()
    }

    /// The semi-ellipsoid by quadrature: z = h sin φ (the radius r cos φ is then smooth in
    /// φ), each disc in polar coordinates (Gauss–Legendre in the radius, the trapezoidal rule
    /// in the angle, exact for the trigonometric polynomials of the moments).
    fn semiellipsoid_by_quadrature(s: &Semiellipsoid, density: f64) -> RigidBody {
        let mut q = Moments {
            m: 0.0,
            first: Vector3::zeros(),
            second: Matrix3::zeros(),
        };
        for (phi, wp) in gauss_legendre(40, 0.0, PI / 2.0) {
            let z = s.height * phi.sin();
            let dz = s.height * phi.cos();
            let rho = s.radius * phi.cos();
            for (u, wu) in gauss_legendre(6, 0.0, rho) {
                for k in 0..8 {
                    let a = 2.0 * PI * k as f64 / 8.0;
                    let w = density * wp * dz * wu * u * (2.0 * PI / 8.0);
                    q.add(Vector3::new(u * a.cos(), u * a.sin(), z), w);
                }
            }
        }
        q.body()
    }

    /// `Exact`'s closed forms against quadrature of the shapes: mass, mass centre and all
    /// nine entries of the inertia to 1e-12 relative (to the mass, the height and the
    /// largest moment). The quadratures are exact to rounding for these smooth integrands
    /// (a few thousand points summed, so 1e-13 or so); 1e-12 leaves room for that and
    /// nothing else. `Yeadon`'s differ exactly where the `Formulas` docs say: its `Ix` by
    /// `D h ∫ 4r(t³ − r²t)/3 dζ` (before the anteroposterior swap), and a truncated cone's
    /// mass centre at `h − z̄`.
    #[test]
    fn the_closed_forms_are_the_shapes_by_quadrature() {
        let st = |radius, thickness| Stadium { radius, thickness };
        let ml = Alignment::Mediolateral;
        let solids = [
            // The torso's stadium to stadium, a circle to a stadium and back, a truncated
            // cone, a cylinder, a heel (anteroposterior).
            StadiumSolid {
                bottom: st(0.12, 0.05),
                top: st(0.09, 0.07),
                height: 0.18,
                alignment: ml,
            },
            StadiumSolid {
                bottom: st(0.03, 0.0),
                top: st(0.025, 0.02),
                height: 0.05,
                alignment: ml,
            },
            StadiumSolid {
                bottom: st(0.025, 0.02),
                top: st(0.03, 0.0),
                height: 0.05,
                alignment: ml,
            },
            StadiumSolid {
                bottom: st(0.04, 0.0),
                top: st(0.06, 0.0),
                height: 0.3,
                alignment: ml,
            },
            StadiumSolid {
                bottom: st(0.05, 0.0),
                top: st(0.05, 0.0),
                height: 0.2,
                alignment: ml,
            },
            StadiumSolid {
                bottom: st(0.035, 0.0),
                top: st(0.03, 0.028),
                height: 0.04,
                alignment: Alignment::Anteroposterior,
            },
        ];
        let d = 1050.0;
        let check = |name: &str, got: &RigidBody, want: &RigidBody, h: f64| {
            assert!(
                (got.mass - want.mass).abs() <= 1e-12 * want.mass,
                "{name} mass"
            );
            assert!(
                (got.centre - want.centre).norm() <= 1e-12 * h,
                "{name} centre {} {}",
                got.centre,
                want.centre
            );
            let scale = want.inertia.abs().max();
            assert!(
                (got.inertia - want.inertia).abs().max() <= 1e-12 * scale,
                "{name} inertia\n{}{}",
                got.inertia,
                want.inertia
            );
        };
        for (i, s) in solids.iter().enumerate() {
            let by_quadrature = stadium_by_quadrature(s, d);
            check(
                &format!("solid {i}"),
                &s.body(d, Formulas::Exact),
                &by_quadrature,
                s.height,
            );
            // yeadon's: the same but for Ix and a cone's mass centre.
            let y = s.body(d, Formulas::Yeadon);
            let (r, t) = s.profiles();
            let slip = d
                * s.height
                * ((4.0 / 3.0) * (r * t * t * t) + (-4.0 / 3.0) * (r * r * r * t)).moment(0);
            let axis = match s.alignment {
                Alignment::Mediolateral => 0,
                Alignment::Anteroposterior => 1,
            };
            let mut want = by_quadrature;
            want.inertia[(axis, axis)] += slip;
            if s.bottom.thickness == 0.0 && s.top.thickness == 0.0 {
                want.centre.z = s.height - want.centre.z;
            }
            check(&format!("solid {i}, yeadon's"), &y, &want, s.height);
        }
        let head = Semiellipsoid {
            radius: 0.095,
            height: 0.12,
        };
        check(
            "head",
            &head.body(d),
            &semiellipsoid_by_quadrature(&head, d),
            head.height,
        );
        assert!((head.volume() * d - head.body(d).mass).abs() < 1e-15);
    }

    /// The polynomial form is Yeadon's: his `F1` … `F5` (1990-ii, Appendix) and his mass,
    /// mass centre and moments, written out as yeadon 2.0.1 writes them, for a solid whose
    /// bottom is not a circle.
    #[test]
    fn the_polynomial_integrals_are_yeadon_s_closed_forms() {
        let f1 = |a: f64, b: f64| 1.0 + (a + b) * 0.5 + a * b / 3.0;
        let f2 = |a: f64, b: f64| 0.5 + (a + b) / 3.0 + a * b * 0.25;
        let f3 = |a: f64, b: f64| 1.0 / 3.0 + (a + b) / 4.0 + a * b * 0.2;
        let f4 = |a: f64, b: f64| {
            1.0 + (a + 3.0 * b) * 0.5
                + (a * b + b * b)
                + (3.0 * a * b * b + b.powi(3)) * 0.25
                + a * b.powi(3) * 0.2
        };
        let f5 = |a: f64, b: f64| {
            1.0 + (a + b)
                + (a * a + 4.0 * a * b + b * b) / 3.0
                + a * b * (a + b) * 0.5
                + a * a * b * b * 0.2
        };
        let s = StadiumSolid {
            bottom: Stadium {
                radius: 0.12,
                thickness: 0.05,
            },
            top: Stadium {
                radius: 0.09,
                thickness: 0.07,
            },
            height: 0.18,
            alignment: Alignment::Mediolateral,
        };
        let (d, h) = (1010.0, s.height);
        let (r0, t0, r1, t1) = (0.12, 0.05, 0.09, 0.07);
        let (a, b) = ((r1 - r0) / r0, (t1 - t0) / t0);
        let mass = d * h * r0 * (4.0 * t0 * f1(a, b) + PI * r0 * f1(a, a));
        let zcom = d * h * h * (4.0 * r0 * t0 * f2(a, b) + PI * r0 * r0 * f2(a, a)) / mass;
        let iz = d
            * h
            * (4.0 * r0 * t0.powi(3) * f4(a, b) / 3.0
                + PI * r0 * r0 * t0 * t0 * f5(a, b)
                + 4.0 * r0.powi(3) * t0 * f4(b, a)
                + PI * r0.powi(4) * f4(a, a) * 0.5);
        let z2 = d * h.powi(3) * (4.0 * r0 * t0 * f3(a, b) + PI * r0 * r0 * f3(a, a));
        let iy = d
            * h
            * (4.0 * r0 * t0.powi(3) * f4(a, b) / 3.0
                + PI * r0 * r0 * t0 * t0 * f5(a, b)
                + 8.0 * r0.powi(3) * t0 * f4(b, a) / 3.0
                + PI * r0.powi(4) * f4(a, a) * 0.25)
            + z2
            - mass * zcom * zcom;
        let ix_yeadon =
            d * h * (4.0 * r0 * t0.powi(3) * f4(a, b) / 3.0 + PI * r0.powi(4) * f4(a, a) * 0.25)
                + z2
                - mass * zcom * zcom;
        let ix_exact =
            d * h * (4.0 * r0.powi(3) * t0 * f4(b, a) / 3.0 + PI * r0.powi(4) * f4(a, a) * 0.25)
                + z2
                - mass * zcom * zcom;
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-13 * y.abs();
        for (formulas, ix) in [(Formulas::Yeadon, ix_yeadon), (Formulas::Exact, ix_exact)] {
            let body = s.body(d, formulas);
            assert!(close(body.mass, mass), "{formulas}");
            assert!(close(body.centre.z, zcom), "{formulas}");
            assert!(close(body.inertia[(0, 0)], ix), "{formulas}");
            assert!(close(body.inertia[(1, 1)], iy), "{formulas}");
            assert!(close(body.inertia[(2, 2)], iz), "{formulas}");
        }
        assert!(close(s.volume() * d, mass));
    }
}
