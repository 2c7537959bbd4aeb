//! Nonlinear model methods of `Bicycle` and the coordinate conversions.

use crate::args;
use crate::bicycle::Bicycle;
use crate::errors::to_py;
use bike_core::coordinates::{from_basu_mandal, from_moore, map_motion, to_basu_mandal, to_moore};
use bike_core::kinematics::coordinate::*;
use bike_core::{Formulation, FullState, Handlebar, NonlinearModel, ReducedState, Torques};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicBool, Ordering};

/// A formulation argument: `newton-euler` (or `newton_euler`), `lagrange` or `kane`.
/// An unknown name is reported as the user typed it.
fn method(name: &str) -> PyResult<Formulation> {
    use bike_core::Named;
    Formulation::from_name(&name.replace('_', "-")).or_else(|_| args::named("method", name))
}

/// A handlebar argument: `forward` or `reversed`.
pub(crate) fn handlebar(name: &str) -> PyResult<Handlebar> {
    args::named("handlebar", name)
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
fn state_from(model: &NonlinearModel, obj: &Bound<'_, PyAny>) -> PyResult<FullState> {
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut r = ReducedState::default();
        let mut speed = None;
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                args::bad(format!(
                    "state keys must be strings, got {}",
                    args::describe(&k)
                ))
            })?;
            let value: f64 = v.extract().map_err(|_| {
                args::bad(format!(
                    "`{key}` must be a number, got {}",
                    args::describe(&v)
                ))
            })?;
            if key == "speed" {
                speed = Some(value);
                continue;
            }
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
                    return Err(args::bad(format!(
                        "unknown state quantity `{key}` (known: {}, speed)",
                        REDUCED_KEYS.join(", ")
                    )));
                }
            };
            *slot = value;
        }
        // `speed`, the forward speed of the rear contact (m/s), in place of the rear wheel
        // rate it fixes (negative when rolling forward).
        if let Some(v) = speed {
            if d.contains("rear_wheel_rate")? {
                return Err(args::bad(
                    "give `speed` or `rear_wheel_rate`, not both (one fixes the other)",
                ));
            }
            if !v.is_finite() {
                return Err(to_py(bike_core::InputError::InvalidSpeed { speed: v }));
            }
            r.rear_wheel_rate = ReducedState::rolling(v, model.parameters().rR).rear_wheel_rate;
        }
        return model.state(&r).map_err(to_py);
    }
    if let Ok((q, u)) = obj.extract::<(Bound<'_, PyAny>, Bound<'_, PyAny>)>() {
        let s = FullState {
            q: args::vector(&q, "q")?,
            u: args::vector(&u, "u")?,
        };
        model.check_state(&s).map_err(to_py)?;
        return Ok(s);
    }
    Err(args::bad(format!(
        "`state` must be a dict of independent quantities or a (q, u) pair of 8-vectors, got {}",
        args::describe(obj)
    )))
}

