//! `pydy_rs._core`: SymPy matrices, exported as a DAG by `pydy_rs/_dag.py`, read into the
//! pydy-rs expression core (`pydy_codegen::sympy_dag`), compiled by the same IR pipeline as
//! model files (`pydy_codegen::compile_only`) and evaluated by the IR interpreter at once.
//! `Model.write_native_crate` writes the `pydy-gen --python` crate of the same compilation
//! (built with cargo by `pydy_rs/_native.py`). The Python API with PyDy's meaning is in
//! `pydy_rs/`; this module takes arrays in the contract's order (`x = [q; u]`, `r`, `p`).
#![forbid(unsafe_code)]

mod args;
mod call;

use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pydy_codegen::Shape;
use pydy_codegen::expr::hash::FxHashMap;
use pydy_codegen::expr::{Context, ExprId, Matrix};
use pydy_codegen::ir::{Inst, Var};
use pydy_codegen::mechanics::EquationsOfMotion;
use pydy_codegen::sympy_dag::{Atoms, Forms, equations};
use pydy_codegen::sympy_dag::{Dag, read};
use pydy_codegen::{CompiledModel, FnKind, Scratch, compile_only};
use pydy_codegen::{PythonOptions, write_python_crate};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;

/// A matrix as node indices (row-major) with its shape.
type Entries = (Vec<u32>, usize, usize);

/// FNV-1a, 64 bits: a content hash stable across runs and platforms.
struct Fnv(u64);

impl Fnv {
    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 = (self.0 ^ x as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    fn num(&mut self, n: u64) {
        self.bytes(&n.to_le_bytes());
    }
    fn text(&mut self, s: &str) {
        self.num(s.len() as u64);
        self.bytes(s.as_bytes());
    }
}

/// The hash of everything that decides the compiled code: this crate's version, the
/// pydy-codegen sources, the DAG, the bindings, the sizes and the matrices.
fn content_hash(
    dag: &Dag<'_>,
    bindings: &[(u32, u32)],
    sizes: (usize, usize, usize, usize),
    mats: [Option<&Entries>; 3],
) -> u64 {
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    h.text(env!("CARGO_PKG_VERSION"));
    h.text(pydy_codegen_version());
    for (k, t) in dag.kinds.iter().zip(dag.texts) {
        h.text(k);
        h.text(t);
    }
    for &a in dag.arity.iter().chain(dag.children) {
        h.num(a as u64);
    }
    for &(n, k) in bindings {
        h.num(n as u64);
        h.num(k as u64);
    }
    for s in [sizes.0, sizes.1, sizes.2, sizes.3] {
        h.num(s as u64);
    }
    for m in mats {
        match m {
            None => h.num(u64::MAX),
            Some((e, r, c)) => {
                h.num(*r as u64);
                h.num(*c as u64);
                e.iter().for_each(|&i| h.num(i as u64));
            }
        }
    }
    h.0
}

fn pydy_codegen_version() -> &'static str {
    // The codegen crate is a path dependency of the same repository: its sources' hash
    // (build.rs), so any change of the emitter or the pipeline makes new module names.
    env!("PYDY_CODEGEN_SOURCE")
}

fn matrix(ids: &[ExprId], m: &Entries, what: &str) -> PyResult<Matrix> {
    let (e, rows, cols) = m;
    if e.len() != rows * cols {
        return Err(PyValueError::new_err(format!(
            "{what}: {} entries for shape ({rows}, {cols})",
            e.len()
        )));
    }
    let data = e
        .iter()
        .map(|&i| ids.get(i as usize).copied())
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| PyValueError::new_err(format!("{what}: an entry is not a node")))?;
    Ok(Matrix {
        rows: *rows,
        cols: *cols,
        data,
    })
}

