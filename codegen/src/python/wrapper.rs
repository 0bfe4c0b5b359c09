//! The `lib.rs` of a Python extension crate: pyo3 wrappers over the generated module
//! `model` (`src/model.rs`), written from the contract table.
//!
//! Every contract function the model has becomes a Python function of the same name and
//! arguments ([`FnKind::args`]): arrays are numpy `float64` arrays (or any float64 buffer)
//! of the contract's lengths, read through the buffer protocol (any strides: they are
//! copied into the fixed-size arrays the generated function takes),
//! `t` is a float; the output is a new `float64` array of the contract's [`Shape`] (a vector
//! is 1-D, a matrix 2-D row-major, a scalar a float). Anything else raises `ValueError`
//! naming the argument and the expected shape; nothing in the wrappers panics. The model's
//! constants (`NAME`, the dimensions of [`Dim::NAMED`], the name lists, a read-only
//! `DEFAULT_PARAMETERS` array and `FUNCTIONS`, the contract functions' names) become module
//! attributes, and `rhs_batch(t, x, r, p)` maps
//! `rhs` over the rows of `(k, NX)`, `(k, NR)` and `(k, NP)` arrays without the GIL (for
//! k ≥ [`DETACH_FROM`]).

use crate::compile::CompiledModel;
use crate::contract::{Arg, Dim, FnKind, Presence, Shape};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// `model::NQ`, … for a dimension (the literal `3` for [`Dim::Three`]).
fn dim_tokens(d: Dim) -> TokenStream {
    match d.constant() {
        Some(c) => {
            let c = format_ident!("{}", c);
            quote!(model::#c)
        }
        None => quote!(3usize),
    }
}

/// Does the model have the constant of `d`?
fn has_dim(model: &CompiledModel, d: Dim) -> bool {
    match d.presence() {
        Presence::Always | Presence::Energy => true,
        Presence::Points => model.has(FnKind::PointPositions),
        Presence::Constraints => model.constraints.is_some(),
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
    let doc = Literal::string(&docstring(model, kind));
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
        #[doc = #doc]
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
            let buf = PyBuffer::<f64>::get(a).map_err(|_| bad(name, &want(), a))?;
            if buf.shape() != shape {
                return Err(bad(name, &want(), a));
            }
            Ok(buf)
        }

        /// A vector argument of length `N`, copied into an array.
        fn vector<const N: usize>(name: &str, a: &Bound<'_, PyAny>) -> PyResult<[f64; N]> {
            let mut out = [0.0; N];
            float64(name, a, &[N])?.copy_to_slice(a.py(), &mut out)?;
            Ok(out)
        }

        /// A float argument (a Python float or int, a numpy float64 scalar).
        fn scalar(name: &str, a: &Bound<'_, PyAny>) -> PyResult<f64> {
            a.extract::<f64>().map_err(|_| bad(name, "a float", a))
        }

        /// The rows of a batch argument: one `N`-vector per state, or one shared by all.
        enum Rows<const N: usize> {
            Shared([f64; N]),
            Each(Vec<[f64; N]>),
        }

        impl<const N: usize> Rows<N> {
            /// `(k, N)`, or `(N,)` shared by every row when `shared_ok`; `k` is the batch
            /// size (`None`: this argument sets it).
            fn read(name: &str, a: &Bound<'_, PyAny>, k: Option<usize>, shared_ok: bool) -> PyResult<Rows<N>> {
                let rows = k.map_or_else(|| "k".to_string(), |k| k.to_string());
                let want = if shared_ok {
                    format!("a float64 array of shape ({rows}, {N}) or ({N},)")
                } else {
                    format!("a float64 array of shape ({rows}, {N})")
                };
                let buf = PyBuffer::<f64>::get(a).map_err(|_| bad(name, &want, a))?;
                match *buf.shape() {
                    [n] if shared_ok && n == N => {
                        let mut out = [0.0; N];
                        buf.copy_to_slice(a.py(), &mut out)?;
                        Ok(Rows::Shared(out))
                    }
                    [m, n] if n == N && k.is_none_or(|k| k == m) => {
                        let mut out = vec![[0.0; N]; m];
                        buf.copy_to_slice(a.py(), out.as_flattened_mut())?;
                        Ok(Rows::Each(out))
                    }
                    _ => Err(bad(name, &want, a)),
                }
            }

            /// The number of rows (`None` when shared).
            fn len(&self) -> Option<usize> {
                match self {
                    Rows::Shared(_) => None,
                    Rows::Each(v) => Some(v.len()),
                }
            }

            /// The first `k` rows.
            fn iter(&self, k: usize) -> Box<dyn Iterator<Item = &[f64; N]> + Send + '_> {
                match self {
                    Rows::Shared(a) => Box::new(std::iter::repeat_n(a, k)),
                    Rows::Each(v) => Box::new(v.iter().take(k)),
                }
            }
        }
    }
}

