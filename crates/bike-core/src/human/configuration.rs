//! The configuration of Yeadon's human: 21 joint angles (rad) that orient each segment
//! relative to its parent by body-fixed x-y-z rotations (Euler 1-2-3 angles; Yeadon, M. R.
//! (1990) "The simulation of aerial movement I: the determination of orientation angles from
//! film data", *J. Biomech.* 23(1):59–66), with the names and ranges of yeadon's
//! `Human.CFGnames` and `Human.CFGbounds` and its documentation page "Configuration".
//!
//! A configuration file ([`Configuration::parse`]) is yeadon's (`misc/CFGtemplate.txt`): a
//! flat YAML mapping of the 21 names to radians.

use super::text::{self, Entry};
use crate::error::ParameterError;
use crate::names::Named;
use nalgebra::Matrix3;
use std::f64::consts::PI;
use std::path::Path;

/// The number of joint angles.
pub const JOINT_ANGLE_COUNT: usize = 21;

/// One of the 21 joint angles of Yeadon's human (rad), named as yeadon names them. Each
/// turns a segment relative to its parent about the parent's axes after the previous
/// rotations (body-fixed x, then y, then z; x to the left, y to the back, z up when all
/// angles are zero).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum JointAngle {
    /// The pelvis about the global x axis (first of its three), rad.
    Somersault,
    /// The pelvis about its y axis after the somersault, rad.
    Tilt,
    /// The pelvis about its z axis after the somersault and tilt, rad.
    Twist,
    /// The thorax relative to the pelvis about the pelvis's x axis, rad.
    PTsagittalFlexion,
    /// The thorax relative to the pelvis about its y axis after the flexion, rad.
    PTbending,
    /// The chest-head relative to the thorax about its z axis, after the flexion, rad.
    TCspinalTorsion,
    /// The chest-head relative to the thorax about the thorax's x axis, rad.
    TCsagittalSpinalFlexion,
    /// The left upper arm relative to the chest-head about its x axis, rad.
    CA1extension,
    /// The left upper arm about its y axis after the extension, rad.
    CA1adduction,
    /// The left upper arm about its z axis (its long axis) after the extension and
    /// adduction, rad.
    CA1rotation,
    /// The right upper arm relative to the chest-head about its x axis, rad.
    CB1extension,
    /// The right upper arm about its y axis after the extension, rad.
    CB1abduction,
    /// The right upper arm about its z axis (its long axis) after the extension and
    /// abduction, rad.
    CB1rotation,
    /// The left forearm-hand relative to the left upper arm about its x axis (the elbow),
    /// rad.
    A1A2extension,
    /// The right forearm-hand relative to the right upper arm about its x axis (the elbow),
    /// rad.
    B1B2extension,
    /// The left thigh relative to the pelvis about its x axis, rad.
    PJ1extension,
    /// The left thigh about its y axis after the extension, rad.
    PJ1adduction,
    /// The right thigh relative to the pelvis about its x axis, rad.
    PK1extension,
    /// The right thigh about its y axis after the extension, rad.
    PK1abduction,
    /// The left shank-foot relative to the left thigh about its x axis (the knee), rad.
    J1J2flexion,
    /// The right shank-foot relative to the right thigh about its x axis (the knee), rad.
    K1K2flexion,
}

crate::named!(JointAngle, "human joint angle", [
    Somersault => "somersault",
    Tilt => "tilt",
    Twist => "twist",
    PTsagittalFlexion => "PTsagittalFlexion",
    PTbending => "PTbending",
    TCspinalTorsion => "TCspinalTorsion",
    TCsagittalSpinalFlexion => "TCsagittalSpinalFlexion",
    CA1extension => "CA1extension",
    CA1adduction => "CA1adduction",
    CA1rotation => "CA1rotation",
    CB1extension => "CB1extension",
    CB1abduction => "CB1abduction",
    CB1rotation => "CB1rotation",
    A1A2extension => "A1A2extension",
    B1B2extension => "B1B2extension",
    PJ1extension => "PJ1extension",
    PJ1adduction => "PJ1adduction",
    PK1extension => "PK1extension",
    PK1abduction => "PK1abduction",
    J1J2flexion => "J1J2flexion",
    K1K2flexion => "K1K2flexion",
]);

