//! Nonlinear model methods of `Bicycle` and the coordinate conversions.

use crate::bicycle::Bicycle;
use crate::errors::to_py;
use bike_core::coordinates::{from_basu_mandal, from_moore, map_motion, to_basu_mandal, to_moore};
use bike_core::kinematics::coordinate::*;
use bike_core::{Handlebar, Method, NonlinearModel, ReducedState, State, Torques};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

fn method(name: &str) -> PyResult<Method> {
    match name {
        "newton-euler" | "newton_euler" => Ok(Method::NewtonEuler),
        "lagrange" => Ok(Method::Lagrange),
        "kane" => Ok(Method::Kane),
        _ => Err(PyValueError::new_err(format!(
            "method must be 'newton-euler', 'lagrange' or 'kane', got {name:?}"
        ))),
    }
}

fn handlebar(name: &str) -> PyResult<Handlebar> {
    match name {
        "forward" => Ok(Handlebar::Forward),
        "reversed" => Ok(Handlebar::Reversed),
        _ => Err(PyValueError::new_err(format!(
            "handlebar must be 'forward' or 'reversed', got {name:?}"
        ))),
    }
}

fn array8(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; 8]> {
    let v: Vec<f64> = obj
        .extract()
        .map_err(|_| PyTypeError::new_err(format!("{what} must be a sequence of 8 floats")))?;
    v.try_into()
        .map_err(|_| PyValueError::new_err(format!("{what} must have 8 entries")))
}

fn array9(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; 9]> {
    let v: Vec<f64> = obj
        .extract()
        .map_err(|_| PyTypeError::new_err(format!("{what} must be a sequence of 9 floats")))?;
    v.try_into()
        .map_err(|_| PyValueError::new_err(format!("{what} must have 9 entries")))
}

const REDUCED_KEYS: [&str; 10] = [
    "x",
    "y",
    "yaw",
    "lean",
    "steer",
    "rear_wheel",
    "front_wheel",
    "lean_rate",
    "steer_rate",
    "rear_wheel_rate",
];

/// A state from a dict of independent quantities (completed by the model) or a `(q, u)` pair.
fn state_from(model: &NonlinearModel, obj: &Bound<'_, PyAny>) -> PyResult<State> {
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut r = ReducedState::default();
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            let value: f64 = v
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("state[{key:?}] must be a float")))?;
            let slot = match key.as_str() {
                "x" => &mut r.x,
                "y" => &mut r.y,
                "yaw" => &mut r.yaw,
                "lean" => &mut r.lean,
                "steer" => &mut r.steer,
                "rear_wheel" => &mut r.rear_wheel,
                "front_wheel" => &mut r.front_wheel,
                "lean_rate" => &mut r.lean_rate,
                "steer_rate" => &mut r.steer_rate,
                "rear_wheel_rate" => &mut r.rear_wheel_rate,
                _ => {
                    return Err(PyValueError::new_err(format!(
                        "unknown state key {key:?} (known: {})",
                        REDUCED_KEYS.join(", ")
                    )));
                }
            };
            *slot = value;
        }
        return model.state(&r).map_err(to_py);
    }
    if let Ok(t) = obj.cast::<PyTuple>() {
        if t.len() == 2 {
            let s = State {
                q: array8(&t.get_item(0)?, "q")?,
                u: array8(&t.get_item(1)?, "u")?,
            };
            model.check_state(&s).map_err(to_py)?;
            return Ok(s);
        }
    }
    Err(PyTypeError::new_err(
        "state must be a dict of independent quantities or a (q, u) tuple of 8-vectors",
    ))
}

fn torques_from(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Torques> {
    match obj {
        None => Ok(Torques::default()),
        Some(o) => {
            let (lean, steer): (f64, f64) = o.extract().map_err(|_| {
                PyTypeError::new_err("torques must be a pair (T_phi, T_delta) in N m")
            })?;
            Ok(Torques { lean, steer })
        }
    }
}

fn vec8<'py>(py: Python<'py>, v: [f64; 8]) -> Bound<'py, PyArray1<f64>> {
    Array1::from_iter(v).into_pyarray(py)
}

fn matrix<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &bike_core::nalgebra::SMatrix<f64, R, C>,
) -> Bound<'py, numpy::PyArray2<f64>> {
    Array2::from_shape_fn((R, C), |(i, j)| m[(i, j)]).into_pyarray(py)
}

#[pymethods]
impl Bicycle {
    /// Pitch (rad) that puts the front wheel on the ground at ``lean``, ``steer`` (rad).
    fn pitch(&self, lean: f64, steer: f64) -> PyResult<f64> {
        self.nonlinear()?.pitch(lean, steer).map_err(to_py)
    }

