//! Reading a bench measurement file and computing the 26 benchmark parameters from it.
//!
//! The method is that of J. K. Moore, *Human Control of a Bicycle*, PhD dissertation, UC
//! Davis, 2012, chapter "Physical Parameters" (and Moore, Hubbard, Peterson, Schwab &
//! Kooijman, *Bicycle and Motorcycle Dynamics 2010*), as implemented in BicycleParameters
//! 1.5.2 (J. K. Moore et al., BSD-2-Clause); `docs/measured-parameters.md` is the full
//! specification. This is an independent implementation of it, written once, generic over
//! [`Real`], so that evaluating [`BenchMeasurements::benchmark`] on dual numbers gives the
//! exact derivatives of the 26 parameters with respect to every measurement
//! ([`BenchMeasurements::jacobian`]) and the first-order standard deviations
//! `σ_p² = Σ_k (∂p/∂x_k)² σ_k²` ([`BenchMeasurements::standard_deviations`]), as
//! BicycleParameters obtains them with the `uncertainties` package.
//!
//! # The steps
//!
//! Lengths are in m, masses in kg, periods in s, `g` in m/s²; the pendulum angles `alpha*`
//! and the head tube angle `gamma` are in **degrees**, λ and β in radians. Benchmark axes: x
//! forward, z down, origin at the rear contact point.
//!
//! 1. Wheel radii from rolling [Moore 2012, Wheel Radii]: `rF = dF / (2π nF)`,
//!    `rR = dR / (2π nR)`.
//! 2. Geometry. With `w` in the file [Head Tube Angle, Trail, Wheelbase]:
//!    `λ = (90° − γ) π/180°`, `c = (rF sin λ − f) / cos λ`. Without it, the alternative
//!    geometry [Alternative Geometry Method]: `a = h1 + h2 − h3 + (d1 − d2)/2`,
//!    `b = h4 − h5 + (d4 − d3)/2`, `c_s = sqrt((d + (d2 + d3)/2)² − (a − b)²)`; λ solves
//!    `F(λ) = (a + b) sin λ − (rF − rR + c_s cos λ) = 0`; then `w = (a + b) cos λ + c_s sin λ`
//!    and the trail `c = (rF sin λ − b) / cos λ`.
//! 3. Handlebar reference point, when fork (S) and handlebar (G) were measured apart
//!    [Center of Mass, Fork and Handlebar]: `l1 = h7 − h6 + (d5 − d6)/2`,
//!    `l0 = l − (d5 + d6)/2`, `l2 = sqrt(l0² − l1²)`, `u1 = l2 sin λ − l1 cos λ`,
//!    `u2 = l2 cos λ + l1 sin λ`; the point is `(w − u1, −rF − u2)`.
//! 4. Mass centres from the pendulum lines [Center of Mass, Rear Frame]: hung in orientation
//!    i, the body is turned by `β_i = λ − α_i π/180°`; the plumb line through the pivot is
//!    `sin β_i x + cos β_i z = sin β_i x_ref + cos β_i z_ref − a_i` in the body's benchmark
//!    axes (`a_i` positive when the reference point — rear axle `(0, −rR)` for B, front axle
//!    `(w, −rF)` for H and S, the handlebar point for G — lies left of the line seen from the
//!    bicycle's right side). The mass centre is the mean of the pairwise intersections of
//!    the lines (BicycleParameters' `com.center_of_mass`; for three lines the centroid of
//!    their triangle).
//! 5. Moments about y from compound pendulums [Inertia, Wheels]:
//!    `I = (T/2π)² m g l − m l²`, with `l = lF`, `lR` for the wheels (rim on a rod), the
//!    distance from the rear axle to (xB, zB) for the frame, from the front axle to the mass
//!    centre for H (or S), from the handlebar point for G.
//! 6. Torsional stiffness from the calibration rod [Torsional Pendulum]:
//!    `I_P = mP (3 (dP/2)² + lP²) / 12`, `k = 4π² I_P / TtP1²`; every torsional period gives
//!    `J = k T² / 4π²`. Wheels: `IFxx = J(TtF1)` (= IFzz), `IRxx = J(TtR1)`.
//! 7. In-plane inertia [Frame]: `J_i = cos²β_i Ixx − 2 sin β_i cos β_i Ixz + sin²β_i Izz`
//!    for each orientation; three orientations are solved exactly, more by least squares
//!    (the normal equations `AᵀA x = Aᵀ J`, equal to BicycleParameters' pseudo-inverse for a
//!    matrix of full column rank, derivatives included).
//! 8. Split front assembly: `mH = mS + mG`, the mass-weighted mass centre, and the
//!    parallel-axis theorem to it: `IHxx = Σ (I_xx + m d_z²)`, `IHzz = Σ (I_zz + m d_x²)`,
//!    `IHxz = Σ (I_xz − m d_x d_z)`, `IHyy = Σ (I_yy + m |d|²)` over S and G.
//!
//! # Where this differs from BicycleParameters
//!
//! - **λ on the `h`/`d` path is exact in its derivatives.** BicycleParameters
//!   (`bicycle.lambda_from_abc`) returns λ as a new independent variable with the
//!   uncertainty of its starting guess `atan(c_s / (a + b))`, losing its correlation with
//!   `rF`, `rR`, `a`, `b`, `c_s`. Here λ is first found in `f64` by Newton's method on
//!   `F(λ) = 0` (from the same guess; `F' = (a + b) cos λ + c_s sin λ`, which is `w`), and
//!   then one Newton step is taken again in `T`: `λ_T = λ₀ − F_T(λ₀) / F'_T(λ₀)` with `λ₀`
//!   the converged `f64` root. Its value is `λ₀` (`F(λ₀)` is round-off) and its first
//!   derivative `−(∂F/∂u) / F'` is the implicit function theorem's, exactly. (Second
//!   derivatives, through nested duals, would need a second step.) The root itself also has
//!   the closed form `λ = atan2(c_s, a + b) + asin((rF − rR) / sqrt((a + b)² + c_s²))`,
//!   which the tests check against. The standard deviations of `w`, `c`, `lam` and of the
//!   frame and fork values on this path therefore differ from BicycleParameters' (see the
//!   document); the nominal values agree to about 1e-13 (SciPy's secant stops about 1e-14
//!   from the root).
//! - Pendulum lines are intersected in their normal form, not BicycleParameters' slope and
//!   intercept (`z = −tan β x + b`), which has no line for `cos β = 0`; the intersections are
//!   the same.
//! - Orientations pair by their number (`alphaB10` with `aB10` and `TtB10`), not by the
//!   position of the key in sorted order. An `aXi` or `TtXi` without its `alphaXi` is
//!   ignored (Gyro's `aB4`), as is every key the 26 parameters do not use (rider keys,
//!   `ds1`, `xcl`, the flywheel `D`).
//! - Missing periods are an error naming the key; BicycleParameters would try to fit them
//!   from pendulum records.
//! - Every failure is one [`ParameterError::Measurement`] naming the key, its value and units,
//!   instead of a `KeyError` (Silver), a NaN or an infinite result.
#![allow(non_snake_case)] // the symbols of the measurement files and of the benchmark

use crate::error::ParameterError;
use crate::numerics::linalg::solve3;
use crate::scalar::{Real, konst, re};
use num_dual::Dual64;
use std::collections::HashMap;
use std::f64::consts::PI;

/// One bench measurement as read: key, nominal value (SI, except degrees for `alpha*` and
/// `gamma`, as in the file), standard deviation (0 when the file gives none), 1-based line.
///
/// Comma-separated repeated readings on one line are replaced by their mean
/// `x̄ = (x1 + … + xn) / n` with `σ = sqrt(σ1² + … + σn²) / n` (each reading independent;
/// their scatter is not used), as BicycleParameters' `io.load_parameter_text_file` does.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// The key as written (`dF`, `alphaB1`, `TtP1`, …).
    pub key: String,
    /// The value, or the mean of the repeated readings.
    pub value: f64,
    /// The standard deviation, 0 for a value without `+/-`.
    pub sigma: f64,
    /// The 1-based line of the file.
    pub line: usize,
    /// How many comma-separated readings the line held (1 for a single value).
    pub repeats: usize,
}

