//! Parameter sweeps: eigenvalues, modes and critical speeds over a grid of one or two
//! parameters, computed in parallel (rayon) and cancellable.
//!
//! A varied parameter is a benchmark key (`c`, `lam`, `w`, `rF`, …; see
//! [`PARAMETER_KEYS`]). Each grid point is an independent
//! [`LinearModel::eigen_sweep`] and [`EigenSweep::critical_speeds`](crate::EigenSweep::critical_speeds) over
//! the same speed grid, so a sweep point equals the `bike eig` result for that bicycle exactly.

use crate::eigen::{CriticalSpeeds, EigenSweep};
use crate::error::{BikeError, InputError};
use crate::geometry::design::{DESIGN_KEYS, Design};
use crate::linear::LinearModel;
use crate::parameters::{PARAMETER_KEYS, Parameters};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// One varied parameter: a benchmark key and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepAxis {
    /// Benchmark key.
    pub key: &'static str,
    /// Values, in the key's SI unit.
    pub values: Vec<f64>,
}

impl SweepAxis {
    /// An axis of `values` (SI units) for `key`, a benchmark key or a geometric name
    /// ([`DESIGN_KEYS`]); errors name an unknown key or a non-finite value.
    pub fn new(key: &str, values: Vec<f64>) -> Result<Self, InputError> {
        let key = Self::key(key)?;
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(InputError::InvalidGrid {
                reason: format!("`{key}` has a non-finite value {v}"),
            });
        }
        Ok(SweepAxis { key, values })
    }

    fn key(key: &str) -> Result<&'static str, InputError> {
        PARAMETER_KEYS
            .iter()
            .chain(DESIGN_KEYS.iter())
            .copied()
            .find(|k| *k == key)
            .ok_or_else(|| InputError::InvalidGrid {
                reason: format!(
                    "unknown parameter `{key}` (benchmark keys: {}; geometric names: {})",
                    PARAMETER_KEYS.join(", "),
                    DESIGN_KEYS.join(", ")
                ),
            })
    }
}

/// The keys that are angles (rad): the steer axis tilt and the head angle. Their grids may
/// be written in degrees.
pub const ANGLE_KEYS: [&str; 2] = ["lam", "head_angle"];

impl std::str::FromStr for SweepAxis {
    type Err = InputError;

    /// `KEY=START:STOP:STEP`, e.g. `c=0:0.15:0.005` (STOP included when on the grid); the
    /// angles of [`ANGLE_KEYS`] may be written in degrees, `head_angle=68deg:75deg:1deg`
    /// ([`crate::units::parse_angle`] for each part).
    ///
    /// ```
    /// use bike_core::sweep::SweepAxis;
    /// let degrees: SweepAxis = "head_angle=68deg:70deg:1deg".parse().unwrap();
    /// assert_eq!(degrees.values.len(), 3);
    /// assert!((degrees.values[2] - 70f64.to_radians()).abs() < 1e-15);
    /// assert!("c=1deg:2deg:1deg".parse::<SweepAxis>().is_err()); // trail is no angle
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |reason: String| InputError::InvalidGrid { reason };
        let (key, range) = s
            .split_once('=')
            .ok_or_else(|| bad(format!("expected KEY=START:STOP:STEP, got `{s}`")))?;
        let key = SweepAxis::key(key.trim())?;
        let units = range.split(':').any(crate::units::in_degrees);
        if units && !ANGLE_KEYS.contains(&key) {
            return Err(bad(format!(
                "`{key}` is not an angle: give it without deg, in its SI unit ({s})"
            )));
        }
        let [start, stop, step] = crate::units::parse_angle_grid(range).map_err(|_| {
            bad(format!(
                "expected {key}=START:STOP:STEP with finite numbers and a positive step, got `{s}`"
            ))
        })?;
        let grid = crate::eigen::SpeedGrid { start, stop, step };
        let values = grid.speeds().map_err(|e| bad(e.to_string()))?;
        Ok(SweepAxis { key, values })
    }
}

