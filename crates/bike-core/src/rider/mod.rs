//! A rider from body measurements, seated on a measured bicycle and added to its rear frame.
//!
//! The rider is a [`Human`] of Yeadon's model (from a yeadon measurement file and, for the
//! torso's lean and anything the seating does not set, a configuration file). Seated on a
//! bicycle measured on BicycleParameters' bench (its `lcs, hbb, lsp, lst, lamst, whb, LhbR,
//! LhbF` and the benchmark `w, rR, rF`), the joint angles that put the hips on the saddle,
//! the feet on the bottom bracket and the hands on the grips are solved ([`seating`]), the
//! body is built in that posture, turned into the benchmark axes and added to the rear frame
//! `B` as BicycleParameters' `Bicycle.add_rider` adds it: the result is an ordinary
//! parameter set. The rider is exact: the bicycle's uncertainty, where it has one, is carried
//! through the composite ([`Uncertainty::with_rear_frame_addition`]).
//!
//! ```
//! use bike_core::bench::BenchMeasurements;
//! use bike_core::human::HumanOptions;
//! use bike_core::rider::Rider;
//! let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/");
//! let browser = std::fs::read_to_string(format!(
//!     "{data}bicycleparameters/measured/raw/bicycles/Browser/RawData/BrowserMeasured.txt"
//! ))?;
//! let bench = BenchMeasurements::parse(&browser)?;
//! let jason = Rider::read(
//!     format!("{data}yeadon/riders/JasonYeadonMeas.txt"),
//!     Some(format!("{data}yeadon/riders/JasonBrowserYeadonCFG.txt")),
//!     &HumanOptions::default(),
//! )?;
//! let seated = jason.seat_on(&bench)?;
//! assert!((seated.parameters.mB - (9.86 + 83.5)).abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! [`Uncertainty::with_rear_frame_addition`]: crate::bench::Uncertainty::with_rear_frame_addition

pub mod seating;

pub use seating::{Reach, SeatGeometry, SeatPoints, SeatedAngles, Seating, seat};

use crate::bench::BenchMeasurements;
use crate::bodies::RigidBody;
use crate::error::ParameterError;
use crate::human::{Configuration, Human, HumanOptions, JointAngle, MeasurementKey, Measurements};
use crate::parameters::Parameters;
use std::path::Path;

/// A person by Yeadon's model, in the configuration of their file (whose `somersault`, the
/// torso's forward lean, the seating keeps).
#[derive(Debug, Clone, PartialEq)]
pub struct Rider {
    /// The person in the configuration file's joint angles (the zero configuration without
    /// one).
    pub human: Human,
    /// A name for people: the measurement file's stem (`Jason` of BicycleParameters'
    /// `JasonYeadonMeas.txt`).
    pub label: String,
}

/// A rider seated on a bicycle.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatedRider {
    /// The posture: the points on the bicycle and the solved joint angles.
    pub seating: Seating,
    /// The person in the seated posture (Yeadon's frame: origin at the pelvis, x left, y
    /// back, z up).
    pub human: Human,
    /// The whole body in the benchmark axes (x forward, y right, z down, origin at the rear
    /// contact point): mass (kg), mass centre (m), inertia about it (kg m²).
    pub body: RigidBody,
    /// The bicycle's parameters before the rider.
    pub bicycle: Parameters,
    /// The parameters with the rider added to the rear frame.
    pub parameters: Parameters,
}

impl Rider {
    /// The rider of a yeadon measurement file and, optionally, a configuration file.
    pub fn read(
        measurements: impl AsRef<Path>,
        configuration: Option<impl AsRef<Path>>,
        options: &HumanOptions,
    ) -> Result<Rider, ParameterError> {
        let path = measurements.as_ref();
        let m = Measurements::read(path)?;
        let c = match configuration {
            Some(p) => Configuration::read(p)?,
            None => Configuration::zero(),
        };
        // BicycleParameters' `<Name>YeadonMeas.txt` names the rider `<Name>`.
        let stem = path
            .file_stem()
            .map_or("rider".into(), |s| s.to_string_lossy().into_owned());
        let label = match stem.strip_suffix("YeadonMeas") {
            Some(name) if !name.is_empty() => name.to_string(),
            _ => stem,
        };
        Ok(Rider {
            human: Human::new(&m, &c, options)?,
            label,
        })
    }

    /// The rider of the texts of a measurement file and, optionally, a configuration file.
    pub fn from_text(
        label: impl Into<String>,
        measurements: &str,
        configuration: Option<&str>,
        options: &HumanOptions,
    ) -> Result<Rider, ParameterError> {
        Ok(Rider {
            human: Human::from_text(measurements, configuration, options)?,
            label: label.into(),
        })
    }

