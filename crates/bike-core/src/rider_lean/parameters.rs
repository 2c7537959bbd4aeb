//! Moore's (2012) parameter set of the leaning-rider bicycle, its YAML files, and the bodies
//! it describes in the benchmark axes.
//!
//! The keys are those of BicycleParameters' `MooreRiderLean2012ParameterSet` (version 1.5.2),
//! which are the constants of the dissertation's Autolev derivation
//! (`src/extensions/lean/RiderLean.al` of the repository moorepants/dissertation):
//!
//! - the Whipple bicycle in Moore's parameterization ([`MooreParameters`]): `rr, rf` wheel
//!   radii; `d1` rear wheel centre to the steer axis, `d3` front wheel centre to the steer
//!   axis (both perpendicular), `d2` along the steer axis between the feet of those
//!   perpendiculars; `l1, l2` the rear frame C's mass centre from the rear wheel centre along
//!   `c1, c3`; `l3, l4` the front frame E's from the front wheel centre along `e1, e3`; masses
//!   `mc, md, me, mf` (rear frame, rear wheel, front frame, front wheel); inertias `ic11, ic22,
//!   ic33, ic31` and `ie11, ie22, ie33, ie31` about the mass centres in the frames C and E,
//!   whose 3-axis is the steer axis, and the wheels' `id11, id22, if11, if22`; gravity `g`;
//! - the rider's upper body G: `d4`, the hinge from the rear wheel centre, `d4` along the
//!   rear frame's downward axis perpendicular to the roll axis (negative: above the wheel
//!   centre); `l5, l6`, G's mass centre from the hinge, forward and down; mass `mg`;
//!   inertias `ig11, ig22, ig33, ig31` about its mass centre in the frame G, which upright is
//!   the benchmark frame (x forward, y right, z down: the dissertation's `body212` rotation by
//!   `-lam` of C, whose pitch upright is the steer axis tilt `lam`); `k9, c9` the passive lean
//!   stiffness (N m/rad) and damping (N m s/rad) of the hinge;
//! - `v`, the forward speed BicycleParameters keeps with the set (m/s); the analyses here take
//!   their speeds from their arguments.
//!
//! The hinge axis is G's 1-axis, fixed in C: upright, the horizontal line along the direction
//! of travel through the point `(0, 0, d4 - rr)` of the benchmark axes (origin at the rear
//! contact, z down), directly above the rear contact. G's mass centre is upright at
//! `(l5, 0, d4 - rr + l6)`. With the lean `q9` locked, G is part of the rear frame, and
//! [`MooreRiderLean2012::locked`] is the ordinary benchmark set of that bicycle.

use crate::bodies::RigidBody;
use crate::error::ParameterError;
use crate::parameters::{MooreParameters, ParameterWarning, Parameters, principal_moments};
use crate::scalar::Real;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The 37 keys of the set, sorted as BicycleParameters lists and writes them.
pub const RIDER_LEAN_KEYS: [&str; 37] = [
    "c9", "d1", "d2", "d3", "d4", "g", "ic11", "ic22", "ic31", "ic33", "id11", "id22", "ie11",
    "ie22", "ie31", "ie33", "if11", "if22", "ig11", "ig22", "ig31", "ig33", "k9", "l1", "l2", "l3",
    "l4", "l5", "l6", "mc", "md", "me", "mf", "mg", "rf", "rr", "v",
];

/// The value of `parameterization:` in BicycleParameters' YAML files of this set.
pub const RIDER_LEAN_PARAMETERIZATION: &str = "MooreRiderLean2012";

