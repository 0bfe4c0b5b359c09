//! The rules of a model's form (`docs/model-format.md`), on what [`super::lower::build`] built
//! (masses are checked with the other value rules, in [`super::param_values`]): one kinematic equation per
//! coordinate, each linear in the rates `q'` (`∂²eᵢ/∂q'ⱼ∂q'ₖ = 0`) and solvable for them
//! (`det k_q̇ ≠ 0` at random states); configuration constraints one per dependent coordinate,
//! velocity-level ones (their derivatives, then the velocity constraints) one per dependent
//! speed; velocity constraints linear in `u`.
//!
//! "Zero" is decided symbolically first (canonical forms make most zeros structural) and
//! then numerically at [`TRIALS`] random states, so that a term that cancels only after
//! simplification is not reported.

use super::error::{ModelError, ModelErrorKind, quote};
use super::lower::Built;
use super::schema::{Doc, Expr};
use super::source::Src;
use crate::expr::{Context, Evaluator, ExprId};

/// Random states tried by the numeric tests.
pub(super) const TRIALS: usize = 3;

/// A small deterministic generator (xorshift64*), for reproducible random states.
pub(super) struct Rng(pub(super) u64);

impl Rng {
    /// Uniform in [−1, 1].
    pub(super) fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// Evaluators at random states (q, u, q', r, t random; parameters at their values).
pub(super) fn random_states(ctx: &mut Context, b: &Built, params: &[f64]) -> Vec<Evaluator> {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    (0..TRIALS)
        .map(|_| {
            let mut ev = Evaluator::new();
            for (&s, &v) in b.params.iter().zip(params) {
                ev.set(ctx, s, v);
            }
            for &s in b.q.iter().chain(&b.u).chain(&b.inputs) {
                ev.set(ctx, s, rng.next());
                let d = ctx.diff_t(s);
                ev.set(ctx, d, rng.next());
            }
            let t = ctx.time();
            ev.set(ctx, t, rng.next().abs());
            ev
        })
        .collect()
}

/// Is `e` zero: structurally, or at every random state (to rounding)?
fn is_zero(ctx: &Context, states: &[Evaluator], e: ExprId) -> bool {
    if ctx.is_zero(e) {
        return true;
    }
    states
        .iter()
        .all(|ev| ev.eval(ctx, &[e]).is_ok_and(|v| v[0].abs() < 1e-12))
}

/// The indices of the variables `vars` that occur in `e`.
fn occurring(ctx: &Context, e: ExprId, vars: &[ExprId]) -> Vec<usize> {
    let index: std::collections::HashMap<ExprId, usize> =
        vars.iter().enumerate().map(|(i, &v)| (v, i)).collect();
    let mut out: Vec<usize> = ctx
        .topo_order(&[e])
        .into_iter()
        .filter_map(|n| index.get(&n).copied())
        .collect();
    out.sort_unstable();
    out
}

/// Is `e` linear in `vars` (every `∂e/∂vⱼ` free of every `vₖ`)? Returns the offending
/// variable's index when not. Only the variables that occur in `e` are tried.
fn nonlinear_in(
    ctx: &mut Context,
    states: &[Evaluator],
    e: ExprId,
    vars: &[ExprId],
) -> Result<Option<usize>, crate::expr::ExprError> {
    let occ = occurring(ctx, e, vars);
    for &j in &occ {
        let d = ctx.diff(e, vars[j])?;
        for &k in &occ {
            let dd = ctx.diff(d, vars[k])?;
            if !is_zero(ctx, states, dd) {
                return Ok(Some(k));
            }
        }
    }
    Ok(None)
}

/// Is the sparse matrix (rows of `(column, entry)`) singular at `ev`? A permuted diagonal
/// (the common `q' = k(q, u)` case) is decided entry by entry; anything else by dense
/// elimination.
fn singular_at(ctx: &Context, ev: &Evaluator, rows: &[Vec<(usize, ExprId)>]) -> bool {
    let n = rows.len();
    let mut cols: Vec<usize> = rows
        .iter()
        .filter(|r| r.len() == 1)
        .map(|r| r[0].0)
        .collect();
    cols.sort_unstable();
    cols.dedup();
    let value = |e: ExprId| ev.eval(ctx, &[e]).map_or(f64::NAN, |v| v[0]);
    if cols.len() == n && rows.iter().all(|r| r.len() == 1) {
        // Singular unless every pivot is clearly non-zero (NaN counts as singular).
        return rows
            .iter()
            .any(|r| value(r[0].1).abs().partial_cmp(&1e-12) != Some(std::cmp::Ordering::Greater));
    }
    let mut a = vec![vec![0.0; n]; n];
    for (i, r) in rows.iter().enumerate() {
        for &(j, e) in r {
            a[i][j] = value(e);
        }
    }
    if a.iter().flatten().any(|x| !x.is_finite()) {
        return true;
    }
    let (d, s) = det_and_scale(a);
    d.abs().partial_cmp(&(1e-10 * s)) != Some(std::cmp::Ordering::Greater)
}

/// `det(a)` by Gaussian elimination with partial pivoting, and the product of the row
/// norms (Hadamard's bound, to judge "zero").
fn det_and_scale(mut a: Vec<Vec<f64>>) -> (f64, f64) {
    let n = a.len();
    let scale: f64 = a
        .iter()
        .map(|r| r.iter().map(|x| x * x).sum::<f64>().sqrt())
        .product();
    let mut det = 1.0;
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap_or(c);
        if a[p][c] == 0.0 {
            return (0.0, scale);
        }
        if p != c {
            a.swap(p, c);
            det = -det;
        }
        det *= a[c][c];
        let pivot_row = a[c].clone();
        for row in a.iter_mut().skip(c + 1) {
            let f = row[c] / pivot_row[c];
            for (x, p) in row.iter_mut().zip(&pivot_row).skip(c) {
                *x -= f * p;
            }
        }
    }
    (det, scale)
}

