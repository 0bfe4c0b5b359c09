//! One job per generated function: the shared environment, the programs, and the checks
//! of names and inputs.

use super::*;

/// What every function's compilation reads: the derived outputs, the signature, the state
/// and input variables, and `F_full` through the n-ary stage (if a function needs it).
pub(super) struct Env<'a> {
    pub(super) ctx: &'a Context,
    pub(super) sig: &'a Signature,
    pub(super) o: &'a Outputs,
    pub(super) x: Vec<Var>,
    pub(super) r: Vec<Var>,
    pub(super) staged_f: Option<Staged>,
    /// `rhs` through the n-ary stage, when it is a program and a function needs it.
    pub(super) staged_rhs: Option<Staged>,
    /// The functions that call another for a block ([`embedding`]).
    pub(super) embeds: Vec<FnKind>,
}

/// The rank of a function's expected compile time (0: the most expensive); the parallel
/// compiler starts with the expensive ones.
pub(super) fn cost_rank(kind: FnKind) -> usize {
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
pub(super) fn joint(env: &Env<'_>) -> Result<Staged, CodegenError> {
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
pub(super) fn function(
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

pub(super) fn check_names(what: &'static str, names: &[String]) -> Result<(), CodegenError> {
    for n in names {
        check_name(what, n)?;
    }
    Ok(())
}

/// The model's input names, for errors.
pub(super) struct InputNames<'a> {
    pub(super) q: &'a [String],
    pub(super) u: &'a [String],
    pub(super) r: &'a [String],
    pub(super) p: &'a [String],
}

/// Every input a function's program reads must be one of its contract arguments (a point
/// position that depends on a speed, or a configuration constraint on time, is an error).
pub(super) fn check_inputs(
    kind: FnKind,
    p: &Program,
    names: &InputNames<'_>,
) -> Result<(), CodegenError> {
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

/// The names of the parameters, coordinates, speeds and inputs, checked: each a valid name,
/// none used twice, every default parameter value finite.
pub(super) fn checked_names(ctx: &Context, o: &Outputs) -> Result<[Vec<String>; 4], CodegenError> {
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
    Ok([parameters, coordinates, speeds, inputs])
}