/// Moore's (2012) leaning-rider bicycle: the Whipple bicycle in Moore's parameterization and
/// an upper body G hinged to the rear frame C (module docs for every key), SI units.
///
/// ```
/// use bike_core::rider_lean::MooreRiderLean2012;
/// let p = MooreRiderLean2012::browser_jason();
/// p.validate().unwrap();
/// // Locked, the upper body is part of the rear frame: an ordinary benchmark set.
/// let locked = p.locked().unwrap();
/// assert!((locked.mB - (p.mc + p.mg)).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MooreRiderLean2012 {
    /// Lean damping of the hinge, N m s/rad.
    pub c9: f64,
    /// Rear wheel centre to the steer axis (perpendicular), m.
    pub d1: f64,
    /// Along the steer axis between the feet of the perpendiculars `d1` and `d3`, m.
    pub d2: f64,
    /// Front wheel centre to the steer axis (perpendicular, the fork offset), m.
    pub d3: f64,
    /// Rear wheel centre to the hinge axis, along the rear frame's downward axis, m
    /// (negative: above).
    pub d4: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// Rear frame moment of inertia about `c1`, kg m².
    pub ic11: f64,
    /// Rear frame moment of inertia about `c2`, kg m².
    pub ic22: f64,
    /// Rear frame product of inertia `c3·I·c1`, kg m².
    pub ic31: f64,
    /// Rear frame moment of inertia about `c3` (the steer axis direction), kg m².
    pub ic33: f64,
    /// Rear wheel diametral moment of inertia, kg m².
    pub id11: f64,
    /// Rear wheel polar moment of inertia, kg m².
    pub id22: f64,
    /// Front frame moment of inertia about `e1`, kg m².
    pub ie11: f64,
    /// Front frame moment of inertia about `e2`, kg m².
    pub ie22: f64,
    /// Front frame product of inertia `e3·I·e1`, kg m².
    pub ie31: f64,
    /// Front frame moment of inertia about `e3` (the steer axis), kg m².
    pub ie33: f64,
    /// Front wheel diametral moment of inertia, kg m².
    pub if11: f64,
    /// Front wheel polar moment of inertia, kg m².
    pub if22: f64,
    /// Upper body moment of inertia about `g1` (forward upright), kg m².
    pub ig11: f64,
    /// Upper body moment of inertia about `g2` (right), kg m².
    pub ig22: f64,
    /// Upper body product of inertia `g3·I·g1`, kg m².
    pub ig31: f64,
    /// Upper body moment of inertia about `g3` (down upright), kg m².
    pub ig33: f64,
    /// Lean stiffness of the hinge, N m/rad.
    pub k9: f64,
    /// Rear frame mass centre from the rear wheel centre along `c1`, m.
    pub l1: f64,
    /// Rear frame mass centre from the rear wheel centre along `c3`, m.
    pub l2: f64,
    /// Front frame mass centre from the front wheel centre along `e1`, m.
    pub l3: f64,
    /// Front frame mass centre from the front wheel centre along `e3`, m.
    pub l4: f64,
    /// Upper body mass centre from the hinge along `g1` (forward), m.
    pub l5: f64,
    /// Upper body mass centre from the hinge along `g3` (down; negative: above), m.
    pub l6: f64,
    /// Rear frame mass (frame and the rider's lower body), kg.
    pub mc: f64,
    /// Rear wheel mass, kg.
    pub md: f64,
    /// Front frame mass, kg.
    pub me: f64,
    /// Front wheel mass, kg.
    pub mf: f64,
    /// Upper body mass, kg.
    pub mg: f64,
    /// Front wheel radius, m.
    pub rf: f64,
    /// Rear wheel radius, m.
    pub rr: f64,
    /// Forward speed kept with the set, m/s (not used by the analyses, which take theirs as
    /// arguments).
    pub v: f64,
}

/// A rigid body hinged to the rear frame of a bicycle: its mass geometry in the reference
/// configuration (upright, steer and lean zero) and the hinge, benchmark axes (x forward,
/// y right, z down, origin at the rear contact), SI units.
///
/// The body turns relative to the rear frame by the angle `theta` about the axis through
/// `hinge` along the unit vector `axis`, both fixed in the rear frame; the hinge resists
/// with the torque `-(stiffness theta + damping theta')`. Generic over the scalar, like
/// [`RigidBody`], so that the closed-form matrices can be differentiated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeaningBody<T: Real = f64> {
    /// Mass, mass centre and inertia about the mass centre (kg, m, kg m²).
    pub body: RigidBody<T>,
    /// A point of the hinge axis, m.
    pub hinge: Vector3<T>,
    /// The hinge axis, a unit vector.
    pub axis: Vector3<T>,
    /// Lean stiffness, N m/rad.
    pub stiffness: T,
    /// Lean damping, N m s/rad.
    pub damping: T,
}

