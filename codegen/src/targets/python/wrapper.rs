//! The `lib.rs` of a Python extension crate: pyo3 wrappers over the generated module
//! `model` (`src/model.rs`), written from the contract table.
//!
//! Every contract function the model has becomes a Python function of the same name and
//! arguments ([`FnKind::args`]): arrays are numpy `float64` arrays (or any float64 buffer)
//! of the contract's lengths, copied into the fixed-size arrays the generated function takes
//! (a contiguous numpy array directly, anything else of any strides through the buffer
//! protocol),
//! `t` is a float; the output is a new `float64` array of the contract's [`Shape`] (a vector
//! is 1-D, a matrix 2-D row-major, a scalar a float). Anything else raises `ValueError`
//! naming the argument and the expected shape; nothing in the wrappers panics. The model's
//! constants (`NAME`, the dimensions of [`Dim::NAMED`], the name lists, a read-only
//! `DEFAULT_PARAMETERS` array and `FUNCTIONS`, the contract functions' names) become module
//! attributes, and `rhs_batch(t, x, r, p)` maps
//! `rhs` over the rows of `(k, NX)`, `(k, NR)` and `(k, NP)` arrays without the GIL (for
//! k ≥ [`DETACH_FROM`]): it reads aligned C-contiguous float64 numpy arrays in place (any
//! other float64 array or buffer is copied once) and writes each row's `rhs` straight into
//! the new `(k, NX)` result array, so a large batch costs `k` calls of `rhs` plus the result's
//! memory.

