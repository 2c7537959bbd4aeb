//! `Bicycle.steady_turn`, `Bicycle.circular_families`, `Bicycle.steer_torque_map`: the
//! hands-free steady circular motions of bike-core's `steady` module as dicts of numpy
//! arrays.

use crate::bicycle::Bicycle;
use crate::errors::to_py;
use bike_core::steady::{Family, FamilyOptions, HandlebarSide, SteadyTurn, SteadyTurns};
use numpy::ndarray::{Array1, Array2};
use numpy::{Complex64, IntoPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn side(handlebar: Option<&str>) -> PyResult<Option<HandlebarSide>> {
    match handlebar {
        None => Ok(None),
        Some("forward") => Ok(Some(HandlebarSide::Forward)),
        Some("reversed") => Ok(Some(HandlebarSide::Reversed)),
        Some(other) => Err(crate::errors::InputError::new_err(format!(
            "handlebar must be 'forward' or 'reversed', got {other:?}"
        ))),
    }
}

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

fn family_dict<'py>(py: Python<'py>, f: &Family) -> PyResult<Bound<'py, PyDict>> {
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
    /// The hands-free steady turn whose rear wheel centre runs on a circle of ``radius`` (m,
    /// positive for a turn to the right).
    #[pyo3(signature = (radius=None, lean_guess=None, steer_guess=None, handlebar=None,
                        zero_gravity=false, speed=1.0))]
    #[allow(clippy::too_many_arguments)]
    fn steady_turn<'py>(
        &self,
        py: Python<'py>,
        radius: Option<f64>,
        lean_guess: Option<f64>,
        steer_guess: Option<f64>,
        handlebar: Option<&str>,
        zero_gravity: bool,
        speed: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let side = side(handlebar)?;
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

    /// Every family of hands-free steady turns (Basu-Mandal et al. 2007), one of each mirror
    /// pair, found by a scan of the lean-steer torus and continuation.
    #[pyo3(signature = (max_step=0.01, min_points=500))]
    fn circular_families<'py>(
        &self,
        py: Python<'py>,
        max_step: f64,
        min_points: usize,
    ) -> PyResult<Bound<'py, PyList>> {
        let turns = SteadyTurns::new(self.parameters_ref()).map_err(to_py)?;
        let options = FamilyOptions {
            max_step,
            min_points,
            max_points: FamilyOptions::default().max_points.max(min_points),
            ..FamilyOptions::default()
        };
        let fams = py.detach(|| turns.families(&options)).map_err(to_py)?;
        let out = PyList::empty(py);
        for f in &fams {
            out.append(family_dict(py, f)?)?;
        }
        Ok(out)
    }

    /// Rider-held steady turns: at each rear contact speed (m/s) and rear wheel centre radius
    /// (m, positive right), the turn balanced in lean with the steer held, and the steer torque
    /// (N m) that holds it.
    fn steer_torque_map<'py>(
        &self,
        py: Python<'py>,
        speeds: Vec<f64>,
        radii: Vec<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let turns = SteadyTurns::new(self.parameters_ref()).map_err(to_py)?;
        let map = py
            .detach(|| turns.torque_map(&speeds, &radii))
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
