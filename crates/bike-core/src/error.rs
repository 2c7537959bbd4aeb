//! Error types of the library.
//!
//! Every error carries what a user needs to fix the input: the parameter key and its value,
//! the file and line, or the speed at which a numerical method failed. Two layers, as in
//! most numerical crates: [`ParameterError`] for bad bicycles and bad files,
//! [`NumericalError`] for methods that did not converge, both wrapped by [`BikeError`].

use thiserror::Error;

/// A parameter set or parameter file that cannot describe a physical bicycle.
///
/// Field names are the benchmark keys of Meijaard et al. (2007) (`w`, `IBxz`, …); values are in
/// SI units and radians.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ParameterError {
    /// A parameter is NaN or infinite.
    #[error("parameter `{field}` must be a finite number, got {value}")]
    NonFinite {
        /// Benchmark key of the parameter.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A mass, radius, the wheelbase or gravity is zero or negative.
    #[error("parameter `{field}` must be positive, got {value}")]
    NotPositive {
        /// Benchmark key of the parameter.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A mass, radius or inertia that may be zero (in the linear model) is negative.
    #[error("parameter `{field}` must not be negative, got {value}")]
    Negative {
        /// Benchmark key of the parameter.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The mass matrix `M` of the linear model is not positive definite, so the lean and
    /// steer accelerations are not determined.
    #[error(
        "the mass matrix M of the linear model is not positive definite (M = [[{m11}, {m12}], [{m12}, {m22}]] kg m^2)"
    )]
    MassMatrixNotPositiveDefinite {
        /// `M_phi_phi`, kg m².
        m11: f64,
        /// `M_phi_delta`, kg m².
        m12: f64,
        /// `M_delta_delta`, kg m².
        m22: f64,
    },
    /// A parameter lies outside its admissible interval.
    #[error("parameter `{field}` = {value} is out of range: {requirement}")]
    OutOfRange {
        /// Benchmark key of the parameter.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// The admissible range, in words.
        requirement: &'static str,
    },
    /// A frame inertia tensor (about the body's mass centre) is not positive definite
    /// (semidefinite, for the linear model, which admits point masses).
    #[error(
        "inertia tensor of body {body} ({fields}) is not positive definite: principal moments {moments:?} kg m^2"
    )]
    InertiaNotPositiveDefinite {
        /// Body label (`B` rear frame, `H` front frame).
        body: &'static str,
        /// The keys that make up the tensor.
        fields: &'static str,
        /// Principal moments of inertia, kg m².
        moments: [f64; 3],
    },
    /// An inertia whose principal moments break the triangle inequality (`I1 <= I2 + I3` for
    /// every ordering), which no mass distribution can produce. The models accept it with a
    /// [`ParameterWarning`](crate::ParameterWarning); only a strict check
    /// ([`Parameters::validate_strict`](crate::Parameters::validate_strict)) refuses it.
    #[error(
        "inertia tensor of body {body} ({fields}) breaks the triangle inequality of principal moments: {moments:?} kg m^2"
    )]
    InertiaTriangleInequality {
        /// Body label (`R` rear wheel, `B` rear frame, `H` front frame, `F` front wheel).
        body: &'static str,
        /// The keys that make up the tensor.
        fields: &'static str,
        /// Principal moments of inertia, kg m².
        moments: [f64; 3],
    },
    /// A key in a parameter file that is not a benchmark parameter.
    #[error("unknown parameter `{key}`{location}")]
    UnknownKey {
        /// The key as written.
        key: String,
        /// Where it was found (`" (line 3)"`), or empty.
        location: String,
    },
    /// A benchmark parameter missing from a parameter file.
    #[error("missing parameter `{key}`")]
    MissingKey {
        /// Benchmark key of the parameter.
        key: &'static str,
    },
    /// A value in a parameter file that is not a number.
    #[error("parameter `{key}` must be a number, got {value}{location}")]
    NotANumber {
        /// The key as written.
        key: String,
        /// The value as written.
        value: String,
        /// Where it was found (`" (line 3)"`), or empty.
        location: String,
    },
    /// A parameter file that is not valid TOML, JSON, YAML or BicycleParameters text.
    #[error("cannot parse {format} parameter file{location}: {message}")]
    Syntax {
        /// `TOML`, `JSON`, `YAML` or `BicycleParameters text`.
        format: &'static str,
        /// The file and line (`" bike.toml (line 3)"`), as far as known, or empty.
        location: String,
        /// The parser's message.
        message: String,
    },
    /// A key given twice in a parameter file.
    #[error("parameter `{key}` is given twice{location}")]
    Repeated {
        /// The key as written.
        key: String,
        /// Where it was found the second time (`" (line 3)"`), or empty.
        location: String,
    },
    /// A redundant key (`IRzz`, `yB`, …) whose value is not the one the model assumes.
    #[error("parameter `{key}` = {value}{location} must equal {expected}: {assumption}")]
    Redundant {
        /// The key as written.
        key: String,
        /// Its value in the file.
        value: f64,
        /// Where it was found (`" (line 3)"`), or empty.
        location: String,
        /// What it must equal (`IRxx = 0.0603`, `0`).
        expected: String,
        /// The model's assumption that fixes it.
        assumption: &'static str,
    },
    /// A bench measurement (a key of a BicycleParameters `<Name>Measured.txt` file: `dF`,
    /// `TcB1`, `alphaH2`, …) that is missing, not finite or out of range, or a set of them
    /// that determines nothing (pendulum lines that do not intersect, a singular fit).
    #[error("bench measurement `{key}`{location}: {reason}")]
    Measurement {
        /// The measurement key (or keys, `alphaB1, alphaB2`) as written.
        key: String,
        /// Where it was found (`" (line 3)"`), or empty.
        location: String,
        /// What is wrong, with the value and the units (`must be positive, got -1.2 s`).
        reason: String,
    },
    /// A rider who cannot be seated on a bicycle: out of reach of the bottom bracket or the
    /// grips (with the distance and the reach), handlebar measurements that meet in no
    /// point, or a posture outside the body's range.
    #[error("cannot seat the rider: {reason}")]
    Seating {
        /// What fails, with the lengths (m) or angles (rad).
        reason: String,
    },
    /// A measurement of Yeadon's (1990) human inertia model (a key of a yeadon measurement
    /// file: `Ls1L`, `La2p`, `Lj6d`, `measurementconversionfactor`, `totalmass`) that is
    /// missing, unknown, without a value, not a number, not positive, or that leaves a solid
    /// of the model without height.
    #[error("human measurement `{key}`{location}: {reason}")]
    HumanMeasurement {
        /// The measurement key as written (or the keys, `Ls2L, Ls1L`).
        key: String,
        /// Where it was found (`" (line 3)"`), or empty.
        location: String,
        /// What is wrong, with the value and its units (`must be positive, got -17.6`).
        reason: String,
    },
    /// A joint angle of Yeadon's (1990) human configuration (a key of a yeadon CFG file:
    /// `somersault`, `CA1extension`, `K1K2flexion`, …) that is missing, unknown, without a
    /// value, not a number or outside the range yeadon allows.
    #[error("human joint angle `{key}`{location}: {reason}")]
    HumanJointAngle {
        /// The joint angle's name as written.
        key: String,
        /// Where it was found (`" (line 3)"`), or empty.
        location: String,
        /// What is wrong, with the value in radians and the range.
        reason: String,
    },
    /// A pendulum record (time and rate columns) from which no period can be fitted.
    #[error("pendulum record{location}: {reason}")]
    Record {
        /// The file and line, as far as known (`" swing.csv (line 4)"`), or empty.
        location: String,
        /// What is wrong (`12 samples, at least 20 are needed`).
        reason: String,
    },
    /// A parameter file that cannot be read.
    #[error("cannot read parameter file {path}: {source}")]
    Io {
        /// Path as given.
        path: String,
        /// The operating system's error.
        source: IoError,
    },
    /// A name that is not a preset, where only presets are taken.
    #[error("no preset named `{name}` (presets: {presets})")]
    UnknownPreset {
        /// The name as given.
        name: String,
        /// The preset names, comma separated.
        presets: String,
    },
    /// A name that is neither a preset nor an existing file.
    #[error("no bicycle preset or file named `{name}` (presets: {presets})")]
    UnknownBicycle {
        /// The name as given.
        name: String,
        /// The preset names, comma separated.
        presets: String,
    },
}

