//! The 95 anthropometric measurements of Yeadon's (1990-ii) model and yeadon's measurement
//! file.
//!
//! Each measurement is a length (m): a *length* `L` along a limb or the torso (from the level
//! named in its description, not from the previous level), a *perimeter* `p`, a *width* `w`
//! (side to side) or a *depth* `d` (front to back) at one of the *levels* of the body (`Ls0`
//! the hip joint centre … `Ls8` the top of the head on the torso, `La0` … `La7` on the left
//! arm, `Lb…` the right arm, `Lj0` … `Lj9` the left leg, `Lk…` the right leg), in the order
//! and with the names of yeadon's `Human.measnames` and its documentation page
//! "Measurements". Yeadon, M. R. (1990) "The simulation of aerial movement II: a
//! mathematical inertia model of the human body", *J. Biomech.* 23(1):67–74.
//!
//! A measurement file ([`Measurements::parse`]) is yeadon's: a flat YAML mapping of the 95
//! keys in the file's units, `measurementconversionfactor` (the factor that turns them into
//! metres: 1 for metres, 0.01 for centimetres, 0.001 for millimetres) and optionally
//! `totalmass` (the measured mass, kg, to which the densities are scaled; zero or negative,
//! as yeadon writes `-1`, for none).

use super::text::{self, Entry};
use crate::error::ParameterError;
use crate::names::Named;
use std::path::Path;

/// The number of measurements of the model.
pub const MEASUREMENT_COUNT: usize = 95;

macro_rules! measurement_keys {
    ($($key:ident => $doc:literal,)+) => {
        /// One of the 95 measurements of Yeadon's model, named as yeadon names it (`Ls1L`,
        /// `La2p`, `Lj6d`, …): `L` and the limb (`s` torso, `a` left arm, `b` right arm, `j`
        /// left leg, `k` right leg), the level, and the kind (`L` length, `p` perimeter, `w`
        /// width, `d` depth). All are in metres in the library.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum MeasurementKey {
            $(
                #[doc = concat!("`", stringify!($key), "`: ", $doc, ", m.")]
                $key,
            )+
        }

        impl MeasurementKey {
            /// The key as yeadon spells it ([`Named::name`]).
            pub fn as_str(self) -> &'static str {
                match self {
                    $(MeasurementKey::$key => stringify!($key),)+
                }
            }

            /// What the measurement is, in words (`Length from Ls0 (hip joint centre) to
            /// Ls1 (umbilicus)`).
            pub fn description(self) -> &'static str {
                match self {
                    $(MeasurementKey::$key => $doc,)+
                }
            }
        }

        /// The keys' names, in order.
        const NAMES: [&str; MEASUREMENT_COUNT] = [$(stringify!($key)),+];

        impl Named for MeasurementKey {
            const WHAT: &'static str = "human measurement";
            const ALL: &'static [Self] = &[$(MeasurementKey::$key),+];
            fn name(self) -> &'static str {
                self.as_str()
            }
        }
    };
}

