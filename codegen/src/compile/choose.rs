//! What a model's code is made of: how `rhs` solves, the sizes, and which functions call
//! another for a block.

use super::*;

/// How `rhs` solves ([`RhsSolve`]): by LU unless `M_full` is symmetric; by the `L D Lᵀ`
/// loop when `M_full = diag(I, M)` (the mass matrix's entries, node for node) and `M` has at
/// least [`LDLT_KERNEL_MIN_SPEEDS`] speeds; written out otherwise.
pub(super) fn rhs_solve(ctx: &Context, o: &Outputs) -> RhsSolve {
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
pub(super) fn dense_solve(ctx: &Context, o: &Outputs) -> RhsSolve {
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
pub(super) fn diag_i_m(ctx: &Context, o: &Outputs) -> bool {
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
pub(super) fn sizes(o: &Outputs) -> Sizes {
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
pub(super) fn output_of(o: &Outputs, kind: FnKind) -> Option<&Matrix> {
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
pub(super) fn embedding(ctx: &Context, o: &Outputs) -> Vec<FnKind> {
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
pub(super) fn without_block(ctx: &Context, o: &Outputs, host: FnKind) -> Matrix {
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

/// The functions to compile for `kinds`: with the ones they call at the rate `rhs` gives,
/// the matrices a numeric `rhs` solve runs, and the blocks of the functions in `embeds`.
pub(super) fn closure(kinds: &[FnKind], rhs_solve: RhsSolve, embeds: &[FnKind]) -> Vec<FnKind> {
    // A function evaluated at the rate `rhs` gives runs `rhs` and the other's program
    // (the calls every model's code makes, [`crate::contract::subset::calls`]).
    let calls: Vec<FnKind> = kinds
        .iter()
        .flat_map(|&k| crate::contract::subset::calls(k))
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
    let embedded: Vec<FnKind> = embeds
        .iter()
        .filter(|k| kinds.contains(k))
        .filter_map(|k| k.embeddable().map(|(inner, ..)| inner))
        .collect();
    kinds.extend(embedded);
    kinds
}
