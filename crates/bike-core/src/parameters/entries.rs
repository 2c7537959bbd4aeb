//! How the keys of a parameter file are read: the benchmark keys, and what BicycleParameters
//! files hold besides them — a forward speed `v` and the keys of other bodies (ignored, with
//! a note), redundant keys (checked against what the model assumes), repeated keys (refused).
//! The module docs of [`files`](super::files) give the rules for users; [`ParameterFile`] is
//! what a file gives, with [`FileNote`]s on what was set aside (read by
//! [`ParameterFile::read`]).

use super::{PARAMETER_KEYS, Parameters};
use crate::error::ParameterError;

/// What a parameter file held besides the benchmark parameters, set aside while reading it.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum FileNote {
    /// Keys read and ignored, and why.
    Ignored {
        /// The keys, in file order.
        keys: Vec<String>,
        /// Why they are ignored.
        reason: &'static str,
    },
    /// The file holds another parameterization, converted to the benchmark one.
    Converted {
        /// The parameterization it holds.
        from: &'static str,
    },
    /// The parameters are computed from bench measurements (Moore 2012), whose standard
    /// deviations are carried to them.
    Measured {
        /// Number of measurements read.
        measurements: usize,
        /// How many of them carry a standard deviation.
        uncertain: usize,
    },
    /// Keys the file does not give, taken from a preset (design files).
    Defaulted {
        /// The keys, in declaration order.
        keys: Vec<String>,
        /// The preset they come from.
        from: &'static str,
    },
}

impl std::fmt::Display for FileNote {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FileNote::Ignored { keys, reason } => {
                write!(f, "ignored {}: {reason}", keys.join(", "))
            }
            FileNote::Converted { from } => {
                write!(f, "converted from the {from} parameterization")
            }
            FileNote::Measured {
                measurements,
                uncertain,
            } => write!(
                f,
                "computed from {measurements} bench measurements (Moore 2012), the standard deviations of {uncertain} carried to the parameters"
            ),
            FileNote::Defaulted { keys, from } => {
                write!(f, "not given, so the {from} preset's: {}", keys.join(", "))
            }
        }
    }
}

/// A parameter set as read from a file, with what was set aside.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterFile {
    /// The benchmark parameters (not validated).
    pub parameters: Parameters,
    /// What was ignored or converted, in the order met.
    pub notes: Vec<FileNote>,
    /// The parameters' standard deviations where the file states them (BicycleParameters
    /// text, `value+/-sigma`), [`PARAMETER_KEYS`] order, SI units; zero where a key has none.
    pub sigma: Option<[f64; 26]>,
}

/// One `key = value` of a file and where it was (`" (line 3)"`, or empty).
pub(super) struct Entry {
    pub(super) key: String,
    pub(super) value: f64,
    pub(super) location: String,
}

/// Why a forward speed in a file is ignored.
pub(super) const SPEED_IGNORED: &str = "a forward speed (m/s) is no parameter of the bicycle; analyses take their speeds from their arguments";

/// Collects the keys a reader sets aside and checks for repeats.
#[derive(Default)]
pub(super) struct Aside {
    seen: Vec<String>,
    speed: Vec<String>,
    bodies: Vec<String>,
    other: Vec<(String, &'static str)>,
}

impl Aside {
    /// Refuse a key given twice.
    pub(super) fn first_time(&mut self, e: &Entry) -> Result<(), ParameterError> {
        if self.seen.contains(&e.key) {
            return Err(ParameterError::Repeated {
                key: e.key.clone(),
                location: e.location.clone(),
            });
        }
        self.seen.push(e.key.clone());
        Ok(())
    }

    /// Set a key aside with the reason given.
    pub(super) fn ignore(&mut self, key: &str, reason: &'static str) {
        self.other.push((key.to_string(), reason));
    }