/// A numerical method that failed on valid input.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum NumericalError {
    /// The eigenvalue iteration did not converge.
    #[error("eigenvalue iteration did not converge at speed {speed} m/s")]
    EigenNoConvergence {
        /// Forward speed, m/s.
        speed: f64,
    },
    /// A critical speed at which its crossing function only touches zero (its derivative in
    /// the speed vanishes), so the speed has no derivative with respect to the parameters.
    #[error(
        "the critical speed {speed} m/s is a tangent crossing (its crossing function's speed derivative is {derivative}), so it has no first-order uncertainty"
    )]
    TangentCrossing {
        /// The critical speed, m/s.
        speed: f64,
        /// The crossing function's speed derivative there.
        derivative: f64,
    },
    /// A linear system of the equations of motion is singular.
    #[error("the {system} is singular at this state")]
    Singular {
        /// Which system.
        system: &'static str,
    },
    /// An iteration (Newton's method on a steady turn) did not converge.
    #[error("no {what} found: Newton's method did not converge{hint}")]
    NoConvergence {
        /// What was sought.
        what: &'static str,
        /// What the caller can try, starting with "; " (or empty).
        hint: &'static str,
    },
    /// A result overflowed double precision (for instance speeds near 1e150 squared).
    #[error("the {quantity} are not finite at this state (its speeds are too large)")]
    Overflow {
        /// Which result.
        quantity: &'static str,
    },
}