    /// Complete a state from independent quantities (``lean, steer, lean_rate, steer_rate,
    /// rear_wheel_rate, yaw, x, y, rear_wheel, front_wheel``): returns ``(q, u)``.
    #[pyo3(signature = (**quantities))]
    fn state<'py>(
        &self,
        py: Python<'py>,
        quantities: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<StatePair<'py>> {
        let empty = PyDict::new(py);
        let d = quantities.unwrap_or(&empty);
        let s = state_from(self.nonlinear()?, d.as_any())?;
        Ok((vec8(py, s.q), vec8(py, s.u)))
    }

    /// Accelerations of the nonlinear model (``method`` ``"newton-euler"``, ``"lagrange"`` or
    /// ``"kane"``).
    #[pyo3(signature = (state, torques=None, method="newton-euler"))]
    fn accelerations<'py>(
        &self,
        py: Python<'py>,
        state: &Bound<'py, PyAny>,
        torques: Option<&Bound<'py, PyAny>>,
        method: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = self.nonlinear()?;
        let s = state_from(model, state)?;
        let tau = torques_from(torques)?;
        let a = model
            .accelerations(&s, tau, self::method(method)?)
            .map_err(to_py)?;
        let d = PyDict::new(py);
        d.set_item("q", vec8(py, s.q))?;
        d.set_item("u", vec8(py, s.u))?;
        d.set_item("udot", vec8(py, a.udot))?;
        d.set_item("pitch", s.q[PITCH])?;
        d.set_item("lean_acceleration", a.udot[LEAN])?;
        d.set_item("steer_acceleration", a.udot[STEER])?;
        d.set_item("rear_wheel_acceleration", a.udot[REAR_WHEEL])?;
        d.set_item("yaw_rate", s.u[YAW])?;
        d.set_item("pitch_rate", s.u[PITCH])?;
        d.set_item("front_wheel_rate", s.u[FRONT_WHEEL])?;
        d.set_item("energy", model.energy(&s))?;
        if let Some(f) = a.contact_forces {
            let c = PyDict::new(py);
            c.set_item("rear", Array1::from_iter(f.rear).into_pyarray(py))?;
            c.set_item("front", Array1::from_iter(f.front).into_pyarray(py))?;
            d.set_item("contact_forces", c)?;
        }
        Ok(d)
    }

    /// Accelerations ``udot`` (shape (n, 8)) at ``n`` consistent states at once.
    #[pyo3(signature = (q, u, torques=None, method="kane"))]
    fn accelerations_batch<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray2<'py, f64>,
        u: PyReadonlyArray2<'py, f64>,
        torques: Option<&Bound<'py, PyAny>>,
        method: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let model = self.nonlinear()?;
        let method = self::method(method)?;
        let (q, u) = (q.as_array(), u.as_array());
        if q.ncols() != 8 || u.ncols() != 8 || q.nrows() != u.nrows() {
            return Err(PyValueError::new_err(format!(
                "q and u must both have shape (n, 8), got {:?} and {:?}",
                q.shape(),
                u.shape()
            )));
        }
        let n = q.nrows();
        let tau: Vec<Torques> = match torques {
            Some(t) if t.hasattr("ndim")? && t.getattr("ndim")?.extract::<usize>()? == 2 => {
                let t: PyReadonlyArray2<'py, f64> = t.extract()?;
                let t = t.as_array();
                if t.shape() != [n, 2] {
                    return Err(PyValueError::new_err(format!(
                        "torques must have shape ({n}, 2), got {:?}",
                        t.shape()
                    )));
                }
                t.rows()
                    .into_iter()
                    .map(|r| Torques {
                        lean: r[0],
                        steer: r[1],
                    })
                    .collect()
            }
            other => vec![torques_from(other)?; n],
        };
        let states: Vec<State> = (0..n)
            .map(|i| State {
                q: std::array::from_fn(|k| q[(i, k)]),
                u: std::array::from_fn(|k| u[(i, k)]),
            })
            .collect();
        let udot = py.detach(|| {
            states
                .iter()
                .zip(&tau)
                .enumerate()
                .map(|(i, (s, t))| model.udot(s, *t, method).map_err(|e| (i, e)))
                .collect::<Result<Vec<_>, _>>()
        });
        let udot = udot.map_err(|(i, e)| {
            let err = to_py(e);
            let message = format!("state {i}: {}", err.value(py));
            let err_type = err.get_type(py);
            PyErr::from_type(err_type, message)
        })?;
        Ok(Array2::from_shape_fn((n, 8), |(i, k)| udot[i][k]).into_pyarray(py))
    }
    /// Forces of the ground on the wheels (N, x forward, y right, z down): ``rear``, ``front``.
    #[pyo3(signature = (state, torques=None))]
    fn contact_forces<'py>(
        &self,
        py: Python<'py>,
        state: &Bound<'py, PyAny>,
        torques: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = self.nonlinear()?;
        let s = state_from(model, state)?;
        let f = model
            .contact_forces(&s, torques_from(torques)?)
            .map_err(to_py)?;
        let c = PyDict::new(py);
        c.set_item("rear", Array1::from_iter(f.rear).into_pyarray(py))?;
        c.set_item("front", Array1::from_iter(f.front).into_pyarray(py))?;
        Ok(c)
    }

    /// Total energy ``T + V`` (J), potential energy zero with the mass centres on the ground.
    fn energy(&self, state: &Bound<'_, PyAny>) -> PyResult<f64> {
        let model = self.nonlinear()?;
        let s = state_from(model, state)?;
        Ok(model.energy(&s))
    }

    /// Exact linearization about upright straight running: ``M, C1, K0, K2, A, B, pitch``.
    #[pyo3(signature = (v, handlebar="forward", method="newton-euler"))]
    fn linearize<'py>(
        &self,
        py: Python<'py>,
        v: f64,
        handlebar: &str,
        method: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let h = self::handlebar(handlebar)?;
        let m = self::method(method)?;
        let model = self.nonlinear()?.clone();
        let lin = py.detach(|| model.linearize(v, h, m)).map_err(to_py)?;
        let d = PyDict::new(py);
        d.set_item("M", matrix(py, &lin.matrices.m))?;
        d.set_item("C1", matrix(py, &lin.matrices.c1))?;
        d.set_item("K0", matrix(py, &lin.matrices.k0))?;
        d.set_item("K2", matrix(py, &lin.matrices.k2))?;
        d.set_item("A", matrix(py, &lin.a))?;
        d.set_item("B", matrix(py, &lin.b))?;
        d.set_item("pitch", lin.pitch)?;
        Ok(d)
    }
}

