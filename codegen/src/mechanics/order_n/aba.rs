//! The articulated-body algorithm (Featherstone, *Rigid Body Dynamics Algorithms*, 2008,
//! §7.3) on the tree of [`super::tree`], expanded symbolically.
//!
//! With joint rates `w` (`V_b = X_b V_p + S_b w_b`, `S_b` the owned columns of `P_b`) and
//! `τ = A⁻ᵀ Fᵣ`, Kane's equations are `S_bᵀ f_b = τ_b` for every body, where
//! `f_b = I_b z_b + β_b + Σ_children X_cᵀ f_c` and `z_b = X_b z_p + S_b ẇ_b` (`z` the
//! accelerations without the velocity terms, which `β` holds). Inward, from the leaves:
//!
//! ```text
//!     Iᴬ_b = I_b + Σ_c X_cᵀ Iᵃ_c X_c,        pᴬ_b = β_b + Σ_c X_cᵀ pᵃ_c
//!     U = Iᴬ S,   D = Sᵀ U,   ũ = τ_b − Sᵀ pᴬ_b
//!     Iᵃ_b = Iᴬ_b − U D⁻¹ Uᵀ,                 pᵃ_b = pᴬ_b + U D⁻¹ ũ
//! ```
//! and outward, from the roots (`z = 0` on the ground):
//!
//! ```text
//!     z′ = X_b z_p,   ẇ_b = D⁻¹ (ũ − Uᵀ z′),   z_b = z′ + S ẇ_b.
//! ```
//! `D` is `k × k` for a body owning `k` speeds, solved by a symbolic `L Δ Lᵀ`; a body owning
//! none only adds its inertia. Every step is a fixed number of operations per body, so the
//! expanded `ẇ` has `O(n)` distinct nodes.

use super::input::SpatialBody;
use super::spatial::{SMat, SVec, axpy, dot, force, inertia, mat_vec, motion, zero_vec};
use super::tree::Tree;
use crate::expr::{Context, ExprId};

/// A body's joint in the articulated-body recursion.
struct Joint {
    s: Vec<SVec>,
    u: Vec<SVec>,
    l: Vec<Vec<ExprId>>,
    diag: Vec<ExprId>,
    rhs: Vec<ExprId>,
}

/// `D = L Δ Lᵀ` of a small symmetric symbolic matrix; `None` if a pivot is structurally
/// zero.
fn ldlt(ctx: &mut Context, d: &[Vec<ExprId>]) -> Option<(Vec<Vec<ExprId>>, Vec<ExprId>)> {
    let k = d.len();
    let mut l = vec![vec![ctx.zero(); k]; k];
    let mut diag = Vec::with_capacity(k);
    for j in 0..k {
        let mut t = vec![d[j][j]];
        for m in 0..j {
            let p = ctx.product([l[j][m], l[j][m], diag[m]]);
            t.push(ctx.neg(p));
        }
        let dj = ctx.sum(t);
        if ctx.is_zero(dj) {
            return None;
        }
        diag.push(dj);
        for i in j + 1..k {
            let mut t = vec![d[i][j]];
            for m in 0..j {
                let p = ctx.product([l[i][m], l[j][m], diag[m]]);
                t.push(ctx.neg(p));
            }
            let s = ctx.sum(t);
            l[i][j] = ctx.div(s, dj);
        }
        l[j][j] = ctx.one();
    }
    Some((l, diag))
}

/// `x = D⁻¹ b` from `L Δ Lᵀ`.
fn ldlt_solve(ctx: &mut Context, l: &[Vec<ExprId>], diag: &[ExprId], b: &[ExprId]) -> Vec<ExprId> {
    let k = b.len();
    let mut y: Vec<ExprId> = Vec::with_capacity(k);
    for i in 0..k {
        let mut t = vec![b[i]];
        for (m, &ym) in y.iter().enumerate() {
            let p = ctx.mul(l[i][m], ym);
            t.push(ctx.neg(p));
        }
        y.push(ctx.sum(t));
    }
    let mut x = vec![ctx.zero(); k];
    for i in (0..k).rev() {
        let yi = ctx.div(y[i], diag[i]);
        let mut t = vec![yi];
        for m in i + 1..k {
            let p = ctx.mul(l[m][i], x[m]);
            t.push(ctx.neg(p));
        }
        x[i] = ctx.sum(t);
    }
    x
}

fn sum_mats(ctx: &mut Context, base: &SMat, more: &[SMat]) -> SMat {
    let mut out = *base;
    for (i, row) in out.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            let terms: Vec<ExprId> = std::iter::once(base[i][j])
                .chain(more.iter().map(|m| m[i][j]))
                .collect();
            *e = ctx.sum(terms);
        }
    }
    out
}