measurement_keys! {
    Ls1L => "Length from Ls0 (hip joint centre) to Ls1 (umbilicus)",
    Ls2L => "Length from Ls0 (hip joint centre) to Ls2 (lowest front rib)",
    Ls3L => "Length from Ls0 (hip joint centre) to Ls3 (nipple)",
    Ls4L => "Length from Ls0 (hip joint centre) to Ls4 (shoulder joint centre)",
    Ls5L => "Length from Ls0 (hip joint centre) to Ls5 (acromion)",
    Ls6L => "Length from Ls5 (acromion) to Ls6 (beneath nose)",
    Ls7L => "Length from Ls5 (acromion) to Ls7 (above ear)",
    Ls8L => "Length from Ls5 (acromion) to Ls8 (top of head)",
    Ls0p => "Perimeter at Ls0 (hip joint centre)",
    Ls1p => "Perimeter at Ls1 (umbilicus)",
    Ls2p => "Perimeter at Ls2 (lowest front rib)",
    Ls3p => "Perimeter at Ls3 (nipple)",
    Ls5p => "Perimeter of the neck at Ls5 (acromion), the base of the neck",
    Ls6p => "Perimeter at Ls6 (beneath nose)",
    Ls7p => "Perimeter at Ls7 (above ear)",
    Ls0w => "Width at Ls0 (hip joint centre)",
    Ls1w => "Width at Ls1 (umbilicus)",
    Ls2w => "Width at Ls2 (lowest front rib)",
    Ls3w => "Width at Ls3 (nipple)",
    Ls4w => "Width at Ls4 (shoulder joint centre)",
    Ls4d => "Depth at Ls4 (shoulder joint centre)",
    La2L => "Left arm length from La0 (shoulder joint centre) to La2 (elbow joint centre)",
    La3L => "Left arm length from La0 (shoulder joint centre) to La3 (maximum forearm perimeter)",
    La4L => "Left arm length from La0 (shoulder joint centre) to La4 (wrist joint centre)",
    La5L => "Left arm length from La4 (wrist joint centre) to La5 (base of thumb)",
    La6L => "Left arm length from La4 (wrist joint centre) to La6 (knuckles)",
    La7L => "Left arm length from La4 (wrist joint centre) to La7 (fingernails)",
    La0p => "Left arm perimeter at La0 (shoulder joint centre)",
    La1p => "Left arm perimeter at La1 (mid-arm)",
    La2p => "Left arm perimeter at La2 (elbow joint centre)",
    La3p => "Left arm perimeter at La3 (maximum forearm perimeter)",
    La4p => "Left arm perimeter at La4 (wrist joint centre)",
    La5p => "Left arm perimeter at La5 (base of thumb)",
    La6p => "Left arm perimeter at La6 (knuckles)",
    La7p => "Left arm perimeter at La7 (fingernails)",
    La4w => "Left arm width at La4 (wrist joint centre)",
    La5w => "Left arm width at La5 (base of thumb)",
    La6w => "Left arm width at La6 (knuckles)",
    La7w => "Left arm width at La7 (fingernails)",
    Lb2L => "Right arm length from Lb0 (shoulder joint centre) to Lb2 (elbow joint centre)",
    Lb3L => "Right arm length from Lb0 (shoulder joint centre) to Lb3 (maximum forearm perimeter)",
    Lb4L => "Right arm length from Lb0 (shoulder joint centre) to Lb4 (wrist joint centre)",
    Lb5L => "Right arm length from Lb4 (wrist joint centre) to Lb5 (base of thumb)",
    Lb6L => "Right arm length from Lb4 (wrist joint centre) to Lb6 (knuckles)",
    Lb7L => "Right arm length from Lb4 (wrist joint centre) to Lb7 (fingernails)",
    Lb0p => "Right arm perimeter at Lb0 (shoulder joint centre)",
    Lb1p => "Right arm perimeter at Lb1 (mid-arm)",
    Lb2p => "Right arm perimeter at Lb2 (elbow joint centre)",
    Lb3p => "Right arm perimeter at Lb3 (maximum forearm perimeter)",
    Lb4p => "Right arm perimeter at Lb4 (wrist joint centre)",
    Lb5p => "Right arm perimeter at Lb5 (base of thumb)",
    Lb6p => "Right arm perimeter at Lb6 (knuckles)",
    Lb7p => "Right arm perimeter at Lb7 (fingernails)",
    Lb4w => "Right arm width at Lb4 (wrist joint centre)",
    Lb5w => "Right arm width at Lb5 (base of thumb)",
    Lb6w => "Right arm width at Lb6 (knuckles)",
    Lb7w => "Right arm width at Lb7 (fingernails)",
    Lj1L => "Left leg length from Lj0 (hip joint centre) to Lj1 (crotch)",
    Lj3L => "Left leg length from Lj0 (hip joint centre) to Lj3 (knee joint centre)",
    Lj4L => "Left leg length from Lj0 (hip joint centre) to Lj4 (maximum calf perimeter)",
    Lj5L => "Left leg length from Lj0 (hip joint centre) to Lj5 (ankle joint centre)",
    Lj6L => "Left leg length from Lj5 (ankle joint centre) to Lj6 (heel)",
    Lj8L => "Left leg length from Lj5 (ankle joint centre) to Lj8 (ball)",
    Lj9L => "Left leg length from Lj5 (ankle joint centre) to Lj9 (toe nails)",
    Lj1p => "Left leg perimeter at Lj1 (crotch)",
    Lj2p => "Left leg perimeter at Lj2 (mid-thigh)",
    Lj3p => "Left leg perimeter at Lj3 (knee joint centre)",
    Lj4p => "Left leg perimeter at Lj4 (maximum calf perimeter)",
    Lj5p => "Left leg perimeter at Lj5 (ankle joint centre)",
    Lj6p => "Left leg perimeter at Lj6 (heel)",
    Lj7p => "Left leg perimeter at Lj7 (arch)",
    Lj8p => "Left leg perimeter at Lj8 (ball)",
    Lj9p => "Left leg perimeter at Lj9 (toe nails)",
    Lj8w => "Left leg width at Lj8 (ball)",
    Lj9w => "Left leg width at Lj9 (toe nails)",
    Lj6d => "Left leg depth at Lj6 (heel), front to back",
    Lk1L => "Right leg length from Lk0 (hip joint centre) to Lk1 (crotch)",
    Lk3L => "Right leg length from Lk0 (hip joint centre) to Lk3 (knee joint centre)",
    Lk4L => "Right leg length from Lk0 (hip joint centre) to Lk4 (maximum calf perimeter)",
    Lk5L => "Right leg length from Lk0 (hip joint centre) to Lk5 (ankle joint centre)",
    Lk6L => "Right leg length from Lk5 (ankle joint centre) to Lk6 (heel)",
    Lk8L => "Right leg length from Lk5 (ankle joint centre) to Lk8 (ball)",
    Lk9L => "Right leg length from Lk5 (ankle joint centre) to Lk9 (toe nails)",
    Lk1p => "Right leg perimeter at Lk1 (crotch)",
    Lk2p => "Right leg perimeter at Lk2 (mid-thigh)",
    Lk3p => "Right leg perimeter at Lk3 (knee joint centre)",
    Lk4p => "Right leg perimeter at Lk4 (maximum calf perimeter)",
    Lk5p => "Right leg perimeter at Lk5 (ankle joint centre)",
    Lk6p => "Right leg perimeter at Lk6 (heel)",
    Lk7p => "Right leg perimeter at Lk7 (arch)",
    Lk8p => "Right leg perimeter at Lk8 (ball)",
    Lk9p => "Right leg perimeter at Lk9 (toe nails)",
    Lk8w => "Right leg width at Lk8 (ball)",
    Lk9w => "Right leg width at Lk9 (toe nails)",
    Lk6d => "Right leg depth at Lk6 (heel), front to back",
}

