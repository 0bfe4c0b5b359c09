//! The compiled model: every generated function's optimized program, and an interpreter
//! that runs them exactly as the generated code computes (each program's [`ir::Tape`]).

use crate::contract::{FnKind, Presence, RhsSolve, Sizes};
use crate::ir::{self, Args, PassStats, Program};

/// One generated function: its optimized program (one output) and the pass statistics.
#[derive(Clone, Debug)]
pub struct Function {
    /// Which function.
    pub kind: FnKind,
    /// Does it call another function for a block of its output ([`FnKind::embeddable`])?
    /// Then its program computes zeros there, and [`CompiledModel::eval_into`] and the
    /// generated code write the other's output into the block.
    pub embeds: bool,
    /// The optimized program.
    pub program: Program,
    /// The program scheduled for the interpreter ([`ir::Tape`]; built from `program`).
    pub tape: ir::Tape,
    /// Operation counts after lowering and after each pass.
    pub stats: Vec<PassStats>,
}

/// Reusable buffers of [`CompiledModel::eval_into`].
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    values: Vec<f64>,
    matrix: Vec<f64>,
    block: Vec<f64>,
    rates: Vec<f64>,
}

/// Everything the emitter needs, and an interpreter for it.
#[derive(Clone, Debug)]
pub struct CompiledModel {
    /// Model name (a validated Rust identifier).
    pub name: String,
    /// Parameter names, in order.
    pub parameters: Vec<String>,
    /// Coordinate names.
    pub coordinates: Vec<String>,
    /// Speed names.
    pub speeds: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Default parameter values (finite).
    pub default_parameters: Vec<f64>,
    /// Names of the drawn points (`VISUAL_POINTS`), empty without `point_positions`.
    pub visual_points: Vec<String>,
    /// Names of the drawn frames (`VISUAL_FRAMES`), empty without `frame_orientations`.
    pub visual_frames: Vec<String>,
    /// Names of the outputs (`OUTPUTS`), in the order of `outputs`.
    pub output_names: Vec<String>,
    /// Dependent coordinates and speeds (`NQD`, `NUD`), if the model is constrained.
    pub constraints: Option<(usize, usize)>,
    /// How `rhs` solves: by [`RhsSolve::Ldlt`] its program is in `functions`; by
    /// [`RhsSolve::Lu`] it has none (it runs `mass_matrix_full`, `forcing_full` and
    /// `crate::solve::lu::lu_solve`), nor by [`RhsSolve::LdltKernel`] (`forcing_full`,
    /// `mass_matrix` and `crate::solve::ldlt_kernel::ldlt_solve`).
    pub rhs_solve: RhsSolve,
    /// The functions with a program, in [`FnKind::ALL`] order (each present per
    /// [`FnKind::presence`]; only the requested ones after [`compile_only`](super::compile_only)).
    pub functions: Vec<Function>,
    /// `mass_matrix_full` and `forcing_full` lowered and optimized as one program (for the
    /// op-count report: what they cost together); empty, without statistics, after
    /// [`compile_only`](crate::compile::compile_only).
    pub joint_full: Function,
    /// The subset of the contract this model was compiled for
    /// ([`crate::compile::compile_subset`]); `None`: the whole contract.
    pub subset: Option<Subset>,
}

/// A subset of the contract (`crate::contract::subset`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Subset {
    /// The functions asked for, in contract order.
    pub asked: Vec<FnKind>,
    /// Those and the functions they call (a superset of `asked`), in contract order: what
    /// is generated.
    pub closed: Vec<FnKind>,
}

impl CompiledModel {
    /// Number of coordinates.
    pub fn nq(&self) -> usize {
        self.coordinates.len()
    }
    /// Number of speeds.
    pub fn nu(&self) -> usize {
        self.speeds.len()
    }
    /// Number of inputs.
    pub fn nr(&self) -> usize {
        self.inputs.len()
    }
    /// Number of parameters.
    pub fn np(&self) -> usize {
        self.parameters.len()
    }
    /// Length of the state.
    pub fn nx(&self) -> usize {
        self.nq() + self.nu()
    }

    /// The model's sizes, for [`crate::contract::Shape`]s.
    pub fn sizes(&self) -> Sizes {
        let (nqd, nud) = self.constraints.unwrap_or((0, 0));
        Sizes {
            nq: self.nq(),
            nu: self.nu(),
            nr: self.nr(),
            np: self.np(),
            nvp: self.visual_points.len(),
            nvf: self.visual_frames.len(),
            nqd,
            nud,
            no: self.output_names.len(),
        }
    }

    /// The program of a kind, if it has one (`rhs` by LU has none: see [`Self::has`]).
    pub fn function(&self, kind: FnKind) -> Option<&Function> {
        self.functions.iter().find(|f| f.kind == kind)
    }

    /// Is the function generated for this model (per [`FnKind::presence`], and in its
    /// [`Self::subset`] if it has one)?
    pub fn has(&self, kind: FnKind) -> bool {
        if self
            .subset
            .as_ref()
            .is_some_and(|s| !s.closed.contains(&kind))
        {
            return false;
        }
        match kind.presence() {
            Presence::Always => true,
            Presence::Energy => self.function(kind).is_some(),
            Presence::Points => !self.visual_points.is_empty(),
            Presence::Frames => !self.visual_frames.is_empty(),
            Presence::Constraints => self.constraints.is_some(),
            Presence::RhsProgram => self.function(kind).is_some(),
        }
    }