use crate::compile::CompiledModel;
use crate::contract::{Arg, Dim, FnKind, Presence, Shape};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// `model::NQ`, … for a dimension (a literal for [`Dim::Three`] and [`Dim::Nine`]).
fn dim_tokens(d: Dim) -> TokenStream {
    match d.constant() {
        Some(c) => {
            let c = format_ident!("{}", c);
            quote!(model::#c)
        }
        None => {
            let n = Literal::usize_suffixed(d.value(&crate::contract::Sizes::default()));
            quote!(#n)
        }
    }
}

/// A docstring as one `#[doc]` attribute per line, which prettyplease prints as `///` lines
/// (one multi-line attribute would print as a `/** */` block). pyo3 joins the lines with
/// newlines and strips the one leading space of each, so Python sees `text` unchanged.
fn doc_attrs(text: &str) -> TokenStream {
    let lines = text.split('\n').map(|l| {
        let l = if l.is_empty() {
            String::new()
        } else {
            format!(" {l}")
        };
        quote!(#[doc = #l])
    });
    quote!(#(#lines)*)
}

/// Does the model have the constant of `d`?
fn has_dim(model: &CompiledModel, d: Dim) -> bool {
    match d.presence() {
        Presence::Always | Presence::Energy => true,
        Presence::Points => model.has(FnKind::PointPositions),
        Presence::Frames => model.has(FnKind::FrameOrientations),
        Presence::Constraints => model.constraints.is_some(),
        Presence::RhsProgram => true,
    }
}

/// The contract doc as a Python docstring: intra-doc links become plain code spans, and a
/// paragraph says what the arrays are.
fn docstring(model: &CompiledModel, kind: FnKind) -> String {
    let s = model.sizes();
    let mut doc = kind.doc(&model.name);
    if kind == FnKind::Rhs {
        doc.push_str("\n\n");
        doc.push_str(model.rhs_solve.doc());
    }
    let doc = doc.replace("[`", "`").replace("`]", "`");
    let args: Vec<String> = kind
        .args()
        .iter()
        .map(|a| match a.dim() {
            Some(d) => format!("`{}` shape ({},)", a.name(), d.value(&s)),
            None => format!("`{}` a float", a.name()),
        })
        .collect();
    let ret = match kind.shape() {
        Shape::Scalar => "a float".to_string(),
        Shape::Vector(n) => format!("a new float64 array of shape ({},)", n.value(&s)),
        Shape::Matrix(r, c) => format!(
            "a new float64 array of shape ({}, {})",
            r.value(&s),
            c.value(&s)
        ),
    };
    format!(
        "{doc}\n\nArrays are numpy float64 arrays (any strides): {}. Returns {ret}. A wrong shape or dtype raises ValueError.",
        args.join(", ")
    )
}

/// One `#[pyfunction]` forwarding to `model::<name>`.
fn function(model: &CompiledModel, kind: FnKind) -> TokenStream {
    let name = format_ident!("{}", kind.name());
    let doc = doc_attrs(&docstring(model, kind));
    let args: Vec<_> = kind
        .args()
        .iter()
        .map(|a| format_ident!("{}", a.name()))
        .collect();
    let reads = kind.args().iter().map(|&a| {
        let n = format_ident!("{}", a.name());
        let lit = Literal::string(a.name());
        match a.dim() {
            Some(d) => {
                let d = dim_tokens(d);
                quote!(let #n: [f64; #d] = vector(#lit, #n)?;)
            }
            None => quote!(let #n: f64 = scalar(#lit, #n)?;),
        }
    });
    let call_args = kind.args().iter().map(|&a| {
        let n = format_ident!("{}", a.name());
        if a == Arg::T { quote!(#n) } else { quote!(&#n) }
    });
    let ret = match kind.shape() {
        Shape::Scalar => quote!(Ok(::pyo3::types::PyFloat::new(py, out).into_any())),
        Shape::Vector(_) => quote!(Ok(PyArray1::from_slice(py, &out).into_any())),
        Shape::Matrix(r, c) => {
            let (r, c) = (dim_tokens(r), dim_tokens(c));
            quote!(Ok(PyArray1::from_slice(py, out.as_flattened()).reshape([#r, #c])?.into_any()))
        }
    };
    quote! {
        #doc
        #[pyfunction]
        #[pyo3(signature = (#(#args),*))]
        fn #name<'py>(py: Python<'py>, #(#args: &Bound<'py, PyAny>),*) -> PyResult<Bound<'py, PyAny>> {
            #(#reads)*
            let out = model::#name(#(#call_args),*);
            #ret
        }
    }
}

/// `rhs_batch` releases the GIL from this many states on: releasing and taking it back
/// costs about a microsecond, a few states' worth.
const DETACH_FROM: usize = 32;

/// The helpers every wrapper shares: reading arguments with ValueError messages.
fn helpers() -> TokenStream {
    let args = argument_helpers();
    let batch = batch_helpers();
    quote! { #args #batch }
}

/// The generated module's argument readers: errors naming the argument, float64 buffers,
/// vectors and scalars.
fn argument_helpers() -> TokenStream {
    let detach = Literal::usize_unsuffixed(DETACH_FROM);
    quote! {
        /// `rhs_batch` runs without the GIL from this many states on.
        const DETACH_FROM: usize = #detach;

        /// `name: expected …, got …` as a ValueError.
        fn bad(name: &str, want: &str, got: &Bound<'_, PyAny>) -> PyErr {
            let got = match got.cast::<PyUntypedArray>() {
                Ok(a) => {
                    let dtype = a.dtype().str().map(|s| s.to_string()).unwrap_or_default();
                    format!("an array of dtype {dtype} and shape {}", shape_text(a.shape()))
                }
                Err(_) => match got.get_type().name() {
                    Ok(n) => format!("an object of type {n} (convert it with numpy.asarray(..., dtype=numpy.float64))"),
                    Err(_) => "an object of unknown type".to_string(),
                },
            };
            PyValueError::new_err(format!("{name}: expected {want}, got {got}"))
        }

        /// `(a, b, …)` as Python prints a shape.
        fn shape_text(dims: &[usize]) -> String {
            match dims {
                [n] => format!("({n},)"),
                _ => format!("({})", dims.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
            }
        }

        /// The argument's float64 buffer (a numpy array of any strides, or any object with
        /// the buffer protocol) if its shape is `shape`.
        fn float64(name: &str, a: &Bound<'_, PyAny>, shape: &[usize]) -> PyResult<PyBuffer<f64>> {
            let want = || format!("a float64 array of shape {}", shape_text(shape));
            let buf = native_f64(a).ok_or_else(|| bad(name, &want(), a))?;
            if buf.shape() != shape {
                return Err(bad(name, &want(), a));
            }
            Ok(buf)
        }

        /// The argument's float64 buffer if it has one in this machine's byte order (pyo3
        /// also takes `>d` on little-endian machines, which would misread big-endian data).
        fn native_f64(a: &Bound<'_, PyAny>) -> Option<PyBuffer<f64>> {
            let buf = PyBuffer::<f64>::get(a).ok()?;
            let foreign: &[u8] = if cfg!(target_endian = "little") { b">!" } else { b"<" };
            match buf.format().to_bytes().first() {
                Some(c) if foreign.contains(c) => None,
                _ => Some(buf),
            }
        }

        /// A vector argument of length `N`, copied into an array: a contiguous float64 numpy
        /// array directly (the common case, several times cheaper than exporting a buffer),
        /// anything else through the buffer protocol.
        fn vector<const N: usize>(name: &str, a: &Bound<'_, PyAny>) -> PyResult<[f64; N]> {
            let mut out = [0.0; N];
            if let Ok(arr) = a.cast::<PyArray1<f64>>()
                && let Ok(v) = arr.to_vec()
                && v.len() == N
            {
                out.copy_from_slice(&v);
                return Ok(out);
            }
            float64(name, a, &[N])?.copy_to_slice(a.py(), &mut out)?;
            Ok(out)
        }

        /// A float argument (a Python float or int, a numpy float64 scalar).
        fn scalar(name: &str, a: &Bound<'_, PyAny>) -> PyResult<f64> {
            a.extract::<f64>().map_err(|_| bad(name, "a float", a))
        }

    }
}

/// The generated module's batch readers: values, row steps, rows, and the filled output.
fn batch_helpers() -> TokenStream {
    quote! {
        /// A batch argument's float64 values, row-major.
        enum Values<'py> {
            /// An aligned C-contiguous numpy array, read in place.
            View(PyReadonlyArrayDyn<'py, f64>),
            /// Any other float64 array or buffer (any strides), copied.
            Copy(Vec<f64>),
        }

        impl<'py> Values<'py> {
            /// `a` if it is a float64 array or buffer whose shape `layout` accepts, with what
            /// `layout` returns for that shape; else a ValueError saying `name: expected
            /// {want()}`.
            fn read<L>(
                name: &str,
                a: &Bound<'py, PyAny>,
                layout: impl Fn(&[usize]) -> Option<L>,
                want: impl Fn() -> String,
            ) -> PyResult<(Values<'py>, L)> {
                if let Ok(arr) = a.cast::<PyArrayDyn<f64>>() {
                    let l = layout(arr.shape()).ok_or_else(|| bad(name, &want(), a))?;
                    if arr.is_c_contiguous()
                        && let Ok(view) = arr.try_readonly()
                        && view.as_slice().is_ok()
                    {
                        return Ok((Values::View(view), l));
                    }
                }
                let buf = native_f64(a).ok_or_else(|| bad(name, &want(), a))?;
                let l = layout(buf.shape()).ok_or_else(|| bad(name, &want(), a))?;
                let mut out = vec![0.0; buf.item_count()];
                buf.copy_to_slice(a.py(), &mut out)?;
                Ok((Values::Copy(out), l))
            }

            /// The values, row-major.
            fn slice(&self) -> PyResult<&[f64]> {
                match self {
                    Values::View(v) => Ok(v.as_slice()?),
                    Values::Copy(v) => Ok(v),
                }
            }
        }

        /// A batch argument's row step ([`Rows`]): 1 for the shape `(k, N)`, 0 for `(N,)`
        /// (one vector shared by every row).
        fn step<const N: usize>(shape: &[usize], k: usize) -> Option<usize> {
            match *shape {
                [n] if n == N => Some(0),
                [m, n] if n == N && m == k => Some(1),
                _ => None,
            }
        }

        /// The rows of a batch argument: row i is `values[i * step * N..][..N]`, so `step` 1
        /// reads a `(k, N)` array and `step` 0 one `N`-vector shared by every row.
        struct Rows<'a, const N: usize> {
            values: &'a [f64],
            step: usize,
        }

        impl<'a, const N: usize> Rows<'a, N> {
            /// Row `i` (`None` past the end).
            fn row(&self, i: usize) -> Option<&'a [f64; N]> {
                self.values.get(i * self.step * N..)?.first_chunk()
            }
        }

        /// Row i of `out` (`(k, NX)` row-major) is `model::rhs` of row i of `ts`, `xs`, `rs`
        /// and `ps`, for i < k; `false` if a row is missing (never: the shapes were checked).
        fn fill(
            out: &mut [f64],
            k: usize,
            ts: &Rows<'_, 1>,
            xs: &Rows<'_, { model::NX }>,
            rs: &Rows<'_, { model::NR }>,
            ps: &Rows<'_, { model::NP }>,
        ) -> bool {
            for i in 0..k {
                let o = out.get_mut(i * model::NX..).and_then(|o| o.first_chunk_mut());
                let (Some(o), Some(t), Some(x), Some(r), Some(p)) = (o, ts.row(i), xs.row(i), rs.row(i), ps.row(i)) else {
                    return false;
                };
                *o = model::rhs(t[0], x, r, p);
            }
            true
        }
    }
}

/// `rhs_batch(t, x, r, p)`.
fn rhs_batch(model: &CompiledModel) -> TokenStream {
    let doc = doc_attrs(&format!(
        "`rhs` of `{}` over a batch of k states, without the GIL (from {DETACH_FROM} states on): row i of the result (shape (k, {nx})) is `rhs(t[i], x[i], r[i], p[i])`, bit for bit.\n\nArguments: `t` a float or a float64 array of shape (k,); `x` a float64 array of shape (k, {nx}); `r` of shape (k, {nr}) and `p` of shape (k, {np}), each also as one vector (shape ({nr},), ({np},)) shared by every row. Any strides: C-contiguous arrays are read in place, others copied once. A wrong shape or dtype raises ValueError.",
        model.name,
        nx = model.nq() + model.nu(),
        nr = model.nr(),
        np = model.np()
    ));
    quote! {
        #doc
        #[pyfunction]
        #[pyo3(signature = (t, x, r, p))]
        fn rhs_batch<'py>(py: Python<'py>, t: &Bound<'py, PyAny>, x: &Bound<'py, PyAny>, r: &Bound<'py, PyAny>, p: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
            let nx = model::NX;
            let (xv, k) = Values::read("x", x, |s| match *s { [m, n] if n == nx => Some(m), _ => None }, || format!("a float64 array of shape (k, {nx})"))?;
            let shared = |n: usize| format!("a float64 array of shape ({k}, {n}) or ({n},)");
            let (rv, r_step) = Values::read("r", r, |s| step::<{ model::NR }>(s, k), || shared(model::NR))?;
            let (pv, p_step) = Values::read("p", p, |s| step::<{ model::NP }>(s, k), || shared(model::NP))?;
            let want_t = || format!("a float or a float64 array of shape ({k},)");
            // A float first: trying the buffer protocol on it would build an exception.
            let t_array = match t.cast::<PyFloat>() {
                Ok(_) => false,
                Err(_) => match t.cast::<PyUntypedArray>() {
                    Ok(a) => a.ndim() > 0,
                    Err(_) => native_f64(t).is_some_and(|b| b.dimensions() > 0),
                },
            };
            let (t_one, tv);
            let ts = if t_array {
                tv = Values::read("t", t, |s| (s == [k]).then_some(()), want_t)?.0;
                Rows { values: tv.slice()?, step: 1 }
            } else {
                t_one = [scalar("t", t).map_err(|_| bad("t", &want_t(), t))?];
                Rows { values: &t_one, step: 0 }
            };
            let xs = Rows { values: xv.slice()?, step: 1 };
            let rs = Rows { values: rv.slice()?, step: r_step };
            let ps = Rows { values: pv.slice()?, step: p_step };
            let out = PyArray2::<f64>::zeros(py, [k, nx], false);
            let mut view = out.try_readwrite()?;
            let slice = view.as_slice_mut()?;
            // Releasing the GIL costs about a microsecond: worth it from a few dozen states.
            let filled = if k >= DETACH_FROM {
                py.detach(|| fill(slice, k, &ts, &xs, &rs, &ps))
            } else {
                fill(slice, k, &ts, &xs, &rs, &ps)
            };
            if !filled {
                return Err(PyRuntimeError::new_err("rhs_batch: an input row is missing"));
            }
            Ok(out)
        }
    }
}

/// The module init: constants, then every function.
fn module_init(model: &CompiledModel, kinds: &[FnKind]) -> TokenStream {
    let name = format_ident!("{}", model.name);
    let dims = Dim::NAMED
        .into_iter()
        .filter(|&d| has_dim(model, d))
        .filter_map(|d| {
            let c = d.constant()?;
            let lit = Literal::string(c);
            let v = dim_tokens(d);
            Some(quote!(m.add(#lit, #v)?;))
        });
    let mut lists = vec![
        quote!(m.add("PARAMETERS", PyTuple::new(py, model::PARAMETERS)?)?;),
        quote!(m.add("COORDINATES", PyTuple::new(py, model::COORDINATES)?)?;),
        quote!(m.add("SPEEDS", PyTuple::new(py, model::SPEEDS)?)?;),
        quote!(m.add("INPUTS", PyTuple::new(py, model::INPUTS)?)?;),
    ];
    if model.has(FnKind::PointPositions) {
        lists.push(quote!(m.add("VISUAL_POINTS", PyTuple::new(py, model::VISUAL_POINTS)?)?;));
    }
    if model.has(FnKind::FrameOrientations) {
        lists.push(quote!(m.add("VISUAL_FRAMES", PyTuple::new(py, model::VISUAL_FRAMES)?)?;));
    }
    let fns = kinds.iter().map(|k| format_ident!("{}", k.name()));
    let names = kinds.iter().map(|k| Literal::string(k.name()));
    let doc = doc_attrs(&format!(
        "Equations of motion of `{}` (generated by pydy-codegen {}): the contract functions over numpy float64 arrays, `rhs_batch`, and the model's names and sizes.",
        model.name,
        env!("CARGO_PKG_VERSION")
    ));
    quote! {
        #doc
        #[pymodule]
        fn #name(m: &Bound<'_, PyModule>) -> PyResult<()> {
            let py = m.py();
            m.add("NAME", model::NAME)?;
            #(#dims)*
            #(#lists)*
            let defaults = PyArray1::from_slice(py, &model::DEFAULT_PARAMETERS);
            defaults.getattr("flags")?.setattr("writeable", false)?;
            m.add("DEFAULT_PARAMETERS", defaults)?;
            m.add("FUNCTIONS", PyTuple::new(py, [#(#names),*])?)?;
            #(m.add_function(wrap_pyfunction!(#fns, m)?)?;)*
            m.add_function(wrap_pyfunction!(rhs_batch, m)?)?;
            Ok(())
        }
    }
}

/// The wrapper crate's `lib.rs` as tokens (see the module docs).
pub(super) fn lib_tokens(model: &CompiledModel) -> TokenStream {
    let kinds: Vec<FnKind> = FnKind::ALL.into_iter().filter(|&k| model.has(k)).collect();
    let fns = kinds.iter().map(|&k| function(model, k));
    let helpers = helpers();
    let batch = rhs_batch(model);
    let init = module_init(model, &kinds);
    let crate_doc = format!(
        " Python bindings of `{}`, generated by pydy-codegen {}: pyo3 wrappers over the generated module [`model`].",
        model.name,
        env!("CARGO_PKG_VERSION")
    );
    quote! {
        #![doc = #crate_doc]
        #![doc = ""]
        #![doc = " Generated code: do not edit; regenerate with `pydy-gen --python`."]
        #![forbid(unsafe_code)]

        pub mod model;

        use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArray, PyUntypedArrayMethods};
        use pyo3::buffer::PyBuffer;
        use pyo3::exceptions::{PyRuntimeError, PyValueError};
        use pyo3::prelude::*;
        use pyo3::types::{PyFloat, PyTuple};

        #helpers

        #(#fns)*

        #batch

        #init
    }
}
