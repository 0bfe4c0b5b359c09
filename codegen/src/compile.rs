//! From equations of motion to one optimized IR program per generated function.
//!
//! [`compile`] derives every contract output ([`crate::outputs`]), lowers each generated
//! function's outputs into its own program ([`crate::ir::lower`]; `rhs` lowers `M` and
//! `F_full` together and appends the `LDLᵀ` solve of [`crate::ir::ldlt`]) and runs the pass
//! pipeline ([`crate::ir::optimize`]). The Jacobians are taken on the optimized n-ary
//! programs of `F_full` and `M_full v` ([`crate::ir::diff`]), which `forcing_full` and both
//! Jacobians of `F_full` share. [`compile_only`] compiles just the functions a caller needs
//! (`eval` needs no `mass_matrix_full_times_jacobian_x`; a simulation without Jacobians
//! needs none of them). The result, a [`CompiledModel`], is what the emitter
//! writes and what the interpreter runs ([`CompiledModel::eval`]).

use crate::contract::{Presence, Sizes};
use crate::emit::ident::{check_identifier, check_model_name};
use crate::error::CodegenError;
use crate::expr::{Context, ExprId, Matrix, Node};
use crate::ir::{
    self, Args, Inst, Lowering, Observer, Output, PassStats, Program, Signature, Var,
    interpret_into,
};
use crate::mechanics::EquationsOfMotion;
use crate::outputs::{Outputs, derive_outputs};

pub use crate::contract::{Arg, FnKind, RhsSolve};

/// One generated function: its optimized program (one output) and the pass statistics.
#[derive(Clone, Debug)]
pub struct Function {
    /// Which function.
    pub kind: FnKind,
    /// The optimized program.
    pub program: Program,
    /// Operation counts after lowering and after each pass.
    pub stats: Vec<PassStats>,
}

/// Reusable buffers of [`CompiledModel::eval_into`].
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    values: Vec<f64>,
    matrix: Vec<f64>,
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
    /// Dependent coordinates and speeds (`NQD`, `NUD`), if the model is constrained.
    pub constraints: Option<(usize, usize)>,
    /// How `rhs` solves: by [`RhsSolve::Ldlt`] its program is in `functions`; by
    /// [`RhsSolve::Lu`] it has none (it runs `mass_matrix_full`, `forcing_full` and
    /// [`ir::lu::lu_solve`]).
    pub rhs_solve: RhsSolve,
    /// The functions with a program, in [`FnKind::ALL`] order (each present per
    /// [`FnKind::presence`]; only the requested ones after [`compile_only`]).
    pub functions: Vec<Function>,
    /// `mass_matrix_full` and `forcing_full` lowered and optimized as one program (for the
    /// op-count report: what they cost together).
    pub joint_full: Function,
}

fn atom_name(ctx: &Context, e: ExprId) -> String {
    match ctx.node(e) {
        Node::Sym(s) | Node::Dyn { sym: s, .. } => ctx.symbol_name(*s).to_string(),
        _ => String::from("?"),
    }
}

fn lower_one(
    ctx: &Context,
    sig: &Signature,
    mats: &[(&Matrix, &str)],
    obs: Observer<'_>,
) -> Result<(Program, Vec<PassStats>), CodegenError> {
    let mut l = Lowering::new(ctx, sig);
    let mut outs = Vec::new();
    for (m, name) in mats {
        outs.push(l.matrix(m, name)?);
    }
    Ok(ir::optimize_observed(l.finish(outs), obs))
}

/// A program lowered and through the n-ary stage of the pipeline, for several functions
/// to continue from.
type Staged = (Program, Vec<PassStats>);

fn lower_nary(
    ctx: &Context,
    sig: &Signature,
    m: &Matrix,
    name: &str,
    obs: Observer<'_>,
) -> Result<Staged, CodegenError> {
    let mut l = Lowering::new(ctx, sig);
    let out = l.matrix(m, name)?;
    Ok(ir::optimize_nary(l.finish(vec![out]), "lower", obs))
}