/// A parsed bench measurement file (BicycleParameters' `<Name>Measured.txt`), from which
/// [`benchmark`](Self::benchmark) computes the 26 benchmark parameters.
///
/// ```
/// use bike_core::bench::BenchMeasurements;
/// let file = BenchMeasurements::parse("dF = 28.06+/-0.01\nnF = 13, 13\n").unwrap();
/// assert_eq!(file.measurements[1].value, 13.0);
/// assert_eq!(file.uncertain(), vec![0]);
/// // The rest of the file is missing, and the error says what:
/// let e = file.nominal().unwrap_err().to_string();
/// assert!(e.contains("`dR`"), "{e}");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BenchMeasurements {
    /// The measurements in file order.
    pub measurements: Vec<Measurement>,
    index: HashMap<String, usize>,
}

/// What a value must be.
#[derive(Clone, Copy)]
enum Sign {
    Positive,
    NonNegative,
    Any,
}

/// A body hung in the pendulums: its letter in the keys, its name, its reference point.
#[derive(Clone, Copy)]
struct Body {
    letter: char,
    name: &'static str,
    reference: &'static str,
}

const REAR_FRAME: Body = Body {
    letter: 'B',
    name: "rear frame",
    reference: "the rear axle",
};
const FRONT_FRAME: Body = Body {
    letter: 'H',
    name: "fork with handlebar",
    reference: "the front axle",
};
const FORK: Body = Body {
    letter: 'S',
    name: "fork",
    reference: "the front axle",
};
const HANDLEBAR: Body = Body {
    letter: 'G',
    name: "handlebar",
    reference: "the handlebar reference point",
};

fn body_name(letter: char) -> Option<&'static str> {
    Some(match letter {
        'B' => "rear frame",
        'H' => "fork with handlebar",
        'S' => "fork",
        'G' => "handlebar",
        'F' => "front wheel",
        'R' => "rear wheel",
        'D' => "front wheel with the flywheel",
        'P' => "calibration rod",
        _ => return None,
    })
}

/// `(prefix, body letter, orientation number)` of a pendulum key such as `alphaB2`, `aH1`,
/// `TcF1`, `TtS5`.
fn pendulum_key(key: &str) -> Option<(&'static str, char, u32)> {
    for prefix in ["alpha", "Tc", "Tt", "a"] {
        if let Some(rest) = key.strip_prefix(prefix) {
            let mut chars = rest.chars();
            let letter = chars.next()?;
            let digits = chars.as_str();
            if letter.is_ascii_uppercase()
                && !digits.is_empty()
                && digits.bytes().all(|b| b.is_ascii_digit())
            {
                return Some((prefix, letter, digits.parse().ok()?));
            }
            return None;
        }
    }
    None
}

/// What a key means, with its unit, for error messages.
fn describe(key: &str) -> String {
    let fixed = match key {
        "dF" => "the distance the front wheel rolls in nF turns, m",
        "dR" => "the distance the rear wheel rolls in nR turns, m",
        "nF" => "the number of front wheel turns over dF",
        "nR" => "the number of rear wheel turns over dR",
        "w" => "the wheelbase, m",
        "gamma" => "the head tube angle from the horizontal, degrees",
        "f" => "the fork offset, m",
        "g" => "the acceleration due to gravity, m/s^2",
        "h1" => "the height of the top of the rear axle above the height gauge's base, m",
        "h2" => "the height of the height gauge's base above the table, m",
        "h3" => "the height of the top of the head tube above the table, m",
        "h4" => "the height of the top of the front axle, m",
        "h5" => "the height of the top of the steer tube, m",
        "d1" => "the head tube's outer diameter, m",
        "d2" => "the rear dummy axle's diameter, m",
        "d3" => "the front dummy axle's diameter, m",
        "d4" => "the steer tube's outer diameter, m",
        "d" => "the inside distance between the dummy axles with the fork reversed, m",
        "h6" | "h7" => "a height gauge reading locating the handlebar's reference point, m",
        "d5" => "the front axle's diameter, m",
        "d6" => "the diameter of the handlebar's stem clamp bolt, m",
        "l" => "the outside distance from the front axle to the handlebar's stem clamp bolt, m",
        "mB" => "the mass of the rear frame, kg",
        "mH" => "the mass of the fork with handlebar, kg",
        "mS" => "the mass of the fork, kg",
        "mG" => "the mass of the handlebar, kg",
        "mF" => "the mass of the front wheel, kg",
        "mR" => "the mass of the rear wheel, kg",
        "lF" => "the front wheel's compound pendulum length (rod to axle), m",
        "lR" => "the rear wheel's compound pendulum length (rod to axle), m",
        "lP" => "the calibration rod's length, m",
        "mP" => "the calibration rod's mass, kg",
        "dP" => "the calibration rod's diameter, m",
        "TtP1" => "the calibration rod's torsional pendulum period, s",
        _ => "",
    };
    if !fixed.is_empty() {
        return fixed.to_string();
    }
    let Some((prefix, letter, i)) = pendulum_key(key) else {
        return "a bench measurement".to_string();
    };
    let name = body_name(letter).unwrap_or("body");
    match prefix {
        "alpha" => {
            format!("the steer axis angle of the {name} hung in orientation {i}, degrees")
        }
        "a" => format!(
            "the distance from the pendulum axis to the {name}'s reference point in orientation {i}, m"
        ),
        "Tc" => format!("the compound pendulum period of the {name}, s"),
        _ if matches!(letter, 'F' | 'R' | 'D') => {
            format!("the torsional pendulum period of the {name} about a diameter, s")
        }
        _ => format!("the torsional pendulum period of the {name} in orientation {i}, s"),
    }
}

/// A value with the unit of its key.
fn with_unit(key: &str, value: f64) -> String {
    if key == "gamma" || key.starts_with("alpha") {
        format!("{value}°")
    } else if key.starts_with('n') {
        format!("{value}")
    } else if key.starts_with('T') {
        format!("{value} s")
    } else if key.starts_with('m') {
        format!("{value} kg")
    } else if key == "g" {
        format!("{value} m/s^2")
    } else {
        format!("{value} m")
    }
}

fn error(key: impl Into<String>, location: String, reason: impl Into<String>) -> ParameterError {
    ParameterError::Measurement {
        key: key.into(),
        location,
        reason: reason.into(),
    }
}

/// Keys only the 26-parameter files have (a file with one of them is not a measurement file).
fn benchmark_only(key: &str) -> bool {
    matches!(
        key,
        "c" | "lam"
            | "rR"
            | "rF"
            | "xB"
            | "yB"
            | "zB"
            | "xH"
            | "yH"
            | "zH"
            | "xS"
            | "zS"
            | "xG"
            | "zG"
    ) || (key.len() == 4 && key.starts_with('I') && key.as_bytes()[1].is_ascii_uppercase())
}

/// Keys only measurement files have.
fn measurement_only(key: &str) -> bool {
    matches!(
        key,
        "dF" | "dR"
            | "nF"
            | "nR"
            | "gamma"
            | "f"
            | "d"
            | "l"
            | "lF"
            | "lR"
            | "lP"
            | "mP"
            | "dP"
            | "mD"
            | "lcs"
            | "hbb"
            | "lsp"
            | "lst"
            | "lamst"
            | "whb"
            | "LhbF"
            | "LhbR"
            | "ds1"
            | "ds3"
    ) || (key.len() == 2
        && (key.starts_with('h') || key.starts_with('d'))
        && matches!(key.as_bytes()[1], b'1'..=b'7'))
        || pendulum_key(key).is_some()
}

