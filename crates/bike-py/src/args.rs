//! Arguments as numpy users pass them: any array-like of numbers (lists, tuples, arrays of
//! any numeric dtype) converted to float64, with shapes checked. Every mistake is an
//! `InputError` whose message names the argument and what was passed.

use crate::errors::InputError;
use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, PyArrayLike1, PyArrayLike2, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// An `InputError` with `message`.
pub fn bad(message: impl Into<String>) -> PyErr {
    InputError::new_err(message.into())
}

/// A shape as numpy prints it: `(2, 8)`, `(3,)`.
pub fn shape(dims: &[usize]) -> String {
    match dims {
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = dims.iter().map(usize::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// What a caller passed, for a message: an array's shape, or the value's type.
pub fn describe(obj: &Bound<'_, PyAny>) -> String {
    if let Ok(a) = obj.cast::<numpy::PyUntypedArray>() {
        return format!("an array of shape {}", shape(a.shape()));
    }
    match obj.get_type().name() {
        Ok(name) => format!("a {name}"),
        Err(_) => "an object".into(),
    }
}

/// The first non-finite entry of `values`, named `arg[i]`.
fn finite(arg: &str, values: impl IntoIterator<Item = f64>) -> PyResult<()> {
    match values.into_iter().enumerate().find(|(_, x)| !x.is_finite()) {
        Some((i, x)) => Err(bad(format!("`{arg}[{i}]` must be finite, got {x}"))),
        None => Ok(()),
    }
}

/// A finite float argument.
pub fn finite_float(arg: &str, x: f64) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(bad(format!("`{arg}` must be a finite number, got {x}")))
    }
}

/// A count (an integer argument that must not be negative).
pub fn count(arg: &str, n: i64) -> PyResult<usize> {
    usize::try_from(n).map_err(|_| bad(format!("`{arg}` must not be negative, got {n}")))
}

/// `N` finite numbers from any 1-D array-like (list, tuple, numpy array of any dtype).
pub fn vector<const N: usize>(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<[f64; N]> {
    let a: PyArrayLike1<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        bad(format!(
            "`{arg}` must be a sequence of {N} numbers (shape ({N},)), got {}",
            describe(obj)
        ))
    })?;
    let v = a.as_array();
    if v.len() != N {
        return Err(bad(format!(
            "`{arg}` must have shape ({N},), got ({},)",
            v.len()
        )));
    }
    finite(arg, v.iter().copied())?;
    Ok(std::array::from_fn(|i| v[i]))
}

/// Numbers from a float or any 1-D array-like (a float64 array is read as it lies in
/// memory); `finite` is not checked here.
pub fn numbers(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<Vec<f64>> {
    if let Ok(v) = obj.extract::<f64>() {
        return Ok(vec![v]);
    }
    let a: PyArrayLike1<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        bad(format!(
            "`{arg}` must be a number or a 1-D sequence of numbers, got {}",
            describe(obj)
        ))
    })?;
    Ok(a.as_array().to_vec())
}

/// An `(n, cols)` array-like of numbers, as a numpy array (a view where it is one of
/// doubles already), its shape checked but not its numbers.
fn table<'py>(
    obj: &Bound<'py, PyAny>,
    arg: &str,
    cols: usize,
) -> PyResult<PyArrayLike2<'py, f64, AllowTypeChange>> {
    let a: PyArrayLike2<'py, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        bad(format!(
            "`{arg}` must be a 2-D array of numbers of shape (n, {cols}), got {}",
            describe(obj)
        ))
    })?;
    if a.as_array().ncols() != cols {
        return Err(bad(format!(
            "`{arg}` must have shape (n, {cols}), got {}",
            shape(a.as_array().shape())
        )));
    }
    Ok(a)
}