/// `M_full v` with `v` the input vector `Var::V`, through the n-ary stage.
fn lower_mass_times_v(
    ctx: &Context,
    sig: &Signature,
    o: &Outputs,
    obs: Observer<'_>,
) -> Result<Staged, CodegenError> {
    let m = &o.mass_matrix_full;
    let mut l = Lowering::new(ctx, sig);
    let mut data = Vec::with_capacity(m.rows);
    for i in 0..m.rows {
        let mut terms = Vec::with_capacity(m.cols);
        for j in 0..m.cols {
            let e = m.get(i, j);
            if ctx.is_zero(e) {
                continue;
            }
            let mij = l.expr(e, "mass_matrix_full")?;
            let b = l.builder();
            let vj = b.push(Inst::Input(Var::V(j)));
            // `M_ij v_j` as one product (as the DAG would multiply it), so that the n-ary
            // passes see the factors of `M_ij` next to `v_j`.
            let (coeff, mut factors) = match b.inst(mij) {
                Inst::Prod { coeff, factors } => (*coeff, factors.clone()),
                _ => (ir::F64(1.0), vec![(mij, 1)]),
            };
            factors.push((vj, 1));
            factors.sort_unstable();
            let t = b.push(Inst::Prod { coeff, factors });
            terms.push((t, ir::F64(1.0)));
        }
        let b = l.builder();
        data.push(match terms.as_slice() {
            [] => b.constant(0.0),
            _ => b.push(Inst::Sum {
                constant: ir::F64(0.0),
                terms,
            }),
        });
    }
    let out = Output {
        name: "mass_matrix_full_times_v".into(),
        rows: m.rows,
        cols: 1,
        data,
    };
    Ok(ir::optimize_nary(l.finish(vec![out]), "lower", obs))
}

/// The Jacobian of a staged program with respect to `wrt`, optimized; its statistics
/// continue those of the program it differentiates.
fn jacobian(
    base: &Staged,
    wrt: &[Var],
    name: &str,
    obs: Observer<'_>,
) -> (Program, Vec<PassStats>) {
    let j = ir::diff::jacobian(&base.0, wrt, name);
    let (j, more) = ir::optimize_nary(j, "diff", obs);
    let mut stats = base.1.clone();
    stats.extend(more);
    ir::optimize_binary(j, stats, obs)
}

/// Is `M_full` structurally symmetric (equal ids across the diagonal)?
fn symmetric(m: &Matrix) -> bool {
    (0..m.rows).all(|i| (0..i).all(|j| m.get(i, j) == m.get(j, i)))
}

/// The `rhs` program: `M_full ẋ = F_full` solved by blocks when `M_full` is block diagonal
/// (an identity block is a copy), otherwise by one `LDLᵀ` of the whole `M_full`.
fn lower_rhs(
    ctx: &Context,
    sig: &Signature,
    o: &Outputs,
    obs: Observer<'_>,
) -> Result<(Program, Vec<PassStats>), CodegenError> {
    let nq = o.q.len();
    let nx = nq + o.u.len();
    let m = &o.mass_matrix_full;
    let off_zero = (0..nq).all(|i| (nq..nx).all(|j| ctx.is_zero(m.get(i, j))));
    let blocks: Vec<(usize, usize)> = if off_zero {
        vec![(0, nq), (nq, nx)]
    } else {
        vec![(0, nx)]
    };
    let mut l = Lowering::new(ctx, sig);
    let mut f = Vec::with_capacity(nx);
    for i in 0..nx {
        f.push(l.expr(o.forcing_full.get(i, 0), "forcing_full")?);
    }
    let mut xdot = Vec::with_capacity(nx);
    for (lo, hi) in blocks {
        let identity = (lo..hi)
            .all(|i| (lo..hi).all(|j| m.get(i, j) == if i == j { ctx.one() } else { ctx.zero() }));
        if identity {
            xdot.extend_from_slice(&f[lo..hi]);
            continue;
        }
        let mut lower = Vec::with_capacity(hi - lo);
        for i in lo..hi {
            let mut row = Vec::with_capacity(i - lo + 1);
            for j in lo..=i {
                row.push(l.expr(m.get(i, j), "mass_matrix_full")?);
            }
            lower.push(row);
        }
        let y = ir::ldlt::solve(l.builder(), &lower, &f[lo..hi]);
        xdot.extend(y);
    }
    let out = Output {
        name: "rhs".into(),
        rows: nx,
        cols: 1,
        data: xdot,
    };
    Ok(ir::optimize_observed(l.finish(vec![out]), obs))
}

