//! The benchmark parameter set of Meijaard, Papadopoulos, Ruina & Schwab (2007).
//!
//! [`Parameters`] holds the 26 numbers of the benchmark paper's Table 1 under the paper's own
//! symbols, which are also the keys of parameter files (TOML, JSON, BicycleParameters text; see
//! [`Parameters::from_toml_str`] and friends). [`Parameters::validate`] checks that they describe
//! a physical bicycle. Named sets live in [`sets`](self#presets): [`Parameters::benchmark`].
//!
//! Axes are those of the reference configuration (upright, steer zero): x forward, y right,
//! z down, origin at the rear contact point. Mass centres above the ground have negative z.

mod bodies;
mod conversions;
mod entries;
mod files;
mod principal;
mod sets;
mod validation;

pub use conversions::*;
pub use entries::{FileNote, ParameterFile};
pub use files::*;
pub use principal::*;
pub use validation::*;

use crate::error::ParameterError;
use serde::{Deserialize, Serialize};

/// The 26 benchmark parameters (Meijaard et al. 2007, Table 1), SI units and radians.
///
/// Bodies: `R` rear wheel, `B` rear frame with rider, `H` front frame (fork and handlebar),
/// `F` front wheel. Inertias are about each body's mass centre in the reference axes (x forward,
/// y right, z down); the wheels are axisymmetric with diametral moment `I*xx` (= `I*zz`) and
/// polar moment `I*yy`.
///
/// Construct with [`Parameters::benchmark`] or from a file, then [`validate`](Self::validate);
/// every analysis in this crate validates before it computes. The scalar `T` is `f64`; a
/// dual number ([`Parameters::map`]) differentiates the mass geometry and the canonical
/// matrices with respect to the parameters (uncertainty propagation, [`crate::uncertainty`]).
///
/// ```
/// let p = bike_core::Parameters::benchmark();
/// assert_eq!(p.w, 1.02);
/// assert!(p.validate().is_ok());
/// ```
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters<T = f64> {
    /// Optional human-readable name of the bicycle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Wheelbase, m.
    pub w: T,
    /// Trail, m (positive when the steer axis meets the ground ahead of the front contact).
    pub c: T,
    /// Steer axis tilt from vertical, rad (positive tilts the top backwards); `|lam| < pi/2`.
    pub lam: T,
    /// Gravitational acceleration, m/s².
    pub g: T,
    /// Rear wheel radius, m.
    pub rR: T,
    /// Rear wheel mass, kg.
    pub mR: T,
    /// Rear wheel diametral moment of inertia, kg m².
    pub IRxx: T,
    /// Rear wheel polar moment of inertia, kg m².
    pub IRyy: T,
    /// Rear frame mass centre, x, m.
    pub xB: T,
    /// Rear frame mass centre, z, m (negative above the ground).
    pub zB: T,
    /// Rear frame mass, kg.
    pub mB: T,
    /// Rear frame moment of inertia about x, kg m².
    pub IBxx: T,
    /// Rear frame moment of inertia about y, kg m².
    pub IByy: T,
    /// Rear frame moment of inertia about z, kg m².
    pub IBzz: T,
    /// Rear frame product of inertia xz, kg m².
    pub IBxz: T,
    /// Front frame mass centre, x, m.
    pub xH: T,
    /// Front frame mass centre, z, m (negative above the ground).
    pub zH: T,
    /// Front frame mass, kg.
    pub mH: T,
    /// Front frame moment of inertia about x, kg m².
    pub IHxx: T,
    /// Front frame moment of inertia about y, kg m².
    pub IHyy: T,
    /// Front frame moment of inertia about z, kg m².
    pub IHzz: T,
    /// Front frame product of inertia xz, kg m².
    pub IHxz: T,
    /// Front wheel radius, m.
    pub rF: T,
    /// Front wheel mass, kg.
    pub mF: T,
    /// Front wheel diametral moment of inertia, kg m².
    pub IFxx: T,
    /// Front wheel polar moment of inertia, kg m².
    pub IFyy: T,
}

