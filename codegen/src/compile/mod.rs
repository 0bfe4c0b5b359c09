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

use crate::error::CodegenError;
use crate::expr::{Context, ExprId, Matrix, Node};
use crate::ident::{check_model_name, check_name};
use crate::ir::{self, Inst, Lowering, Observer, Output, PassStats, Program, Signature, Var};
use crate::mechanics::EquationsOfMotion;
use crate::outputs::{Outputs, derive_outputs};

mod model;

pub use crate::contract::{
    Arg, EMBED_MIN_SPEEDS, FnKind, LDLT_KERNEL_MIN_SPEEDS, ORDER_N_MIN_SPEEDS, RhsSolve,
};
use crate::contract::{Presence, Sizes};
pub use model::{CompiledModel, Function, Scratch, Subset};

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

/// The `rhs` program through the n-ary stage: by [`RhsSolve::OrderN`] the order-n `ẋ`
/// lowered like any output; by [`RhsSolve::Ldlt`] `M_full ẋ = F_full` solved by blocks
/// when `M_full` is block diagonal (an identity block is a copy), otherwise by one `LDLᵀ`
/// of the whole `M_full`. Its Jacobians continue from it.
fn lower_rhs(
    ctx: &Context,
    sig: &Signature,
    o: &Outputs,
    solve: RhsSolve,
    obs: Observer<'_>,
) -> Result<Staged, CodegenError> {
    if solve == RhsSolve::OrderN {
        let m = o.order_n_rhs.as_ref().expect("the order-n rhs");
        return lower_nary(ctx, sig, m, FnKind::Rhs.name(), obs);
    }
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
    Ok(ir::optimize_nary(l.finish(vec![out]), "lower", obs))
}

/// How `rhs` solves ([`RhsSolve`]): by LU unless `M_full` is symmetric; by the `L D Lᵀ`
/// loop when `M_full = diag(I, M)` (the mass matrix's entries, node for node) and `M` has at
/// least [`LDLT_KERNEL_MIN_SPEEDS`] speeds; written out otherwise.
fn rhs_solve(ctx: &Context, o: &Outputs) -> RhsSolve {
    if o.constraints.is_some() || !symmetric(&o.mass_matrix_full) {
        return RhsSolve::Lu;
    }
    if o.order_n_rhs.is_some() && o.u.len() >= ORDER_N_MIN_SPEEDS {
        return RhsSolve::OrderN;
    }
    dense_solve(ctx, o)
}

/// The dense solve: LU unless `M_full` is symmetric, the loop from
/// [`LDLT_KERNEL_MIN_SPEEDS`] speeds when `M_full = diag(I, M)`, else written out.
fn dense_solve(ctx: &Context, o: &Outputs) -> RhsSolve {
    if o.constraints.is_some() || !symmetric(&o.mass_matrix_full) {
        return RhsSolve::Lu;
    }
    if diag_i_m(ctx, o) && o.u.len() >= LDLT_KERNEL_MIN_SPEEDS {
        RhsSolve::LdltKernel
    } else {
        RhsSolve::Ldlt
    }
}

/// Is `M_full = diag(I, M)` with `M` the mass matrix's entries, node for node?
fn diag_i_m(ctx: &Context, o: &Outputs) -> bool {
    let (nq, nu) = (o.q.len(), o.u.len());
    let m = &o.mass_matrix_full;
    (0..nq + nu).all(|i| {
        (0..nq + nu).all(|j| match (i < nq, j < nq) {
            (true, true) => m.get(i, j) == if i == j { ctx.one() } else { ctx.zero() },
            (false, false) => m.get(i, j) == o.mass_matrix.get(i - nq, j - nq),
            _ => ctx.is_zero(m.get(i, j)),
        })
    })
}

/// The sizes of the derived outputs.
fn sizes(o: &Outputs) -> Sizes {
    let (nqd, nud) = o.constraints.as_ref().map_or((0, 0), |c| (c.nqd, c.nud));
    Sizes {
        nq: o.q.len(),
        nu: o.u.len(),
        nr: o.r.len(),
        np: o.p.len(),
        nvp: o.point_names.len(),
        nvf: o.frame_names.len(),
        nqd,
        nud,
        no: o.output_names.len(),
    }
}

/// A contract matrix of the derived outputs (the four [`FnKind::embeddable`] speaks of).
fn output_of(o: &Outputs, kind: FnKind) -> Option<&Matrix> {
    match kind {
        FnKind::MassMatrix => Some(&o.mass_matrix),
        FnKind::Forcing => Some(&o.forcing),
        FnKind::MassMatrixFull => Some(&o.mass_matrix_full),
        FnKind::ForcingFull => Some(&o.forcing_full),
        _ => None,
    }
}