/// Torques `(T_phi, T_delta)` or `(T_phi, T_delta, T_d)` (N m: lean, steer, drive) from two
/// or three numbers; none are zero torques.
fn torques_from(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Torques> {
    match obj {
        None => Ok(Torques::default()),
        Some(o) if o.is_none() => Ok(Torques::default()),
        Some(o) => match args::numbers(o, "torques").map(|v| v.len()) {
            Ok(3) => {
                let [lean, steer, drive] = args::vector::<3>(o, "torques")?;
                Ok(Torques { lean, steer, drive })
            }
            // Both lengths are accepted: say so where the length is what is wrong.
            Ok(n) if n != 2 => Err(args::bad(format!(
                "`torques` must have shape (2,) (lean, steer) or (3,) (lean, steer, drive), \
                 got ({n},)"
            ))),
            _ => {
                let [lean, steer] = args::vector::<2>(o, "torques")?;
                Ok(Torques {
                    lean,
                    steer,
                    drive: 0.0,
                })
            }
        },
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

/// The most numbers each buffer of [`BATCH_SCRATCH`] keeps between calls (8 MB).
const BATCH_KEEP: usize = 1 << 20;

thread_local! {
    /// The copies of `q`, `u` and a torque table that [`Bicycle::accelerations_batch`]
    /// reads while the GIL is released, kept between calls on this thread.
    static BATCH_SCRATCH: std::cell::RefCell<(Vec<f64>, Vec<f64>, Vec<f64>)> =
        const { std::cell::RefCell::new((Vec::new(), Vec::new(), Vec::new())) };
}

#[pymethods]
impl Bicycle {
    #[doc = stub_doc!("Bicycle.pitch")]
    fn pitch(
        &self,
        #[pyo3(from_py_with = args::real::lean)] lean: f64,
        #[pyo3(from_py_with = args::real::steer)] steer: f64,
    ) -> PyResult<f64> {
        self.nonlinear()?.pitch(lean, steer).map_err(to_py)
    }

    #[doc = stub_doc!("Bicycle.state")]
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

    #[doc = stub_doc!("Bicycle.accelerations")]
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

    #[doc = stub_doc!("Bicycle.accelerations_batch")]
    #[pyo3(signature = (q, u, torques=None, method="kane"))]
    fn accelerations_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
        torques: Option<&Bound<'py, PyAny>>,
        method: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let model = self.nonlinear()?;
        let method = self::method(method)?;
        // The inputs are copied (the GIL is released while they are read) into buffers kept
        // from call to call on this thread, and the accelerations written straight into the
        // array returned: one fresh allocation per call, not five (the fresh pages of a
        // batch of 10,000 states cost it about a third of its time in page faults).
        BATCH_SCRATCH.with_borrow_mut(|scratch| {
            let (qs, us, ts) = (&mut scratch.0, &mut scratch.1, &mut scratch.2);
            let n = args::rows_into(q, "q", 8, qs)?;
            let rows = args::rows_into(u, "u", 8, us)?;
            if rows != n {
                return Err(args::bad(format!(
                    "`q` and `u` must have the same number of rows, got shapes ({n}, 8) and ({rows}, 8)"
                )));
            }
            // A table of torques per state: (n, 3) with the drive, or (n, 2).
            let table = torques
                .filter(|t| !t.is_none())
                .and_then(|t| Some((t, [3, 2].into_iter().find(|&c| args::table_shaped(t, c))?)));
            let per_state = match table {
                Some((t, cols)) => {
                    let rows = args::rows_into(t, "torques", cols, ts)?;
                    if rows != n {
                        return Err(args::bad(format!(
                            "`torques` must be one pair (or triple) or have shape ({n}, 2) or \
                             ({n}, 3), got ({rows}, {cols})"
                        )));
                    }
                    Some(cols)
                }
                None => None,
            };
            let fixed = match per_state {
                Some(_) => Torques::default(),
                None => torques_from(torques)?,
            };
            let torque = |i: usize| match per_state {
                Some(cols) => Torques {
                    lean: ts[i * cols],
                    steer: ts[i * cols + 1],
                    drive: if cols == 3 { ts[i * cols + 2] } else { 0.0 },
                },
                None => fixed,
            };
            let evaluate = |cancel: Option<&AtomicBool>| {
                let mut out = Array2::<f64>::zeros((n, 8));
                for (i, mut row) in out.rows_mut().into_iter().enumerate() {
                    if i % 1024 == 0 && cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                        return Err((i, bike_core::BikeError::Interrupted));
                    }
                    let state = FullState {
                        q: std::array::from_fn(|k| qs[8 * i + k]),
                        u: std::array::from_fn(|k| us[8 * i + k]),
                    };
                    let udot = model.udot(&state, torque(i), method).map_err(|e| (i, e))?;
                    for (o, a) in row.iter_mut().zip(udot) {
                        *o = a;
                    }
                }
                Ok(out)
            };
            // Short batches run in place; long ones where Ctrl-C can stop them.
            let udot = if n <= 100_000 {
                py.detach(|| evaluate(None))
            } else {
                crate::interrupt::raising(py, |c| evaluate(Some(c)))?
            };
            let udot = udot.map_err(|(i, e)| {
                let err = to_py(e);
                let message = format!("state {i}: {}", err.value(py));
                let err_type = err.get_type(py);
                PyErr::from_type(err_type, message)
            })?;
            // Keep what a batch of up to 131,072 states needs, no more.
            for buffer in [qs, us, ts] {
                if buffer.capacity() > BATCH_KEEP {
                    *buffer = Vec::new();
                }
            }
            Ok(udot.into_pyarray(py))
        })
    }
    #[doc = stub_doc!("Bicycle.contact_forces")]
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

    #[doc = stub_doc!("Bicycle.energy")]
    fn energy(&self, state: &Bound<'_, PyAny>) -> PyResult<f64> {
        let model = self.nonlinear()?;
        let s = state_from(model, state)?;
        Ok(model.energy(&s))
    }

    #[doc = stub_doc!("Bicycle.linearize")]
    #[pyo3(signature = (speed=None, handlebar="forward", method="newton-euler", *, v=None))]
    fn linearize<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::optional_real::speed)] speed: Option<f64>,
        handlebar: &str,
        method: &str,
        #[pyo3(from_py_with = args::optional_real::v)] v: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let v = crate::bicycle::speed_arg(py, speed, v)?;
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

