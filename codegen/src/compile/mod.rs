//! From equations of motion to one optimized IR program per generated function.
//!
//! [`compile`] derives every contract output ([`crate::outputs`]), lowers each generated
//! function's outputs into its own program ([`crate::ir::lower`]; `rhs` lowers `M` and
//! `F_full` together and appends the `LDLᵀ` solve of [`crate::solve::ldlt`]) and runs the pass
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

mod choose;
mod jobs;
mod lower;
mod model;

use choose::*;
use jobs::*;
use lower::*;

pub(crate) use crate::contract::{
    EMBED_MIN_SPEEDS, FnKind, LDLT_KERNEL_MIN_SPEEDS, ORDER_N_MIN_SPEEDS, RhsSolve,
};
use crate::contract::{Presence, Sizes};
pub use model::{CompiledModel, Function, Scratch, Subset};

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
/// functions (`crate::contract::subset`): [`compile_only`], closed over the functions they call,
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
            crate::contract::subset::all_names()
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
    let [parameters, coordinates, speeds, inputs] = checked_names(ctx, &o)?;
    let sig = Signature::of(&o);
    let ctx = &*ctx;
    let rhs_solve = solve.unwrap_or_else(|| rhs_solve(ctx, &o));
    let asked = kinds;
    let embeds = embedding(ctx, &o);
    let kinds = closure(kinds, rhs_solve, &embeds);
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