/// The 26 benchmark keys, in the order of the benchmark paper's Table 1 as used by
/// BicycleParameters (`w, c, lam, g`, then rear wheel, rear frame, front frame, front wheel).
pub const PARAMETER_KEYS: [&str; 26] = [
    "w", "c", "lam", "g", "rR", "mR", "IRxx", "IRyy", "xB", "zB", "mB", "IBxx", "IByy", "IBzz",
    "IBxz", "xH", "zH", "mH", "IHxx", "IHyy", "IHzz", "IHxz", "rF", "mF", "IFxx", "IFyy",
];

/// Unit of each benchmark key, for tables and documentation.
pub fn parameter_unit(key: &str) -> Option<&'static str> {
    Some(match key {
        "w" | "c" | "rR" | "rF" | "xB" | "zB" | "xH" | "zH" => "m",
        "lam" => "rad",
        "g" => "m/s^2",
        "mR" | "mB" | "mH" | "mF" => "kg",
        k if k.starts_with('I') && PARAMETER_KEYS.contains(&k) => "kg m^2",
        _ => return None,
    })
}

/// Expands to a `match` from a benchmark key to the field of that name (by value, or by
/// mutable reference when called as `field_value!(&mut p, key)`).
macro_rules! field_value {
    (&mut $p:expr, $key:expr) => { field_value!(@arms (&mut $p.), $key) };
    ($p:expr, $key:expr) => { field_value!(@arms ($p.), $key) };
    (@arms ($($prefix:tt)*), $key:expr) => {
        match $key {
            "w" => $($prefix)* w,
            "c" => $($prefix)* c,
            "lam" => $($prefix)* lam,
            "g" => $($prefix)* g,
            "rR" => $($prefix)* rR,
            "mR" => $($prefix)* mR,
            "IRxx" => $($prefix)* IRxx,
            "IRyy" => $($prefix)* IRyy,
            "xB" => $($prefix)* xB,
            "zB" => $($prefix)* zB,
            "mB" => $($prefix)* mB,
            "IBxx" => $($prefix)* IBxx,
            "IByy" => $($prefix)* IByy,
            "IBzz" => $($prefix)* IBzz,
            "IBxz" => $($prefix)* IBxz,
            "xH" => $($prefix)* xH,
            "zH" => $($prefix)* zH,
            "mH" => $($prefix)* mH,
            "IHxx" => $($prefix)* IHxx,
            "IHyy" => $($prefix)* IHyy,
            "IHzz" => $($prefix)* IHzz,
            "IHxz" => $($prefix)* IHxz,
            "rF" => $($prefix)* rF,
            "mF" => $($prefix)* mF,
            "IFxx" => $($prefix)* IFxx,
            "IFyy" => $($prefix)* IFyy,
            _ => unreachable!("only keys from PARAMETER_KEYS reach here"),
        }
    };
}

