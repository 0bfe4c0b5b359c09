//! Dependent speeds: the velocity-level constraints and the reduction of Kane's equations.
//!
//! With `u = [u_ind; u_dep]` (p independent, m dependent) and velocity constraints
//! `f_v = B u + b = 0` (`B = ∂f_v/∂u`, split into `B_ind` and `B_dep`), the dependent speeds
//! are `u_dep = A_rs u_ind + b_rs` with `A_rs = −B_dep⁻¹ B_ind` (Kane & Levinson, §4.x), and
//! the equations of motion are the reduced ones (SymPy's `k_d`, `f_d`)
//!
//! ```text
//!     (Fr + Fr*)_ind + A_rsᵀ (Fr + Fr*)_dep = 0,
//! ```
//! then the constraints differentiated in time, `B u̇ + (Ḃ u + ḃ) = 0` (SymPy's `k_dnh`,
//! `f_dnh`). `B_dep⁻¹ = adj(B_dep) / det(B_dep)`: when the determinant `D` is a number the
//! reduced rows are formed with `A_rs` itself; otherwise they are multiplied through by `D`,
//! `D (Fr + Fr*)_ind − B_indᵀ adj(B_dep)ᵀ (Fr + Fr*)_dep = 0`, which has the same solutions
//! and no division at all, so no configuration makes a spurious `0/0` (M and f of a
//! constrained model are unique only up to such row scalings; `docs/model-format.md`).

use super::super::MechanicsError;
use super::super::linsolve::{self, contains_any};
use crate::expr::hash::{FxHashMap, FxHashSet};
use crate::expr::{Context, ExprId, Matrix};

/// The reduction of the dynamic rows.
pub(super) struct Reduction {
    /// The factor multiplying the independent rows (`1` or `det B_dep`).
    pub scale: ExprId,
    /// `scale · A_rsᵀ` (`p × m`).
    pub coeff: Matrix,
    /// `B = ∂f_v/∂u` (`m × nu`): the rows of `M` for the differentiated constraints.
    pub k_dnh: Matrix,
    /// `Ḃ u + ḃ` (`m`): minus the rows of `f` for the differentiated constraints.
    pub f_dnh: Vec<ExprId>,
}

/// The velocity-level constraints: `d/dt f_c` (rates substituted by `kd_map`), then the
/// nonholonomic constraints `f_nh` (rates substituted as well).
pub(super) fn velocity_constraints(
    ctx: &mut Context,
    f_c: &[ExprId],
    f_nh: &[ExprId],
    kd_map: &FxHashMap<ExprId, ExprId>,
) -> Vec<ExprId> {
    let mut out = Vec::with_capacity(f_c.len() + f_nh.len());
    for &c in f_c {
        let d = ctx.diff_t(c);
        out.push(ctx.subs(d, kd_map));
    }
    for &c in f_nh {
        out.push(ctx.subs(c, kd_map));
    }
    out
}

/// Form the reduction for the velocity constraints `f_v` (already in `q`, `u`, `t`), with
/// `p` independent speeds first in `u`.
pub(super) fn reduce(
    ctx: &mut Context,
    f_v: &[ExprId],
    u: &[ExprId],
    p: usize,
    udot: &[ExprId],
    kd_map: &FxHashMap<ExprId, ExprId>,
) -> Result<Reduction, MechanicsError> {
    let m = f_v.len();
    let nu = u.len();
    let speeds: FxHashSet<ExprId> = u.iter().copied().collect();
    let fm = Matrix::column(f_v.to_vec());
    let b = fm.jacobian(ctx, u)?;
    for i in 0..m {
        for j in 0..nu {
            if contains_any(ctx, b.get(i, j), &speeds) {
                return Err(MechanicsError::ConstraintNotLinear { index: i });
            }
        }
    }
    if m > linsolve::MAX_CORE {
        return Err(MechanicsError::Unsupported(format!(
            "{m} dependent speeds (at most {} are supported)",
            linsolve::MAX_CORE
        )));
    }
    let b_dep = Matrix {
        rows: m,
        cols: m,
        data: (0..m)
            .flat_map(|i| (p..nu).map(move |j| (i, j)))
            .map(|(i, j)| b.get(i, j))
            .collect(),
    };
    let (det, adj) = linsolve::det_adj(ctx, &b_dep).ok_or_else(|| {
        MechanicsError::Unsupported(format!(
            "{m} dependent speeds in constraints too dense to solve symbolically"
        ))
    })?;
    if linsolve::is_singular(ctx, det) {
        return Err(MechanicsError::ConstraintsSingular);
    }
    let numeric = ctx.as_num(det).is_some();
    let scale = if numeric { ctx.one() } else { det };
    let inv = if numeric { ctx.pow(det, -1) } else { ctx.one() };
    // coeff = −B_indᵀ adjᵀ (· 1/D when D is a number): entry (i, k) = −Σ_j B[j][i] adj[k][j].
    let mut coeff = Matrix::zeros(ctx, p, m);
    for i in 0..p {
        for k in 0..m {
            let terms: Vec<ExprId> = (0..m)
                .map(|j| ctx.mul(b.get(j, i), adj.get(k, j)))
                .collect();
            let s = ctx.sum(terms);
            let s = ctx.mul(s, inv);
            coeff.set(i, k, ctx.neg(s));
        }
    }
    // Differentiated constraints: d/dt f_v = B u̇ + (Ḃ u + ḃ).
    let udot_zero: FxHashMap<ExprId, ExprId> = udot.iter().map(|&v| (v, ctx.zero())).collect();
    let mut f_dnh = Vec::with_capacity(m);
    for &c in f_v {
        let d = ctx.diff_t(c);
        let d = ctx.subs(d, kd_map);
        f_dnh.push(ctx.subs(d, &udot_zero));
    }
    ctx.check()?;
    Ok(Reduction {
        scale,
        coeff,
        k_dnh: b,
        f_dnh,
    })
}
