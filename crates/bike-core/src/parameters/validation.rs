//! Whether a parameter set describes a bicycle the models can compute with.
//!
//! Errors are what no model can use: numbers that are not finite, masses, radii, wheelbase or
//! gravity that are not positive, a steer axis at a right angle, and inertia tensors that are
//! not positive definite (the kinetic energy must be positive for every motion). Warnings
//! ([`ParameterWarning`]) are what no rigid body can have but the equations of motion do not
//! mind: principal moments that break the triangle inequality `I3 <= I1 + I2`. Measured
//! bicycles do this within their measurement error (BicycleParameters' Browser, Yellow and
//! Yellowrev frames), so they are accepted with a warning; a strict check refuses them
//! ([`Parameters::validate_strict`]).

use super::Parameters;
use crate::error::ParameterError;

/// Something about a valid parameter set that no physical body can have, which the models
/// accept: a body whose principal moments of inertia break the triangle inequality.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ParameterWarning {
    /// The largest principal moment `I3` of a body exceeds the sum `I1 + I2` of the other two
    /// (for a wheel, with moments `(Ixx, Ixx, Iyy)`: the polar moment exceeds twice the
    /// diametral one).
    TriangleInequality {
        /// Body label: `R` rear wheel, `B` rear frame, `H` front frame, `F` front wheel.
        body: &'static str,
        /// The keys that make up its tensor.
        fields: &'static str,
        /// Principal moments of inertia, ascending, kg m².
        moments: [f64; 3],
        /// By how much the inequality is broken, `I3 - (I1 + I2)`, kg m² (positive).
        margin: f64,
    },
}

impl ParameterWarning {
    /// The error a strict check makes of this warning.
    pub fn to_error(&self) -> ParameterError {
        match *self {
            ParameterWarning::TriangleInequality {
                body,
                fields,
                moments,
                ..
            } => ParameterError::InertiaTriangleInequality {
                body,
                fields,
                moments,
            },
        }
    }
}

impl std::fmt::Display for ParameterWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParameterWarning::TriangleInequality {
                body,
                fields,
                moments,
                margin,
            } => write!(
                f,
                "inertia of body {body} ({fields}) breaks the triangle inequality of principal \
                 moments by {} kg m^2, {:.2} % of the largest (moments {}, {}, {} kg m^2): no \
                 rigid body has it, the equations of motion accept it",
                significant(*margin),
                100.0 * margin / moments[2],
                significant(moments[0]),
                significant(moments[1]),
                significant(moments[2]),
            ),
        }
    }
}

/// A number to four significant digits, in fixed notation where that stays short.
fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor();
    if (-4.0..6.0).contains(&magnitude) {
        format!("{x:.*}", (3.0 - magnitude).max(0.0) as usize)
    } else {
        format!("{x:.3e}")
    }
}

/// Principal moments of `[[ixx, 0, ixz], [0, iyy, 0], [ixz, 0, izz]]`, ascending.
pub fn principal_moments(ixx: f64, iyy: f64, izz: f64, ixz: f64) -> [f64; 3] {
    let mean = 0.5 * (ixx + izz);
    let radius = (0.25 * (ixx - izz) * (ixx - izz) + ixz * ixz).sqrt();
    let mut m = [mean - radius, mean + radius, iyy];
    m.sort_by(f64::total_cmp);
    m
}

/// How definite an inertia tensor must be: positive definite for the nonlinear model,
/// positive semidefinite (to round-off) for the linear model, which takes point masses.
#[derive(Clone, Copy)]
enum Definiteness {
    Positive,
    Semi,
}

/// One body's inertia: its label, keys and principal moments.
struct BodyMoments {
    body: &'static str,
    fields: &'static str,
    moments: [f64; 3],
}

impl Parameters {
    /// The four bodies' principal moments: frames from their tensors, wheels as
    /// `(Ixx, Ixx, Iyy)`.
    fn body_moments(&self) -> [BodyMoments; 4] {
        let wheel = |diametral: f64, polar: f64| {
            let mut m = [diametral, diametral, polar];
            m.sort_by(f64::total_cmp);
            m
        };
        [
            BodyMoments {
                body: "R",
                fields: "IRxx, IRyy",
                moments: wheel(self.IRxx, self.IRyy),
            },
            BodyMoments {
                body: "B",
                fields: "IBxx, IByy, IBzz, IBxz",
                moments: principal_moments(self.IBxx, self.IByy, self.IBzz, self.IBxz),
            },
            BodyMoments {
                body: "H",
                fields: "IHxx, IHyy, IHzz, IHxz",
                moments: principal_moments(self.IHxx, self.IHyy, self.IHzz, self.IHxz),
            },
            BodyMoments {
                body: "F",
                fields: "IFxx, IFyy",
                moments: wheel(self.IFxx, self.IFyy),
            },
        ]
    }