impl BenchMeasurements {
    /// Parse the text of a measurement file: one `key = value+/-sigma` or `key = value` per
    /// line; comma-separated repeated readings are averaged (`σ = sqrt(Σσᵢ²)/n`); blank lines,
    /// `#` lines and anything after a `#` are skipped. `±` is read as `+/-`.
    ///
    /// Errors ([`ParameterError`]): a line without `=` ([`Syntax`](ParameterError::Syntax)), a
    /// value that is not a number ([`NotANumber`](ParameterError::NotANumber)), a key given
    /// twice ([`Repeated`](ParameterError::Repeated)), a non-finite value, a negative standard
    /// deviation, or readings with and without `+/-` on one line (which BicycleParameters
    /// would read with the uncertainty of the last digit)
    /// ([`Measurement`](ParameterError::Measurement)); each with `" (line n)"`.
    pub fn parse(text: &str) -> Result<Self, ParameterError> {
        let mut measurements: Vec<Measurement> = Vec::new();
        let mut index = HashMap::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let location = format!(" (line {line})");
            let content = raw.split('#').next().unwrap_or("").trim();
            if content.is_empty() {
                continue;
            }
            let Some((key, rhs)) = content.split_once('=') else {
                return Err(ParameterError::Syntax {
                    format: "BicycleParameters measurement",
                    location,
                    message: format!("expected `key = value`, got `{content}`"),
                });
            };
            let key = key.trim();
            if key.is_empty() || key.contains(char::is_whitespace) {
                return Err(ParameterError::Syntax {
                    format: "BicycleParameters measurement",
                    location,
                    message: format!("expected one key before `=`, got `{content}`"),
                });
            }
            let rhs = rhs.trim().replace('±', "+/-");
            let uncertain = rhs.contains("+/-");
            let number = |s: &str| -> Result<f64, ParameterError> {
                s.trim()
                    .parse::<f64>()
                    .map_err(|_| ParameterError::NotANumber {
                        key: key.to_string(),
                        value: rhs.clone(),
                        location: location.clone(),
                    })
            };
            let (mut sum, mut variance, mut repeats) = (0.0, 0.0, 0usize);
            for item in rhs.split(',') {
                let (value, sigma) = if uncertain {
                    let Some((v, s)) = item.split_once("+/-") else {
                        return Err(error(
                            key,
                            location,
                            format!(
                                "the reading `{}` has no `+/-` while others on the line do; give every reading its standard deviation",
                                item.trim()
                            ),
                        ));
                    };
                    (number(v)?, number(s)?)
                } else {
                    (number(item)?, 0.0)
                };
                if !value.is_finite() {
                    return Err(error(
                        key,
                        location,
                        format!("must be a finite number, got {}", item.trim()),
                    ));
                }
                if !(sigma.is_finite() && sigma >= 0.0) {
                    return Err(error(
                        key,
                        location,
                        format!(
                            "the standard deviation must be a finite number of at least 0, got {sigma}"
                        ),
                    ));
                }
                sum += value;
                variance += sigma * sigma;
                repeats += 1;
            }
            let n = repeats as f64;
            let (value, sigma) = (sum / n, variance.sqrt() / n);
            if !value.is_finite() || !sigma.is_finite() {
                return Err(error(
                    key,
                    location,
                    format!("the mean of the readings overflows ({value}+/-{sigma})"),
                ));
            }
            if index.insert(key.to_string(), measurements.len()).is_some() {
                return Err(ParameterError::Repeated {
                    key: key.to_string(),
                    location,
                });
            }
            measurements.push(Measurement {
                key: key.to_string(),
                value,
                sigma,
                line,
                repeats,
            });
        }
        Ok(BenchMeasurements {
            measurements,
            index,
        })
    }

    /// True when the text's keys are those of a measurement file (a rolling distance, a
    /// pendulum key such as `TtP1`, `alphaB1`, `aB1`, the rod's `lP`, `mP`, a rider key …)
    /// and none is a key only a 26-parameter file has (`c`, `lam`, `rR`, `xB`, `IBxx`, …).
    /// Reads only the keys; used to tell the two kinds of BicycleParameters text file apart.
    pub fn looks_measured(text: &str) -> bool {
        let mut measured = false;
        for raw in text.lines() {
            let content = raw.split('#').next().unwrap_or("");
            let Some((key, _)) = content.split_once('=') else {
                continue;
            };
            let key = key.trim();
            if benchmark_only(key) {
                return false;
            }
            measured |= measurement_only(key);
        }
        measured
    }

    /// The measurements that are uncertain inputs (σ > 0), by index in
    /// [`measurements`](Self::measurements), in file order: the independent variables of the
    /// propagation. (BicycleParameters also makes `0.0+/-0.0` a variable; with σ = 0 it adds
    /// nothing to any standard deviation.)
    pub fn uncertain(&self) -> Vec<usize> {
        (0..self.measurements.len())
            .filter(|&i| self.measurements[i].sigma > 0.0)
            .collect()
    }

    /// The measurement of a key, if the file has it.
    pub fn get(&self, key: &str) -> Option<&Measurement> {
        self.position(key).map(|i| &self.measurements[i])
    }

    /// The index of a key in [`measurements`](Self::measurements), if the file has it.
    pub fn position(&self, key: &str) -> Option<usize> {
        self.index.get(key).copied()
    }

    /// The nominal values of the measurements, in file order (the `x` of
    /// [`benchmark`](Self::benchmark) at the nominal point).
    pub fn values(&self) -> Vec<f64> {
        self.measurements.iter().map(|m| m.value).collect()
    }

    /// True when the fork (`S`) and the handlebar (`G`) were measured as two bodies (Rigid,
    /// Rigidcl): the file has `mS`, `mG` or a pendulum key of either body.
    pub fn fork_split(&self) -> bool {
        self.split_key().is_some()
    }

    fn split_key(&self) -> Option<&str> {
        self.measurements.iter().map(|m| m.key.as_str()).find(|k| {
            matches!(*k, "mS" | "mG")
                || pendulum_key(k).is_some_and(|(_, letter, _)| matches!(letter, 'S' | 'G'))
        })
    }

    /// True when the geometry comes from the alternative `h`/`d` measurements (no `w` in the
    /// file), whose steer axis tilt solves `F(λ) = 0` (see the module documentation).
    pub fn alternative_geometry(&self) -> bool {
        self.position("w").is_none()
    }

    /// The 26 benchmark parameters in [`PARAMETER_KEYS`](crate::PARAMETER_KEYS) order
    /// (`w, c, lam, g, rR, mR, IRxx, IRyy, xB, zB, mB, IBxx, IByy, IBzz, IBxz, xH, zH, mH,
    /// IHxx, IHyy, IHzz, IHxz, rF, mF, IFxx, IFyy`; SI units, λ in radians) computed with
    /// measurement `i` taking the value `x[i]` (so `x.len() == measurements.len()`; pass
    /// `T::from(value)` for the exact ones). Generic: with `x[k]` seeded as a dual number the
    /// result carries `∂p/∂x_k` exactly (see the module documentation for the steps and for
    /// λ on the `h`/`d` path).
    ///
    /// Errors, as one [`ParameterError::Measurement`] naming the key(s): a missing key (and
    /// which set it belongs to), a non-finite value, a zero or negative period, mass, count or
    /// length, fewer than three orientations of a body, parallel pendulum lines, a singular
    /// inertia fit, geometry that admits no bicycle.
    pub fn benchmark<T: Real>(&self, x: &[T]) -> Result<[T; 26], ParameterError> {
        if x.len() != self.measurements.len() {
            return Err(error(
                "x",
                String::new(),
                format!(
                    "one value per measurement is needed: got {} values for {} measurements",
                    x.len(),
                    self.measurements.len()
                ),
            ));
        }
        Reader { file: self, x }.compute()
    }

    /// The 26 benchmark parameters at the nominal measurements.
    pub fn nominal(&self) -> Result<[f64; 26], ParameterError> {
        self.benchmark(&self.values())
    }

    /// The derivatives of the 26 parameters with respect to every measurement at the nominal
    /// point: entry `[k][p]` is `∂p/∂x_k` (measurement `k` in file order, parameter `p` in
    /// [`PARAMETER_KEYS`](crate::PARAMETER_KEYS) order), from [`benchmark`](Self::benchmark)
    /// on [`Dual64`] numbers seeded one measurement at a time. Rows of keys the parameters do
    /// not use are zero.
    pub fn jacobian(&self) -> Result<Vec<[f64; 26]>, ParameterError> {
        self.nominal()?;
        let base: Vec<Dual64> = self
            .measurements
            .iter()
            .map(|m| Dual64::from(m.value))
            .collect();
        let mut rows = Vec::with_capacity(base.len());
        for k in 0..base.len() {
            let mut x = base.clone();
            x[k] = x[k].derivative();
            rows.push(self.benchmark(&x)?.map(|p| p.eps));
        }
        Ok(rows)
    }

    /// The covariance `J diag(σ²) Jᵀ` of the 26 parameters (first order, every measurement an
    /// independent Gaussian with its σ), in [`PARAMETER_KEYS`](crate::PARAMETER_KEYS) order.
    pub fn covariance(&self) -> Result<[[f64; 26]; 26], ParameterError> {
        let jacobian = self.jacobian()?;
        let mut covariance = [[0.0; 26]; 26];
        for (row, m) in jacobian.iter().zip(&self.measurements) {
            let variance = m.sigma * m.sigma;
            if variance == 0.0 {
                continue;
            }
            for p in 0..26 {
                for q in 0..26 {
                    covariance[p][q] += row[p] * row[q] * variance;
                }
            }
        }
        Ok(covariance)
    }

    /// The first-order standard deviations `σ_p = sqrt(Σ_k (∂p/∂x_k σ_k)²)` of the 26
    /// parameters, in [`PARAMETER_KEYS`](crate::PARAMETER_KEYS) order.
    pub fn standard_deviations(&self) -> Result<[f64; 26], ParameterError> {
        let covariance = self.covariance()?;
        Ok(std::array::from_fn(|p| covariance[p][p].sqrt()))
    }
}