fn sum_vecs(ctx: &mut Context, base: &SVec, more: &[SVec]) -> SVec {
    [0, 1, 2, 3, 4, 5].map(|i| {
        let terms: Vec<ExprId> = std::iter::once(base[i])
            .chain(more.iter().map(|v| v[i]))
            .collect();
        ctx.sum(terms)
    })
}

/// The inward pass for one body: its joint, and what it hands its parent
/// (`Iᵃ`, `pᵃ`).
fn articulate(
    ctx: &mut Context,
    ia: SMat,
    pa: SVec,
    s: Vec<SVec>,
    tau: Vec<ExprId>,
) -> Option<(Joint, SMat, SVec)> {
    let u: Vec<SVec> = s.iter().map(|si| mat_vec(ctx, &ia, si)).collect();
    let k = s.len();
    let d: Vec<Vec<ExprId>> = (0..k)
        .map(|i| (0..k).map(|j| dot(ctx, &s[i], &u[j])).collect())
        .collect();
    let rhs: Vec<ExprId> = (0..k)
        .map(|i| {
            let sp = dot(ctx, &s[i], &pa);
            ctx.sub(tau[i], sp)
        })
        .collect();
    let (l, diag) = ldlt(ctx, &d)?;
    let mut ia_out = ia;
    for c in 0..6 {
        let col: Vec<ExprId> = u.iter().map(|ui| ui[c]).collect();
        let y = ldlt_solve(ctx, &l, &diag, &col);
        for (r, row) in ia_out.iter_mut().enumerate() {
            let mut t = vec![row[c]];
            for (ui, &yi) in u.iter().zip(&y) {
                let p = ctx.mul(ui[r], yi);
                t.push(ctx.neg(p));
            }
            row[c] = ctx.sum(t);
        }
    }
    let g = ldlt_solve(ctx, &l, &diag, &rhs);
    let mut pa_out = pa;
    for (ui, &gi) in u.iter().zip(&g) {
        pa_out = axpy(ctx, &pa_out, gi, ui);
    }
    let joint = Joint { s, u, l, diag, rhs };
    Some((joint, ia_out, pa_out))
}

/// `ẇ` for every speed (indexed by speed), or `None` if a joint's `D` is structurally
/// singular.
pub(super) fn joint_accelerations(
    ctx: &mut Context,
    tree: &Tree,
    bodies: &[SpatialBody],
    tau: &[ExprId],
) -> Option<Vec<ExprId>> {
    let nb = bodies.len();
    let mut child_i: Vec<Vec<SMat>> = vec![Vec::new(); nb];
    let mut child_p: Vec<Vec<SVec>> = vec![Vec::new(); nb];
    let mut joints: Vec<Option<Joint>> = (0..nb).map(|_| None).collect();
    for &b in tree.order.iter().rev() {
        let ia = sum_mats(ctx, &bodies[b].inertia, &child_i[b]);
        let pa = sum_vecs(ctx, &bodies[b].bias, &child_p[b]);
        let (ia, pa) = if tree.own[b].is_empty() {
            (ia, pa)
        } else {
            let s = tree.own[b].iter().map(|&k| bodies[b].partial[k]).collect();
            let t = tree.own[b].iter().map(|&k| tau[k]).collect();
            let (joint, ia, pa) = articulate(ctx, ia, pa, s, t)?;
            joints[b] = Some(joint);
            (ia, pa)
        };
        if let Some(p) = tree.parent[b] {
            let moved = inertia(ctx, tree.shift[b], &ia);
            child_i[p].push(moved);
            let f = force(ctx, tree.shift[b], &pa);
            child_p[p].push(f);
        }
    }
    let mut wdot = vec![ctx.zero(); tau.len()];
    let mut z: Vec<SVec> = vec![zero_vec(ctx); nb];
    for &b in &tree.order {
        let mut zb = match tree.parent[b] {
            Some(p) => motion(ctx, tree.shift[b], &z[p]),
            None => zero_vec(ctx),
        };
        if let Some(j) = &joints[b] {
            let rhs: Vec<ExprId> = j
                .rhs
                .iter()
                .zip(&j.u)
                .map(|(&r, ui)| {
                    let uz = dot(ctx, ui, &zb);
                    ctx.sub(r, uz)
                })
                .collect();
            let wd = ldlt_solve(ctx, &j.l, &j.diag, &rhs);
            for ((si, &w), &k) in j.s.iter().zip(&wd).zip(&tree.own[b]) {
                zb = axpy(ctx, &zb, w, si);
                wdot[k] = w;
            }
        }
        z[b] = zb;
    }
    Some(wdot)
}