/// The functions that call another for a block of their output: those whose
/// [`FnKind::embeddable`] block is the other's output node for node, from
/// [`EMBED_MIN_SPEEDS`] speeds on.
fn embedding(ctx: &Context, o: &Outputs) -> Vec<FnKind> {
    if o.u.len() < EMBED_MIN_SPEEDS {
        return Vec::new();
    }
    let sizes = sizes(o);
    FnKind::ALL
        .into_iter()
        .filter(|&host| {
            let Some((inner, r0, c0)) = host.embeddable_at(&sizes) else {
                return false;
            };
            let (Some(h), Some(b)) = (output_of(o, host), output_of(o, inner)) else {
                return false;
            };
            let fits = r0 + b.rows <= h.rows && c0 + b.cols <= h.cols;
            fits && (0..b.rows).all(|i| (0..b.cols).all(|j| h.get(r0 + i, c0 + j) == b.get(i, j)))
                // Calling for a block of zeros would save nothing.
                && b.data.iter().any(|&e| !ctx.is_zero(e))
        })
        .collect()
}

/// `host`'s matrix with its embedded block ([`FnKind::embeddable`]) set to zero: what its
/// own program computes when it calls the other function for the block.
fn without_block(ctx: &Context, o: &Outputs, host: FnKind) -> Matrix {
    let mut m = output_of(o, host).expect("an embeddable function").clone();
    let (inner, r0, c0) = host
        .embeddable_at(&sizes(o))
        .expect("an embeddable function");
    let b = output_of(o, inner).expect("an embeddable function");
    for i in 0..b.rows {
        for j in 0..b.cols {
            m.data[(r0 + i) * m.cols + c0 + j] = ctx.zero();
        }
    }
    m
}

/// What every function's compilation reads: the derived outputs, the signature, the state
/// and input variables, and `F_full` through the n-ary stage (if a function needs it).
struct Env<'a> {
    ctx: &'a Context,
    sig: &'a Signature,
    o: &'a Outputs,
    x: Vec<Var>,
    r: Vec<Var>,
    staged_f: Option<Staged>,
    /// `rhs` through the n-ary stage, when it is a program and a function needs it.
    staged_rhs: Option<Staged>,
    /// The functions that call another for a block ([`embedding`]).
    embeds: Vec<FnKind>,
}

/// The rank of a function's expected compile time (0: the most expensive); the parallel
/// compiler starts with the expensive ones.
fn cost_rank(kind: FnKind) -> usize {
    match kind {
        FnKind::Rhs => 0,
        FnKind::ForcingFullJacobianX => 1,
        FnKind::MassMatrixFullTimesJacobianX => 2,
        FnKind::MassMatrixFull => 3,
        FnKind::MassMatrix => 4,
        _ => 5,
    }
}

/// The joint `M_full + F_full` program (for the op-count report).
fn joint(env: &Env<'_>) -> Result<Staged, CodegenError> {
    let o = env.o;
    lower_one(
        env.ctx,
        env.sig,
        &[
            (&o.mass_matrix_full, "mass_matrix_full"),
            (&o.forcing_full, "forcing_full"),
        ],
        &mut |_, _| {},
    )
}