impl Parameters {
    /// The value of a benchmark key, or `None` for an unknown key.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.field(key).map(|(_, v)| v)
    }

    /// Set a benchmark key; returns the key's canonical `&'static str` or an
    /// [`ParameterError::UnknownKey`]. The result is not validated.
    pub fn set(&mut self, key: &str, value: f64) -> Result<&'static str, ParameterError> {
        let k = PARAMETER_KEYS
            .iter()
            .copied()
            .find(|k| *k == key)
            .ok_or_else(|| ParameterError::UnknownKey {
                key: key.to_string(),
                location: String::new(),
            })?;
        *self.field_mut(k) = value;
        Ok(k)
    }

    /// All 26 `(key, value)` pairs in [`PARAMETER_KEYS`] order.
    pub fn entries(&self) -> [(&'static str, f64); 26] {
        PARAMETER_KEYS.map(|k| (k, self.get(k).expect("every key is a field")))
    }

    fn field(&self, key: &str) -> Option<(&'static str, f64)> {
        let k = PARAMETER_KEYS.iter().copied().find(|k| *k == key)?;
        Some((k, field_value!(self, k)))
    }

    fn field_mut(&mut self, key: &'static str) -> &mut f64 {
        field_value!(&mut self, key)
    }

    /// Build a parameter set from `(key, value)` pairs: every benchmark key exactly once, no
    /// others. The result is not validated; see [`validate`](Self::validate).
    pub fn from_entries<'a, I>(entries: I, name: Option<String>) -> Result<Self, ParameterError>
    where
        I: IntoIterator<Item = (&'a str, f64)>,
    {
        let mut p = Parameters::benchmark();
        p.name = name;
        let mut seen = [false; 26];
        for (key, value) in entries {
            let k = p.set(key, value)?;
            let i = PARAMETER_KEYS
                .iter()
                .position(|x| *x == k)
                .expect("known key");
            seen[i] = true;
        }
        if let Some(i) = seen.iter().position(|s| !s) {
            return Err(ParameterError::MissingKey {
                key: PARAMETER_KEYS[i],
            });
        }
        Ok(p)
    }
}

impl<T: Copy> Parameters<T> {
    /// The 26 values in [`PARAMETER_KEYS`] order.
    pub fn values(&self) -> [T; 26] {
        PARAMETER_KEYS.map(|k| field_value!(self, k))
    }
}

impl<T> Parameters<T> {
    /// A set from its 26 values in [`PARAMETER_KEYS`] order.
    #[allow(non_snake_case)] // the benchmark keys
    pub fn from_values(values: [T; 26], name: Option<String>) -> Self {
        let [
            w,
            c,
            lam,
            g,
            rR,
            mR,
            IRxx,
            IRyy,
            xB,
            zB,
            mB,
            IBxx,
            IByy,
            IBzz,
            IBxz,
            xH,
            zH,
            mH,
            IHxx,
            IHyy,
            IHzz,
            IHxz,
            rF,
            mF,
            IFxx,
            IFyy,
        ] = values;
        Parameters {
            name,
            w,
            c,
            lam,
            g,
            rR,
            mR,
            IRxx,
            IRyy,
            xB,
            zB,
            mB,
            IBxx,
            IByy,
            IBzz,
            IBxz,
            xH,
            zH,
            mH,
            IHxx,
            IHyy,
            IHzz,
            IHxz,
            rF,
            mF,
            IFxx,
            IFyy,
        }
    }
}

impl Parameters {
    /// The same set in another scalar: `f(i, value)` for the parameter `PARAMETER_KEYS[i]`,
    /// e.g. a dual number seeded on one parameter to differentiate with respect to it.
    ///
    /// ```
    /// use bike_core::Parameters;
    /// use num_dual::{Dual64, DualNum};
    /// // d(mT)/d(mB) = 1: the total mass with the rear frame's mass seeded.
    /// let p = Parameters::benchmark()
    ///     .map(|i, x| if i == 10 { Dual64::from(x).derivative() } else { Dual64::from(x) });
    /// assert_eq!(p.whole_bicycle().mass.eps, 1.0);
    /// ```
    pub fn map<U>(&self, mut f: impl FnMut(usize, f64) -> U) -> Parameters<U> {
        let v = self.values();
        Parameters::from_values(std::array::from_fn(|i| f(i, v[i])), self.name.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn get_set_cover_every_key() {
        let mut p = Parameters::benchmark();
        for (i, k) in PARAMETER_KEYS.iter().enumerate() {
            p.set(k, 100.0 + i as f64).unwrap();
        }
        for (i, k) in PARAMETER_KEYS.iter().enumerate() {
            assert_eq!(p.get(k), Some(100.0 + i as f64), "{k}");
        }
        assert!(p.get("nope").is_none());
        assert!(matches!(
            p.set("IBxy", 1.0),
            Err(ParameterError::UnknownKey { .. })
        ));
    }
}