fn check_names(what: &'static str, names: &[String]) -> Result<(), CodegenError> {
    for n in names {
        check_identifier(what, n)?;
    }
    Ok(())
}

/// The model's input names, for errors.
struct InputNames<'a> {
    q: &'a [String],
    u: &'a [String],
    r: &'a [String],
    p: &'a [String],
}

/// Every input a function's program reads must be one of its contract arguments (a point
/// position that depends on a speed, or a configuration constraint on time, is an error).
fn check_inputs(kind: FnKind, p: &Program, names: &InputNames<'_>) -> Result<(), CodegenError> {
    let nq = names.q.len();
    for inst in &p.insts {
        let Inst::Input(v) = *inst else { continue };
        if kind.locate(v, nq).is_none() {
            let what = match v {
                ir::Var::Q(i) => format!("the coordinate `{}`", names.q[i]),
                ir::Var::U(i) => format!("the speed `{}`", names.u[i]),
                ir::Var::R(i) => format!("the input `{}`", names.r[i]),
                ir::Var::P(i) => format!("the parameter `{}`", names.p[i]),
                ir::Var::T => "time `t`".to_string(),
                ir::Var::V(i) => format!("`v[{i}]`"),
            };
            let args: Vec<&str> = kind.args().iter().map(|a| a.name()).collect();
            return Err(CodegenError::Invalid(format!(
                "`{}` depends on {what}, but its arguments are ({})",
                kind.name(),
                args.join(", ")
            )));
        }
    }
    Ok(())
}

/// Compile `eom`: every function of the contract (see the module docs).
pub fn compile(ctx: &mut Context, eom: &EquationsOfMotion) -> Result<CompiledModel, CodegenError> {
    compile_only(ctx, eom, &FnKind::ALL)
}

/// Compile only the functions in `kinds` (and the joint `M_full + F_full` report program);
/// [`CompiledModel::function`] is `None` for the others.
pub fn compile_only(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
    kinds: &[FnKind],
) -> Result<CompiledModel, CodegenError> {
    compile_observed(ctx, eom, kinds, &mut |_, _, _| {})
}