    /// Check that the parameters describe a bicycle of the nonlinear (and linear) model, and
    /// return the warnings about them ([`ParameterWarning`]).
    ///
    /// Rejects, naming the key and value: non-finite numbers; non-positive masses, wheel
    /// radii, wheel moments, wheelbase or gravity; `|lam| >= pi/2`; frame inertia tensors
    /// (`IB*`, `IH*`) that are not positive definite. Warns where a body's principal moments
    /// break the triangle inequality (a wheel's polar moment above twice its diametral one).
    ///
    /// ```
    /// let mut p = bike_core::Parameters::benchmark();
    /// assert!(p.validate().unwrap().is_empty());
    /// p.mR = -1.0;
    /// let err = p.validate().unwrap_err();
    /// assert_eq!(err.to_string(), "parameter `mR` must be positive, got -1");
    /// ```
    pub fn validate(&self) -> Result<Vec<ParameterWarning>, ParameterError> {
        self.check_finite()?;
        let scales = [("w", self.w), ("g", self.g)];
        for (field, value) in scales.into_iter().chain(self.bodies_sizes()) {
            if value <= 0.0 {
                return Err(ParameterError::NotPositive { field, value });
            }
        }
        self.check_tilt()?;
        self.check_frame_inertias(Definiteness::Positive)?;
        Ok(self.warnings())
    }

    /// [`validate`](Self::validate), with every warning an error: for those who want
    /// inertias that a rigid body can have.
    ///
    /// ```
    /// let mut p = bike_core::Parameters::benchmark();
    /// p.IByy = 30.0; // more than IBxx + IBzz
    /// assert_eq!(p.validate().unwrap().len(), 1);
    /// assert!(p.validate_strict().is_err());
    /// ```
    pub fn validate_strict(&self) -> Result<(), ParameterError> {
        match self.validate()?.first() {
            Some(w) => Err(w.to_error()),
            None => Ok(()),
        }
    }

    /// Check that the parameters define a linear model (`M q'' + v C1 q' + (g K0 + v² K2) q
    /// = f`), which admits more than the nonlinear model: wheels of zero radius (skates, with
    /// no spin: `IRyy = 0` when `rR = 0`), zero wheel masses and inertias, and point-mass
    /// frames, as in the two-mass-skate bicycle of Kooijman et al. (2011); and return the
    /// warnings about them. Rejects, naming the key and value: non-finite numbers;
    /// non-positive wheelbase or gravity; negative masses, radii or moments; no front
    /// assembly mass (`mH + mF = 0`); `|lam| >= pi/2`; frame tensors that are not positive
    /// semidefinite. [`validate`](Self::validate) implies this. The mass matrix `M` must also
    /// be positive definite, which [`LinearModel::new`](crate::LinearModel::new) checks.
    ///
    /// ```
    /// let skate = bike_core::Parameters::two_mass_skate();
    /// assert!(skate.validate_linear().is_ok());
    /// assert!(skate.validate().is_err()); // no nonlinear model without wheel radii
    /// ```
    pub fn validate_linear(&self) -> Result<Vec<ParameterWarning>, ParameterError> {
        self.check_finite()?;
        for (field, value) in [("w", self.w), ("g", self.g)] {
            if value <= 0.0 {
                return Err(ParameterError::NotPositive { field, value });
            }
        }
        for (field, value) in self.bodies_sizes() {
            if value < 0.0 {
                return Err(ParameterError::Negative { field, value });
            }
        }
        if self.mH + self.mF <= 0.0 {
            return Err(ParameterError::NotPositive {
                field: "mH",
                value: self.mH,
            });
        }
        self.check_tilt()?;
        self.check_frame_inertias(Definiteness::Semi)?;
        for (polar_field, polar, radius) in
            [("IRyy", self.IRyy, self.rR), ("IFyy", self.IFyy, self.rF)]
        {
            if radius == 0.0 && polar != 0.0 {
                return Err(ParameterError::OutOfRange {
                    field: polar_field,
                    value: polar,
                    requirement: "a wheel of zero radius (a skate) has no spin: the polar moment must be 0",
                });
            }
        }
        Ok(self.warnings())
    }