impl MooreRiderLean2012 {
    /// BicycleParameters' `mooreriderlean2012_browser_jason` (`parameter_dicts.py` of version
    /// 1.5.2): Jason sitting on the Browser, the rear frame carrying his legs, his upper body
    /// hinged at 1.011 m above the ground (the dissertation's `src/extensions/lean/riderlean.py`,
    /// from Moore's inertia model of the rider), the hinge free (`k9 = c9 = 0`).
    pub fn browser_jason() -> Self {
        let rr = 0.340958858855;
        let d4 = -1.011421527346159 + rr;
        MooreRiderLean2012 {
            c9: 0.0,
            d1: 0.9631492634872098,
            d2: 0.4338396131640938,
            d3: 0.0705000000001252,
            d4,
            g: 9.81,
            ic11: 2.296859222953584,
            ic22: 2.9922715238,
            ic31: 0.01594448114273473,
            ic33: 1.5101858377464155,
            id11: 0.0904106601579,
            id22: 0.152467620286,
            ie11: 0.2811355367159554,
            ie22: 0.246138810935,
            ie31: 0.0063377219110826045,
            ie33: 0.06782113764394461,
            if11: 0.0883819364527,
            if22: 0.149389340425,
            ig11: 2.038073562525466,
            ig22: 1.692108544034995,
            ig31: 0.002113501449812,
            ig33: 1.100753962972129,
            k9: 0.0,
            l1: 0.47759794513190806,
            l2: -0.1680324796714025,
            l3: -0.07654646159268344,
            l4: -0.47166687226492093,
            l5: 0.231223496809401,
            l6: -1.283035074598082 + rr - d4,
            mc: 33.044,
            md: 3.11,
            me: 3.22,
            mf: 2.02,
            mg: 48.816,
            rf: 0.34352982332,
            rr,
            v: 1.0,
        }
    }