/// `(q, u)` as numpy arrays.
type StatePair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// `(q, u, udot)` as numpy arrays.
type Motion8<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

fn zeros_or<const N: usize>(
    obj: Option<&Bound<'_, PyAny>>,
    f: fn(&Bound<'_, PyAny>, &str) -> PyResult<[f64; N]>,
    what: &str,
) -> PyResult<[f64; N]> {
    match obj {
        Some(o) => f(o, what),
        None => Ok([0.0; N]),
    }
}

fn array8_or(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<[f64; 8]> {
    zeros_or(obj, array8, what)
}

fn array9_or(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<[f64; 9]> {
    zeros_or(obj, array9, what)
}

fn out<'py, const M: usize>(py: Python<'py>, r: ([f64; M], [f64; M], [f64; M])) -> Motion8<'py> {
    (
        Array1::from_iter(r.0).into_pyarray(py),
        Array1::from_iter(r.1).into_pyarray(py),
        Array1::from_iter(r.2).into_pyarray(py),
    )
}

/// Our ``(q, u, udot)`` (8 each) from Basu-Mandal et al.'s 9 coordinates and their derivatives.
#[pyfunction(name = "from_basu_mandal")]
#[pyo3(signature = (q, qdot=None, qddot=None, *, lam, rR))]
#[allow(non_snake_case)]
pub fn from_basu_mandal_motion<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    qdot: Option<&Bound<'py, PyAny>>,
    qddot: Option<&Bound<'py, PyAny>>,
    lam: f64,
    rR: f64,
) -> PyResult<Motion8<'py>> {
    let (q, qd, qdd) = (
        array9(q, "q")?,
        array9_or(qdot, "qdot")?,
        array9_or(qddot, "qddot")?,
    );
    Ok(out(
        py,
        map_motion(|b| from_basu_mandal(b, lam, rR), &q, &qd, &qdd),
    ))
}

/// Basu-Mandal et al.'s 9 coordinates, rates and accelerations from ours.
#[pyfunction(name = "to_basu_mandal")]
#[pyo3(signature = (q, u=None, udot=None, *, lam, rR))]
#[allow(non_snake_case)]
pub fn to_basu_mandal_motion<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    u: Option<&Bound<'py, PyAny>>,
    udot: Option<&Bound<'py, PyAny>>,
    lam: f64,
    rR: f64,
) -> PyResult<Motion8<'py>> {
    let (q, u, a) = (
        array8(q, "q")?,
        array8_or(u, "u")?,
        array8_or(udot, "udot")?,
    );
    Ok(out(
        py,
        map_motion(|x| to_basu_mandal(x, lam, rR), &q, &u, &a),
    ))
}

/// Ours from Moore's ``q1..q8`` (``q5 = pitch + lam``) and derivatives.
#[pyfunction(name = "from_moore")]
#[pyo3(signature = (q, u=None, udot=None, *, lam))]
pub fn from_moore_motion<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    u: Option<&Bound<'py, PyAny>>,
    udot: Option<&Bound<'py, PyAny>>,
    lam: f64,
) -> PyResult<Motion8<'py>> {
    let (q, u, a) = (
        array8(q, "q")?,
        array8_or(u, "u")?,
        array8_or(udot, "udot")?,
    );
    Ok(out(py, map_motion(|x| from_moore(x, lam), &q, &u, &a)))
}

/// Moore's ``q1..q8`` and derivatives from ours.
#[pyfunction(name = "to_moore")]
#[pyo3(signature = (q, u=None, udot=None, *, lam))]
pub fn to_moore_motion<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    u: Option<&Bound<'py, PyAny>>,
    udot: Option<&Bound<'py, PyAny>>,
    lam: f64,
) -> PyResult<Motion8<'py>> {
    let (q, u, a) = (
        array8(q, "q")?,
        array8_or(u, "u")?,
        array8_or(udot, "udot")?,
    );
    Ok(out(py, map_motion(|x| to_moore(x, lam), &q, &u, &a)))
}