/// One hanging orientation of a body: the plumb line `sin β x + cos β z = offset` and the
/// torsional period about it.
struct Hanging<T> {
    alpha_key: String,
    line: usize,
    alpha: f64,
    sin: T,
    cos: T,
    offset: T,
    period: T,
}

/// The measurements at the values `x`.
struct Reader<'a, T> {
    file: &'a BenchMeasurements,
    x: &'a [T],
}

impl<T: Real> Reader<'_, T> {
    fn has(&self, key: &str) -> bool {
        self.file.index.contains_key(key)
    }

    fn location(&self, key: &str) -> String {
        self.file
            .get(key)
            .map(|m| format!(" (line {})", m.line))
            .unwrap_or_default()
    }

    /// The value of `key`, checked: `need` is appended to the message of a missing key.
    fn get(&self, key: &str, sign: Sign, need: &str) -> Result<T, ParameterError> {
        let Some(i) = self.file.position(key) else {
            // BicycleParameters would fit missing periods from pendulum records.
            let periods = if key.starts_with('T') {
                "; the periods must be given (they are not fitted from pendulum records here)"
            } else {
                ""
            };
            return Err(error(
                key,
                String::new(),
                format!("missing ({}){need}{periods}", describe(key)),
            ));
        };
        let value = self.x[i];
        let v = re(value);
        let bad = if !v.is_finite() {
            Some("must be a finite number")
        } else {
            match sign {
                Sign::Positive if v <= 0.0 => Some("must be positive"),
                Sign::NonNegative if v < 0.0 => Some("must not be negative"),
                _ => None,
            }
        };
        match bad {
            Some(what) => Err(error(
                key,
                self.location(key),
                format!("{what}, got {} ({})", with_unit(key, v), describe(key)),
            )),
            None => Ok(value),
        }
    }

    fn compute(&self) -> Result<[T; 26], ParameterError> {
        let two_pi = 2.0 * PI;
        // 1. Wheel radii.
        let dF = self.get("dF", Sign::Positive, "")?;
        let nF = self.get("nF", Sign::Positive, "")?;
        let dR = self.get("dR", Sign::Positive, "")?;
        let nR = self.get("nR", Sign::Positive, "")?;
        let rF = dF / (nF * two_pi);
        let rR = dR / (nR * two_pi);

        // 2. Wheelbase, steer axis tilt, trail (and the fork offset b of the h/d path).
        let (w, c, lam) = if self.has("w") {
            self.geometry_w_gamma_f(rF)?
        } else {
            self.geometry_h_d(rF, rR)?
        };
        let g = self.get("g", Sign::Positive, "")?;

        // Masses; the front assembly whole (H) or split (S, G).
        let mB = self.get("mB", Sign::Positive, "")?;
        let mF = self.get("mF", Sign::Positive, "")?;
        let mR = self.get("mR", Sign::Positive, "")?;

        // 6. The torsional stiffness from the calibration rod, and the wheels.
        let lP = self.get("lP", Sign::Positive, "")?;
        let mP = self.get("mP", Sign::Positive, "")?;
        let dP = self.get("dP", Sign::NonNegative, "")?;
        let TtP1 = self.get("TtP1", Sign::Positive, "")?;
        let rod = mP * ((dP * 0.5).powi(2) * 3.0 + lP * lP) / 12.0;
        let k = rod * (4.0 * PI * PI) / (TtP1 * TtP1);
        let torsional = |period: T| k * period * period / (4.0 * PI * PI);
        let IFxx = torsional(self.get("TtF1", Sign::Positive, "")?);
        let IRxx = torsional(self.get("TtR1", Sign::Positive, "")?);

        // 5. Wheels' moments about the axle from compound pendulums on a rod.
        let lF = self.get("lF", Sign::Positive, "")?;
        let lR = self.get("lR", Sign::Positive, "")?;
        let IFyy = compound(mF, lF, self.get("TcF1", Sign::Positive, "")?, g);
        let IRyy = compound(mR, lR, self.get("TcR1", Sign::Positive, "")?, g);

        // 4, 5, 7. Rear frame: mass centre, IByy about the rear axle, in-plane inertia.
        let rear_axle = (konst::<T>(0.0), -rR);
        let frame = self.hangings(REAR_FRAME, lam, rear_axle, "")?;
        let (xB, zB) = mass_centre(&frame, REAR_FRAME)?;
        let TcB1 = self.get("TcB1", Sign::Positive, "")?;
        let IByy = compound(
            mB,
            self.pendulum_length(REAR_FRAME, (xB, zB), rear_axle)?,
            TcB1,
            g,
        );
        let [IBxx, IBxz, IBzz] = in_plane_inertia(&frame, k, REAR_FRAME)?;

        // The front assembly.
        let front_axle = (w, -rF);
        let front = match self.file.split_key() {
            None => {
                let mH = self.get("mH", Sign::Positive, "")?;
                let lines = self.hangings(FRONT_FRAME, lam, front_axle, "")?;
                let (xH, zH) = mass_centre(&lines, FRONT_FRAME)?;
                let l = self.pendulum_length(FRONT_FRAME, (xH, zH), front_axle)?;
                let IHyy = compound(mH, l, self.get("TcH1", Sign::Positive, "")?, g);
                let [IHxx, IHxz, IHzz] = in_plane_inertia(&lines, k, FRONT_FRAME)?;
                [xH, zH, mH, IHxx, IHyy, IHzz, IHxz]
            }
            Some(by) => {
                let need = format!(
                    "; the fork and the handlebar were measured apart (the file has `{by}`), which needs mS, mG, h6, h7, d5, d6, l and the pendulums of S and G"
                );
                let need = need.as_str();
                let mS = self.get("mS", Sign::Positive, need)?;
                let mG = self.get("mG", Sign::Positive, need)?;
                // 3. The handlebar's reference point.
                let h6 = self.get("h6", Sign::NonNegative, need)?;
                let h7 = self.get("h7", Sign::NonNegative, need)?;
                let d5 = self.get("d5", Sign::NonNegative, need)?;
                let d6 = self.get("d6", Sign::NonNegative, need)?;
                let l = self.get("l", Sign::Positive, need)?;
                let l1 = h7 - h6 + (d5 - d6) * 0.5;
                let l0 = l - (d5 + d6) * 0.5;
                let l2_squared = l0 * l0 - l1 * l1;
                if re(l0) <= 0.0 || re(l2_squared) <= 0.0 {
                    return Err(error(
                        "l",
                        self.location("l"),
                        format!(
                            "the centre distance l − (d5 + d6)/2 = {} m from the front axle to the handlebar's bolt must exceed |l1| = |h7 − h6 + (d5 − d6)/2| = {} m, got l = {} m",
                            re(l0),
                            re(l1).abs(),
                            re(l)
                        ),
                    ));
                }
                let l2 = l2_squared.sqrt();
                let u1 = l2 * lam.sin() - l1 * lam.cos();
                let u2 = l2 * lam.cos() + l1 * lam.sin();
                let handlebar_point = (w - u1, -rF - u2);

                let fork = self.hangings(FORK, lam, front_axle, need)?;
                let (xS, zS) = mass_centre(&fork, FORK)?;
                let l = self.pendulum_length(FORK, (xS, zS), front_axle)?;
                let ISyy = compound(mS, l, self.get("TcS1", Sign::Positive, need)?, g);
                let [ISxx, ISxz, ISzz] = in_plane_inertia(&fork, k, FORK)?;

                let bar = self.hangings(HANDLEBAR, lam, handlebar_point, need)?;
                let (xG, zG) = mass_centre(&bar, HANDLEBAR)?;
                let l = self.pendulum_length(HANDLEBAR, (xG, zG), handlebar_point)?;
                let IGyy = compound(mG, l, self.get("TcG1", Sign::Positive, need)?, g);
                let [IGxx, IGxz, IGzz] = in_plane_inertia(&bar, k, HANDLEBAR)?;

                // 8. Combined by the parallel-axis theorem about their common mass centre.
                let mH = mS + mG;
                let xH = (mS * xS + mG * xG) / mH;
                let zH = (mS * zS + mG * zG) / mH;
                let (dSx, dSz) = (xS - xH, zS - zH);
                let (dGx, dGz) = (xG - xH, zG - zH);
                let IHxx = ISxx + IGxx + mS * dSz * dSz + mG * dGz * dGz;
                let IHzz = ISzz + IGzz + mS * dSx * dSx + mG * dGx * dGx;
                let IHxz = ISxz + IGxz - mS * dSx * dSz - mG * dGx * dGz;
                let IHyy =
                    ISyy + IGyy + mS * (dSx * dSx + dSz * dSz) + mG * (dGx * dGx + dGz * dGz);
                [xH, zH, mH, IHxx, IHyy, IHzz, IHxz]
            }
        };
        let [xH, zH, mH, IHxx, IHyy, IHzz, IHxz] = front;

        let p = [
            w, c, lam, g, rR, mR, IRxx, IRyy, xB, zB, mB, IBxx, IByy, IBzz, IBxz, xH, zH, mH, IHxx,
            IHyy, IHzz, IHxz, rF, mF, IFxx, IFyy,
        ];
        for (key, value) in crate::PARAMETER_KEYS.iter().zip(&p) {
            if !re(*value).is_finite() {
                return Err(error(
                    *key,
                    String::new(),
                    format!(
                        "the computed benchmark parameter is not finite ({}): the measurements are out of any physical range",
                        re(*value)
                    ),
                ));
            }
        }
        Ok(p)
    }

    /// `w`, `c`, `λ` from the measured wheelbase, head tube angle and fork offset.
    fn geometry_w_gamma_f(&self, rF: T) -> Result<(T, T, T), ParameterError> {
        let need = "; it goes with `w` (the wheelbase, head tube angle and fork offset)";
        let w = self.get("w", Sign::Positive, need)?;
        let gamma = self.get("gamma", Sign::Any, need)?;
        let f = self.get("f", Sign::Any, need)?;
        if !(re(gamma) > 0.0 && re(gamma) < 180.0) {
            return Err(error(
                "gamma",
                self.location("gamma"),
                format!(
                    "the head tube angle must lie between 0° and 180° (exclusive), got {}°",
                    re(gamma)
                ),
            ));
        }
        let lam = (konst::<T>(90.0) - gamma) * (PI / 180.0);
        let c = (rF * lam.sin() - f) / lam.cos();
        Ok((w, c, lam))
    }

    /// `w`, `c`, `λ` from the alternative geometry `h1`–`h5`, `d1`–`d4`, `d`.
    fn geometry_h_d(&self, rF: T, rR: T) -> Result<(T, T, T), ParameterError> {
        const KEYS: [&str; 10] = ["h1", "h2", "h3", "h4", "h5", "d1", "d2", "d3", "d4", "d"];
        if !KEYS.iter().any(|k| self.has(k)) {
            return Err(error(
                "w",
                String::new(),
                "missing (the wheelbase, m), and so is the alternative geometry h1–h5, d1–d4, d that replaces w, gamma and f",
            ));
        }
        let need = "; the file has no `w`, so the geometry comes from h1–h5, d1–d4 and d, which is incomplete";
        let [h1, h2, h3, h4, h5, d1, d2, d3, d4] = [
            KEYS[0], KEYS[1], KEYS[2], KEYS[3], KEYS[4], KEYS[5], KEYS[6], KEYS[7], KEYS[8],
        ]
        .map(|k| self.get(k, Sign::NonNegative, need));
        let (h1, h2, h3, h4, h5) = (h1?, h2?, h3?, h4?, h5?);
        let (d1, d2, d3, d4) = (d1?, d2?, d3?, d4?);
        let d = self.get("d", Sign::Positive, need)?;
        // Perpendicular distances of the rear (a) and front (b) axles from the steer axis,
        // and the distance between their feet along it.
        let a = h1 + h2 - h3 + (d1 - d2) * 0.5;
        let b = h4 - h5 + (d4 - d3) * 0.5;
        let axles = d + (d2 + d3) * 0.5;
        let c_squared = axles * axles - (a - b) * (a - b);
        if re(c_squared) <= 0.0 {
            return Err(error(
                "d",
                self.location("d"),
                format!(
                    "the axle-to-axle distance d + (d2 + d3)/2 = {} m must exceed |a − b| = {} m, the difference of the axles' distances from the steer axis (a = h1 + h2 − h3 + (d1 − d2)/2 = {} m, b = h4 − h5 + (d4 − d3)/2 = {} m)",
                    re(axles),
                    re(a - b).abs(),
                    re(a),
                    re(b)
                ),
            ));
        }
        let cs = c_squared.sqrt();
        let (s, c0, dr) = (re(a + b), re(cs), re(rF - rR));
        let Some(lam0) = steer_axis_tilt(s, c0, dr) else {
            return Err(error(
                "dF, dR",
                format!("{}{}", self.location("dF"), self.location("dR")),
                format!(
                    "no steer axis tilt puts both wheels on the ground: the wheel radii rF = {} m and rR = {} m differ by more than the axles' separation sqrt((a + b)² + c²) = {} m allows",
                    re(rF),
                    re(rR),
                    s.hypot(c0)
                ),
            ));
        };
        // One Newton step in T from the f64 root: value λ0, first derivative by the implicit
        // function theorem, −(∂F/∂u)/F'.
        let lam0: T = konst(lam0);
        let (sin0, cos0) = (lam0.sin(), lam0.cos());
        let residual = (a + b) * sin0 - (rF - rR) - cs * cos0;
        let slope = (a + b) * cos0 + cs * sin0;
        let lam = lam0 - residual / slope;
        let w = (a + b) * lam.cos() + cs * lam.sin();
        let c = (rF * lam.sin() - b) / lam.cos();
        if !(re(lam).abs() < 0.5 * PI && re(w) > 0.0) {
            return Err(error(
                KEYS.join(", "),
                String::new(),
                format!(
                    "the alternative geometry gives no upright bicycle: steer axis tilt λ = {} rad, wheelbase w = {} m (a = {} m, b = {} m, c = {} m)",
                    re(lam),
                    re(w),
                    re(a),
                    re(b),
                    c0
                ),
            ));
        }
        Ok((w, c, lam))
    }

    /// The orientations of a body, sorted by number, with their pendulum lines through the
    /// body's reference point `(x_ref, z_ref)`.
    fn hangings(
        &self,
        body: Body,
        lam: T,
        (x_ref, z_ref): (T, T),
        need: &str,
    ) -> Result<Vec<Hanging<T>>, ParameterError> {
        let L = body.letter;
        let mut numbers: Vec<(u32, &str)> = self
            .file
            .measurements
            .iter()
            .filter_map(|m| match pendulum_key(&m.key) {
                Some(("alpha", letter, i)) if letter == L => Some((i, &m.key[6..])),
                _ => None,
            })
            .collect();
        numbers.sort();
        if numbers.len() < 3 {
            let next = (1..)
                .find(|i| !numbers.iter().any(|(n, _)| n == i))
                .unwrap_or(1);
            let have: Vec<String> = numbers
                .iter()
                .map(|(_, s)| format!("alpha{L}{s}"))
                .collect();
            return Err(error(
                format!("alpha{L}{next}"),
                String::new(),
                format!(
                    "missing: the {} must be hung in at least three orientations (alpha{L}i, a{L}i, Tt{L}i) for its mass centre and in-plane inertia; the file has {}{}{need}",
                    body.name,
                    numbers.len(),
                    if have.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", have.join(", "))
                    }
                ),
            ));
        }
        let mut out = Vec::with_capacity(numbers.len());
        for (_, suffix) in numbers {
            let alpha_key = format!("alpha{L}{suffix}");
            let a_key = format!("a{L}{suffix}");
            let need_a = format!(
                "; `{alpha_key}` is given, and its line runs from {}{need}",
                body.reference
            );
            let alpha = self.get(&alpha_key, Sign::Any, need)?;
            let a = self.get(&a_key, Sign::Any, &need_a)?;
            let period = self.get(
                &format!("Tt{L}{suffix}"),
                Sign::Positive,
                &format!("; `{alpha_key}` is given{need}"),
            )?;
            let beta = lam - alpha * (PI / 180.0);
            let (sin, cos) = (beta.sin(), beta.cos());
            out.push(Hanging {
                line: self.file.get(&alpha_key).map_or(0, |m| m.line),
                alpha_key,
                alpha: re(alpha),
                sin,
                cos,
                offset: sin * x_ref + cos * z_ref - a,
                period,
            });
        }
        Ok(out)
    }

    /// The distance from a pivot to a mass centre, which must not be zero.
    fn pendulum_length(
        &self,
        body: Body,
        (x, z): (T, T),
        (xp, zp): (T, T),
    ) -> Result<T, ParameterError> {
        let squared = (x - xp) * (x - xp) + (z - zp) * (z - zp);
        if re(squared).is_nan() || re(squared) <= 0.0 {
            let key = format!("Tc{}1", body.letter);
            return Err(error(
                key.clone(),
                self.location(&key),
                format!(
                    "the {}'s mass centre ({}, {}) m lies on its compound pendulum's pivot ({}), so the pendulum length is zero",
                    body.name,
                    re(x),
                    re(z),
                    body.reference
                ),
            ));
        }
        Ok(squared.sqrt())
    }
}

