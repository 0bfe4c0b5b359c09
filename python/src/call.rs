//! `Rhs`: the `rhs(x, t, p)` / `rhs(x, t, r, p)` that `pydy_rs` returns, as one pyo3 object,
//! so the common call never runs Python code of ours.
//!
//! The fast path: the right number of arguments, `x`, `p` (and `r`) float64 numpy arrays and
//! `t` a float go straight to the compiled `rhs`: the interpreter's [`Model::rhs`], or the
//! native module's `rhs(t, x, r, p)` once `backend="native"` has built it. Anything else (`p`
//! a dict, `r` a function or a dict, sequences, another dtype, which the native module
//! refuses with a `ValueError`) calls the Python `checked(x, t, rp)` of `pydy_rs/_system.py`,
//! which parses as PyDy does. Both paths compute with the same compiled rhs on the same
//! numbers, so they agree bit for bit.

use crate::Model;
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::sync::OnceLock;

/// PyDy's rhs over a compiled model (see the module docs).
/// Instances have a `__dict__`, so Python can give each its docstring (PyDy writes one), and
/// take weak references (the system that tells them of its native build holds them weakly).
#[pyclass(module = "pydy_rs._core", frozen, dict, weakref)]
pub struct Rhs {
    model: Py<Model>,
    /// `checked(x, t, rp)`: the checked path.
    checked: Py<PyAny>,
    /// The native module's `rhs(t, x, r, p)`, once built.
    native: OnceLock<Py<PyAny>>,
    /// Does the system have specifieds (`r` among the arguments)?
    with_r: bool,
    /// Are the arguments `(t, x, …)`?
    time_first: bool,
    empty: Py<PyArray1<f64>>,
}

impl Rhs {
    /// The fast path's result, `None` if the arguments are not all arrays and a float.
    fn fast<'py>(&self, args: &Bound<'py, PyTuple>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let py = args.py();
        let n = if self.with_r { 4 } else { 3 };
        if args.len() != n {
            return Ok(None);
        }
        let (xi, ti) = if self.time_first { (1, 0) } else { (0, 1) };
        let (x, t, p) = (
            args.get_item(xi)?,
            args.get_item(ti)?,
            args.get_item(n - 1)?,
        );
        let r = match self.with_r {
            true => args.get_item(2)?,
            false => self.empty.bind(py).clone().into_any(),
        };
        let arrays = [&x, &r, &p];
        if !arrays.iter().all(|a| a.cast::<PyArray1<f64>>().is_ok()) {
            return Ok(None);
        }
        if let Some(native) = self.native.get() {
            return match native.bind(py).call1((&t, &x, &r, &p)) {
                Ok(out) => Ok(Some(out)),
                // An array the native module refuses: the checked path converts it or says
                // what is wrong.
                Err(e) if e.is_instance_of::<PyValueError>(py) => Ok(None),
                Err(e) => Err(e),
            };
        }
        let Ok(t) = t.extract::<f64>() else {
            return Ok(None);
        };
        let mut model = self.model.bind(py).try_borrow_mut()?;
        Ok(Some(model.rhs(py, &x, t, &r, &p)?.into_any()))
    }
}

#[pymethods]
impl Rhs {
    #[new]
    #[pyo3(signature = (model, checked, with_r, time_first))]
    fn new(
        py: Python<'_>,
        model: Py<Model>,
        checked: Py<PyAny>,
        with_r: bool,
        time_first: bool,
    ) -> Rhs {
        Rhs {
            model,
            checked,
            native: OnceLock::new(),
            with_r,
            time_first,
            empty: PyArray1::zeros(py, 0, false).unbind(),
        }
    }

    /// `ẋ` (see the module docs of `pydy_rs/_system.py` for the arguments).
    #[pyo3(signature = (*args))]
    fn __call__<'py>(&self, args: &Bound<'py, PyTuple>) -> PyResult<Bound<'py, PyAny>> {
        if let Some(out) = self.fast(args)? {
            return Ok(out);
        }
        let (xi, ti) = if self.time_first { (1, 0) } else { (0, 1) };
        let py = args.py();
        let get = |i: usize| args.get_item(i).ok();
        let rest = args.get_slice(2, args.len());
        self.checked.bind(py).call1((get(xi), get(ti), rest))
    }

    /// From now on, the fast path calls the native module's `rhs(t, x, r, p)` (once).
    fn set_native(&self, rhs: Py<PyAny>) {
        let _ = self.native.set(rhs);
    }
}