impl JointAngle {
    /// The range yeadon allows (`Human.CFGbounds`), `(low, high)` rad, both ends included.
    pub fn bounds(self) -> (f64, f64) {
        use JointAngle::*;
        match self {
            Somersault | Tilt | Twist | CA1rotation | CB1rotation => (-PI, PI),
            PTsagittalFlexion => (-PI / 2.0, PI),
            PTbending | TCspinalTorsion | TCsagittalSpinalFlexion | PJ1adduction | PK1abduction => {
                (-PI / 2.0, PI / 2.0)
            }
            CA1extension | CB1extension | PJ1extension | PK1extension => (-PI, PI / 2.0),
            CA1adduction => (-3.0 * PI / 2.0, PI / 2.0),
            CB1abduction => (-PI / 2.0, 3.0 * PI / 2.0),
            A1A2extension | B1B2extension => (-PI, 0.0),
            J1J2flexion | K1K2flexion => (0.0, PI),
        }
    }

    /// [`bounds`](Self::bounds) in words, in multiples of π (`[-π/2, π]`).
    fn bounds_text(self) -> &'static str {
        use JointAngle::*;
        match self {
            Somersault | Tilt | Twist | CA1rotation | CB1rotation => "[-π, π]",
            PTsagittalFlexion => "[-π/2, π]",
            PTbending | TCspinalTorsion | TCsagittalSpinalFlexion | PJ1adduction | PK1abduction => {
                "[-π/2, π/2]"
            }
            CA1extension | CB1extension | PJ1extension | PK1extension => "[-π, π/2]",
            CA1adduction => "[-3π/2, π/2]",
            CB1abduction => "[-π/2, 3π/2]",
            A1A2extension | B1B2extension => "[-π, 0]",
            J1J2flexion | K1K2flexion => "[0, π]",
        }
    }
}

/// The 21 joint angles of one configuration (rad), each within yeadon's range.
///
/// The default is yeadon's: every angle zero, standing with the arms down.
///
/// ```
/// use bike_core::human::{Configuration, JointAngle};
/// let c = Configuration::parse("somersault: 0.284488668\n")
///     .unwrap_err()
///     .to_string();
/// assert_eq!(c, "human joint angle `tilt`: missing (a configuration gives all 21 angles)");
/// let c = Configuration::zero().with(JointAngle::Somersault, 0.2845)?;
/// assert_eq!(c[JointAngle::Somersault], 0.2845);
/// assert!(Configuration::zero().with(JointAngle::K1K2flexion, -0.1).is_err());
/// # Ok::<(), bike_core::ParameterError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Configuration {
    angles: [f64; JOINT_ANGLE_COUNT],
}

fn error(key: impl Into<String>, location: String, reason: impl Into<String>) -> ParameterError {
    ParameterError::HumanJointAngle {
        key: key.into(),
        location,
        reason: reason.into(),
    }
}

/// `value` (rad) if it lies within the range of `angle`.
fn check(
    angle: JointAngle,
    value: f64,
    location: impl FnOnce() -> String,
) -> Result<f64, ParameterError> {
    let (low, high) = angle.bounds();
    if !value.is_finite() {
        return Err(error(
            angle.as_str(),
            location(),
            format!("must be a finite number of radians, got {value}"),
        ));
    }
    if value < low || value > high {
        return Err(error(
            angle.as_str(),
            location(),
            format!(
                "{value} rad is out of yeadon's range {} ({low} to {high} rad)",
                angle.bounds_text()
            ),
        ));
    }
    Ok(value)
}

impl Configuration {
    /// Every angle zero: standing upright, arms down (yeadon's default).
    pub fn zero() -> Self {
        Configuration::default()
    }

    /// The angles `angles` (rad) in the order of [`JointAngle`] (yeadon's `Human.CFGnames`).
    /// Errors: an angle that is not finite or outside its range
    /// ([`ParameterError::HumanJointAngle`]).
    pub fn new(angles: [f64; JOINT_ANGLE_COUNT]) -> Result<Self, ParameterError> {
        for (angle, &v) in JointAngle::ALL.iter().zip(&angles) {
            check(*angle, v, String::new)?;
        }
        Ok(Configuration { angles })
    }

