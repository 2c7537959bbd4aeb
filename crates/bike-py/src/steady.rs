//! `Bicycle.steady_turn`, `Bicycle.circular_families`, `Bicycle.steer_torque_map`: the
//! hands-free steady circular motions of bike-core's `steady` module as dicts of numpy
//! arrays.

use crate::args;
use crate::bicycle::Bicycle;
use crate::errors::to_py;
use bike_core::Handlebar;
use bike_core::steady::{FamilyOptions, SteadyTurn, SteadyTurns, TurnFamily};
use numpy::ndarray::{Array1, Array2};
use numpy::{Complex64, IntoPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn side(handlebar: Option<&str>) -> PyResult<Option<Handlebar>> {
    handlebar
        .map(|h| args::named::<Handlebar>("handlebar", h))
        .transpose()
}

/// Sweeps and maps up to this many turns run in place; larger ones where Ctrl-C can stop
/// them.
const INLINE_TURNS: usize = 1_000;

/// One steady turn as a dict: the keys of `bike turns solve --format json`.
fn turn_dict<'py>(py: Python<'py>, t: &SteadyTurn) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in [
        ("lean", t.lean),
        ("steer", t.steer),
        ("pitch", t.pitch),
        ("rear_wheel_rate", t.rear_wheel_rate),
        ("front_wheel_rate", t.front_wheel_rate),
        ("yaw_rate", t.yaw_rate),
        ("speed", t.speed),
        ("front_contact_speed", t.front_contact_speed),
        ("radius_rear_contact", t.radius_rear_contact),
        ("radius_rear_wheel_centre", t.radius_rear_wheel_centre),
        ("radius_front_contact", t.radius_front_contact),
        ("lean_torque", t.lean_torque),
        ("steer_torque", t.steer_torque),
    ] {
        d.set_item(k, v)?;
    }
    d.set_item("handlebar", t.handlebar.as_str())?;
    d.set_item("stable", t.stable)?;
    let eig: Vec<Complex64> = t
        .eigenvalues
        .iter()
        .map(|l| Complex64::new(l.re, l.im))
        .collect();
    d.set_item("eigenvalues", Array1::from_vec(eig).into_pyarray(py))?;
    let forces = PyDict::new(py);
    forces.set_item(
        "rear",
        Array1::from_vec(t.contact_forces.rear.to_vec()).into_pyarray(py),
    )?;
    forces.set_item(
        "front",
        Array1::from_vec(t.contact_forces.front.to_vec()).into_pyarray(py),
    )?;
    d.set_item("contact_forces", forces)?;
    d.set_item(
        "friction",
        Array1::from_vec(t.friction.to_vec()).into_pyarray(py),
    )?;
    Ok(d)
}

