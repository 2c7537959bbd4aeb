//! The human body's mass geometry by Yeadon's inertia model: Yeadon, M. R. (1990) "The
//! simulation of aerial movement II: a mathematical inertia model of the human body",
//! *J. Biomech.* 23(1):67–74, as the Python package yeadon 2.0.1 (C. Dembia, J. K. Moore
//! et al., <https://github.com/chrisdembia/yeadon>) implements it; BicycleParameters builds
//! its riders with it.
//!
//! The body is 40 solids (39 [stadium solids](StadiumSolid) and the head's
//! [semi-ellipsoid](Semiellipsoid)) defined by 95 anthropometric measurements
//! ([`Measurements`]), grouped in 11 rigid [segments](SegmentName) turned by 21 joint angles
//! ([`Configuration`]), each solid with the density of its part of the body
//! ([`DensitySet`]), optionally scaled so that the whole body has a measured mass.
//! [`Human::new`] builds it; [`Human::body`] is the whole body and [`Human::segments`],
//! [`Human::solids`] its parts, each a [`RigidBody`] with the positions and dimensions a
//! drawing needs.
//!
//! **Frame.** yeadon's global frame: origin at the centre of the `Ls0` stadium (the bottom
//! of the pelvis, at the height of the hip joint centres), `x` to the person's left, `y` to
//! the back, `z` up, when all joint angles are zero (standing, arms down). Lengths in
//! metres, masses in kilograms, inertias in kg m² about each body's mass centre, angles in
//! radians.
//!
//! **Agreement.** yeadon 2.0.1 departs from the exact mass geometry of its own shapes in
//! four places (see [`Formulas`]): a stadium solid's moment across its long axis, the mass
//! centre of its truncated cones, the direction in which it turns a segment's inertia into
//! the global frame, and the right arm's stadia. The default, [`Formulas::Exact`], is the
//! shapes' own mass geometry (tested against quadrature of every solid and against a rigid
//! rotation of the whole body); [`Formulas::Yeadon`] reproduces yeadon's to rounding (the
//! tests compare them to 1e-10 for every rider of BicycleParameters), for agreement with
//! yeadon and BicycleParameters. The two differ by about 2 % in the standing body's moments
//! and by up to 17 % in a seated rider's product of inertia. Where
//! yeadon only prints a warning, this module refuses: a joint angle outside yeadon's range
//! is an error, and so is a length that would give a solid no height; a stadium whose
//! perimeter and width describe none is set to a circle as yeadon sets it, and listed
//! ([`Human::corrections`]).
//!
//! ```
//! use bike_core::human::{Configuration, Human, HumanOptions, Measurements};
//! let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/yeadon/riders/");
//! let measurements = Measurements::read(format!("{dir}JasonYeadonMeas.txt"))?;
//! let configuration = Configuration::read(format!("{dir}JasonRigidYeadonCFG.txt"))?;
//! let jason = Human::new(&measurements, &configuration, &HumanOptions::default())?;
//! let body = jason.body();
//! // The densities are scaled to the measured 83.5 kg.
//! assert!((body.mass - 83.5).abs() < 1e-12);
//! // Hunched forward (somersault 0.28 rad): the mass centre moves ahead of the hips (-y).
//! assert!(body.centre.y < 0.0 && body.centre.z > 0.0);
//! # Ok::<(), bike_core::ParameterError>(())
//! ```

mod configuration;
mod densities;
mod measurements;
mod segments;
mod solids;
mod text;

pub use configuration::{Configuration, JOINT_ANGLE_COUNT, JointAngle, euler_123};
pub use densities::{BodyPart, DensitySet};
pub use measurements::{MEASUREMENT_COUNT, MeasurementKey, Measurements};
pub use segments::{Segment, SegmentName, Solid, StadiumCorrection};
pub use solids::{Alignment, Formulas, Semiellipsoid, Shape, Stadium, StadiumSolid};

use crate::bodies::RigidBody;
use crate::error::ParameterError;

/// The choices of the model that are not measurements or joint angles; the default is
/// yeadon's (`Human(meas, CFG)`: Dempster's densities, symmetric limbs) with the shapes'
/// exact formulas ([`Formulas::Exact`]; [`Formulas::Yeadon`] for yeadon 2.0.1's numbers).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct HumanOptions {
    /// The densities of the body's parts (yeadon's `density_set`; default Dempster's).
    pub density: DensitySet,
    /// Whether each left limb's measurements and its right limb's are averaged before the
    /// solids are built (yeadon's `symmetric`, default true); the torso's are kept.
    pub symmetric: bool,
    /// The shapes' exact formulas (the default) or yeadon 2.0.1's.
    pub formulas: Formulas,
}

impl Default for HumanOptions {
    fn default() -> Self {
        HumanOptions {
            density: DensitySet::Dempster,
            symmetric: true,
            formulas: Formulas::Exact,
        }
    }
}

