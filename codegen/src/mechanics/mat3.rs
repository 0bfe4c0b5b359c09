//! 3 × 3 matrices and 3-vectors of expressions: the one home of the small linear algebra
//! that frames (direction cosines), vectors (cross products) and Kane's method (inertia
//! dyadics in a frame) share.

use crate::expr::{Context, ExprId};

/// A 3 × 3 matrix of expressions, row-major: `m[i][j]` is row `i`, column `j`.
pub(crate) type Mat3 = [[ExprId; 3]; 3];

/// Component triple of a vector in one frame.
pub(crate) type Vec3 = [ExprId; 3];

/// The identity.
pub(crate) fn identity(ctx: &Context) -> Mat3 {
    let (z, o) = (ctx.zero(), ctx.one());
    [[o, z, z], [z, o, z], [z, z, o]]
}

/// `a b`.
pub(crate) fn matmul(ctx: &mut Context, a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = identity(ctx);
    for i in 0..3 {
        for j in 0..3 {
            let terms: Vec<ExprId> = (0..3).map(|k| ctx.mul(a[i][k], b[k][j])).collect();
            out[i][j] = ctx.sum(terms);
        }
    }
    out
}

/// `aᵀ`.
pub(crate) fn transpose(a: &Mat3) -> Mat3 {
    let mut t = *a;
    for (i, row) in a.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            t[j][i] = v;
        }
    }
    t
}

/// `a v`.
pub(crate) fn matvec(ctx: &mut Context, a: &Mat3, v: Vec3) -> Vec3 {
    let mut out = [ctx.zero(); 3];
    for (i, row) in a.iter().enumerate() {
        let terms: Vec<ExprId> = (0..3).map(|k| ctx.mul(row[k], v[k])).collect();
        out[i] = ctx.sum(terms);
    }
    out
}

/// `a ± b` entry-wise (`sign` = 1 or −1).
pub(crate) fn add(ctx: &mut Context, a: &Mat3, b: &Mat3, sign: i128) -> Mat3 {
    let mut out = *a;
    for i in 0..3 {
        for j in 0..3 {
            let bj = if sign < 0 { ctx.neg(b[i][j]) } else { b[i][j] };
            out[i][j] = ctx.add(a[i][j], bj);
        }
    }
    out
}

/// `a × b` for component triples in the same frame.
pub(crate) fn cross3(ctx: &mut Context, a: Vec3, b: Vec3) -> Vec3 {
    let mut comp = |i: usize, j: usize| {
        let p = ctx.mul(a[i], b[j]);
        let q = ctx.mul(a[j], b[i]);
        ctx.sub(p, q)
    };
    [comp(1, 2), comp(2, 0), comp(0, 1)]
}

/// `[k]ₓ`, the cross-product matrix: `[k]ₓ v = k × v`.
pub(crate) fn cross_matrix(ctx: &mut Context, k: Vec3) -> Mat3 {
    let z = ctx.zero();
    let nk = k.map(|e| ctx.neg(e));
    [[z, nk[2], k[1]], [k[2], z, nk[0]], [nk[1], k[0], z]]
}

/// The non-zero products `aᵢ bᵢ` (their sum is `a · b`).
pub(crate) fn dot3_terms(ctx: &mut Context, a: Vec3, b: Vec3) -> Vec<ExprId> {
    let mut out = Vec::new();
    for i in 0..3 {
        if !ctx.is_zero(a[i]) && !ctx.is_zero(b[i]) {
            out.push(ctx.mul(a[i], b[i]));
        }
    }
    out
}

/// `a · b`.
pub(crate) fn dot3(ctx: &mut Context, a: Vec3, b: Vec3) -> ExprId {
    let t = dot3_terms(ctx, a, b);
    ctx.sum(t)
}

/// The rotation by `angle` about the unit axis `k` (components in the parent), as the
/// direction cosine matrix `ᴾR_B = cos θ · 1 + sin θ · [k]ₓ + (1 − cos θ) k kᵀ` (Rodrigues):
/// its columns are the rotated frame's unit vectors in the parent's basis.
pub(crate) fn rodrigues(ctx: &mut Context, angle: ExprId, k: Vec3) -> Mat3 {
    let (c, s) = (ctx.cos(angle), ctx.sin(angle));
    let one = ctx.one();
    let omc = ctx.sub(one, c);
    let kx = cross_matrix(ctx, k);
    let z = ctx.zero();
    let mut r = identity(ctx);
    for i in 0..3 {
        for j in 0..3 {
            let id = if i == j { c } else { z };
            let skew = ctx.mul(s, kx[i][j]);
            let kk = ctx.product([omc, k[i], k[j]]);
            r[i][j] = ctx.sum([id, skew, kk]);
        }
    }
    r
}