/// The index of a name's limb (`s a b j k`), level (`0`–`9`) and kind (`L p w d`) in
/// [`INDEX`], or `None` for a name that has not yeadon's four-letter form.
fn slot(name: &[u8]) -> Option<usize> {
    let [b'L', limb, level, kind] = *name else {
        return None;
    };
    let limb = match limb {
        b's' => 0,
        b'a' => 1,
        b'b' => 2,
        b'j' => 3,
        b'k' => 4,
        _ => return None,
    };
    let kind = match kind {
        b'L' => 0,
        b'p' => 1,
        b'w' => 2,
        b'd' => 3,
        _ => return None,
    };
    level
        .is_ascii_digit()
        .then(|| (limb * 10 + (level - b'0') as usize) * 4 + kind)
}

/// Each slot's key index (or `u8::MAX`): a name is found in one table look-up, so that a
/// file of 95 keys parses in a few microseconds.
static INDEX: std::sync::LazyLock<[u8; 200]> = std::sync::LazyLock::new(|| {
    let mut index = [u8::MAX; 200];
    for (i, name) in NAMES.iter().enumerate() {
        if let Some(s) = slot(name.as_bytes()) {
            index[s] = i as u8;
        }
    }
    index
});

impl MeasurementKey {
    /// The key named `name` (as yeadon spells it), if any.
    pub fn from_key(name: &str) -> Option<MeasurementKey> {
        let i = *INDEX.get(slot(name.as_bytes())?)?;
        MeasurementKey::ALL.get(i as usize).copied()
    }
}