    /// The wheel radii, the four masses and the wheel moments: positive for the nonlinear
    /// model, not negative for the linear one.
    fn bodies_sizes(&self) -> [(&'static str, f64); 10] {
        [
            ("rR", self.rR),
            ("rF", self.rF),
            ("mR", self.mR),
            ("mB", self.mB),
            ("mH", self.mH),
            ("mF", self.mF),
            ("IRxx", self.IRxx),
            ("IRyy", self.IRyy),
            ("IFxx", self.IFxx),
            ("IFyy", self.IFyy),
        ]
    }

    /// Bodies whose principal moments break the triangle inequality `I3 <= I1 + I2`, with a
    /// relative allowance of a few ulps for planar bodies and thin rings, which satisfy it
    /// with equality.
    fn warnings(&self) -> Vec<ParameterWarning> {
        self.body_moments()
            .into_iter()
            .filter_map(|b| {
                let [i1, i2, i3] = b.moments;
                let margin = i3 - (i1 + i2);
                (i3 > (i1 + i2) * (1.0 + 4.0 * f64::EPSILON)).then_some(
                    ParameterWarning::TriangleInequality {
                        body: b.body,
                        fields: b.fields,
                        moments: b.moments,
                        margin,
                    },
                )
            })
            .collect()
    }

    fn check_finite(&self) -> Result<(), ParameterError> {
        for (field, value) in self.entries() {
            if !value.is_finite() {
                return Err(ParameterError::NonFinite { field, value });
            }
        }
        Ok(())
    }

    fn check_tilt(&self) -> Result<(), ParameterError> {
        if self.lam.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(ParameterError::OutOfRange {
                field: "lam",
                value: self.lam,
                requirement: "|lam| < pi/2",
            });
        }
        Ok(())
    }

    /// The frames' tensors are positive definite (or semidefinite to round-off).
    fn check_frame_inertias(&self, definiteness: Definiteness) -> Result<(), ParameterError> {
        for b in &self.body_moments()[1..3] {
            let m = b.moments;
            let refused = match definiteness {
                Definiteness::Positive => m[0] <= 0.0,
                Definiteness::Semi => {
                    m[0] < -4.0 * f64::EPSILON * m[2].abs().max(f64::MIN_POSITIVE)
                }
            };
            if refused {
                return Err(ParameterError::InertiaNotPositiveDefinite {
                    body: b.body,
                    fields: b.fields,
                    moments: m,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn principal_moments_of_rotated_tensor() {
        // diag(1, 2, 3) rotated about y by 0.3 rad.
        let (s, c) = 0.3f64.sin_cos();
        let (a, b) = (1.0, 3.0);
        let ixx = a * c * c + b * s * s;
        let izz = a * s * s + b * c * c;
        let ixz = (b - a) * s * c;
        let m = principal_moments(ixx, 2.0, izz, ixz);
        for (x, y) in m.iter().zip([1.0, 2.0, 3.0]) {
            assert!((x - y).abs() < 1e-14);
        }
    }

    #[test]
    fn the_margin_is_the_excess_of_the_largest_moment() {
        let mut p = Parameters::benchmark();
        p.IRyy = 0.13; // twice IRxx is 0.1206
        let w = p.validate().unwrap();
        assert_eq!(w.len(), 1);
        let ParameterWarning::TriangleInequality { body, margin, .. } = &w[0];
        assert_eq!(*body, "R");
        assert!((margin - (0.13 - 0.1206)).abs() < 1e-15);
        let text = w[0].to_string();
        assert!(
            text.contains("body R (IRxx, IRyy)") && text.contains("by 0.009400 kg m^2"),
            "{text}"
        );
    }

    #[test]
    fn significant_digits() {
        assert_eq!(significant(0.0300001), "0.03000");
        assert_eq!(significant(13.125), "13.12");
        assert_eq!(significant(6.8e-4), "0.0006800");
        assert_eq!(significant(6.8e-5), "6.800e-5");
        assert_eq!(significant(3.0e-7), "3.000e-7");
    }
}