/// Moment of inertia about the mass centre from a compound pendulum of mass `m`, pivot at
/// distance `l` and period `T`: `(T/2π)² m g l − m l²` [Moore 2012, Inertia].
fn compound<T: Real>(m: T, l: T, period: T, g: T) -> T {
    let f = period / (2.0 * PI);
    f * f * m * g * l - m * l * l
}

/// λ solving `s sin λ − dr − c cos λ = 0` (`s = a + b`) by Newton's method from the equal
/// radii solution `atan2(c, s)`, on the branch with `F' = s cos λ + c sin λ > 0`. `None`
/// when `|dr| ≥ sqrt(s² + c²)` (no root) or on non-finite input.
fn steer_axis_tilt(s: f64, c: f64, dr: f64) -> Option<f64> {
    let radius = s.hypot(c);
    if !(radius.is_finite() && dr.is_finite() && dr.abs() < radius) {
        return None;
    }
    // F(λ) = R sin(λ − φ) − dr is concave on the way from φ to the root (convex for dr < 0):
    // the iteration approaches the root monotonically, never leaving |λ − φ| < π/2.
    let mut lam = c.atan2(s);
    for _ in 0..200 {
        let residual = s * lam.sin() - dr - c * lam.cos();
        let slope = s * lam.cos() + c * lam.sin();
        if slope.is_nan() || slope <= 0.0 {
            return None;
        }
        let step = residual / slope;
        lam -= step;
        if step.abs() <= 4.0 * f64::EPSILON * lam.abs().max(1.0) {
            break;
        }
    }
    let residual = s * lam.sin() - dr - c * lam.cos();
    (residual.abs() <= 1e-12 * radius).then_some(lam)
}