    /// The angles from `(name, radians)` pairs, every one of the 21 once: yeadon's
    /// dictionary input (`Human(meas, CFG=dict)`, `Human.set_CFG_dict`).
    ///
    /// Errors ([`ParameterError::HumanJointAngle`]): an unknown name, a name given twice, an
    /// angle out of range, an angle missing.
    pub fn from_pairs<'a>(
        pairs: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<Self, ParameterError> {
        let mut angles = [None; JOINT_ANGLE_COUNT];
        for (name, value) in pairs {
            let angle = angle_of(name, String::new())?;
            if angles[angle as usize].is_some() {
                return Err(ParameterError::Repeated {
                    key: name.to_string(),
                    location: String::new(),
                });
            }
            angles[angle as usize] = Some(check(angle, value, String::new)?);
        }
        complete(&angles)
    }

    /// Parse the text of a yeadon configuration file (`misc/CFGtemplate.txt`): `name: value`
    /// lines of all 21 joint angles in radians (a value may also carry the unit `deg`, as
    /// every angle this crate reads may; yeadon itself reads radians only), `#` comments.
    ///
    /// Errors, each naming the angle and, but for a missing one, its line
    /// ([`ParameterError::HumanJointAngle`]): an unknown name, a name without a value, a
    /// value that is not a number, an angle outside yeadon's range (`Human.CFGbounds`;
    /// yeadon itself only prints a warning), an angle missing; a name given twice
    /// ([`ParameterError::Repeated`]) and lines that are not `name: value`
    /// ([`ParameterError::Syntax`]).
    pub fn parse(text: &str) -> Result<Self, ParameterError> {
        let mut angles = [None; JOINT_ANGLE_COUNT];
        for e in text::entries(text, "yeadon configuration")? {
            let angle = angle_of(e.key, e.location())?;
            if angles[angle as usize].is_some() {
                return Err(ParameterError::Repeated {
                    key: e.key.to_string(),
                    location: e.location(),
                });
            }
            let value = radians(&e)?;
            angles[angle as usize] = Some(check(angle, value, || e.location())?);
        }
        complete(&angles)
    }

    /// Read a yeadon configuration file ([`parse`](Self::parse)); errors name the file.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, ParameterError> {
        let path = path.as_ref();
        let contents = std::fs::read_to_string(path).map_err(|e| ParameterError::Io {
            path: path.display().to_string(),
            source: e.into(),
        })?;
        Self::parse(&contents).map_err(|e| text::at_path(e, path))
    }

    /// The joint angle `angle`, rad.
    pub fn get(&self, angle: JointAngle) -> f64 {
        self.angles[angle as usize]
    }

    /// All 21 angles (rad), in the order of [`JointAngle`].
    pub fn angles(&self) -> &[f64; JOINT_ANGLE_COUNT] {
        &self.angles
    }

    /// This configuration with `angle` set to `value` (rad; yeadon's `Human.set_CFG`).
    /// Errors: a value that is not finite or out of range
    /// ([`ParameterError::HumanJointAngle`]).
    pub fn with(mut self, angle: JointAngle, value: f64) -> Result<Self, ParameterError> {
        self.angles[angle as usize] = check(angle, value, String::new)?;
        Ok(self)
    }
}

impl std::ops::Index<JointAngle> for Configuration {
    type Output = f64;
    /// The joint angle `angle`, rad.
    fn index(&self, angle: JointAngle) -> &f64 {
        &self.angles[angle as usize]
    }
}

/// The angle of a name, or an error naming it.
fn angle_of(name: &str, location: String) -> Result<JointAngle, ParameterError> {
    JointAngle::from_name(name).map_err(|_| {
        error(
            name,
            location,
            "not one of yeadon's 21 joint angles (somersault, tilt, twist, PTsagittalFlexion, …, K1K2flexion)",
        )
    })
}