/// Check everything of the module docs.
pub(crate) fn check(
    ctx: &mut Context,
    src: &Src<'_>,
    doc: &Doc,
    b: &Built,
    params: &[f64],
) -> Result<(), ModelError> {
    let fail = |e: &Expr, kind, msg: String| src.in_expr(e, 0, kind, msg);
    let whole = |msg: String| src.at(&doc.kinematics.span(), ModelErrorKind::Equations, msg);
    let sym = |e: crate::expr::ExprError| whole(format!("cannot differentiate: {e}"));
    let states = random_states(ctx, b, params);
    // Kinematics.
    let eqs = &doc.kinematics.get_ref().equations;
    if eqs.len() != b.q.len() {
        return Err(whole(format!(
            "{} kinematic equations for {} coordinates; give one per coordinate",
            eqs.len(),
            b.q.len()
        )));
    }
    let qd: Vec<ExprId> = b.q.iter().map(|&q| ctx.diff_t(q)).collect();
    let mut k = Vec::with_capacity(eqs.len());
    for (i, (&e, text)) in b.kd.iter().zip(eqs).enumerate() {
        if let Some(j) = nonlinear_in(ctx, &states, e, &qd).map_err(sym)? {
            return Err(fail(
                text,
                ModelErrorKind::Equations,
                format!(
                    "kinematics.equations[{i}]: {} is not linear in the rate {}'",
                    quote(text.get_ref()),
                    ctx_name(ctx, b.q[j])
                ),
            ));
        }
        let mut row = Vec::new();
        for j in occurring(ctx, e, &qd) {
            let d = ctx.diff(e, qd[j]).map_err(sym)?;
            row.push((j, d));
        }
        k.push(row);
    }
    if !eqs.is_empty() && states.iter().all(|ev| singular_at(ctx, ev, &k)) {
        return Err(whole(format!(
            "the kinematic equations cannot be solved for the coordinate rates ({}): \
             their matrix k_q' is singular",
            b.q.iter()
                .map(|&q| format!("{}'", ctx_name(ctx, q)))
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    // Constraints.
    let cspan = doc
        .constraints
        .as_ref()
        .map_or(doc.name.span(), |c| c.span());
    if b.configuration.len() != b.n_dep_q {
        return Err(src.at(
            &cspan,
            ModelErrorKind::Equations,
            format!(
                "{} configuration constraints for {} dependent coordinates; give one per \
                 dependent coordinate",
                b.configuration.len(),
                b.n_dep_q
            ),
        ));
    }
    let nv = b.configuration.len() + b.velocity.len();
    if nv != b.n_dep_u {
        return Err(src.at(
            &cspan,
            ModelErrorKind::Equations,
            format!(
                "{nv} velocity-level constraints ({} configuration + {} velocity) for {} \
                 dependent speeds; give one per dependent speed",
                b.configuration.len(),
                b.velocity.len(),
                b.n_dep_u
            ),
        ));
    }
    if let Some(c) = &doc.constraints {
        for (i, (&e, text)) in b.velocity.iter().zip(&c.get_ref().velocity).enumerate() {
            if let Some(j) = nonlinear_in(ctx, &states, e, &b.u).map_err(sym)? {
                return Err(fail(
                    text,
                    ModelErrorKind::Equations,
                    format!(
                        "constraints.velocity[{i}]: {} is not linear in the speed {}",
                        quote(text.get_ref()),
                        ctx_name(ctx, b.u[j])
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn ctx_name(ctx: &Context, e: ExprId) -> String {
    match ctx.node(e) {
        crate::expr::Node::Dyn { sym, .. } | crate::expr::Node::Sym(sym) => {
            ctx.symbol_name(*sym).to_string()
        }
        _ => "?".into(),
    }
}
