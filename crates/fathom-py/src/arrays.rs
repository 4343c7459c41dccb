//! Arrays in and out: a state, command or current given as one row `(n,)` or many `(N, n)`.

use std::borrow::Cow;

use numpy::ndarray::{Array1, Array2};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::value_error;

/// A float array of rows of `width` values, row-major.
pub struct Rows<'a> {
    /// The values, row after row.
    pub data: Cow<'a, [f64]>,
    /// How many rows.
    pub count: usize,
    /// `true` when it was given as one row `(width,)`.
    pub single: bool,
}

/// Call `f` with `obj` (anything numpy turns into a float array) as [`Rows`] of `width`:
/// shape `(width,)` or `(N, width)`, else a `ValueError` naming `what`, its expected
/// shape and the shape given.
pub fn with_rows<R>(
    obj: &Bound<'_, PyAny>,
    what: &str,
    width: usize,
    f: impl FnOnce(Rows<'_>) -> PyResult<R>,
) -> PyResult<R> {
    let array: PyArrayLikeDyn<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        value_error(format!(
            "{what} must be an array of numbers of shape ({width},) or (N, {width})"
        ))
    })?;
    let shape = array.shape().to_vec();
    let (count, single) = match shape.as_slice() {
        [w] if *w == width => (1, true),
        [n, w] if *w == width => (*n, false),
        _ => {
            return Err(value_error(format!(
                "{what} must have shape ({width},) or (N, {width}), got {shape:?}"
            )));
        }
    };
    let view = array.as_array();
    let data = match view.as_slice() {
        Some(s) => Cow::Borrowed(s),
        None => Cow::Owned(view.iter().copied().collect()),
    };
    f(Rows {
        data,
        count,
        single,
    })
}

/// `data` (`count` rows of `width`) as a numpy array: `(width,)` when `single`, else
/// `(count, width)`.
pub fn to_numpy(
    py: Python<'_>,
    data: Vec<f64>,
    count: usize,
    width: usize,
    single: bool,
) -> PyResult<Py<PyAny>> {
    if single {
        return Ok(Array1::from_vec(data).into_pyarray(py).into_any().unbind());
    }
    let a = Array2::from_shape_vec((count, width), data)
        .map_err(|e| value_error(format!("internal shape error: {e}")))?;
    Ok(a.into_pyarray(py).into_any().unbind())
}

/// A matrix (nalgebra, column-major) as a 2-D numpy array.
pub fn matrix<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    py: Python<'_>,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> Py<PyAny> {
    let a = Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]);
    a.into_pyarray(py).into_any().unbind()
}

/// A vector as a 1-D numpy array.
pub fn vector(py: Python<'_>, v: &[f64]) -> Py<PyAny> {
    Array1::from_vec(v.to_vec())
        .into_pyarray(py)
        .into_any()
        .unbind()
}