/// A request (speed, grid, option) that cannot be carried out as given.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum InputError {
    /// A speed that is not a finite number.
    #[error("speed must be a finite number, got {speed}")]
    InvalidSpeed {
        /// The offending speed, m/s.
        speed: f64,
    },
    /// An angle that cannot be read.
    #[error("invalid angle `{text}`: expected radians (1.27, 1.27rad) or degrees (73deg)")]
    InvalidAngle {
        /// The text as given.
        text: String,
    },
    /// A torque signal that cannot be parsed or used.
    #[error("invalid torque signal: {reason}")]
    InvalidSignal {
        /// What is wrong with it.
        reason: String,
    },
    /// An option out of range (of a simulation, a steady-turn search, a controller design).
    #[error("invalid option: {reason}")]
    InvalidOption {
        /// What is wrong with it.
        reason: String,
    },
    /// A parameter grid that cannot be swept.
    #[error("invalid sweep grid: {reason}")]
    InvalidGrid {
        /// What is wrong with it.
        reason: String,
    },
    /// A speed grid that cannot be swept.
    #[error("invalid speed grid: {reason}")]
    InvalidSpeedGrid {
        /// What is wrong with it.
        reason: String,
    },
    /// A feedback controller that cannot be parsed or designed.
    #[error("invalid controller: {reason}")]
    InvalidController {
        /// What is wrong with it.
        reason: String,
    },
    /// A name that is not one of the names a function knows (a design dimension, a method).
    #[error("unknown {what} `{name}` (known: {known})")]
    UnknownName {
        /// What kind of name, e.g. "geometric name".
        what: &'static str,
        /// The name as given.
        name: String,
        /// The known names, comma-separated.
        known: String,
    },
}

/// A state of the nonlinear bicycle that cannot be used as given.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum StateError {
    /// No configuration puts both wheels on the ground with their lowest points.
    #[error("no contact configuration at lean {lean} rad, steer {steer} rad: {reason}")]
    NoContact {
        /// Lean, rad.
        lean: f64,
        /// Steer, rad.
        steer: f64,
        /// Why.
        reason: &'static str,
    },
    /// A coordinate, speed or torque that is not finite.
    #[error("`{field}` must be a finite number, got {value}")]
    NonFinite {
        /// Name of the quantity.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The dependent speeds cannot be found from `[lean_rate, steer_rate, rear_wheel_rate]`
    /// here (the front wheel's rolling normal passes through the rear contact: pivoting).
    #[error(
        "the speed partition [lean_rate, steer_rate, rear_wheel_rate] is singular at lean {lean} rad, steer {steer} rad, pitch {pitch} rad (pivoting); give all speeds instead"
    )]
    SingularPartition {
        /// Lean, rad.
        lean: f64,
        /// Steer, rad.
        steer: f64,
        /// Pitch, rad.
        pitch: f64,
    },
    /// Speeds that violate the rolling constraints.
    #[error("speeds violate the rolling constraints (residual {residual} m/s)")]
    Inconsistent {
        /// Largest contact-point velocity, m/s.
        residual: f64,
    },
}

/// An output file that cannot be written.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum OutputError {
    /// Writing failed.
    #[error("cannot write {path}: {source}")]
    Write {
        /// Path as given.
        path: String,
        /// The operating system's error (or the encoder's).
        source: IoError,
    },
}

/// An operating-system error kept as the source of a file error: cloneable and comparable
/// (by kind and message) so that the error types stay `Clone + PartialEq`.
#[derive(Debug, Clone)]
pub struct IoError(std::sync::Arc<std::io::Error>);

impl IoError {
    /// The operating system's error.
    pub fn get(&self) -> &std::io::Error {
        &self.0
    }
}

impl From<std::io::Error> for IoError {
    fn from(e: std::io::Error) -> Self {
        IoError(std::sync::Arc::new(e))
    }
}

impl PartialEq for IoError {
    fn eq(&self, other: &Self) -> bool {
        self.0.kind() == other.0.kind() && self.0.to_string() == other.0.to_string()
    }
}

impl std::fmt::Display for IoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for IoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}

/// Any error of the library.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum BikeError {
    /// Bad parameters or parameter file.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// A request that cannot be carried out as given.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A state of the nonlinear model that cannot be used.
    #[error(transparent)]
    State(#[from] StateError),
    /// A numerical method failed.
    #[error(transparent)]
    Numerical(#[from] NumericalError),
    /// An output file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Stopped from outside through a cancellation flag (e.g. Ctrl-C) before a result was
    /// complete.
    #[error("interrupted")]
    Interrupted,
}