/// The key, as yeadon spells it.
impl std::fmt::Display for MeasurementKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The key of a name ([`Named::from_name`]).
impl std::str::FromStr for MeasurementKey {
    type Err = crate::error::InputError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        <MeasurementKey as Named>::from_name(s)
    }
}

/// The left limbs' measurements (`La…`, `Lj…`) and the right limbs' (`Lb…`, `Lk…`) at the
/// same places: yeadon's `Human._average_limbs` pairs the indices 21–38 with 39–56 and
/// 57–75 with 76–94.
const LEFT_RIGHT: [(std::ops::Range<usize>, std::ops::Range<usize>); 2] =
    [(21..39, 39..57), (57..76, 76..95)];

/// The 95 measurements of one person (m), and the measured mass (kg) to scale the model's
/// densities to, if any.
///
/// ```
/// use bike_core::human::{MeasurementKey, Measurements};
/// let text = std::fs::read_to_string(concat!(
///     env!("CARGO_MANIFEST_DIR"),
///     "/../../tests/data/yeadon/riders/JasonYeadonMeas.txt"
/// ))?;
/// let m = Measurements::parse(&text)?;
/// // `Ls1L: 17.6` with `measurementconversionfactor: .01`.
/// assert!((m[MeasurementKey::Ls1L] - 0.176).abs() < 1e-15);
/// assert_eq!(m.measured_mass(), Some(83.5));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Measurements {
    values: [f64; MEASUREMENT_COUNT],
    measured_mass: Option<f64>,
}

fn error(key: impl Into<String>, location: String, reason: impl Into<String>) -> ParameterError {
    ParameterError::HumanMeasurement {
        key: key.into(),
        location,
        reason: reason.into(),
    }
}

/// A measurement that must be a finite positive length, m.
fn check(
    key: MeasurementKey,
    value: f64,
    location: impl FnOnce() -> String,
) -> Result<f64, ParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else if value.is_nan() || value.is_infinite() {
        Err(error(
            key.as_str(),
            location(),
            format!("must be a finite number, got {value}"),
        ))
    } else {
        Err(error(
            key.as_str(),
            location(),
            format!("must be positive, got {value}"),
        ))
    }
}

/// A measured mass: `Some` when positive (kg), `None` when zero or negative (not measured).
fn measured(mass: f64, location: impl FnOnce() -> String) -> Result<Option<f64>, ParameterError> {
    if !mass.is_finite() {
        return Err(error(
            "totalmass",
            location(),
            format!("must be a finite number (kg, or -1 for none), got {mass}"),
        ));
    }
    Ok((mass > 0.0).then_some(mass))
}

impl Measurements {
    /// The measurements `values` (m), in the order of [`MeasurementKey`] (yeadon's
    /// `Human.measnames`), and the measured mass (kg) to scale the densities to, if any.
    ///
    /// Errors: a measurement that is not a finite positive length, or a measured mass that
    /// is not finite ([`ParameterError::HumanMeasurement`]); a measured mass of zero or less
    /// is none.
    pub fn new(
        values: [f64; MEASUREMENT_COUNT],
        measured_mass: Option<f64>,
    ) -> Result<Self, ParameterError> {
        for (key, &v) in MeasurementKey::ALL.iter().zip(&values) {
            check(*key, v, String::new)?;
        }
        let measured_mass = match measured_mass {
            Some(m) => measured(m, String::new)?,
            None => None,
        };
        Ok(Measurements {
            values,
            measured_mass,
        })
    }

