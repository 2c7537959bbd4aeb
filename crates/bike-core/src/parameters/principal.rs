//! The principal parameterization of Moore & Hubbard (2019), "Expanded optimization for
//! discovering optimal lateral handling bicycles" (BMD 2019), used by BicycleParameters'
//! YAML sets (`parameterization: principal`).
//!
//! It describes five bodies — rear frame `D`, rider `P` (together the benchmark's `B`), front
//! frame `H`, wheels `R` and `F` — by their masses, mass centres and principal radii of
//! gyration: `k*yy` about the lateral axis and `k*aa`, `k*bb` about the two principal axes
//! in the plane of symmetry, the `a` axis turned by `alpha*` from x about y. A body's inertia
//! in the benchmark axes is then `m R diag(kaa², kyy², kbb²) Rᵀ` with `R` the rotation about
//! y by `alpha`, and the rear frame and rider combine by the parallel-axis theorem.

#![allow(non_snake_case)] // the published symbols

use super::Parameters;
use super::conversions::{rot_y, tensor};
use super::entries::{Aside, Entry, FileNote, ParameterFile, SPEED_IGNORED, agrees};
use crate::bodies::RigidBody;
use crate::error::ParameterError;
use nalgebra::{Matrix3, Vector3};

/// The principal parameters of Moore & Hubbard (2019), SI units and radians: the minimal set
/// (BicycleParameters' `Moore2019ParameterSet` without the speed `v` and the rider's drawing
/// dimensions `lP`, `wP`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PrincipalParameters {
    /// Wheelbase, m.
    pub w: f64,
    /// Trail, m.
    pub c: f64,
    /// Steer axis tilt, rad.
    pub lam: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// Rear wheel radius, m.
    pub rR: f64,
    /// Rear wheel mass, kg.
    pub mR: f64,
    /// Rear wheel diametral radius of gyration, m.
    pub kRaa: f64,
    /// Rear wheel polar radius of gyration, m.
    pub kRyy: f64,
    /// Rear frame mass, kg.
    pub mD: f64,
    /// Rear frame mass centre, x, m.
    pub xD: f64,
    /// Rear frame mass centre, z, m.
    pub zD: f64,
    /// Rear frame radius of gyration about its first in-plane principal axis, m.
    pub kDaa: f64,
    /// Rear frame radius of gyration about its second in-plane principal axis, m.
    pub kDbb: f64,
    /// Rear frame radius of gyration about y, m.
    pub kDyy: f64,
    /// Angle of the rear frame's first principal axis from x, about y, rad.
    pub alphaD: f64,
    /// Rider mass, kg.
    pub mP: f64,
    /// Rider mass centre, x, m.
    pub xP: f64,
    /// Rider mass centre, z, m.
    pub zP: f64,
    /// Rider radius of gyration about the first in-plane principal axis, m.
    pub kPaa: f64,
    /// Rider radius of gyration about the second in-plane principal axis, m.
    pub kPbb: f64,
    /// Rider radius of gyration about y, m.
    pub kPyy: f64,
    /// Angle of the rider's first principal axis from x, about y, rad.
    pub alphaP: f64,
    /// Front frame mass, kg.
    pub mH: f64,
    /// Front frame mass centre, x, m.
    pub xH: f64,
    /// Front frame mass centre, z, m.
    pub zH: f64,
    /// Front frame radius of gyration about its first in-plane principal axis, m.
    pub kHaa: f64,
    /// Front frame radius of gyration about its second in-plane principal axis, m.
    pub kHbb: f64,
    /// Front frame radius of gyration about y, m.
    pub kHyy: f64,
    /// Angle of the front frame's first principal axis from x, about y, rad.
    pub alphaH: f64,
    /// Front wheel radius, m.
    pub rF: f64,
    /// Front wheel mass, kg.
    pub mF: f64,
    /// Front wheel diametral radius of gyration, m.
    pub kFaa: f64,
    /// Front wheel polar radius of gyration, m.
    pub kFyy: f64,
}