fn family_dict<'py>(py: Python<'py>, f: &TurnFamily) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("label", &f.label)?;
    d.set_item("handlebar", f.handlebar.as_str())?;
    let ends = PyList::empty(py);
    for e in &f.ends {
        let x = PyDict::new(py);
        x.set_item("label", &e.label)?;
        x.set_item("reason", e.reason.as_str())?;
        x.set_item("lean", e.lean)?;
        x.set_item("steer", e.steer)?;
        x.set_item("speed", e.speed)?;
        x.set_item("radius_rear_wheel_centre", e.radius_rear_wheel_centre)?;
        ends.append(x)?;
    }
    d.set_item("ends", ends)?;
    let special = PyList::empty(py);
    for s in &f.special_points {
        let x = turn_dict(py, &s.turn)?;
        x.set_item("kind", s.kind.as_str())?;
        x.set_item("index", s.index)?;
        special.append(x)?;
    }
    d.set_item("special_points", special)?;
    let points = PyDict::new(py);
    let col = |g: fn(&SteadyTurn) -> f64| Array1::from_iter(f.points.iter().map(g));
    for (k, g) in [
        ("lean", (|t| t.lean) as fn(&SteadyTurn) -> f64),
        ("steer", |t| t.steer),
        ("pitch", |t| t.pitch),
        ("speed", |t| t.speed),
        ("front_contact_speed", |t| t.front_contact_speed),
        ("rear_wheel_rate", |t| t.rear_wheel_rate),
        ("front_wheel_rate", |t| t.front_wheel_rate),
        ("yaw_rate", |t| t.yaw_rate),
        ("radius_rear_contact", |t| t.radius_rear_contact),
        ("radius_rear_wheel_centre", |t| t.radius_rear_wheel_centre),
        ("radius_front_contact", |t| t.radius_front_contact),
        ("lean_torque", |t| t.lean_torque),
        ("steer_torque", |t| t.steer_torque),
    ] {
        points.set_item(k, col(g).into_pyarray(py))?;
    }
    let stable: Vec<bool> = f.points.iter().map(|t| t.stable).collect();
    points.set_item("stable", Array1::from_vec(stable).into_pyarray(py))?;
    let eig = Array2::from_shape_fn((f.points.len(), 4), |(i, k)| {
        let l = f.points[i].eigenvalues[k];
        Complex64::new(l.re, l.im)
    });
    points.set_item("eigenvalues", eig.into_pyarray(py))?;
    d.set_item("points", points)?;
    Ok(d)
}

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.steady_turn")]
    #[pyo3(signature = (radius=None, lean_guess=None, steer_guess=None, handlebar=None,
                        zero_gravity=false, speed=None))]
    #[allow(clippy::too_many_arguments)]
    fn steady_turn<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::optional_real::radius)] radius: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::lean_guess)] lean_guess: Option<f64>,
        #[pyo3(from_py_with = args::optional_real::steer_guess)] steer_guess: Option<f64>,
        handlebar: Option<&str>,
        zero_gravity: bool,
        #[pyo3(from_py_with = args::optional_real::speed)] speed: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let side = side(handlebar)?;
        for (name, x) in [
            ("radius", radius),
            ("lean_guess", lean_guess),
            ("steer_guess", steer_guess),
            ("speed", speed),
        ] {
            if let Some(x) = x {
                args::finite_float(name, x)?;
            }
        }
        if zero_gravity {
            if let Some(r) = radius {
                return Err(args::bad(format!(
                    "`radius` = {r} is not used with zero_gravity=True: the infinite-speed turn has the radius the bicycle gives it"
                )));
            }
            if handlebar.is_some() {
                return Err(args::bad(
                    "`handlebar` is not used with zero_gravity=True (there is one such turn)",
                ));
            }
        } else if let Some(v) = speed {
            return Err(args::bad(format!(
                "`speed` = {v} is only used with zero_gravity=True: a hands-free turn of a given radius has its own speed"
            )));
        }
        let speed = speed.unwrap_or(1.0);
        let turns = SteadyTurns::new(self.parameters_ref()).map_err(to_py)?;
        let t = if zero_gravity {
            let guess = match (lean_guess, steer_guess) {
                (None, None) => None,
                (l, s) => Some([l.unwrap_or(0.0), s.unwrap_or(0.0)]),
            };
            py.detach(|| turns.find_zero_gravity(guess, speed))
        } else {
            let radius = radius.ok_or_else(|| {
                crate::errors::InputError::new_err(
                    "steady_turn needs a radius (or zero_gravity=True)",
                )
            })?;
            py.detach(|| turns.find(radius, lean_guess, steer_guess, side))
        }
        .map_err(to_py)?;
        turn_dict(py, &t)
    }

    #[doc = stub_doc!("Bicycle.circular_families")]
    #[pyo3(signature = (max_step=0.01, min_points=500))]
    fn circular_families<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::real::max_step)] max_step: f64,
        min_points: i64,
    ) -> PyResult<Bound<'py, PyList>> {
        let turns = SteadyTurns::new(self.parameters_ref()).map_err(to_py)?;
        let most = bike_core::steady::families::MAX_POINTS;
        let min_points = usize::try_from(min_points)
            .ok()
            .filter(|&n| n <= most)
            .ok_or_else(|| {
                args::bad(format!(
                    "`min_points` must be in [0, {most}], got {min_points}"
                ))
            })?;
        let options = FamilyOptions {
            max_step,
            min_points,
            max_points: FamilyOptions::default().max_points.max(min_points),
            ..FamilyOptions::default()
        };
        let fams = crate::interrupt::raising(py, |c| turns.families_with(&options, Some(c)))?
            .map_err(to_py)?;
        let out = PyList::empty(py);
        for f in &fams {
            out.append(family_dict(py, f)?)?;
        }
        Ok(out)
    }

    #[doc = stub_doc!("Bicycle.steer_torque_map")]
    fn steer_torque_map<'py>(
        &self,
        py: Python<'py>,
        speeds: &Bound<'py, PyAny>,
        radii: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (speeds, radii) = (
            args::numbers(speeds, "speeds")?,
            args::numbers(radii, "radii")?,
        );
        let turns = SteadyTurns::new(self.parameters_ref()).map_err(to_py)?;
        let map = if speeds.len().saturating_mul(radii.len()) <= INLINE_TURNS {
            py.detach(|| turns.torque_map(&speeds, &radii))
        } else {
            crate::interrupt::raising(py, |c| turns.torque_map_with(&speeds, &radii, Some(c)))?
        }
        .map_err(to_py)?;
        let (n, m) = (speeds.len(), radii.len());
        let grid = |g: fn(&SteadyTurn) -> f64| {
            Array2::from_shape_fn((n, m), |(i, j)| {
                map.turns[i][j].as_ref().map(g).unwrap_or(f64::NAN)
            })
        };
        let d = PyDict::new(py);
        d.set_item(
            "speeds",
            Array1::from_vec(map.speeds.clone()).into_pyarray(py),
        )?;
        d.set_item(
            "radii",
            Array1::from_vec(map.radii.clone()).into_pyarray(py),
        )?;
        d.set_item("lean", grid(|t| t.lean).into_pyarray(py))?;
        d.set_item("steer", grid(|t| t.steer).into_pyarray(py))?;
        d.set_item("steer_torque", grid(|t| t.steer_torque).into_pyarray(py))?;
        let flags = |g: fn(&Option<SteadyTurn>) -> bool| {
            Array2::from_shape_fn((n, m), |(i, j)| g(&map.turns[i][j]))
        };
        d.set_item("found", flags(|t| t.is_some()).into_pyarray(py))?;
        d.set_item(
            "stable",
            flags(|t| t.as_ref().is_some_and(|t| t.stable)).into_pyarray(py),
        )?;
        Ok(d)
    }
}