    /// The measurements from `(key, value)` pairs in metres, every key once: yeadon's
    /// dictionary input (`Human(dict)`), which has no measured mass.
    ///
    /// Errors ([`ParameterError::HumanMeasurement`]): an unknown key, a key given twice, a
    /// value that is not a finite positive length, a key missing.
    pub fn from_pairs<'a>(
        pairs: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<Self, ParameterError> {
        let mut values = [None; MEASUREMENT_COUNT];
        for (name, value) in pairs {
            let key = key_of(name, String::new())?;
            if values[key as usize].is_some() {
                return Err(ParameterError::Repeated {
                    key: name.to_string(),
                    location: String::new(),
                });
            }
            values[key as usize] = Some(check(key, value, String::new)?);
        }
        Ok(Measurements {
            values: complete(&values)?,
            measured_mass: None,
        })
    }

    /// Parse the text of a yeadon measurement file (the format of yeadon's
    /// `misc/meastemplate.txt`): `key: value` lines of the 95 measurements in the file's
    /// units, `measurementconversionfactor` (required: what turns them into metres) and
    /// optionally `totalmass` (kg; zero or negative for none); `#` comments. Each value is
    /// multiplied by the factor, as yeadon's `Human._read_measurements` does.
    ///
    /// Errors, each naming the key and, but for a missing key, its line
    /// ([`ParameterError::HumanMeasurement`]): an unknown key, a key without a value, a
    /// value that is not a number, a measurement or factor that is not a finite positive
    /// number, a measured mass that is not finite, a measurement or the factor missing;
    /// a key given twice ([`ParameterError::Repeated`]) and lines that are not `key: value`
    /// ([`ParameterError::Syntax`]).
    pub fn parse(text: &str) -> Result<Self, ParameterError> {
        let mut raw: [Option<(f64, usize)>; MEASUREMENT_COUNT] = [None; MEASUREMENT_COUNT];
        let mut factor = None;
        let mut measured_mass = None;
        let mut total_given = false;
        for e in text::entries(text, "yeadon measurement")? {
            if MeasurementKey::from_key(e.key).is_none()
                && !matches!(e.key, "measurementconversionfactor" | "totalmass")
            {
                key_of(e.key, e.location())?;
            }
            let value = value_of(&e)?;
            match e.key {
                "measurementconversionfactor" if factor.is_some() => {
                    return Err(repeated(&e));
                }
                "totalmass" if total_given => return Err(repeated(&e)),
                "measurementconversionfactor" => {
                    if !(value.is_finite() && value > 0.0) {
                        return Err(error(
                            e.key,
                            e.location(),
                            format!(
                                "must be a positive number (the factor from the file's units to metres: 1 for m, 0.01 for cm, 0.001 for mm), got {value}"
                            ),
                        ));
                    }
                    factor = Some(value);
                }
                "totalmass" => {
                    total_given = true;
                    measured_mass = measured(value, || e.location())?;
                }
                name => {
                    let key = key_of(name, e.location())?;
                    if raw[key as usize].is_some() {
                        return Err(repeated(&e));
                    }
                    check(key, value, || e.location())?;
                    raw[key as usize] = Some((value, e.line));
                }
            }
        }
        let Some(factor) = factor else {
            return Err(error(
                "measurementconversionfactor",
                String::new(),
                "missing: give the factor from the file's units to metres (1 for m, 0.01 for cm, 0.001 for mm)",
            ));
        };
        let mut values = [None; MEASUREMENT_COUNT];
        for (i, r) in raw.iter().enumerate() {
            if let Some((v, line)) = *r {
                let key = MeasurementKey::ALL[i];
                values[i] = Some(check(key, v * factor, || format!(" (line {line})"))?);
            }
        }
        Ok(Measurements {
            values: complete(&values)?,
            measured_mass,
        })
    }