/// Values given on a command line: `START:STOP:STEP` (a grid as [`crate::eigen::SpeedGrid`]
/// takes it, STOP included when on the grid) or finite numbers separated by commas
/// (`3.0, 5.0, -10`). Units are the caller's.
///
/// ```
/// use bike_core::sweep::parse_values;
/// assert_eq!(parse_values("1:2:0.5").unwrap(), vec![1.0, 1.5, 2.0]);
/// assert_eq!(parse_values("3, -10").unwrap(), vec![3.0, -10.0]);
/// assert!(parse_values("1,nan").is_err() && parse_values("").is_err());
/// ```
pub fn parse_values(s: &str) -> Result<Vec<f64>, InputError> {
    let bad = || InputError::InvalidGrid {
        reason: format!(
            "expected START:STOP:STEP (finite, STOP >= START, a positive step, at most {} \
             values) or finite numbers separated by commas, got `{s}`",
            crate::eigen::SpeedGrid::MAX_POINTS
        ),
    };
    if s.contains(':') {
        let grid: crate::eigen::SpeedGrid = s.parse().map_err(|_| bad())?;
        return grid.speeds().map_err(|_| bad());
    }
    s.split(',')
        .map(|x| match x.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(bad()),
        })
        .collect()
}

/// The result at one grid point.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// The varied values, in axis order.
    pub values: Vec<f64>,
    /// Eigenvalues and modes over the speed grid, or why this bicycle is invalid.
    pub result: Result<(EigenSweep, CriticalSpeeds), BikeError>,
}

/// A sweep over a grid of parameters (the outer axis first).
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The varied keys.
    pub keys: Vec<&'static str>,
    /// Every grid point, the last axis varying fastest.
    pub points: Vec<SweepPoint>,
}

/// Sweep `axes` (one or two benchmark keys) around the `base` bicycle over `speeds` (m/s), in
/// parallel. `cancel` stops the sweep with [`BikeError::Interrupted`]; `progress` is called
/// with the number of points done.
pub fn sweep(
    base: &Parameters,
    axes: &[SweepAxis],
    speeds: &[f64],
    cancel: Option<&AtomicBool>,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<Sweep, BikeError> {
    if let Some(a) = axes.iter().find(|a| !PARAMETER_KEYS.contains(&a.key)) {
        return Err(InputError::InvalidGrid {
            reason: format!(
                "`{}` is a geometric name: it needs a bicycle built from its geometry (a design, such as the road-bike preset)",
                a.key
            ),
        }
        .into());
    }
    grid_sweep(axes, speeds, cancel, progress, |values| {
        let mut p = base.clone();
        for (axis, v) in axes.iter().zip(values) {
            p.set(axis.key, *v).expect("keys are checked");
        }
        Ok(p)
    })
}

/// Most bicycles × speeds a sweep may hold (about 70 bytes each: 20,000,000 is 1.4 GB).
pub const MAX_EIGENVALUE_ROWS: usize = 20_000_000;

/// The benchmark keys a geometric name fixes when a design is swept: varying both would let
/// the benchmark key silently override the geometric one.
pub fn fixed_by(design_key: &str) -> &'static [&'static str] {
    match design_key {
        // The head angle and the front wheel keep the trail by moving the fork offset.
        "trail" => &["c", "fork_offset"],
        "fork_offset" => &["c", "trail", "head_angle", "front_wheel_diameter"],
        "head_angle" => &["lam", "fork_offset"],
        "wheelbase" => &["w"],
        "front_wheel_diameter" => &["rF", "fork_offset"],
        "rider_mass" | "rider_height" => &["mB", "xB", "zB", "IBxx", "IByy", "IBzz", "IBxz"],
        "chainstay" => &["mB", "xB", "zB", "IBxx", "IByy", "IBzz", "IBxz"],
        _ => &[],
    }
}