    pub(super) fn notes(self, mut notes: Vec<FileNote>) -> Vec<FileNote> {
        if !self.bodies.is_empty() {
            notes.push(FileNote::Ignored {
                keys: self.bodies,
                reason: "bodies the benchmark model does not have",
            });
        }
        if !self.speed.is_empty() {
            notes.push(FileNote::Ignored {
                keys: self.speed,
                reason: SPEED_IGNORED,
            });
        }
        let mut reasons: Vec<&'static str> = Vec::new();
        for (_, r) in &self.other {
            if !reasons.contains(r) {
                reasons.push(r);
            }
        }
        for reason in reasons {
            notes.push(FileNote::Ignored {
                keys: self
                    .other
                    .iter()
                    .filter(|(_, r)| *r == reason)
                    .map(|(k, _)| k.clone())
                    .collect(),
                reason,
            });
        }
        notes
    }
}

/// A redundant benchmark-model key: the key it must equal (or `None` for zero) and the
/// assumption that makes it redundant.
pub(super) fn redundant(key: &str) -> Option<(Option<&'static str>, &'static str)> {
    const SYMMETRIC: &str = "the benchmark bicycle is symmetric about its x-z plane";
    Some(match key {
        "IRzz" => (
            Some("IRxx"),
            "the benchmark model's wheels are axisymmetric",
        ),
        "IFzz" => (
            Some("IFxx"),
            "the benchmark model's wheels are axisymmetric",
        ),
        "yB" | "yH" | "IBxy" | "IByz" | "IHxy" | "IHyz" => (None, SYMMETRIC),
        _ => return None,
    })
}

/// A key of a rigid body other than the benchmark's four (`IGxx`, `mS`, `xG`, …).
pub(super) fn other_body(key: &str) -> bool {
    let b = key.as_bytes();
    let foreign = |c: u8| c.is_ascii_uppercase() && !b"RBHF".contains(&c);
    match b {
        [b'm' | b'x' | b'y' | b'z', c] => foreign(*c),
        [b'I', c, rest @ ..] => {
            foreign(*c) && matches!(rest, b"xx" | b"yy" | b"zz" | b"xz" | b"xy" | b"yz")
        }
        _ => false,
    }
}

/// Whether a redundant value equals the one the model assumes (see the module docs).
pub(super) fn agrees(value: f64, assumed: f64) -> bool {
    if assumed == 0.0 {
        value.abs() <= 1e-12
    } else {
        (value - assumed).abs() <= 1e-9 * assumed.abs()
    }
}

/// The benchmark parameters from a file's entries, with the redundant keys checked.
pub(super) fn benchmark_set(
    entries: Vec<Entry>,
    name: Option<String>,
) -> Result<ParameterFile, ParameterError> {
    let mut aside = Aside::default();
    let mut values = Vec::with_capacity(26);
    let mut redundants = Vec::new();
    for e in entries {
        aside.first_time(&e)?;
        if PARAMETER_KEYS.contains(&e.key.as_str()) {
            values.push(e);
        } else if e.key == "v" {
            aside.speed.push(e.key);
        } else if let Some((equal_to, why)) = redundant(&e.key) {
            redundants.push((e, equal_to, why));
        } else if other_body(&e.key) {
            aside.bodies.push(e.key);
        } else {
            return Err(ParameterError::UnknownKey {
                key: e.key,
                location: e.location,
            });
        }
    }
    let parameters =
        Parameters::from_entries(values.iter().map(|e| (e.key.as_str(), e.value)), name)?;
    for (e, equal_to, assumption) in redundants {
        let assumed = equal_to.map_or(0.0, |k| parameters.get(k).expect("a benchmark key"));
        if !agrees(e.value, assumed) {
            return Err(ParameterError::Redundant {
                key: e.key,
                value: e.value,
                location: e.location,
                expected: match equal_to {
                    Some(k) => format!("{k} = {assumed}"),
                    None => "0".to_string(),
                },
                assumption,
            });
        }
    }
    Ok(ParameterFile {
        parameters,
        notes: aside.notes(Vec::new()),
        sigma: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn other_bodies_are_recognized_by_their_key_shape() {
        for k in ["IGxx", "ISxz", "mG", "xS", "zG", "yG"] {
            assert!(other_body(k), "{k}");
        }
        for k in ["IBxx", "mR", "xH", "IGab", "mass", "v", "IG", "Ixx"] {
            assert!(!other_body(k), "{k}");
        }
    }
}