    /// The lengths the seating uses (m), as the model uses them (the limbs averaged when
    /// symmetric; the left limb's otherwise, as BicycleParameters mirrors the left side).
    pub fn reach(&self) -> Reach {
        let m = self.human.measurements();
        use MeasurementKey as K;
        Reach {
            hip_to_knee: m[K::Lj3L],
            hip_to_ankle: m[K::Lj5L],
            ankle_to_heel: m[K::Lj6L],
            hip_to_shoulder: m[K::Ls4L],
            shoulder_width: m[K::Ls4w],
            shoulder_to_elbow: m[K::La2L],
            shoulder_to_wrist: m[K::La4L],
            wrist_to_thumb: m[K::La5L],
        }
    }

    /// Seat this rider on the bicycle of `bench` (its rider measurements and its computed
    /// benchmark parameters) and add the body to the rear frame.
    pub fn seat_on(&self, bench: &BenchMeasurements) -> Result<SeatedRider, ParameterError> {
        let bicycle = Parameters::from_values(bench.nominal()?, None);
        self.seat_on_parameters(bench, &bicycle)
    }

    /// As [`seat_on`](Self::seat_on), onto `bicycle` (the parameters computed from `bench`,
    /// perhaps named or otherwise kept).
    pub fn seat_on_parameters(
        &self,
        bench: &BenchMeasurements,
        bicycle: &Parameters,
    ) -> Result<SeatedRider, ParameterError> {
        let geometry = SeatGeometry::from_bench(bench, bicycle)?;
        let somersault = self.human.configuration()[JointAngle::Somersault];
        let seating = seat(&self.reach(), &geometry, somersault)?;
        let mut configuration = *self.human.configuration();
        for (name, value) in seating.angles.configuration_entries() {
            let angle = <JointAngle as crate::Named>::from_name(name).expect("a joint angle");
            configuration =
                configuration
                    .with(angle, value)
                    .map_err(|e| ParameterError::Seating {
                        reason: format!("the seated posture is outside the body's range: {e}"),
                    })?;
        }
        let human = self.human.configured(&configuration)?;
        let body = human
            .body()
            .turned(&seating::yeadon_to_benchmark())
            .moved(&seating.points.seat);
        let parameters = bicycle.with_rear_frame_addition(&body);
        Ok(SeatedRider {
            seating,
            human,
            body,
            bicycle: bicycle.clone(),
            parameters,
        })
    }
}

impl SeatGeometry {
    /// The seating's measurements from a bench file (`lcs, hbb, lsp, lst, lamst, whb, LhbR,
    /// LhbF`; `lamst` in radians, as BicycleParameters writes it) and the bicycle's `w, rR,
    /// rF`. A missing or non-positive one is an error naming it.
    pub fn from_bench(
        bench: &BenchMeasurements,
        bicycle: &Parameters,
    ) -> Result<SeatGeometry, ParameterError> {
        let what = |key: &str| match key {
            "lcs" => "the chain stay length, rear hub to bottom bracket, m",
            "hbb" => "the bottom bracket's height, m",
            "lsp" => "the seat post's length, m",
            "lst" => "the seat tube's length, m",
            "lamst" => "the seat tube's angle from the horizontal, rad",
            "whb" => "the handlebar's width, grip to grip, m",
            "LhbR" => "the distance from the rear hub to a grip, m",
            _ => "the distance from the front hub to a grip, m",
        };
        let mut v = [0.0; 8];
        for (slot, key) in v.iter_mut().zip(seating::SEAT_KEYS) {
            let m = bench.get(key).ok_or_else(|| ParameterError::Measurement {
                key: key.to_string(),
                location: String::new(),
                reason: format!("missing ({}), which seating a rider needs", what(key)),
            })?;
            if !(m.value.is_finite() && m.value > 0.0) {
                return Err(ParameterError::Measurement {
                    key: key.to_string(),
                    location: format!(" (line {})", m.line),
                    reason: format!("must be positive, got {} ({})", m.value, what(key)),
                });
            }
            *slot = m.value;
        }
        let [lcs, hbb, lsp, lst, lamst, whb, lhb_r, lhb_f] = v;
        Ok(SeatGeometry {
            lcs,
            hbb,
            lsp,
            lst,
            lamst,
            whb,
            lhb_r,
            lhb_f,
            w: bicycle.w,
            r_r: bicycle.rR,
            r_f: bicycle.rF,
        })
    }
}