/// Sweep `axes` (geometric names of [`DESIGN_KEYS`] and benchmark keys, one or two) around
/// the `base` design: each point is the design with the geometric values set
/// ([`Design::set`]), reduced to its benchmark parameters, then the benchmark keys set.
pub fn sweep_design(
    base: &Design,
    axes: &[SweepAxis],
    speeds: &[f64],
    cancel: Option<&AtomicBool>,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<Sweep, BikeError> {
    if let [a, b] = axes {
        if fixed_by(a.key).contains(&b.key) || fixed_by(b.key).contains(&a.key) {
            return Err(InputError::InvalidGrid {
                reason: format!(
                    "`{}` and `{}` fix the same quantity of a designed bicycle: vary one of them",
                    a.key, b.key
                ),
            }
            .into());
        }
    }
    grid_sweep(axes, speeds, cancel, progress, |values| {
        let mut d = *base;
        for (axis, v) in axes.iter().zip(values) {
            if DESIGN_KEYS.contains(&axis.key) {
                d = d.set(axis.key, *v)?;
            }
        }
        let mut p = d.parameters(None)?;
        for (axis, v) in axes.iter().zip(values) {
            if PARAMETER_KEYS.contains(&axis.key) {
                p.set(axis.key, *v).expect("keys are checked");
            }
        }
        Ok(p)
    })
}

fn grid_sweep(
    axes: &[SweepAxis],
    speeds: &[f64],
    cancel: Option<&AtomicBool>,
    progress: Option<&(dyn Fn(usize) + Sync)>,
    build: impl Fn(&[f64]) -> Result<Parameters, BikeError> + Sync,
) -> Result<Sweep, BikeError> {
    if axes.is_empty() || axes.len() > 2 {
        return Err(InputError::InvalidGrid {
            reason: format!("sweep one or two parameters, got {}", axes.len()),
        }
        .into());
    }
    if axes.len() == 2 && axes[0].key == axes[1].key {
        return Err(InputError::InvalidGrid {
            reason: format!("`{}` is varied twice", axes[0].key),
        }
        .into());
    }
    if let Some(a) = axes.iter().find(|a| a.values.is_empty()) {
        return Err(InputError::InvalidGrid {
            reason: format!("`{}` has no values", a.key),
        }
        .into());
    }
    let points = axes.iter().map(|a| a.values.len()).product::<usize>();
    if points.saturating_mul(speeds.len()) > MAX_EIGENVALUE_ROWS {
        return Err(InputError::InvalidGrid {
            reason: format!(
                "{points} bicycles x {} speeds is more than the limit of {MAX_EIGENVALUE_ROWS} (each keeps its eigenvalues at every speed): use fewer values or a coarser speed grid (critical speeds are refined regardless)",
                speeds.len()
            ),
        }
        .into());
    }
    let grid: Vec<Vec<f64>> = match axes {
        [a] => a.values.iter().map(|&x| vec![x]).collect(),
        [a, b] => a
            .values
            .iter()
            .flat_map(|&x| b.values.iter().map(move |&y| vec![x, y]))
            .collect(),
        _ => unreachable!("checked above"),
    };
    let done = AtomicUsize::new(0);
    let stopped = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let points: Vec<Option<SweepPoint>> = grid
        .into_par_iter()
        .map(|values| {
            if stopped() {
                return None;
            }
            let result = build(&values)
                .and_then(|p| LinearModel::new(&p).map_err(BikeError::from))
                .and_then(|m| m.eigen_sweep(speeds))
                .and_then(|s| s.critical_speeds().map(|c| (s, c)));
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(f) = progress {
                f(n);
            }
            Some(SweepPoint { values, result })
        })
        .collect();
    if points.iter().any(Option::is_none) {
        return Err(BikeError::Interrupted);
    }
    Ok(Sweep {
        keys: axes.iter().map(|a| a.key).collect(),
        points: points.into_iter().flatten().collect(),
    })
}