/// A person by Yeadon's model in one configuration: 40 placed solids, 11 segments and the
/// whole body, in yeadon's global frame (origin at the centre of the `Ls0` stadium, x left,
/// y back, z up; m, kg, kg m²).
#[derive(Debug, Clone, PartialEq)]
pub struct Human {
    given: Measurements,
    measurements: Measurements,
    configuration: Configuration,
    options: HumanOptions,
    density_scale: f64,
    densities: [f64; 10],
    solids: Vec<Solid>,
    segments: Vec<Segment>,
    body: RigidBody,
    corrections: Vec<StadiumCorrection>,
}

impl Human {
    /// The person of `measurements` in `configuration`, with `options`.
    ///
    /// As yeadon's `Human`: the limbs averaged when `options.symmetric`; the solids built
    /// with the densities of `options.density`, and, when the measurements give a measured
    /// mass, every density multiplied by the measured mass over the model's
    /// (`Human.scale_human_by_mass`); the segments placed and turned by the joint angles.
    ///
    /// Errors ([`ParameterError::HumanMeasurement`]): lengths that leave a solid no
    /// positive height (`Ls2L` not beyond `Ls1L`, …), and a stadium whose perimeter is
    /// exactly twice its width.
    pub fn new(
        measurements: &Measurements,
        configuration: &Configuration,
        options: &HumanOptions,
    ) -> Result<Human, ParameterError> {
        let given = measurements.clone();
        let measurements = if options.symmetric {
            measurements.symmetrized()
        } else {
            measurements.clone()
        };
        let solids = segments::solids(&measurements, options.formulas)?;
        let published = options.density.densities();
        let density_scale = match measurements.measured_mass() {
            Some(measured) => {
                let model: f64 = solids
                    .unplaced
                    .iter()
                    .map(|u| published[u.part as usize] * u.shape.volume())
                    .sum();
                measured / model
            }
            None => 1.0,
        };
        let densities = published.map(|d| d * density_scale);
        let (placed, segments) =
            segments::assemble(&solids, configuration, &densities, options.formulas);
        let bodies: [RigidBody; 11] = std::array::from_fn(|i| segments[i].body);
        Ok(Human {
            given,
            measurements,
            configuration: *configuration,
            options: *options,
            density_scale,
            densities,
            body: RigidBody::combine(&bodies),
            solids: placed,
            segments,
            corrections: solids.corrections,
        })
    }

    /// The person of the texts of a yeadon measurement file and, optionally, a configuration
    /// file (the zero configuration without), with `options`: [`Measurements::parse`],
    /// [`Configuration::parse`] and [`new`](Self::new).
    pub fn from_text(
        measurements: &str,
        configuration: Option<&str>,
        options: &HumanOptions,
    ) -> Result<Human, ParameterError> {
        let m = Measurements::parse(measurements)?;
        let c = match configuration {
            Some(text) => Configuration::parse(text)?,
            None => Configuration::zero(),
        };
        Human::new(&m, &c, options)
    }

    /// The same person in another configuration (yeadon's `Human.set_CFG_dict`).
    pub fn configured(&self, configuration: &Configuration) -> Result<Human, ParameterError> {
        Human::new(&self.given, configuration, &self.options)
    }

    /// The whole body: mass (kg), mass centre (m) and inertia about it (kg m²), in the
    /// global frame (yeadon's `Human.mass`, `center_of_mass`, `inertia`).
    pub fn body(&self) -> RigidBody {
        self.body
    }

    /// The whole body's mass, kg.
    pub fn mass(&self) -> f64 {
        self.body.mass
    }

    /// The 11 segments, in the order of [`SegmentName`] (`P, T, C, A1, A2, B1, B2, J1, J2,
    /// K1, K2`, yeadon's `Human.segments`).
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The segment `name`.
    pub fn segment(&self, name: SegmentName) -> &Segment {
        &self.segments[name as usize]
    }

    /// The 40 solids, segment by segment (`s0 … s7, a0 … a6, b0 … b6, j0 … j8, k0 … k8`).
    pub fn solids(&self) -> &[Solid] {
        &self.solids
    }

    /// The solids of the segment `name`.
    pub fn solids_of(&self, name: SegmentName) -> &[Solid] {
        &self.solids[self.segment(name).solids.clone()]
    }

    /// The measurements the solids were built from (m): the given ones, the limbs averaged
    /// when symmetric.
    pub fn measurements(&self) -> &Measurements {
        &self.measurements
    }

    /// The joint angles, rad.
    pub fn configuration(&self) -> &Configuration {
        &self.configuration
    }

    /// The options it was built with.
    pub fn options(&self) -> &HumanOptions {
        &self.options
    }

    /// The densities used (kg/m³, in the order of [`BodyPart`]): the set's, scaled to the
    /// measured mass.
    pub fn densities(&self) -> &[f64; 10] {
        &self.densities
    }

    /// The factor the set's densities were multiplied by: the measured mass over the
    /// model's, or 1 without a measured mass.
    pub fn density_scale(&self) -> f64 {
        self.density_scale
    }

    /// The stadia whose perimeter and width describe no stadium, set to circles as yeadon
    /// sets them (yeadon warns of each).
    pub fn corrections(&self) -> &[StadiumCorrection] {
        &self.corrections
    }
}