/// The keys of [`PrincipalParameters`], as in files.
pub const PRINCIPAL_KEYS: [&str; 33] = [
    "w", "c", "lam", "g", "rR", "mR", "kRaa", "kRyy", "mD", "xD", "zD", "kDaa", "kDbb", "kDyy",
    "alphaD", "mP", "xP", "zP", "kPaa", "kPbb", "kPyy", "alphaP", "mH", "xH", "zH", "kHaa", "kHbb",
    "kHyy", "alphaH", "rF", "mF", "kFaa", "kFyy",
];

/// A body's inertia in the benchmark axes from its mass, principal radii of gyration and the
/// angle of its first in-plane principal axis.
fn inertia(m: f64, kaa: f64, kyy: f64, kbb: f64, alpha: f64) -> Matrix3<f64> {
    let r = rot_y(alpha);
    r * tensor(kaa * kaa, kyy * kyy, kbb * kbb, 0.0) * r.transpose() * m
}

impl PrincipalParameters {
    /// Build from `(key, value)` pairs with every key of [`PRINCIPAL_KEYS`] exactly once
    /// (finite values).
    pub fn from_entries<'a>(
        entries: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<Self, ParameterError> {
        let mut map = serde_json::Map::new();
        for (key, value) in entries {
            let field = PRINCIPAL_KEYS
                .iter()
                .copied()
                .find(|k| *k == key)
                .ok_or_else(|| ParameterError::UnknownKey {
                    key: key.to_string(),
                    location: String::new(),
                })?;
            let number = serde_json::Number::from_f64(value)
                .ok_or(ParameterError::NonFinite { field, value })?;
            map.insert(field.to_string(), number.into());
        }
        if let Some(key) = PRINCIPAL_KEYS.iter().find(|k| !map.contains_key(**k)) {
            return Err(ParameterError::MissingKey { key });
        }
        Ok(serde_json::from_value(serde_json::Value::Object(map))
            .expect("every field is present and a finite number"))
    }

    /// The benchmark parameters of the same bicycle: the rear frame and rider lumped into
    /// `B` (mass centre by mass weighting, inertia by the parallel-axis theorem), each
    /// tensor turned from its principal axes into the benchmark axes, wheel moments
    /// `m k²`. Not validated.
    pub fn to_benchmark(&self, name: Option<String>) -> Parameters {
        let frame = RigidBody::new(
            self.mD,
            Vector3::new(self.xD, 0.0, self.zD),
            inertia(self.mD, self.kDaa, self.kDyy, self.kDbb, self.alphaD),
        );
        let rider = RigidBody::new(
            self.mP,
            Vector3::new(self.xP, 0.0, self.zP),
            inertia(self.mP, self.kPaa, self.kPyy, self.kPbb, self.alphaP),
        );
        let b = RigidBody::combine(&[frame, rider]);
        let (mB, xB, zB, ib) = (b.mass, b.centre.x, b.centre.z, b.inertia);
        let ih = inertia(self.mH, self.kHaa, self.kHyy, self.kHbb, self.alphaH);
        Parameters {
            name,
            w: self.w,
            c: self.c,
            lam: self.lam,
            g: self.g,
            rR: self.rR,
            mR: self.mR,
            IRxx: self.mR * self.kRaa * self.kRaa,
            IRyy: self.mR * self.kRyy * self.kRyy,
            xB,
            zB,
            mB,
            IBxx: ib[(0, 0)],
            IByy: ib[(1, 1)],
            IBzz: ib[(2, 2)],
            IBxz: ib[(0, 2)],
            xH: self.xH,
            zH: self.zH,
            mH: self.mH,
            IHxx: ih[(0, 0)],
            IHyy: ih[(1, 1)],
            IHzz: ih[(2, 2)],
            IHxz: ih[(0, 2)],
            rF: self.rF,
            mF: self.mF,
            IFxx: self.mF * self.kFaa * self.kFaa,
            IFyy: self.mF * self.kFyy * self.kFyy,
        }
    }

