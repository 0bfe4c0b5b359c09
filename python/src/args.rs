//! Reading Python arguments into `f64` buffers, with `ValueError`s that name the argument.

use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `name: …` as a ValueError.
pub fn value_error(name: &str, what: String) -> PyErr {
    PyValueError::new_err(format!("{name}: {what}"))
}

fn type_name(a: &Bound<'_, PyAny>) -> String {
    a.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// Read `a` (a float64 numpy array, or any sequence of numbers) of length `n` into `out`.
pub fn vector(name: &str, a: &Bound<'_, PyAny>, n: usize, out: &mut Vec<f64>) -> PyResult<()> {
    out.clear();
    // A contiguous float64 array is copied as it is (`to_vec` does without the borrow
    // tracking of `readonly`, which costs more than copying a state vector).
    if let Ok(arr) = a.cast::<PyArray1<f64>>()
        && let Ok(v) = arr.to_vec()
    {
        *out = v;
    } else {
        match a.extract::<Vec<f64>>() {
            Ok(v) => *out = v,
            Err(_) => {
                return Err(value_error(
                    name,
                    format!(
                        "expected a sequence of {n} floats, got an object of type {}",
                        type_name(a)
                    ),
                ));
            }
        }
    }
    if out.len() != n {
        return Err(value_error(
            name,
            format!("expected {n} values, got {}", out.len()),
        ));
    }
    Ok(())
}

/// A float argument.
pub fn scalar(name: &str, a: &Bound<'_, PyAny>) -> PyResult<f64> {
    a.extract::<f64>().map_err(|_| {
        value_error(
            name,
            format!("expected a float, got an object of type {}", type_name(a)),
        )
    })
}

/// A batch argument: a float64 numpy array of shape `(k, n)` (`step` 1) or `(n,)` shared by
/// every row (`step` 0). Returns the values row-major and the step.
pub fn rows(name: &str, a: &Bound<'_, PyAny>, k: usize, n: usize) -> PyResult<(Vec<f64>, usize)> {
    let want = || format!("expected a float64 array of shape ({k}, {n}) or ({n},)");
    let arr = a
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| value_error(name, want()))?;
    let step = match *arr.shape() {
        [m] if m == n => 0,
        [m, c] if m == k && c == n => 1,
        _ => return Err(value_error(name, want())),
    };
    Ok((arr.to_vec()?, step))
}