/// An `(n, cols)` array of finite numbers from any 2-D array-like.
pub fn rows(obj: &Bound<'_, PyAny>, arg: &str, cols: usize) -> PyResult<Array2<f64>> {
    let a = table(obj, arg, cols)?;
    let m = a.as_array();
    finite(arg, m.iter().copied())?;
    Ok(m.to_owned())
}

/// [`rows`] copied into `out` (cleared first, its capacity kept: a buffer reused from call
/// to call allocates nothing): the number of rows.
pub fn rows_into(
    obj: &Bound<'_, PyAny>,
    arg: &str,
    cols: usize,
    out: &mut Vec<f64>,
) -> PyResult<usize> {
    let a = table(obj, arg, cols)?;
    let m = a.as_array();
    out.clear();
    match m.as_slice() {
        Some(contiguous) => out.extend_from_slice(contiguous),
        None => out.extend(m.iter().copied()),
    }
    finite(arg, out.iter().copied())?;
    Ok(m.nrows())
}

/// Whether `obj` is a 2-D array-like of numbers with `cols` columns (finite or not).
pub fn table_shaped(obj: &Bound<'_, PyAny>, cols: usize) -> bool {
    obj.extract::<PyArrayLike2<'_, f64, AllowTypeChange>>()
        .is_ok_and(|a| a.as_array().ncols() == cols)
}

/// A choice bike-core names (`handlebar="forward"`), by its name; a `ValueError` naming the
/// argument and the choices otherwise.
pub fn named<T: bike_core::Named>(arg: &str, value: &str) -> PyResult<T> {
    T::from_name(value).map_err(|_| {
        let names: Vec<String> = T::names().iter().map(|n| format!("'{n}'")).collect();
        bad(format!(
            "`{arg}` must be one of {}, got {value:?}",
            names.join(", ")
        ))
    })
}

/// A real-number argument named `name`: a float, an int, a numpy scalar (anything with
/// `__float__`), else an [`InputError`] naming the argument and what it got. pyo3's own
/// extraction raises a `TypeError` that does not name it (only a note does).
pub fn real_named(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    obj.extract::<f64>().map_err(|_| {
        let shown = obj
            .repr()
            .map(|r| r.to_string())
            .unwrap_or_default()
            .chars()
            .take(40)
            .collect::<String>();
        bad(format!(
            "`{name}` must be a real number, got {} {shown}",
            describe(obj)
        ))
    })
}

/// One extractor per argument name, for `#[pyo3(from_py_with = args::real::NAME)]`.
macro_rules! extractors {
    ($module:ident, $out:ty, $body:expr, [$($name:ident),* $(,)?]) => {
        #[allow(non_snake_case)]
        pub mod $module {
            use pyo3::prelude::*;
            $(
                #[doc = concat!("The argument `", stringify!($name), "`.")]
                pub fn $name(obj: &Bound<'_, PyAny>) -> PyResult<$out> {
                    $body(obj, stringify!($name))
                }
            )*
        }
    };
}

/// [`real_named`], or `None` for `None`.
pub fn optional_real_named(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<f64>> {
    if obj.is_none() {
        Ok(None)
    } else {
        real_named(obj, name).map(Some)
    }
}

extractors!(
    real,
    f64,
    super::real_named,
    [
        atol,
        cruise_gain,
        cruise_max_torque,
        cruise_speed,
        duration,
        hold_push,
        lam,
        lean,
        lean_rate,
        length,
        max_drive_torque,
        max_step,
        max_value,
        rR,
        rate,
        rtol,
        settle_time,
        shift,
        speed,
        start_lean,
        start_speed,
        steer,
        steer_rate,
        step,
        tolerance
    ]
);
extractors!(
    optional_real,
    Option<f64>,
    super::optional_real_named,
    [
        cruise_speed,
        effort_weight,
        lean_guess,
        max_drive_torque,
        max_lean,
        max_steer_torque,
        radius,
        speed,
        steer_guess,
        time_weight,
        tracking_weight,
        v
    ]
);
