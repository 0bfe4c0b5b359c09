//! The kinematic differential equations `k_q̇ q̇ + k_u u + f_k = 0` solved for `q̇`.
//!
//! Each equation must be linear in the rates `q̇` (its coefficients `k_q̇ = ∂/∂q̇` free of
//! every `q̇`); the rest may be any function of `q`, `u` and `t`. The solution
//! `q̇ = k_q̇⁻¹ (−(k_u u + f_k))` (SymPy's `kindiffdict`) comes from the pivot-safe solver of
//! [`crate::mechanics::linsolve`], so a triangular `k_q̇` (every kinematic equation of the
//! seed, `q̇ᵢ − uᵢ = 0`) costs no determinant.

use super::super::MechanicsError;
use super::super::linsolve::{self, SolveError, contains_any};
use crate::expr::hash::{FxHashMap, FxHashSet};
use crate::expr::{Context, ExprId, Matrix, Node};

/// The solved kinematics.
pub(super) struct Kinematics {
    /// `q̇ᵢ → expression in q, u, t`, in coordinate order.
    pub kindiff: Vec<(ExprId, ExprId)>,
    /// The same as a substitution map.
    pub map: FxHashMap<ExprId, ExprId>,
}

/// The time derivative node `ẋ` of a dynamic symbol `x`.
pub(super) fn dot_of(ctx: &mut Context, x: ExprId) -> Result<ExprId, MechanicsError> {
    match *ctx.node(x) {
        Node::Dyn { sym, order } => Ok(ctx.dyn_derivative(sym, order + 1)),
        _ => Err(MechanicsError::Unsupported(
            "coordinates and speeds must be dynamic symbols".into(),
        )),
    }
}

/// Solve `kd = 0` for the rates of `q`.
pub(super) fn solve_kinematics(
    ctx: &mut Context,
    q: &[ExprId],
    kd: &[ExprId],
) -> Result<Kinematics, MechanicsError> {
    let nq = q.len();
    if kd.len() != nq {
        return Err(MechanicsError::Count(format!(
            "{} kinematic differential equations for {nq} coordinates",
            kd.len()
        )));
    }
    let qdot: Vec<ExprId> = q
        .iter()
        .map(|&x| dot_of(ctx, x))
        .collect::<Result<_, _>>()?;
    let rates: FxHashSet<ExprId> = qdot.iter().copied().collect();
    let kdm = Matrix::column(kd.to_vec());
    let k = kdm.jacobian(ctx, &qdot)?;
    for i in 0..nq {
        for j in 0..nq {
            if contains_any(ctx, k.get(i, j), &rates) {
                return Err(MechanicsError::KinematicsNotLinear { index: i });
            }
        }
    }
    let zero: FxHashMap<ExprId, ExprId> = qdot.iter().map(|&v| (v, ctx.zero())).collect();
    let rest = ctx.subs_many(kd, &zero);
    let rhs: Vec<ExprId> = rest.iter().map(|&e| ctx.neg(e)).collect();
    let sol = linsolve::solve(ctx, &k, &Matrix::column(rhs)).map_err(|e| match e {
        SolveError::Singular => MechanicsError::KinematicsSingular,
        SolveError::TooLarge(n) => MechanicsError::Unsupported(format!(
            "the kinematic equations couple {n} coordinate rates in one block that cannot be \
             split (at most {} coupled rates, and a block no denser than {} minors, are \
             supported)",
            linsolve::MAX_CORE,
            linsolve::MINOR_BUDGET
        )),
    })?;
    ctx.check()?;
    let kindiff: Vec<(ExprId, ExprId)> = qdot.iter().copied().zip(sol.data).collect();
    let map = kindiff.iter().copied().collect();
    Ok(Kinematics { kindiff, map })
}