/// One function's optimized program (`None` if the model has no such function).
fn function(
    env: &Env<'_>,
    kind: FnKind,
    obs: Observer<'_>,
) -> Result<Option<Staged>, CodegenError> {
    let (ctx, sig, o) = (env.ctx, env.sig, env.o);
    let staged_f = || env.staged_f.as_ref().expect("forcing_full staged");
    let c = o.constraints.as_ref();
    let one =
        |m: &Matrix, obs: Observer<'_>| lower_one(ctx, sig, &[(m, kind.name())], obs).map(Some);
    if env.embeds.contains(&kind) {
        return one(&without_block(ctx, o, kind), obs);
    }
    Ok(match kind {
        FnKind::MassMatrix => one(&o.mass_matrix, obs)?,
        FnKind::Forcing => one(&o.forcing, obs)?,
        FnKind::MassMatrixFull => one(&o.mass_matrix_full, obs)?,
        FnKind::ForcingFull => {
            let (p, s) = staged_f().clone();
            Some(ir::optimize_binary(p, s, obs))
        }
        FnKind::ForcingFullJacobianX => Some(jacobian(staged_f(), &env.x, kind.name(), obs)),
        FnKind::ForcingFullJacobianR => Some(jacobian(staged_f(), &env.r, kind.name(), obs)),
        FnKind::MassMatrixFullTimesJacobianX => {
            let mv = lower_mass_times_v(ctx, sig, o, obs)?;
            Some(jacobian(&mv, &env.x, kind.name(), obs))
        }
        FnKind::Rhs => env.staged_rhs.as_ref().map(|(p, s)| {
            let (p, s) = (p.clone(), s.clone());
            ir::optimize_binary(p, s, obs)
        }),
        FnKind::RhsJacobianX => env
            .staged_rhs
            .as_ref()
            .map(|st| jacobian(st, &env.x, kind.name(), obs)),
        FnKind::RhsJacobianR => env
            .staged_rhs
            .as_ref()
            .map(|st| jacobian(st, &env.r, kind.name(), obs)),
        FnKind::TotalEnergy => match &o.total_energy {
            Some(e) => one(e, obs)?,
            None => None,
        },
        FnKind::PointPositions if o.point_names.is_empty() => None,
        FnKind::PointPositions => one(&o.point_positions, obs)?,
        FnKind::FrameOrientations if o.frame_names.is_empty() => None,
        FnKind::FrameOrientations => one(&o.frame_orientations, obs)?,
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
        FnKind::OutputsAt => one(&o.outputs, obs)?,
        // `outputs_at` at the rate `rhs` gives ([`FnKind::rates_from`]).
        FnKind::Outputs => None,
    })
}