    /// Run a function through the interpreter. `x` is `[q; u]`; `v` is only read by
    /// `mass_matrix_full_times_jacobian_x` and `outputs_at`. Returns the output row-major (`None` if the
    /// function is not generated for this model).
    ///
    /// # Panics
    /// If a slice is shorter than the model needs.
    pub fn eval(
        &self,
        kind: FnKind,
        x: &[f64],
        r: &[f64],
        t: f64,
        p: &[f64],
        v: &[f64],
    ) -> Option<Vec<f64>> {
        if !self.has(kind) {
            return None;
        }
        let mut out = vec![0.0; kind.shape().len(&self.sizes())];
        self.eval_into(kind, x, (r, t, v), p, &mut Scratch::default(), &mut out);
        Some(out)
    }

    /// [`Self::eval`] into `out` (row-major, [`FnKind::shape`]'s length) with `scratch` for
    /// the program's values: no allocation once `scratch` has grown. `inputs` is
    /// `(r, t, v)`. `rhs` by LU runs `mass_matrix_full` and `forcing_full` and solves with
    /// `crate::solve::lu::lu_solve`, by the `L D Lᵀ` loop `forcing_full` and `mass_matrix` and
    /// `crate::solve::ldlt_kernel::ldlt_solve`, exactly as the generated `rhs` does.
    ///
    /// # Panics
    /// If the function is not generated, `x` is shorter than `NX` or `out` has the wrong
    /// length.
    pub fn eval_into(
        &self,
        kind: FnKind,
        x: &[f64],
        inputs: (&[f64], f64, &[f64]),
        p: &[f64],
        scratch: &mut Scratch,
        out: &mut [f64],
    ) {
        let (r, t, v) = inputs;
        // Evaluated at the rate `rhs` gives: `rhs` first, then the other function.
        if let Some(inner) = kind.rates_from() {
            let mut rates = std::mem::take(&mut scratch.rates);
            rates.resize(self.nx(), 0.0);
            self.eval_into(FnKind::Rhs, x, (r, t, &[]), p, scratch, &mut rates);
            self.eval_into(inner, x, (r, t, &rates), p, scratch, out);
            scratch.rates = rates;
            return;
        }
        let nq = self.nq();
        let args = Args {
            q: &x[..nq],
            u: &x[nq..],
            r,
            t,
            p,
            v,
        };
        // `rhs` by a numeric solve: the matrix and `forcing_full`, then the very loop the
        // generated `rhs` runs, over the rows from `first` on.
        if let Some(matrix) = self.rhs_solve.matrix().filter(|_| kind == FnKind::Rhs) {
            let first = if matrix == FnKind::MassMatrix {
                self.nq()
            } else {
                0
            };
            let n = self.nx() - first;
            let m = self.function(matrix).expect("compiled with rhs");
            let f = self
                .function(FnKind::ForcingFull)
                .expect("compiled with rhs");
            let a = &mut scratch.matrix;
            a.resize(n * n, 0.0);
            self.run(m, &args, &mut scratch.values, &mut scratch.block, a);
            self.run(f, &args, &mut scratch.values, &mut scratch.block, out);
            let solve = match self.rhs_solve {
                RhsSolve::LdltKernel => crate::solve::ldlt_kernel::ldlt_solve,
                _ => crate::solve::lu::lu_solve,
            };
            solve(n, a, &mut out[first..]);
            return;
        }
        let f = self
            .function(kind)
            .unwrap_or_else(|| panic!("{} is not generated for this model", kind.name()));
        self.run(f, &args, &mut scratch.values, &mut scratch.block, out);
    }

    /// Run one function's program into `out`, and the function it calls for a block of its
    /// output ([`Function::embeds`]) into that block, as the generated code does.
    fn run(
        &self,
        f: &Function,
        args: &Args<'_>,
        values: &mut Vec<f64>,
        block: &mut Vec<f64>,
        out: &mut [f64],
    ) {
        f.tape.run_into(&f.program, args, values, out);
        if !f.embeds {
            return;
        }
        let (inner, r0, c0) = f
            .kind
            .embeddable_at(&self.sizes())
            .expect("only an embeddable function embeds");
        let g = self
            .function(inner)
            .expect("compiled with the function it embeds");
        let (rows, cols) = (g.program.outputs[0].rows, g.program.outputs[0].cols);
        block.resize(rows * cols, 0.0);
        g.tape.run_into(&g.program, args, values, block);
        let host_cols = f.program.outputs[0].cols;
        for (i, row) in block.chunks_exact(cols.max(1)).enumerate().take(rows) {
            let at = (r0 + i) * host_cols + c0;
            out[at..at + cols].copy_from_slice(row);
        }
    }

    /// A human-readable report: operation counts per function before and after each pass.
    pub fn stats_report(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let _ = writeln!(s, "model {}", self.name);
        let _ = writeln!(s, "rhs solve: {}", self.rhs_solve.name());
        let all = self
            .functions
            .iter()
            .map(|f| (f.kind.name(), f))
            .chain(Some((
                "mass_matrix_full + forcing_full (joint)",
                &self.joint_full,
            )));
        for (name, f) in all.filter(|(_, f)| !f.stats.is_empty()) {
            let _ = writeln!(s, "{name}:");
            for st in &f.stats {
                let _ = writeln!(s, "  {:<13} {}", st.pass, st.counts);
            }
        }
        s
    }
}