    /// The 37 `(key, value)` pairs in [`RIDER_LEAN_KEYS`] order.
    pub fn entries(&self) -> [(&'static str, f64); 37] {
        let v = [
            self.c9, self.d1, self.d2, self.d3, self.d4, self.g, self.ic11, self.ic22, self.ic31,
            self.ic33, self.id11, self.id22, self.ie11, self.ie22, self.ie31, self.ie33, self.if11,
            self.if22, self.ig11, self.ig22, self.ig31, self.ig33, self.k9, self.l1, self.l2,
            self.l3, self.l4, self.l5, self.l6, self.mc, self.md, self.me, self.mf, self.mg,
            self.rf, self.rr, self.v,
        ];
        std::array::from_fn(|i| (RIDER_LEAN_KEYS[i], v[i]))
    }

    /// The value of `key` (one of [`RIDER_LEAN_KEYS`]), if it is one.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.entries()
            .into_iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v)
    }

    /// A set from `(key, value)` pairs, each of the 37 keys exactly once (not validated).
    ///
    /// A key missing, unknown or given twice is an error naming it.
    ///
    /// ```
    /// use bike_core::rider_lean::MooreRiderLean2012;
    /// let p = MooreRiderLean2012::browser_jason();
    /// let entries = p.entries();
    /// assert_eq!(MooreRiderLean2012::from_entries(entries).unwrap(), p);
    /// let err = MooreRiderLean2012::from_entries(entries.into_iter().filter(|(k, _)| *k != "k9"))
    ///     .unwrap_err();
    /// assert_eq!(err.to_string(), "missing parameter `k9`");
    /// ```
    pub fn from_entries<'a, I>(entries: I) -> Result<Self, ParameterError>
    where
        I: IntoIterator<Item = (&'a str, f64)>,
    {
        let mut values = [None; 37];
        for (key, value) in entries {
            let Some(i) = RIDER_LEAN_KEYS.iter().position(|k| *k == key) else {
                return Err(ParameterError::UnknownKey {
                    key: key.to_string(),
                    location: String::new(),
                });
            };
            if values[i].replace(value).is_some() {
                return Err(ParameterError::Repeated {
                    key: key.to_string(),
                    location: String::new(),
                });
            }
        }
        let mut v = [0.0; 37];
        for (i, value) in values.iter().enumerate() {
            v[i] = value.ok_or(ParameterError::MissingKey {
                key: RIDER_LEAN_KEYS[i],
            })?;
        }
        let [
            c9,
            d1,
            d2,
            d3,
            d4,
            g,
            ic11,
            ic22,
            ic31,
            ic33,
            id11,
            id22,
            ie11,
            ie22,
            ie31,
            ie33,
            if11,
            if22,
            ig11,
            ig22,
            ig31,
            ig33,
            k9,
            l1,
            l2,
            l3,
            l4,
            l5,
            l6,
            mc,
            md,
            me,
            mf,
            mg,
            rf,
            rr,
            speed,
        ] = v;
        Ok(MooreRiderLean2012 {
            c9,
            d1,
            d2,
            d3,
            d4,
            g,
            ic11,
            ic22,
            ic31,
            ic33,
            id11,
            id22,
            ie11,
            ie22,
            ie31,
            ie33,
            if11,
            if22,
            ig11,
            ig22,
            ig31,
            ig33,
            k9,
            l1,
            l2,
            l3,
            l4,
            l5,
            l6,
            mc,
            md,
            me,
            mf,
            mg,
            rf,
            rr,
            v: speed,
        })
    }

    /// Parse a YAML set as BicycleParameters' `ParameterSet.to_yaml` writes it: a top-level
    /// `parameterization: MooreRiderLean2012` (and the metadata `description`, `parameters`,
    /// `rider`, not read) with the 37 keys under `values:`; a bare map of the 37 keys is read
    /// too. Not validated ([`validate`](Self::validate)).
    ///
    /// ```
    /// use bike_core::rider_lean::MooreRiderLean2012;
    /// let p = MooreRiderLean2012::browser_jason();
    /// assert_eq!(MooreRiderLean2012::from_yaml_str(&p.to_yaml_string()).unwrap(), p);
    /// let text = p.to_yaml_string().replace("  mg: 48.816\n", "");
    /// let err = MooreRiderLean2012::from_yaml_str(&text).unwrap_err();
    /// assert_eq!(err.to_string(), "missing parameter `mg`");
    /// ```
    pub fn from_yaml_str(text: &str) -> Result<Self, ParameterError> {
        use serde_norway::Value;
        let bad = |message: String| ParameterError::Syntax {
            format: "YAML",
            location: String::new(),
            message,
        };
        let doc: Value = serde_norway::from_str(text).map_err(|e| ParameterError::Syntax {
            format: "YAML",
            location: e
                .location()
                .map(|l| format!(" (line {})", l.line()))
                .unwrap_or_default(),
            message: e.to_string(),
        })?;
        let top = doc
            .as_mapping()
            .ok_or_else(|| bad("the top level must be a mapping".into()))?;
        let values = match top.get("values") {
            Some(v) => {
                match top.get("parameterization").and_then(Value::as_str) {
                    Some(RIDER_LEAN_PARAMETERIZATION) | None => {}
                    Some(other) => {
                        return Err(bad(format!(
                            "parameterization `{other}` is not {RIDER_LEAN_PARAMETERIZATION}"
                        )));
                    }
                }
                v.as_mapping().ok_or_else(|| {
                    bad("`values` must be a mapping of parameter names to numbers".into())
                })?
            }
            None => top,
        };
        let mut entries = Vec::with_capacity(values.len());
        for (key, value) in values {
            let key = key
                .as_str()
                .ok_or_else(|| bad(format!("parameter names must be text, got {key:?}")))?;
            let number = value.as_f64().ok_or_else(|| ParameterError::NotANumber {
                key: key.to_string(),
                value: format!("{value:?}"),
                location: String::new(),
            })?;
            entries.push((key, number));
        }
        Self::from_entries(entries)
    }

    /// Read a YAML file ([`from_yaml_str`](Self::from_yaml_str)); a syntax error names the
    /// file. Not validated.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, ParameterError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ParameterError::Io {
            path: path.display().to_string(),
            source: e.into(),
        })?;
        Self::from_yaml_str(&text).map_err(|e| match e {
            ParameterError::Syntax {
                format,
                location,
                message,
            } => ParameterError::Syntax {
                format,
                location: format!(" {}{location}", path.display()),
                message,
            },
            other => other,
        })
    }

    /// The set as BicycleParameters' `ParameterSet.to_yaml` writes it (PyYAML's `dump`: the
    /// top-level keys sorted, empty metadata, the values sorted by key, floats in shortest
    /// round-trip form), so that BicycleParameters and [`from_yaml_str`](Self::from_yaml_str)
    /// read it back exactly.
    pub fn to_yaml_string(&self) -> String {
        let mut out = format!(
            "description: ''\nparameterization: {RIDER_LEAN_PARAMETERIZATION}\n\
             parameters: ''\nrider: null\nvalues:\n"
        );
        for (k, v) in self.entries() {
            out.push_str(&format!("  {k}: {}\n", yaml_float(v)));
        }
        out
    }

    /// Check that the set describes a bicycle of the leaning-rider models, and return the
    /// warnings about the locked bicycle ([`locked`](Self::locked)).
    ///
    /// Rejects, naming the key and value: non-finite numbers; non-positive gravity, wheel
    /// radii, masses and wheel moments of inertia; negative lean stiffness or damping (a
    /// passive hinge); frame inertia tensors (C, E, G) that are not positive definite; a
    /// geometry that puts no steer axis tilt between the wheels
    /// ([`MooreParameters::steer_axis_tilt`]);
    /// and what the benchmark parameters of the bicycle without and with the rider's upper
    /// body refuse ([`Parameters::validate`]).
    ///
    /// ```
    /// use bike_core::rider_lean::MooreRiderLean2012;
    /// let mut p = MooreRiderLean2012::browser_jason();
    /// p.mg = -1.0;
    /// let message = |p: &MooreRiderLean2012| p.validate().unwrap_err().to_string();
    /// assert_eq!(message(&p), "parameter `mg` must be positive, got -1");
    /// p.mg = f64::NAN;
    /// assert_eq!(message(&p), "parameter `mg` must be a finite number, got NaN");
    /// ```
    pub fn validate(&self) -> Result<Vec<ParameterWarning>, ParameterError> {
        for (field, value) in self.entries() {
            if !value.is_finite() {
                return Err(ParameterError::NonFinite { field, value });
            }
        }
        for field in [
            "g", "rr", "rf", "mc", "md", "me", "mf", "mg", "id11", "id22", "if11", "if22",
        ] {
            let value = self.get(field).expect("a key of the set");
            if value <= 0.0 {
                return Err(ParameterError::NotPositive { field, value });
            }
        }
        for field in ["k9", "c9"] {
            let value = self.get(field).expect("a key of the set");
            if value < 0.0 {
                return Err(ParameterError::Negative { field, value });
            }
        }
        let frames = [
            (
                "C",
                "ic11, ic22, ic33, ic31",
                [self.ic11, self.ic22, self.ic33, self.ic31],
            ),
            (
                "E",
                "ie11, ie22, ie33, ie31",
                [self.ie11, self.ie22, self.ie33, self.ie31],
            ),
            (
                "G",
                "ig11, ig22, ig33, ig31",
                [self.ig11, self.ig22, self.ig33, self.ig31],
            ),
        ];
        for (body, fields, [i11, i22, i33, i31]) in frames {
            let moments = principal_moments(i11, i22, i33, i31);
            if moments[0] <= 0.0 {
                return Err(ParameterError::InertiaNotPositiveDefinite {
                    body,
                    fields,
                    moments,
                });
            }
        }
        self.bicycle()?;
        let locked = self.locked_unchecked()?;
        locked.validate()
    }

    /// The Whipple bicycle without the upper body (rear frame C, wheels D and F, front frame
    /// E) in Moore's parameterization.
    pub fn whipple(&self) -> MooreParameters {
        MooreParameters {
            rf: self.rf,
            rr: self.rr,
            d1: self.d1,
            d2: self.d2,
            d3: self.d3,
            l1: self.l1,
            l2: self.l2,
            l3: self.l3,
            l4: self.l4,
            mc: self.mc,
            md: self.md,
            me: self.me,
            mf: self.mf,
            id11: self.id11,
            id22: self.id22,
            if11: self.if11,
            if22: self.if22,
            ic11: self.ic11,
            ic22: self.ic22,
            ic33: self.ic33,
            ic31: self.ic31,
            ie11: self.ie11,
            ie22: self.ie22,
            ie33: self.ie33,
            ie31: self.ie31,
            g: self.g,
        }
    }

    /// The benchmark parameters of the bicycle without the upper body (the rear frame `B` is
    /// C alone), validated ([`MooreParameters::to_benchmark`]).
    pub fn bicycle(&self) -> Result<Parameters, ParameterError> {
        self.whipple()
            .to_benchmark(Some("rider-lean bicycle without the upper body".into()))
    }

    /// The upper body G and its hinge in the benchmark axes of the reference configuration:
    /// mass `mg` at `(l5, 0, d4 - rr + l6)` with the inertia `[[ig11, 0, ig31], [0, ig22, 0],
    /// [ig31, 0, ig33]]` about it, hinged about the x axis through `(0, 0, d4 - rr)` with
    /// stiffness `k9` and damping `c9`.
    pub fn rider(&self) -> LeaningBody {
        let hinge_z = self.d4 - self.rr;
        LeaningBody {
            body: RigidBody::planar(
                self.mg,
                self.l5,
                hinge_z + self.l6,
                [self.ig11, self.ig22, self.ig33, self.ig31],
            ),
            hinge: Vector3::new(0.0, 0.0, hinge_z),
            axis: Vector3::x(),
            stiffness: self.k9,
            damping: self.c9,
        }
    }

    /// The benchmark parameters of the bicycle with the lean locked (`q9 = 0`): the upper
    /// body is part of the rear frame, `B = C + G` ([`RigidBody::combine`]). Validated
    /// ([`validate`](Self::validate)).
    ///
    /// ```
    /// use bike_core::rider_lean::MooreRiderLean2012;
    /// let p = MooreRiderLean2012::browser_jason();
    /// let locked = p.locked().unwrap();
    /// // The whole bicycle's mass centre is that of the parts'.
    /// let total = locked.whole_bicycle();
    /// let parts = p.bicycle().unwrap().whole_bicycle();
    /// let g = p.rider().body;
    /// let z = (parts.mass * parts.centre.z + g.mass * g.centre.z) / (parts.mass + g.mass);
    /// assert!((total.centre.z - z).abs() < 1e-14);
    /// ```
    pub fn locked(&self) -> Result<Parameters, ParameterError> {
        self.validate()?;
        self.locked_unchecked()
    }

    fn locked_unchecked(&self) -> Result<Parameters, ParameterError> {
        let mut p = self.bicycle()?;
        let rear = RigidBody::combine(&[p.rear_frame(), self.rider().body]);
        let [xx, yy, zz, xz] = rear.planar_inertia();
        p.name = Some("rider-lean bicycle, lean locked".into());
        p.mB = rear.mass;
        p.xB = rear.centre.x;
        p.zB = rear.centre.z;
        p.IBxx = xx;
        p.IByy = yy;
        p.IBzz = zz;
        p.IBxz = xz;
        Ok(p)
    }
}