/// `rhs_batch(t, x, r, p)`.
fn rhs_batch(model: &CompiledModel) -> TokenStream {
    let doc = Literal::string(&format!(
        "`rhs` of `{}` over a batch of k states, without the GIL (from {DETACH_FROM} states on): row i of the result (shape (k, {nx})) is `rhs(t[i], x[i], r[i], p[i])`, bit for bit.\n\nArguments: `t` a float or a float64 array of shape (k,); `x` a float64 array of shape (k, {nx}); `r` of shape (k, {nr}) and `p` of shape (k, {np}), each also as one vector (shape ({nr},), ({np},)) shared by every row. Any strides. A wrong shape or dtype raises ValueError.",
        model.name,
        nx = model.nq() + model.nu(),
        nr = model.nr(),
        np = model.np()
    ));
    quote! {
        #[doc = #doc]
        #[pyfunction]
        #[pyo3(signature = (t, x, r, p))]
        fn rhs_batch<'py>(py: Python<'py>, t: &Bound<'py, PyAny>, x: &Bound<'py, PyAny>, r: &Bound<'py, PyAny>, p: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
            let xs = Rows::<{ model::NX }>::read("x", x, None, false)?;
            let k = xs.len().unwrap_or(0);
            let rs = Rows::<{ model::NR }>::read("r", r, Some(k), true)?;
            let ps = Rows::<{ model::NP }>::read("p", p, Some(k), true)?;
            // A float first: trying the buffer protocol on it would build an exception.
            let ts: Vec<f64> = match t.cast::<PyFloat>() {
                Ok(t) => vec![t.value(); k],
                Err(_) => match PyBuffer::<f64>::get(t) {
                    Ok(buf) if buf.dimensions() > 0 => {
                        let mut ts = vec![0.0; k];
                        float64("t", t, &[k])?.copy_to_slice(py, &mut ts)?;
                        ts
                    }
                    _ => vec![scalar("t", t).map_err(|_| bad("t", &format!("a float or a float64 array of shape ({k},)"), t))?; k],
                },
            };
            let run = || {
                let mut out = Vec::with_capacity(k * model::NX);
                for (((t, x), r), p) in ts.iter().zip(xs.iter(k)).zip(rs.iter(k)).zip(ps.iter(k)) {
                    out.extend_from_slice(&model::rhs(*t, x, r, p));
                }
                out
            };
            // Releasing the GIL costs about a microsecond: worth it from a few dozen states.
            let out = if k >= DETACH_FROM { py.detach(run) } else { run() };
            PyArray1::from_vec(py, out).reshape([k, model::NX])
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
    let fns = kinds.iter().map(|k| format_ident!("{}", k.name()));
    let names = kinds.iter().map(|k| Literal::string(k.name()));
    let doc = Literal::string(&format!(
        "Equations of motion of `{}` (generated by pydy-codegen {}): the contract functions over numpy float64 arrays, `rhs_batch`, and the model's names and sizes.",
        model.name,
        env!("CARGO_PKG_VERSION")
    ));
    quote! {
        #[doc = #doc]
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

        use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
        use pyo3::buffer::PyBuffer;
        use pyo3::exceptions::PyValueError;
        use pyo3::prelude::*;
        use pyo3::types::{PyFloat, PyTuple};

        #helpers

        #(#fns)*

        #batch

        #init
    }
}