    /// Read a yeadon measurement file ([`parse`](Self::parse)); errors name the file.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, ParameterError> {
        let path = path.as_ref();
        let contents = std::fs::read_to_string(path).map_err(|e| ParameterError::Io {
            path: path.display().to_string(),
            source: e.into(),
        })?;
        Self::parse(&contents).map_err(|e| text::at_path(e, path))
    }

    /// The measurement `key`, m.
    pub fn get(&self, key: MeasurementKey) -> f64 {
        self.values[key as usize]
    }

    /// All 95 measurements (m), in the order of [`MeasurementKey`].
    pub fn values(&self) -> &[f64; MEASUREMENT_COUNT] {
        &self.values
    }

    /// The measured mass (kg) the model's densities are scaled to, if any.
    pub fn measured_mass(&self) -> Option<f64> {
        self.measured_mass
    }

    /// These measurements with another measured mass (kg; `None`, zero or negative for
    /// none). Errors: a mass that is not finite ([`ParameterError::HumanMeasurement`]).
    pub fn with_measured_mass(mut self, mass: Option<f64>) -> Result<Self, ParameterError> {
        self.measured_mass = match mass {
            Some(m) => measured(m, String::new)?,
            None => None,
        };
        Ok(self)
    }

    /// These measurements with each left limb's and its right limb's averaged, `(L + R) / 2`
    /// (yeadon's `symmetric=True`, its default); the torso's are kept.
    pub fn symmetrized(&self) -> Self {
        let mut out = self.clone();
        for (left, right) in LEFT_RIGHT {
            for (l, r) in left.zip(right) {
                let average = 0.5 * (self.values[l] + self.values[r]);
                out.values[l] = average;
                out.values[r] = average;
            }
        }
        out
    }
}

impl std::ops::Index<MeasurementKey> for Measurements {
    type Output = f64;
    /// The measurement `key`, m.
    fn index(&self, key: MeasurementKey) -> &f64 {
        &self.values[key as usize]
    }
}

/// The key of a name, or an error naming it.
fn key_of(name: &str, location: String) -> Result<MeasurementKey, ParameterError> {
    MeasurementKey::from_key(name).ok_or_else(|| {
        error(
            name,
            location,
            "not one of yeadon's 95 measurements (Ls1L … Lk6d), measurementconversionfactor or totalmass",
        )
    })
}

/// A key given a second time.
fn repeated(e: &Entry<'_>) -> ParameterError {
    ParameterError::Repeated {
        key: e.key.to_string(),
        location: e.location(),
    }
}

/// The number of an entry, or an error naming its key and text.
fn value_of(e: &Entry<'_>) -> Result<f64, ParameterError> {
    let Some(text) = e.value else {
        return Err(error(e.key, e.location(), "has no value"));
    };
    text::number(text).ok_or_else(|| {
        error(
            e.key,
            e.location(),
            format!("must be a number, got `{text}`"),
        )
    })
}

/// All 95 values, or an error naming the first missing one.
fn complete(
    values: &[Option<f64>; MEASUREMENT_COUNT],
) -> Result<[f64; MEASUREMENT_COUNT], ParameterError> {
    let missing: Vec<&str> = MeasurementKey::ALL
        .iter()
        .zip(values)
        .filter(|(_, v)| v.is_none())
        .map(|(k, _)| k.as_str())
        .collect();
    if let Some(first) = missing.first() {
        let reason = if missing.len() == 1 {
            "missing (the model needs all 95 measurements)".to_string()
        } else {
            format!(
                "missing, and {} more (the model needs all 95 measurements; missing: {})",
                missing.len() - 1,
                missing.join(", ")
            )
        };
        return Err(error(*first, String::new(), reason));
    }
    Ok(values.map(|v| v.unwrap_or_default()))
}