/// The mean of the pairwise intersections of a body's pendulum lines.
fn mass_centre<T: Real>(lines: &[Hanging<T>], body: Body) -> Result<(T, T), ParameterError> {
    let (mut x, mut z) = (konst::<T>(0.0), konst::<T>(0.0));
    let mut pairs = 0.0;
    for (i, p) in lines.iter().enumerate() {
        for q in &lines[i + 1..] {
            // sin(βp − βq): zero for parallel lines.
            let det = p.sin * q.cos - p.cos * q.sin;
            if re(det).abs() < 1e-6 {
                return Err(error(
                    format!("{}, {}", p.alpha_key, q.alpha_key),
                    format!(" (lines {}, {})", p.line, q.line),
                    format!(
                        "the {}'s pendulum lines at {} = {}° and {} = {}° are parallel (the angles differ by a multiple of 180°) and do not intersect, so they do not locate its mass centre",
                        body.name, p.alpha_key, p.alpha, q.alpha_key, q.alpha
                    ),
                ));
            }
            x += (p.offset * q.cos - p.cos * q.offset) / det;
            z += (p.sin * q.offset - p.offset * q.sin) / det;
            pairs += 1.0;
        }
    }
    Ok((x / pairs, z / pairs))
}

/// `[Ixx, Ixz, Izz]` from `J_i = cos²β_i Ixx − 2 sin β_i cos β_i Ixz + sin²β_i Izz`,
/// `J_i = k T_i² / 4π²`: exact for three orientations, least squares (normal equations) for
/// more.
fn in_plane_inertia<T: Real>(
    lines: &[Hanging<T>],
    k: T,
    body: Body,
) -> Result<[T; 3], ParameterError> {
    let rows: Vec<([T; 3], T)> = lines
        .iter()
        .map(|h| {
            (
                [h.cos * h.cos, h.sin * h.cos * (-2.0), h.sin * h.sin],
                k * h.period * h.period / (4.0 * PI * PI),
            )
        })
        .collect();
    let solution = if rows.len() == 3 {
        let a = std::array::from_fn(|e| rows[e / 3].0[e % 3]);
        solve3(&a, &[rows[0].1, rows[1].1, rows[2].1])
    } else {
        let mut ata = [konst::<T>(0.0); 9];
        let mut atj = [konst::<T>(0.0); 3];
        for (row, j) in &rows {
            for r in 0..3 {
                for c in 0..3 {
                    ata[3 * r + c] += row[r] * row[c];
                }
                atj[r] += row[r] * *j;
            }
        }
        solve3(&ata, &atj)
    };
    solution.ok_or_else(|| {
        let keys: Vec<&str> = lines.iter().map(|h| h.alpha_key.as_str()).collect();
        let L = body.letter;
        error(
            keys.join(", "),
            String::new(),
            format!(
                "the torsional pendulum orientations of the {} (at {}) do not determine I{L}xx, I{L}xz, I{L}zz: the fit is singular",
                body.name,
                lines
                    .iter()
                    .map(|h| format!("{}°", h.alpha))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::DualNum;

    /// BicycleParameters' `BrowserMeasured.txt` (the w/gamma/f path), rider keys left out.
    const BROWSER: &str = "\
lF = 0.293+/-0.001
lP = 1.05+/-0.001
nF = 13
lR = 0.29325+/-0.001
nR = 13
aB1 = 0.098+/-0.003
aB2 = 0.169+/-0.003
aB3 = -0.294+/-0.003
aH1 = 0.474+/-0.003
aH2 = 0.383+/-0.003
aH3 = 0.215+/-0.003
mF = 2.02+/-0.02
mP = 5.56+/-0.02
mB = 9.86+/-0.02
mH = 3.22+/-0.02
alphaB1 = 3.4+/-0.2
alphaB2 = 138.7+/-0.2
alphaB3 = 229.8+/-0.2
mR = 3.11+/-0.02
alphaH1 = 346.7+/-0.2
alphaH2 = 28.1+/-0.2
alphaH3 = 287.0+/-0.2
f = 0.0705+/-0.001
dF = 28.06+/-0.01
dP = 0.03+/-0.0001
w = 1.121+/-0.002
dR = 27.85+/-0.01
gamma = 67.1+/-0.2
g = 9.81 +/- 0.01
TcB1 = 1.71730688911+/-4.98313880734e-06
TcF1 = 1.4811273727+/-7.31000200392e-06
TcH1 = 1.60185105189+/-6.90549490599e-06
TcR1 = 1.36108970039+/-3.90671672693e-06
TtB1 = 2.09957410356+/-8.09275635443e-05
TtB2 = 2.37671750273+/-2.4333984297e-05
TtB3 = 1.83976940999+/-1.02546435087e-05
TtF1 = 0.787577011406+/-1.46269721914e-06
TtH1 = 1.36879552035+/-5.95874853641e-06
TtH2 = 1.29527226157+/-6.44254076091e-06
TtH3 = 0.760950957261+/-2.80094376959e-06
TtP1 = 1.89399317145+/-5.93377589066e-06
TtR1 = 0.796564786052+/-1.16766813788e-06
";

    /// BicycleParameters' `Balanceassistv1Measured.txt` (the h/d path, repeated readings, a
    /// plain `g`), rider keys left out.
    const BALANCE_ASSIST: &str = "\
aB1 = -0.155+/-0.001
aB2 = 0.480+/-0.001
aB3 = 0.030+/-0.001
aH1 = -0.57+/-0.001
aH2 = 0.315+/-0.001
aH3 = 0.055+/-0.001
alphaB1 = 340.5+/-0.5
alphaB2 = 65.4+/-0.5
alphaB3 = 172.4+/-0.5
alphaH1 = 173.6+/-0.5
alphaH2 = 46.4+/-0.5
alphaH3 = 80.0+/-0.5
d = 1.02+/-0.005
d1 = 0.0101+/-0.005
d2 = 0.0+/-0.005
d3 = 0.0+/-0.005
d4 = 0.0286+/-0.005
dF = 8.825+/-0.005, 8.884+/-0.005
dP = 0.020+/-0.001
dR = 8.77+/-0.005, 8.77+/-0.005
g = 9.80665
h1 = 1.035+/-0.001
h2 = 0.0+/-0.001
h3 = 0.0101+/-0.001
h4 = 0.132+/-0.001
h5 = 0.098+/-0.001
lF = 0.297+/-0.001
lP = 0.836+/-0.001
lR = 0.295+/-0.001
mB = 22.50+/-0.01
mF = 2.235+/-0.01
mH = 4.300+/-0.01
mP = 2.045+/-0.01
mR = 4.085+/-0.01
nF = 4, 4
nR = 4, 4
TcB1 = 1.79887+/-0.00005
TcF1 = 1.532598+/-0.000021
TcH1 = 1.621215+/-0.000033
TcR1 = 1.348251+/-0.000011
TtB1 = 3.29557+/-0.00020
TtB2 = 3.71436+/-0.00019
TtB3 = 3.09933+/-0.00015
TtF1 = 0.881810+/-0.000017
TtH1 = 1.51300+/-0.00013
TtH2 = 1.24038+/-0.00015
TtH3 = 0.73673+/-0.00005
TtP1 = 0.964822+/-0.000034
TtR1 = 0.893870+/-0.000021
";

    fn message(text: &str) -> String {
        let e = match BenchMeasurements::parse(text) {
            Ok(m) => m.nominal().expect_err("an error").to_string(),
            Err(e) => e.to_string(),
        };
        assert_eq!(e.lines().count(), 1, "{e}");
        e
    }

    #[test]
    fn parses_repeats_comments_and_plain_values() {
        let text = "# a comment\n\ndF = 21.078+/-0.001, 21.086 +/- 0.001, 21.090±0.001 # three\nnF = 10, 10, 10\ng = 9.80665\n";
        let m = BenchMeasurements::parse(text).unwrap();
        assert_eq!(m.measurements.len(), 3);
        let dF = m.get("dF").unwrap();
        assert_eq!((dF.line, dF.repeats), (3, 3));
        assert!((dF.value - 21.084666666666667).abs() < 1e-14);
        // sqrt(3 × 0.001²) / 3, not the scatter of the readings.
        assert!((dF.sigma - 0.001 / 3f64.sqrt()).abs() < 1e-18);
        assert_eq!(
            (m.get("nF").unwrap().value, m.get("nF").unwrap().sigma),
            (10.0, 0.0)
        );
        assert_eq!(m.get("g").unwrap().line, 5);
        assert_eq!(m.uncertain(), vec![0]);
        assert_eq!(m.position("g"), Some(2));
    }

    #[test]
    fn parse_errors_name_the_key_and_line() {
        let e = BenchMeasurements::parse("dF = 1\nnF 13\n").unwrap_err();
        assert!(
            matches!(e, ParameterError::Syntax { ref location, .. } if location == " (line 2)")
        );
        let e = BenchMeasurements::parse("dF = abc+/-0.1\n").unwrap_err();
        assert!(matches!(e, ParameterError::NotANumber { ref key, .. } if key == "dF"));
        let e = BenchMeasurements::parse("dF = 1\n\ndF = 2\n").unwrap_err();
        assert_eq!(
            e,
            ParameterError::Repeated {
                key: "dF".into(),
                location: " (line 3)".into()
            }
        );
        for (text, key) in [
            ("mB = 1+/-0.1, 2\n", "mB"),
            ("mB = inf\n", "mB"),
            ("mB = 1+/-nan\n", "mB"),
            ("mB = 1+/--0.1\n", "mB"),
            ("mB = 1e308+/-0.1, 1e308+/-0.1\n", "mB"),
        ] {
            let e = BenchMeasurements::parse(text).unwrap_err();
            assert!(
                matches!(e, ParameterError::Measurement { key: ref k, ref location, .. } if k == key && location == " (line 1)"),
                "{text}: {e}"
            );
        }
    }

    #[test]
    fn measurement_files_are_told_from_parameter_files() {
        assert!(BenchMeasurements::looks_measured(BROWSER));
        assert!(BenchMeasurements::looks_measured(BALANCE_ASSIST));
        assert!(BenchMeasurements::looks_measured(
            "lcs = 0.46\nLhbF = 0.75\n"
        ));
        assert!(!BenchMeasurements::looks_measured(
            "w = 1.02+/-0\nc = 0.08\nlam = 0.31\nmB = 85\nIBxx = 9.2\n"
        ));
        assert!(!BenchMeasurements::looks_measured("w = 1.02\ng = 9.81\n"));
        assert!(!BenchMeasurements::looks_measured(""));
    }

    #[test]
    fn browser_follows_the_w_gamma_f_formulas() {
        let m = BenchMeasurements::parse(BROWSER).unwrap();
        let p = m.nominal().unwrap();
        let lam = (90.0 - 67.1) * PI / 180.0;
        let rF = 28.06 / (2.0 * PI * 13.0);
        assert!((p[2] - lam).abs() < 1e-15);
        assert!((p[22] - rF).abs() < 1e-15);
        assert!((p[1] - (rF * lam.sin() - 0.0705) / lam.cos()).abs() < 1e-15);
        assert_eq!((p[0], p[3], p[17]), (1.121, 9.81, 3.22));
        // BicycleParameters 1.5.2 (reference.json): xB, IBxx, IHxz.
        for (i, theirs) in [
            (8, 0.27595128567729876),
            (11, 0.5296289062098962),
            (21, -0.07202172632930028),
        ] {
            assert!(
                (p[i] - theirs).abs() < 1e-13 * theirs.abs(),
                "{i}: {}",
                p[i]
            );
        }
        // The rear wheel's IRzz = IRxx is not a benchmark parameter; IRxx = k TtR1² / 4π².
        let rod = 5.56 * (3.0 * 0.015f64.powi(2) + 1.05f64.powi(2)) / 12.0;
        let IRxx = rod * (0.796564786052f64 / 1.89399317145).powi(2);
        assert!((p[6] - IRxx).abs() < 1e-15);
    }

    /// The steer axis tilt of the h/d path: Newton's root in f64 and, after the step in T,
    /// its derivatives, against the closed form `atan2(c, a + b) + asin(Δr / R)`.
    #[test]
    fn lambda_is_the_root_and_its_derivative_that_of_the_closed_form() {
        for (s, c, dr) in [
            (1.0, 0.3, 0.003),
            (1.0, 0.3, -0.2),
            (0.5, 1.0, 0.9),
            (1.0, 0.0, 0.0),
        ] {
            let lam = steer_axis_tilt(s, c, dr).unwrap();
            let closed = c.atan2(s) + (dr / s.hypot(c)).asin();
            assert!((lam - closed).abs() < 1e-15, "{s} {c} {dr}: {lam} {closed}");
        }
        assert_eq!(steer_axis_tilt(1.0, 0.3, 1.1), None);
        assert_eq!(steer_axis_tilt(f64::NAN, 0.3, 0.0), None);

        let m = BenchMeasurements::parse(BALANCE_ASSIST).unwrap();
        let jacobian = m.jacobian().unwrap();
        let base: Vec<Dual64> = m.values().into_iter().map(Dual64::from).collect();
        for k in 0..m.measurements.len() {
            let mut x = base.clone();
            x[k] = x[k].derivative();
            let v = |key: &str| x[m.position(key).unwrap()];
            let a = v("h1") + v("h2") - v("h3") + (v("d1") - v("d2")) * 0.5;
            let b = v("h4") - v("h5") + (v("d4") - v("d3")) * 0.5;
            let axles = v("d") + (v("d2") + v("d3")) * 0.5;
            let c = (axles * axles - (a - b) * (a - b)).sqrt();
            let rF = v("dF") / (v("nF") * 2.0 * PI);
            let rR = v("dR") / (v("nR") * 2.0 * PI);
            let radius = ((a + b) * (a + b) + c * c).sqrt();
            let lam = c.atan2(a + b) + ((rF - rR) / radius).asin();
            let ours = jacobian[k][2];
            assert!(
                (ours - lam.eps).abs() <= 1e-13 * lam.eps.abs().max(1e-3),
                "dlam/d{}: {ours} {}",
                m.measurements[k].key,
                lam.eps
            );
        }
    }

    #[test]
    fn bad_measurements_give_one_line_naming_the_key() {
        let cases = [
            ("dF = 28.06+/-0.01\n", "", "`dF`"),
            ("nR = 13\n", "nR = 0\n", "`nR`"),
            ("TtH2 = 1.29527226157", "TtH2 = -1.29527226157", "`TtH2`"),
            ("mB = 9.86+/-0.02", "mB = 0", "`mB`"),
            ("lF = 0.293+/-0.001", "lF = -0.293+/-0.001", "`lF`"),
            ("gamma = 67.1+/-0.2", "gamma = 190", "`gamma`"),
            (
                "alphaH2 = 28.1+/-0.2",
                "alphaH2 = 346.7",
                "`alphaH1, alphaH2`",
            ),
            ("aH2 = 0.383+/-0.003\n", "", "`aH2`"),
            ("TtB3 = 1.83976940999+/-1.02546435087e-05\n", "", "`TtB3`"),
            ("w = 1.121+/-0.002\n", "", "`w`"),
        ];
        for (from, to, named) in cases {
            assert!(BROWSER.contains(from), "{from}");
            let e = message(&BROWSER.replacen(from, to, 1));
            assert!(e.contains(named), "{from} -> {to}: {e}");
        }
        let e = message(&BALANCE_ASSIST.replacen("d = 1.02+/-0.005", "d = 0.01", 1));
        assert!(e.contains("`d`") && e.contains("|a − b|"), "{e}");
        let e = message(&BALANCE_ASSIST.replacen("h4 = 0.132+/-0.001\n", "", 1));
        assert!(e.contains("`h4`") && e.contains("no `w`"), "{e}");
        let e =
            message(&BALANCE_ASSIST.replacen("dF = 8.825+/-0.005, 8.884+/-0.005", "dF = 60", 1));
        assert!(e.contains("`dF, dR`") && e.contains("ground"), "{e}");
        // A wrong number of values.
        let m = BenchMeasurements::parse(BROWSER).unwrap();
        assert!(m.benchmark(&[1.0]).is_err());
    }

    /// Every line dropped or its value replaced by something absurd: an error or finite
    /// parameters, never a panic or NaN.
    #[test]
    fn no_input_panics_or_gives_nan() {
        for text in [BROWSER, BALANCE_ASSIST] {
            let lines: Vec<&str> = text.lines().collect();
            for i in 0..lines.len() {
                let key = lines[i].split('=').next().unwrap();
                let mut variants = vec![String::new()];
                for v in ["0", "-1", "1e300", "1e-300", "-1e300", "400"] {
                    variants.push(format!("{key}= {v}"));
                }
                for variant in variants {
                    let mut edited = lines.clone();
                    edited[i] = &variant;
                    let edited = edited.join("\n");
                    match BenchMeasurements::parse(&edited).and_then(|m| m.nominal()) {
                        Ok(p) => assert!(p.iter().all(|x| x.is_finite()), "{variant}"),
                        Err(e) => assert_eq!(e.to_string().lines().count(), 1, "{e}"),
                    }
                }
            }
        }
    }
}