fn check_names(what: &'static str, names: &[String]) -> Result<(), CodegenError> {
    for n in names {
        check_name(what, n)?;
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
/// With the joint `M_full + F_full` program of the op-count report
/// ([`CompiledModel::joint_full`]).
pub fn compile(ctx: &mut Context, eom: &EquationsOfMotion) -> Result<CompiledModel, CodegenError> {
    compile_with(ctx, eom, &FnKind::ALL, None, true, false, None)
}

/// Compile only the functions in `kinds`; [`CompiledModel::function`] is `None` for the
/// others. The joint report program is not compiled: [`CompiledModel::joint_full`] is an
/// empty program without statistics (`compile_only(.., &FnKind::ALL)` is what writing a
/// crate needs).
pub fn compile_only(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
    kinds: &[FnKind],
) -> Result<CompiledModel, CodegenError> {
    compile_with(ctx, eom, kinds, None, false, false, None)
}

/// Compile the subset `kinds` of the contract for a crate or module that has only these
/// functions ([`crate::subset`]): [`compile_only`], closed over the functions they call,
/// with [`CompiledModel::subset`] set, so that the emitter writes only the closed list
/// ([`CompiledModel::has`]). A function asked for that the model does not have (drawn
/// points without `[visual]`, constraints of an unconstrained model, an energy the
/// mechanics layer does not give) is an error.
pub fn compile_subset(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
    kinds: &[FnKind],
) -> Result<CompiledModel, CodegenError> {
    compile_subset_choosing(ctx, eom, kinds, RhsChoice::Auto)
}

/// [`compile_subset`] with the `rhs` of `choice` (as [`compile_only_choosing`]).
pub fn compile_subset_choosing(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
    kinds: &[FnKind],
    choice: RhsChoice,
) -> Result<CompiledModel, CodegenError> {
    if kinds.is_empty() {
        return Err(CodegenError::Subset(format!(
            "the function list is empty; name one or more of: {}",
            crate::subset::all_names()
        )));
    }
    let solve = match choice {
        RhsChoice::Auto => None,
        RhsChoice::OrderN => Some(checked_solve(ctx, eom, RhsSolve::OrderN)?),
        RhsChoice::Dense => {
            let o = derive_outputs(ctx, eom)?;
            Some(dense_solve(ctx, &o))
        }
    };
    let model = compile_with(ctx, eom, kinds, None, false, true, solve)?;
    for &k in kinds {
        if !model.has(k) {
            let why = match k.presence() {
                Presence::Energy => "the mechanics layer gives no energy for it",
                Presence::Points => "it draws no points (no `[visual]` points)",
                Presence::Frames => "it draws no shapes on moving frames (no `[[visual.shapes]]`)",
                Presence::Constraints => "it has no constraints",
                Presence::RhsProgram => {
                    "its `rhs` is a numeric solve (LU or the LDLᵀ loop), not a program to \
                     differentiate"
                }
                Presence::Always => "internal error: a function of every model is missing",
            };
            return Err(CodegenError::Subset(format!(
                "the model `{}` has no function `{}`: {why}",
                model.name,
                k.name()
            )));
        }
    }
    Ok(model)
}

/// Which `rhs` a caller asks for (`pydy-gen --rhs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RhsChoice {
    /// By the size rule ([`ORDER_N_MIN_SPEEDS`]).
    #[default]
    Auto,
    /// The dense path, whatever the size.
    Dense,
    /// The order-n path (an error if the model is not a tree of joint rates).
    OrderN,
}

/// [`compile_only`] with the `rhs` of `choice`.
pub fn compile_only_choosing(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
    kinds: &[FnKind],
    choice: RhsChoice,
) -> Result<CompiledModel, CodegenError> {
    let solve = match choice {
        RhsChoice::Auto => return compile_only(ctx, eom, kinds),
        RhsChoice::OrderN => RhsSolve::OrderN,
        RhsChoice::Dense => {
            let o = derive_outputs(ctx, eom)?;
            dense_solve(ctx, &o)
        }
    };
    compile_only_with_rhs(ctx, eom, kinds, solve)
}

/// [`compile_only`] with `rhs` solved by `solve` instead of the size rule of
/// [`RhsSolve`] (tests compare the order-n and the dense `rhs` of one model). An error if
/// the model cannot be solved so: [`RhsSolve::OrderN`] without an order-n `u̇`, a symmetric
/// solve of an unsymmetric or constrained `M_full`, the loop without `M_full = diag(I, M)`.
pub fn compile_only_with_rhs(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
    kinds: &[FnKind],
    solve: RhsSolve,
) -> Result<CompiledModel, CodegenError> {
    let solve = checked_solve(ctx, eom, solve)?;
    compile_with(ctx, eom, kinds, None, false, false, Some(solve))
}

/// `solve` if the model's `rhs` can be solved so (see [`compile_only_with_rhs`]).
fn checked_solve(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
    solve: RhsSolve,
) -> Result<RhsSolve, CodegenError> {
    let o = derive_outputs(ctx, eom)?;
    let natural = rhs_solve(ctx, &o);
    let ok = match solve {
        RhsSolve::OrderN if o.order_n_rhs.is_none() => {
            return Err(CodegenError::Invalid(format!(
                "`{}` is not a kinematic tree whose speeds are joint rates (or it has \
                 constraints): no order-n rhs",
                eom.name
            )));
        }
        RhsSolve::OrderN => natural != RhsSolve::Lu,
        RhsSolve::Lu => true,
        RhsSolve::Ldlt => natural != RhsSolve::Lu,
        RhsSolve::LdltKernel => {
            natural == RhsSolve::LdltKernel || (natural != RhsSolve::Lu && diag_i_m(ctx, &o))
        }
    };
    if !ok {
        return Err(CodegenError::Invalid(format!(
            "`rhs` of `{}` cannot be solved as {}",
            eom.name,
            solve.name()
        )));
    }
    Ok(solve)
}

/// [`compile_only`] with the joint report program (as [`compile`]), showing every
/// intermediate program of every function to `observe` (the function, the stage and the
/// program after it). The staged `forcing_full` that its
/// Jacobians differentiate is shown once, as [`FnKind::ForcingFull`]'s.
pub fn compile_observed(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
    kinds: &[FnKind],
    observe: &mut dyn FnMut(FnKind, &'static str, &Program),
) -> Result<CompiledModel, CodegenError> {
    compile_with(ctx, eom, kinds, Some(observe), true, false, None)
}

/// Sees every intermediate program of every function ([`compile_observed`]).
type FnObserver<'a> = &'a mut dyn FnMut(FnKind, &'static str, &Program);

/// Compile with an observer one function after the other, or without one on
/// [`crate::par::threads`] threads (the programs are the same either way: each function is
/// compiled on its own).
fn compile_with(
    ctx: &mut Context,
    eom: &EquationsOfMotion,
    kinds: &[FnKind],
    observe: Option<FnObserver<'_>>,
    with_joint: bool,
    as_subset: bool,
    solve: Option<RhsSolve>,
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
    let rhs_solve = solve.unwrap_or_else(|| rhs_solve(ctx, &o));
    let asked = kinds;
    // A function evaluated at the rate `rhs` gives runs `rhs` and the other's program
    // (the calls every model's code makes, [`crate::subset::calls`]).
    let calls: Vec<FnKind> = kinds
        .iter()
        .flat_map(|&k| crate::subset::calls(k))
        .collect();
    let kinds: Vec<FnKind> = kinds.iter().copied().chain(calls).collect();
    let kinds = &kinds[..];
    // `rhs` by a numeric solve runs the programs of the matrices it solves with.
    let rhs_needs = rhs_solve
        .matrix()
        .filter(|_| kinds.contains(&FnKind::Rhs))
        .map(|m| [m, FnKind::ForcingFull]);
    let mut kinds: Vec<FnKind> = kinds
        .iter()
        .copied()
        .chain(rhs_needs.into_iter().flatten())
        .collect();
    // A function that calls another for a block runs that one's program too.
    let embeds = embedding(ctx, &o);
    let embedded: Vec<FnKind> = embeds
        .iter()
        .filter(|k| kinds.contains(k))
        .filter_map(|k| k.embeddable().map(|(inner, ..)| inner))
        .collect();
    kinds.extend(embedded);
    let subset = as_subset.then(|| Subset {
        asked: FnKind::ALL
            .into_iter()
            .filter(|k| asked.contains(k))
            .collect(),
        closed: FnKind::ALL
            .into_iter()
            .filter(|k| kinds.contains(k))
            .collect(),
    });
    let names = InputNames {
        q: &coordinates,
        u: &speeds,
        r: &inputs,
        p: &parameters,
    };
    let needs_f = [
        FnKind::ForcingFull,
        FnKind::ForcingFullJacobianX,
        FnKind::ForcingFullJacobianR,
    ]
    .iter()
    .any(|k| kinds.contains(k));
    let mut noop = |_: FnKind, _: &'static str, _: &Program| {};
    let parallel = observe.is_none();
    let observe = observe.unwrap_or(&mut noop);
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
    let rhs_program = matches!(rhs_solve, RhsSolve::Ldlt | RhsSolve::OrderN);
    let needs_rhs = [FnKind::Rhs, FnKind::RhsJacobianX, FnKind::RhsJacobianR]
        .iter()
        .any(|k| kinds.contains(k));
    let staged_rhs = match rhs_program && needs_rhs {
        true => Some(lower_rhs(ctx, &sig, &o, rhs_solve, &mut |s, p| {
            observe(FnKind::Rhs, s, p)
        })?),
        false => None,
    };
    let env = Env {
        ctx,
        sig: &sig,
        o: &o,
        staged_rhs,
        x: (0..o.q.len())
            .map(Var::Q)
            .chain((0..o.u.len()).map(Var::U))
            .collect(),
        r: (0..o.r.len()).map(Var::R).collect(),
        staged_f,
        embeds,
    };
    let wanted: Vec<FnKind> = FnKind::ALL
        .into_iter()
        .filter(|k| kinds.contains(k))
        .collect();
    // Job `wanted.len()` is the joint `M_full + F_full` program of the op-count report.
    let job = |j: usize, obs: Observer<'_>| match wanted.get(j) {
        Some(&kind) => function(&env, kind, obs),
        None => joint(&env).map(Some),
    };
    let njobs = wanted.len() + usize::from(with_joint);
    let mut lowered: Vec<Result<Option<Staged>, CodegenError>> = if parallel {
        crate::par::map_ranked(
            njobs,
            |j| wanted.get(j).map_or(5, |&k| cost_rank(k)),
            |j| job(j, &mut |_, _| {}),
        )
    } else {
        (0..njobs)
            .map(|j| match wanted.get(j) {
                Some(&kind) => job(j, &mut |s, p| observe(kind, s, p)),
                None => job(j, &mut |_, _| {}),
            })
            .collect()
    };
    let (program, stats) = match with_joint {
        true => lowered
            .pop()
            .expect("the joint job")?
            .expect("the joint program"),
        false => (Program::default(), Vec::new()),
    };
    let joint_full = Function {
        kind: FnKind::MassMatrixFull,
        embeds: false,
        tape: ir::Tape::default(),
        program,
        stats,
    };
    let mut functions = Vec::new();
    for (kind, lowered) in wanted.into_iter().zip(lowered) {
        let Some((program, stats)) = lowered? else {
            continue;
        };
        check_inputs(kind, &program, &names)?;
        functions.push(Function {
            kind,
            embeds: env.embeds.contains(&kind),
            tape: ir::Tape::new(&program),
            program,
            stats,
        });
    }
    Ok(CompiledModel {
        name: o.name.clone(),
        parameters,
        coordinates,
        speeds,
        inputs,
        default_parameters: o.default_params.clone(),
        visual_points: o.point_names.clone(),
        visual_frames: o.frame_names.clone(),
        output_names: o.output_names.clone(),
        constraints: o.constraints.as_ref().map(|c| (c.nqd, c.nud)),
        rhs_solve,
        functions,
        joint_full,
        subset,
    })
}