/// The radians of an entry (a number, or an angle with `deg`), or an error naming its key.
fn radians(e: &Entry<'_>) -> Result<f64, ParameterError> {
    let Some(text) = e.value else {
        return Err(error(e.key, e.location(), "has no value"));
    };
    if crate::units::in_degrees(text) {
        return crate::units::parse_angle(text).map_err(|_| {
            error(
                e.key,
                e.location(),
                format!("must be a number of radians (or degrees with `deg`), got `{text}`"),
            )
        });
    }
    text::number(text).ok_or_else(|| {
        error(
            e.key,
            e.location(),
            format!("must be a number of radians, got `{text}`"),
        )
    })
}

/// All 21 angles, or an error naming the first missing one.
fn complete(angles: &[Option<f64>; JOINT_ANGLE_COUNT]) -> Result<Configuration, ParameterError> {
    if let Some(i) = angles.iter().position(Option::is_none) {
        return Err(error(
            JointAngle::ALL[i].as_str(),
            String::new(),
            "missing (a configuration gives all 21 angles)",
        ));
    }
    Ok(Configuration {
        angles: angles.map(|a| a.unwrap_or_default()),
    })
}

/// The rotation matrix of body-fixed x-y-z (Euler 1-2-3) angles `[a, b, c]` (rad):
/// `R = Rx(a) Ry(b) Rz(c)`, which takes a vector's components in the rotated frame to the
/// reference frame's, `v_ref = R v_rot` (yeadon's `inertia.euler_123`; Yeadon 1990-i).
///
/// ```
/// use bike_core::human::euler_123;
/// use bike_core::nalgebra::Vector3;
/// // A quarter turn about x takes the rotated frame's z axis to the reference frame's -y.
/// let r = euler_123([std::f64::consts::FRAC_PI_2, 0.0, 0.0]);
/// assert!((r * Vector3::z() - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
/// ```
pub fn euler_123<T: crate::scalar::Real>([a, b, c]: [T; 3]) -> Matrix3<T> {
    let (s1, c1) = a.sin_cos();
    let (s2, c2) = b.sin_cos();
    let (s3, c3) = c.sin_cos();
    Matrix3::new(
        c2 * c3,
        -c2 * s3,
        s2,
        s1 * s2 * c3 + c1 * s3,
        -s1 * s2 * s3 + c1 * c3,
        -s1 * c2,
        -c1 * s2 * c3 + s1 * s3,
        c1 * s2 * s3 + s1 * c3,
        c1 * c2,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form is the product of the three elementary rotations, in that order.
    #[test]
    fn euler_123_is_rx_ry_rz() {
        let [a, b, c]: [f64; 3] = [0.3, -1.1, 2.4];
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, a.cos(), -a.sin(), 0.0, a.sin(), a.cos());
        let ry = Matrix3::new(b.cos(), 0.0, b.sin(), 0.0, 1.0, 0.0, -b.sin(), 0.0, b.cos());
        let rz = Matrix3::new(c.cos(), -c.sin(), 0.0, c.sin(), c.cos(), 0.0, 0.0, 0.0, 1.0);
        assert!((euler_123([a, b, c]) - rx * ry * rz).norm() < 1e-15);
    }

    #[test]
    fn bounds_are_yeadon_s_and_inclusive() {
        assert_eq!(JointAngle::ALL.len(), JOINT_ANGLE_COUNT);
        assert_eq!(
            JointAngle::CA1adduction.bounds(),
            (-3.0 * PI / 2.0, PI / 2.0)
        );
        for &angle in JointAngle::ALL {
            let (low, high) = angle.bounds();
            for v in [low, high] {
                assert!(Configuration::zero().with(angle, v).is_ok(), "{angle} {v}");
            }
            let e = Configuration::zero().with(angle, high + 1e-9).unwrap_err();
            assert!(
                e.to_string()
                    .starts_with(&format!("human joint angle `{angle}`"))
            );
        }
    }

    #[test]
    fn degrees_are_read_as_radians() {
        let mut text = String::new();
        for angle in JointAngle::ALL {
            text.push_str(&format!("{angle}: 0\n"));
        }
        let text = text.replace("somersault: 0", "somersault: 16.3deg");
        let c = Configuration::parse(&text).unwrap();
        assert!((c[JointAngle::Somersault] - 16.3f64.to_radians()).abs() < 1e-16);
    }
}