/// An optional vector argument; zeros when not given.
fn vector_or<const N: usize>(obj: Option<&Bound<'_, PyAny>>, arg: &str) -> PyResult<[f64; N]> {
    match obj {
        Some(o) if !o.is_none() => args::vector(o, arg),
        _ => Ok([0.0; N]),
    }
}

/// The head angle `lam` and, for Basu-Mandal's coordinates, the rear wheel radius `rR`
/// of a conversion, checked as a parameter set checks them.
fn conversion_parameters(lam: f64, rr: Option<f64>) -> PyResult<()> {
    args::finite_float("lam", lam)?;
    if lam.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(args::bad(format!(
            "`lam` must be in (-pi/2, pi/2) rad, got {lam}"
        )));
    }
    if let Some(r) = rr {
        if args::finite_float("rR", r)? <= 0.0 {
            return Err(args::bad(format!("`rR` must be positive, got {r}")));
        }
    }
    Ok(())
}

/// `(q, u, udot)` of a conversion in our 8 coordinates (rates and accelerations optional).
fn motion8(
    q: &Bound<'_, PyAny>,
    u: Option<&Bound<'_, PyAny>>,
    udot: Option<&Bound<'_, PyAny>>,
) -> PyResult<([f64; 8], [f64; 8], [f64; 8])> {
    Ok((
        args::vector(q, "q")?,
        vector_or(u, "u")?,
        vector_or(udot, "udot")?,
    ))
}

fn out<'py, const M: usize>(py: Python<'py>, r: ([f64; M], [f64; M], [f64; M])) -> Motion8<'py> {
    (
        Array1::from_iter(r.0).into_pyarray(py),
        Array1::from_iter(r.1).into_pyarray(py),
        Array1::from_iter(r.2).into_pyarray(py),
    )
}

#[doc = stub_doc!("from_basu_mandal")]
#[pyfunction(name = "from_basu_mandal")]
#[pyo3(signature = (q, qdot=None, qddot=None, *, lam, rR))]
#[allow(non_snake_case)]
pub fn from_basu_mandal_motion<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    qdot: Option<&Bound<'py, PyAny>>,
    qddot: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = args::real::lam)] lam: f64,
    #[pyo3(from_py_with = args::real::rR)] rR: f64,
) -> PyResult<Motion8<'py>> {
    conversion_parameters(lam, Some(rR))?;
    let (q, qd, qdd) = (
        args::vector::<9>(q, "q")?,
        vector_or::<9>(qdot, "qdot")?,
        vector_or::<9>(qddot, "qddot")?,
    );
    Ok(out(
        py,
        map_motion(|b| from_basu_mandal(b, lam, rR), &q, &qd, &qdd),
    ))
}

#[doc = stub_doc!("to_basu_mandal")]
#[pyfunction(name = "to_basu_mandal")]
#[pyo3(signature = (q, u=None, udot=None, *, lam, rR))]
#[allow(non_snake_case)]
pub fn to_basu_mandal_motion<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    u: Option<&Bound<'py, PyAny>>,
    udot: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = args::real::lam)] lam: f64,
    #[pyo3(from_py_with = args::real::rR)] rR: f64,
) -> PyResult<Motion8<'py>> {
    conversion_parameters(lam, Some(rR))?;
    let (q, u, a) = motion8(q, u, udot)?;
    Ok(out(
        py,
        map_motion(|x| to_basu_mandal(x, lam, rR), &q, &u, &a),
    ))
}

#[doc = stub_doc!("from_moore")]
#[pyfunction(name = "from_moore")]
#[pyo3(signature = (q, u=None, udot=None, *, lam))]
pub fn from_moore_motion<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    u: Option<&Bound<'py, PyAny>>,
    udot: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = args::real::lam)] lam: f64,
) -> PyResult<Motion8<'py>> {
    conversion_parameters(lam, None)?;
    let (q, u, a) = motion8(q, u, udot)?;
    Ok(out(py, map_motion(|x| from_moore(x, lam), &q, &u, &a)))
}

#[doc = stub_doc!("to_moore")]
#[pyfunction(name = "to_moore")]
#[pyo3(signature = (q, u=None, udot=None, *, lam))]
pub fn to_moore_motion<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    u: Option<&Bound<'py, PyAny>>,
    udot: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = args::real::lam)] lam: f64,
) -> PyResult<Motion8<'py>> {
    conversion_parameters(lam, None)?;
    let (q, u, a) = motion8(q, u, udot)?;
    Ok(out(py, map_motion(|x| to_moore(x, lam), &q, &u, &a)))
}
