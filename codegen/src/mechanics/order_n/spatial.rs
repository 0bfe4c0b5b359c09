//! Spatial vectors and matrices (Featherstone, *Rigid Body Dynamics Algorithms*, 2008,
//! ch. 2) as expression arrays, with every component in the inertial frame `N`.
//!
//! A motion vector is `(ω; v)`: the angular velocity, then the velocity of the body's
//! reference point (its mass centre). A force vector is `(n; f)`: the moment about that
//! point, then the force. Between a parent reference point `P` and a child's `C` with
//! `r = r_{C/P}` (both in `N`), the transport is
//!
//! ```text
//!     X = [[1, 0], [−[r]×, 1]]:   X (ω; v) = (ω; v + ω × r),   Xᵀ (n; f) = (n + r × f; f),
//! ```
//! and an inertia moves as `Xᵀ I X`. With no shift (`r = None`) `X` is the identity.
//! Zeros and ones fold on construction, so the structural zeros of a planar chain vanish.

use crate::expr::{Context, ExprId};
use crate::mechanics::mat3::{Vec3, cross3};

/// A spatial (motion or force) vector: `(angular; linear)`.
pub(super) type SVec = [ExprId; 6];
/// A spatial matrix, row-major.
pub(super) type SMat = [[ExprId; 6]; 6];

/// The zero vector.
pub(super) fn zero_vec(ctx: &Context) -> SVec {
    [ctx.zero(); 6]
}

/// The zero matrix.
pub(super) fn zero_mat(ctx: &Context) -> SMat {
    [[ctx.zero(); 6]; 6]
}

/// Is every component structurally zero?
pub(super) fn is_zero_vec(ctx: &Context, v: &SVec) -> bool {
    v.iter().all(|&e| ctx.is_zero(e))
}

fn split(v: &SVec) -> (Vec3, Vec3) {
    ([v[0], v[1], v[2]], [v[3], v[4], v[5]])
}

fn join(a: Vec3, b: Vec3) -> SVec {
    [a[0], a[1], a[2], b[0], b[1], b[2]]
}

/// `X v = (ω; v + ω × r)`.
pub(super) fn motion(ctx: &mut Context, r: Option<Vec3>, v: &SVec) -> SVec {
    let Some(r) = r else { return *v };
    let (w, lin) = split(v);
    let wr = cross3(ctx, w, r);
    let lin = [0, 1, 2].map(|i| ctx.add(lin[i], wr[i]));
    join(w, lin)
}

/// `Xᵀ f = (n + r × f; f)`.
pub(super) fn force(ctx: &mut Context, r: Option<Vec3>, f: &SVec) -> SVec {
    let Some(r) = r else { return *f };
    let (n, lin) = split(f);
    let rf = cross3(ctx, r, lin);
    let n = [0, 1, 2].map(|i| ctx.add(n[i], rf[i]));
    join(n, lin)
}

/// `Xᵀ I X` (column by column: `I X` applies `X` to each column's motion, then `Xᵀ` to each
/// column of the result as a force).
pub(super) fn inertia(ctx: &mut Context, r: Option<Vec3>, m: &SMat) -> SMat {
    if r.is_none() {
        return *m;
    }
    // I X: row i of I X is (X ᵀ (row i of I))ᵀ, since (I X)ᵢ = Xᵀ Iᵢᵀ for each row.
    let mut ix = zero_mat(ctx);
    for (i, row) in m.iter().enumerate() {
        ix[i] = force(ctx, r, row);
    }
    // Xᵀ (I X): apply Xᵀ to each column.
    let mut out = zero_mat(ctx);
    for j in 0..6 {
        let col: SVec = [0, 1, 2, 3, 4, 5].map(|i| ix[i][j]);
        let c = force(ctx, r, &col);
        for i in 0..6 {
            out[i][j] = c[i];
        }
    }
    out
}

/// `a · b`.
pub(super) fn dot(ctx: &mut Context, a: &SVec, b: &SVec) -> ExprId {
    let terms: Vec<ExprId> = (0..6).map(|i| ctx.mul(a[i], b[i])).collect();
    ctx.sum(terms)
}

/// `M v`.
pub(super) fn mat_vec(ctx: &mut Context, m: &SMat, v: &SVec) -> SVec {
    let mut out = zero_vec(ctx);
    for (i, row) in m.iter().enumerate() {
        out[i] = dot(ctx, row, v);
    }
    out
}

/// `a + s b` for a number `s` (`1` or `−1` in practice) or any scalar expression.
pub(super) fn axpy(ctx: &mut Context, a: &SVec, s: ExprId, b: &SVec) -> SVec {
    [0, 1, 2, 3, 4, 5].map(|i| {
        let t = ctx.mul(s, b[i]);
        ctx.add(a[i], t)
    })
}