    /// A file's principal set converted to benchmark parameters; the redundant keys of
    /// BicycleParameters' full set are checked against what the minimal set implies
    /// (`alphaF = alphaR = 0`, `kFbb = kFaa`, `kRbb = kRaa`, `y* = 0`, `xR = 0`, `xF = w`,
    /// `zR = -rR`, `zF = -rF`), and `v`, `lP`, `wP` ignored.
    pub(super) fn from_file_entries(
        entries: Vec<Entry>,
        name: Option<String>,
    ) -> Result<ParameterFile, ParameterError> {
        let mut aside = Aside::default();
        let mut minimal = Vec::with_capacity(33);
        let mut redundant = Vec::new();
        for e in entries {
            aside.first_time(&e)?;
            match e.key.as_str() {
                k if PRINCIPAL_KEYS.contains(&k) => minimal.push(e),
                "v" => aside.ignore(&e.key, SPEED_IGNORED),
                "lP" | "wP" => aside.ignore(&e.key, "the rider's dimensions for drawings"),
                "alphaF" | "alphaR" | "kFbb" | "kRbb" | "yD" | "yF" | "yH" | "yP" | "yR" | "xR"
                | "xF" | "zR" | "zF" => redundant.push(e),
                _ => {
                    return Err(ParameterError::UnknownKey {
                        key: e.key,
                        location: e.location,
                    });
                }
            }
        }
        let set = Self::from_entries(minimal.iter().map(|e| (e.key.as_str(), e.value)))?;
        for e in redundant {
            let (expected, assumed, assumption) = match e.key.as_str() {
                "kFbb" => ("kFaa", set.kFaa, "the wheels are axisymmetric"),
                "kRbb" => ("kRaa", set.kRaa, "the wheels are axisymmetric"),
                "xF" => ("w", set.w, "the front contact is a wheelbase ahead"),
                "zR" => (
                    "-rR",
                    -set.rR,
                    "the rear wheel centre is a radius above the ground",
                ),
                "zF" => (
                    "-rF",
                    -set.rF,
                    "the front wheel centre is a radius above the ground",
                ),
                "xR" => ("0", 0.0, "the rear wheel centre is above the origin"),
                "alphaF" | "alphaR" => ("0", 0.0, "the wheels are axisymmetric"),
                _ => ("0", 0.0, "the bicycle is symmetric about its x-z plane"),
            };
            if !agrees(e.value, assumed) {
                return Err(ParameterError::Redundant {
                    key: e.key,
                    value: e.value,
                    location: e.location,
                    expected: if expected == "0" {
                        "0".into()
                    } else {
                        format!("{expected} = {assumed}")
                    },
                    assumption,
                });
            }
        }
        Ok(ParameterFile {
            parameters: set.to_benchmark(name),
            notes: aside.notes(vec![FileNote::Converted {
                from: "principal (Moore & Hubbard 2019)",
            }]),
            sigma: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A body with equal in-plane radii of gyration is isotropic in that plane: its tensor
    /// does not depend on the angle.
    #[test]
    fn equal_in_plane_radii_ignore_the_angle() {
        let a = inertia(2.0, 0.3, 0.4, 0.3, 0.0);
        let b = inertia(2.0, 0.3, 0.4, 0.3, 1.1);
        assert!((a - b).norm() < 1e-15);
        assert!((a[(0, 0)] - 0.18).abs() < 1e-15 && (a[(1, 1)] - 0.32).abs() < 1e-15);
    }

    /// The key list names exactly the struct's fields.
    #[test]
    fn the_keys_are_the_fields() {
        let set =
            PrincipalParameters::from_entries(PRINCIPAL_KEYS.iter().map(|k| (*k, 1.0))).unwrap();
        let serde_json::Value::Object(map) = serde_json::to_value(set).unwrap() else {
            panic!("an object");
        };
        let mut fields: Vec<&str> = map.keys().map(String::as_str).collect();
        let mut keys = PRINCIPAL_KEYS.to_vec();
        fields.sort();
        keys.sort();
        assert_eq!(fields, keys);
        let e = PrincipalParameters::from_entries([("w", f64::NAN)]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "parameter `w` must be a finite number, got NaN"
        );
    }

    /// Turning by alpha keeps the principal moments (the tensor's invariants).
    #[test]
    fn the_rotation_keeps_the_principal_moments() {
        let i = inertia(3.0, 0.2, 0.5, 0.4, 0.7);
        let m = super::super::principal_moments(i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 2)]);
        for (x, y) in m.iter().zip([0.12, 0.48, 0.75]) {
            assert!((x - y).abs() < 1e-14, "{m:?}");
        }
    }
}