/// A model compiled from SymPy matrices: the interpreter over its programs.
#[pyclass(module = "pydy_rs._core")]
struct Model {
    ctx: Context,
    eom: EquationsOfMotion,
    /// Compiled models, each with the functions it was compiled for.
    compiled: Vec<(Vec<FnKind>, CompiledModel)>,
    scratch: Scratch,
    x: Vec<f64>,
    r: Vec<f64>,
    p: Vec<f64>,
    v: Vec<f64>,
    out: Vec<f64>,
    #[pyo3(get)]
    content_hash: u64,
    #[pyo3(get)]
    nq: usize,
    #[pyo3(get)]
    nu: usize,
    #[pyo3(get)]
    nr: usize,
    #[pyo3(get)]
    np: usize,
}

/// The functions compiled together when one of them is asked for.
fn group(kind: FnKind) -> Vec<FnKind> {
    match kind {
        FnKind::ForcingFullJacobianX
        | FnKind::ForcingFullJacobianR
        | FnKind::MassMatrixFullTimesJacobianX => vec![
            FnKind::ForcingFullJacobianX,
            FnKind::ForcingFullJacobianR,
            FnKind::MassMatrixFullTimesJacobianX,
        ],
        k => vec![k],
    }
}

fn codegen_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

impl Model {
    /// The index of a compiled model with `kind`, compiling it (and its group) if needed.
    fn compiled_for(&mut self, py: Python<'_>, kind: FnKind) -> PyResult<usize> {
        if let Some(i) = self.compiled.iter().position(|(k, _)| k.contains(&kind)) {
            return Ok(i);
        }
        let kinds = group(kind);
        let (ctx, eom) = (&mut self.ctx, &self.eom);
        let m = py
            .detach(|| compile_only(ctx, eom, &kinds))
            .map_err(codegen_error)?;
        if !m.has(kind) {
            return Err(PyValueError::new_err(format!(
                "`{}` is not available for this model",
                kind.name()
            )));
        }
        self.compiled.push((kinds, m));
        Ok(self.compiled.len() - 1)
    }

    /// Run `kind` on the arguments already in the buffers, into `self.out`.
    fn run(&mut self, py: Python<'_>, kind: FnKind, t: f64) -> PyResult<()> {
        let i = self.compiled_for(py, kind)?;
        let m = &self.compiled[i].1;
        let n = kind.shape().len(&m.sizes());
        self.out.resize(n, 0.0);
        m.eval_into(
            kind,
            &self.x,
            (&self.r, t, &self.v),
            &self.p,
            &mut self.scratch,
            &mut self.out,
        );
        Ok(())
    }

    fn nx(&self) -> usize {
        self.nq + self.nu
    }

    fn read_common(
        &mut self,
        x: &Bound<'_, PyAny>,
        r: &Bound<'_, PyAny>,
        p: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        args::vector("x", x, self.nx(), &mut self.x)?;
        args::vector("r", r, self.nr, &mut self.r)?;
        args::vector("p", p, self.np, &mut self.p)
    }
}

fn kind_named(name: &str) -> PyResult<FnKind> {
    FnKind::ALL
        .into_iter()
        .find(|k| k.name() == name)
        .ok_or_else(|| PyValueError::new_err(format!("no generated function is named `{name}`")))
}

