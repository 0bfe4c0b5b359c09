//! Lowering outputs to optimized programs: one program, the n-ary stage the Jacobians
//! differentiate, `M_full v`, the Jacobians, and `rhs` with its solve.

use super::*;

pub(super) fn atom_name(ctx: &Context, e: ExprId) -> String {
    match ctx.node(e) {
        Node::Sym(s) | Node::Dyn { sym: s, .. } => ctx.symbol_name(*s).to_string(),
        _ => String::from("?"),
    }
}

pub(super) fn lower_one(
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
pub(super) type Staged = (Program, Vec<PassStats>);

pub(super) fn lower_nary(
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
pub(super) fn lower_mass_times_v(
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
pub(super) fn jacobian(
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
pub(super) fn symmetric(m: &Matrix) -> bool {
    (0..m.rows).all(|i| (0..i).all(|j| m.get(i, j) == m.get(j, i)))
}

/// The `rhs` program through the n-ary stage: by [`RhsSolve::OrderN`] the order-n `ẋ`
/// lowered like any output; by [`RhsSolve::Ldlt`] `M_full ẋ = F_full` solved by blocks
/// when `M_full` is block diagonal (an identity block is a copy), otherwise by one `LDLᵀ`
/// of the whole `M_full`. Its Jacobians continue from it.
pub(super) fn lower_rhs(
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
        let y = crate::solve::ldlt::solve(l.builder(), &lower, &f[lo..hi]);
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