/// A float as PyYAML writes it: Python's `repr` (shortest round trip, exponent with a sign
/// and two digits at least), a `.0` in a mantissa without a point, `.nan`, `.inf`, `-.inf`.
fn yaml_float(x: f64) -> String {
    if x.is_nan() {
        return ".nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 {
            ".inf".into()
        } else {
            "-.inf".into()
        };
    }
    let magnitude = x.abs();
    // Python's repr is positional from 1e-4 to below 1e16, exponential outside.
    if magnitude == 0.0 || (1e-4..1e16).contains(&magnitude) {
        return format!("{x:?}");
    }
    let text = format!("{x:e}");
    let (mantissa, exponent) = text.split_once('e').expect("exponential form");
    let exponent: i32 = exponent.parse().expect("an integer exponent");
    let mantissa = if mantissa.contains('.') {
        mantissa.to_string()
    } else {
        format!("{mantissa}.0")
    };
    let sign = if exponent < 0 { '-' } else { '+' };
    format!("{mantissa}e{sign}{:02}", exponent.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_are_written_as_pyyaml_writes_them() {
        for (x, s) in [
            (0.0, "0.0"),
            (-0.5, "-0.5"),
            (48.816, "48.816"),
            (1e-5, "1.0e-05"),
            (-2.5e-7, "-2.5e-07"),
            (1e16, "1.0e+16"),
            (1.25e20, "1.25e+20"),
            (0.0001, "0.0001"),
            (f64::NAN, ".nan"),
        ] {
            assert_eq!(yaml_float(x), s);
        }
    }
}