#[pymethods]
impl Model {
    /// `ẋ = M_full⁻¹ F_full` at `(x, t, r, p)` (arrays in the contract's order).
    fn rhs<'py>(
        &mut self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        t: f64,
        r: &Bound<'py, PyAny>,
        p: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.read_common(x, r, p)?;
        self.run(py, FnKind::Rhs, t)?;
        Ok(PyArray1::from_slice(py, &self.out))
    }

    /// `rhs` with the state given as `q` and `u` (PyDy's base rhs).
    fn rhs_qu<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
        t: f64,
        r: &Bound<'py, PyAny>,
        p: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut qu = std::mem::take(&mut self.v);
        args::vector("q", q, self.nq, &mut qu)?;
        self.x.clear();
        self.x.extend_from_slice(&qu);
        args::vector("u", u, self.nu, &mut qu)?;
        self.x.extend_from_slice(&qu);
        self.v = qu;
        args::vector("r", r, self.nr, &mut self.r)?;
        args::vector("p", p, self.np, &mut self.p)?;
        self.run(py, FnKind::Rhs, t)?;
        Ok(PyArray1::from_slice(py, &self.out))
    }

    /// Any contract function by name; matrices are 2-D row-major arrays. `v` is read only by
    /// `mass_matrix_full_times_jacobian_x`.
    #[pyo3(signature = (name, x, t, r, p, v=None))]
    #[allow(clippy::too_many_arguments)]
    fn eval<'py>(
        &mut self,
        py: Python<'py>,
        name: &str,
        x: &Bound<'py, PyAny>,
        t: f64,
        r: &Bound<'py, PyAny>,
        p: &Bound<'py, PyAny>,
        v: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let kind = kind_named(name)?;
        self.read_common(x, r, p)?;
        match v {
            Some(v) => args::vector("v", v, self.nx(), &mut self.v)?,
            None => self.v = vec![0.0; self.nx()],
        }
        self.run(py, kind, t)?;
        let i = self.compiled_for(py, kind)?;
        let sizes = self.compiled[i].1.sizes();
        let flat = PyArray1::from_slice(py, &self.out);
        Ok(match kind.shape() {
            Shape::Matrix(r, c) => flat.reshape([r.value(&sizes), c.value(&sizes)])?.into_any(),
            _ => flat.into_any(),
        })
    }

    /// `rhs` over the rows of `x` (`(k, NX)`), with `t` a float or `(k,)`, and `r`, `p` as
    /// `(k, N)` arrays or one shared vector. Runs without the GIL.
    fn rhs_batch<'py>(
        &mut self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        t: &Bound<'py, PyAny>,
        r: &Bound<'py, PyAny>,
        p: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let nx = self.nx();
        let xa = x.cast::<PyArrayDyn<f64>>().map_err(|_| {
            args::value_error("x", format!("expected a float64 array of shape (k, {nx})"))
        })?;
        let k = match *xa.shape() {
            [k, n] if n == nx => k,
            _ => {
                return Err(args::value_error(
                    "x",
                    format!("expected a float64 array of shape (k, {nx})"),
                ));
            }
        };
        let xs = xa.to_vec()?;
        let (ts, t_step) = match args::scalar("t", t) {
            Ok(t) => (vec![t], 0),
            Err(_) => args::rows("t", t, k, 1).map(|(v, _)| (v, 1)).map_err(|_| {
                args::value_error("t", format!("expected a float or an array of shape ({k},)"))
            })?,
        };
        let (rs, r_step) = args::rows("r", r, k, self.nr)?;
        let (ps, p_step) = args::rows("p", p, k, self.np)?;
        let i = self.compiled_for(py, FnKind::Rhs)?;
        let (nr, np) = (self.nr, self.np);
        let m = &self.compiled[i].1;
        let scratch = &mut self.scratch;
        let mut out = vec![0.0; k * nx];
        py.detach(|| {
            for (j, o) in out.chunks_exact_mut(nx.max(1)).enumerate().take(k) {
                let x = &xs[j * nx..(j + 1) * nx];
                let r = &rs[j * r_step * nr..][..nr];
                let p = &ps[j * p_step * np..][..np];
                m.eval_into(FnKind::Rhs, x, (r, ts[j * t_step], &[]), p, scratch, o);
            }
        });
        PyArray1::from_vec(py, out).reshape([k, nx])
    }

    /// Does any compiled function read `t` explicitly?
    fn uses_time(&mut self, py: Python<'_>) -> PyResult<bool> {
        let i = self.compiled_for(py, FnKind::Rhs)?;
        let m = &self.compiled[i].1;
        Ok(m.functions.iter().any(|f| {
            f.program
                .insts
                .iter()
                .any(|i| matches!(i, Inst::Input(Var::T)))
        }))
    }

    /// The name of the native module (`pydy_rs_<content hash>`).
    #[getter]
    fn module_name(&self) -> String {
        self.eom.name.clone()
    }

    /// Operation counts of the compiled functions after each pass.
    fn stats(&self) -> String {
        self.compiled
            .iter()
            .map(|(_, m)| m.stats_report())
            .collect::<Vec<_>>()
            .join("")
    }

    /// Compile every contract function and write the `pydy-gen --python` crate of this model
    /// into `dir` (replacing an earlier one). Returns the module name.
    fn write_native_crate(&mut self, py: Python<'_>, dir: PathBuf) -> PyResult<String> {
        let (ctx, eom) = (&mut self.ctx, &self.eom);
        py.detach(|| {
            let m = compile_only(ctx, eom, &FnKind::default_set())?;
            write_python_crate(&dir, &m, &PythonOptions { force: true })
        })
        .map_err(codegen_error)?;
        Ok(self.eom.name.clone())
    }
}