/// [`compile_only`], showing every intermediate program of every function to `observe`
/// (the function, the stage and the program after it). The staged `forcing_full` that its
/// Jacobians differentiate is shown once, as [`FnKind::ForcingFull`]'s.
pub fn compile_observed(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
    kinds: &[FnKind],
    observe: &mut dyn FnMut(FnKind, &'static str, &Program),
) -> Result<CompiledModel, CodegenError> {
    check_model_name(&eom.name)?;
    let o = derive_outputs(ctx, eom)?;
    let parameters: Vec<String> = o.p.iter().map(|&e| atom_name(ctx, e)).collect();
    let coordinates: Vec<String> = o.q.iter().map(|&e| atom_name(ctx, e)).collect();
    let speeds: Vec<String> = o.u.iter().map(|&e| atom_name(ctx, e)).collect();
    let inputs: Vec<String> = o.r.iter().map(|&e| atom_name(ctx, e)).collect();
    check_names("parameter name", &parameters)?;
    check_names("coordinate name", &coordinates)?;
    check_names("speed name", &speeds)?;
    check_names("input name", &inputs)?;
    let mut all: Vec<&String> = parameters
        .iter()
        .chain(&coordinates)
        .chain(&speeds)
        .chain(&inputs)
        .collect();
    all.sort();
    if let Some(w) = all.windows(2).find(|w| w[0] == w[1]) {
        return Err(CodegenError::Invalid(format!(
            "the name `{}` is used twice",
            w[0]
        )));
    }
    for (name, &v) in parameters.iter().zip(&o.default_params) {
        if !v.is_finite() {
            return Err(CodegenError::NonFinite {
                what: format!("the default value of parameter `{name}`"),
                value: v,
            });
        }
    }
    let sig = Signature::of(&o);
    let ctx = &*ctx;
    let rhs_solve = if o.constraints.is_some() || !symmetric(&o.mass_matrix_full) {
        RhsSolve::Lu
    } else {
        RhsSolve::Ldlt
    };
    let names = InputNames {
        q: &coordinates,
        u: &speeds,
        r: &inputs,
        p: &parameters,
    };
    let x: Vec<Var> = (0..o.q.len())
        .map(Var::Q)
        .chain((0..o.u.len()).map(Var::U))
        .collect();
    let r: Vec<Var> = (0..o.r.len()).map(Var::R).collect();
    let needs_f = [
        FnKind::ForcingFull,
        FnKind::ForcingFullJacobianX,
        FnKind::ForcingFullJacobianR,
    ]
    .iter()
    .any(|k| kinds.contains(k));
    let staged_f = match needs_f {
        true => Some(lower_nary(
            ctx,
            &sig,
            &o.forcing_full,
            FnKind::ForcingFull.name(),
            &mut |s, p| observe(FnKind::ForcingFull, s, p),
        )?),
        false => None,
    };
    let staged_f = || staged_f.as_ref().expect("forcing_full staged");
    let mut functions = Vec::new();
    for kind in FnKind::ALL.into_iter().filter(|k| kinds.contains(k)) {
        let c = o.constraints.as_ref();
        let obs = &mut |s: &'static str, p: &Program| observe(kind, s, p);
        let one = |m: &Matrix, obs: Observer<'_>| {
            lower_one(ctx, &sig, &[(m, kind.name())], obs).map(Some)
        };
        let lowered = match kind {
            FnKind::MassMatrix => one(&o.mass_matrix, obs)?,
            FnKind::Forcing => one(&o.forcing, obs)?,
            FnKind::MassMatrixFull => one(&o.mass_matrix_full, obs)?,
            FnKind::ForcingFull => {
                let (p, s) = staged_f().clone();
                Some(ir::optimize_binary(p, s, obs))
            }
            FnKind::ForcingFullJacobianX => Some(jacobian(staged_f(), &x, kind.name(), obs)),
            FnKind::ForcingFullJacobianR => Some(jacobian(staged_f(), &r, kind.name(), obs)),
            FnKind::MassMatrixFullTimesJacobianX => {
                let mv = lower_mass_times_v(ctx, &sig, &o, obs)?;
                Some(jacobian(&mv, &x, kind.name(), obs))
            }
            FnKind::Rhs => match rhs_solve {
                RhsSolve::Ldlt => Some(lower_rhs(ctx, &sig, &o, obs)?),
                RhsSolve::Lu => None,
            },
            FnKind::TotalEnergy => match &o.total_energy {
                Some(e) => one(e, obs)?,
                None => None,
            },
            FnKind::PointPositions if o.point_names.is_empty() => None,
            FnKind::PointPositions => one(&o.point_positions, obs)?,
            FnKind::ConfigurationConstraints => match c {
                Some(c) => one(&c.configuration, obs)?,
                None => None,
            },
            FnKind::ConfigurationConstraintsJacobianQ => match c {
                Some(c) => one(&c.configuration_jacobian_q, obs)?,
                None => None,
            },
            FnKind::VelocityConstraints => match c {
                Some(c) => one(&c.velocity, obs)?,
                None => None,
            },
            FnKind::VelocityConstraintsJacobianQ => match c {
                Some(c) => one(&c.velocity_jacobian_q, obs)?,
                None => None,
            },
            FnKind::VelocityConstraintsJacobianU => match c {
                Some(c) => one(&c.velocity_jacobian_u, obs)?,
                None => None,
            },
        };
        let Some((program, stats)) = lowered else {
            continue;
        };
        check_inputs(kind, &program, &names)?;
        functions.push(Function {
            kind,
            program,
            stats,
        });
    }
    let (program, stats) = lower_one(
        ctx,
        &sig,
        &[
            (&o.mass_matrix_full, "mass_matrix_full"),
            (&o.forcing_full, "forcing_full"),
        ],
        &mut |_, _| {},
    )?;
    let joint_full = Function {
        kind: FnKind::MassMatrixFull,
        program,
        stats,
    };
    Ok(CompiledModel {
        name: o.name.clone(),
        parameters,
        coordinates,
        speeds,
        inputs,
        default_parameters: o.default_params.clone(),
        visual_points: o.point_names.clone(),
        constraints: o.constraints.as_ref().map(|c| (c.nqd, c.nud)),
        rhs_solve,
        functions,
        joint_full,
    })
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
            nqd,
            nud,
        }
    }

    /// The program of a kind, if it has one (`rhs` by LU has none: see [`Self::has`]).
    pub fn function(&self, kind: FnKind) -> Option<&Function> {
        self.functions.iter().find(|f| f.kind == kind)
    }

    /// Is the function generated for this model (per [`FnKind::presence`])?
    pub fn has(&self, kind: FnKind) -> bool {
        match kind.presence() {
            Presence::Always => true,
            Presence::Energy => self.function(kind).is_some(),
            Presence::Points => !self.visual_points.is_empty(),
            Presence::Constraints => self.constraints.is_some(),
        }
    }

    /// Run a function through the interpreter. `x` is `[q; u]`; `v` is only read by
    /// `mass_matrix_full_times_jacobian_x`. Returns the output row-major (`None` if the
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
    /// [`ir::lu::lu_solve`], exactly as the generated `rhs` does.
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
        let nq = self.nq();
        let args = Args {
            q: &x[..nq],
            u: &x[nq..],
            r,
            t,
            p,
            v,
        };
        if kind == FnKind::Rhs && self.rhs_solve == RhsSolve::Lu {
            let nx = self.nx();
            let (m, f) = (
                self.function(FnKind::MassMatrixFull)
                    .expect("mass_matrix_full"),
                self.function(FnKind::ForcingFull).expect("forcing_full"),
            );
            let a = &mut scratch.matrix;
            a.resize(nx * nx, 0.0);
            interpret_into(&m.program, &args, &mut scratch.values, a);
            interpret_into(&f.program, &args, &mut scratch.values, out);
            ir::lu::lu_solve(nx, a, out);
            return;
        }
        let f = self
            .function(kind)
            .unwrap_or_else(|| panic!("{} is not generated for this model", kind.name()));
        interpret_into(&f.program, &args, &mut scratch.values, out);
    }

    /// A human-readable report: operation counts per function before and after each pass.
    pub fn stats_report(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let _ = writeln!(s, "model {}", self.name);
        let all = self
            .functions
            .iter()
            .map(|f| (f.kind.name(), f))
            .chain(Some((
                "mass_matrix_full + forcing_full (joint)",
                &self.joint_full,
            )));
        for (name, f) in all {
            let _ = writeln!(s, "{name}:");
            for st in &f.stats {
                let _ = writeln!(s, "  {:<13} {}", st.pass, st.counts);
            }
        }
        s
    }
}