/// Read the exported DAG and compile `rhs` (see the module docs). `bindings` pairs a leaf's
/// node index with its atom in `[q; u; r; p; t]`; `sizes` is `(nq, nu, nr, np)`; the
/// matrices are PyDy's `right_hand_side`, `mass_matrix` and `coordinate_derivatives`.
#[pyfunction]
#[pyo3(signature = (kinds, texts, arity, children, bindings, sizes, rhs, mass=None, qdot=None))]
#[allow(clippy::too_many_arguments)]
fn build(
    py: Python<'_>,
    kinds: Vec<String>,
    texts: Vec<String>,
    arity: Vec<u32>,
    children: Vec<u32>,
    bindings: Vec<(u32, u32)>,
    sizes: (usize, usize, usize, usize),
    rhs: Entries,
    mass: Option<Entries>,
    qdot: Option<Entries>,
) -> PyResult<Model> {
    let dag = Dag {
        kinds: &kinds,
        texts: &texts,
        arity: &arity,
        children: &children,
    };
    let hash = content_hash(
        &dag,
        &bindings,
        sizes,
        [Some(&rhs), mass.as_ref(), qdot.as_ref()],
    );
    let (nq, nu, nr, np) = sizes;
    let mut ctx = Context::new();
    let atoms = Atoms::new(&mut ctx, nq, nu, nr, np).map_err(codegen_error)?;
    let order = atoms.binding_order(&mut ctx);
    let mut bound = FxHashMap::default();
    for &(node, k) in &bindings {
        let atom = order.get(k as usize).ok_or_else(|| {
            PyValueError::new_err(format!("binding to atom {k} of {}", order.len()))
        })?;
        bound.insert(node, *atom);
    }
    let ids = read(&mut ctx, &dag, &bound).map_err(codegen_error)?;
    let forms = Forms {
        rhs: matrix(&ids, &rhs, "right_hand_side")?,
        mass: mass.map(|m| matrix(&ids, &m, "mass_matrix")).transpose()?,
        qdot: qdot
            .map(|m| matrix(&ids, &m, "coordinate_derivatives"))
            .transpose()?,
    };
    let name = format!("pydy_rs_{hash:016x}");
    let eom = equations(&mut ctx, &name, &atoms, &forms).map_err(codegen_error)?;
    let mut model = Model {
        ctx,
        eom,
        compiled: Vec::new(),
        scratch: Scratch::default(),
        x: Vec::new(),
        r: Vec::new(),
        p: Vec::new(),
        v: Vec::new(),
        out: Vec::new(),
        content_hash: hash,
        nq,
        nu,
        nr,
        np,
    };
    model.compiled_for(py, FnKind::Rhs)?;
    Ok(model)
}

/// The floor of a call's cost, for `benches/compare/pydy_rs_bench.py`: a pyo3 function
/// taking `rhs`'s arguments that reads none of them and returns a new float64 array of
/// `len(x)` zeros (what every `rhs` returns).
#[pyfunction]
fn call_floor<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    t: f64,
    r: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let _ = (t, r, p);
    Ok(PyArray1::zeros(py, x.len()?, false))
}

/// The native half of `pydy_rs`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Model>()?;
    m.add_class::<call::Rhs>()?;
    m.add_function(wrap_pyfunction!(build, m)?)?;
    m.add_function(wrap_pyfunction!(call_floor, m)?)?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
