//! Small symbolic linear systems `K x = b`, solved without creating `0/0`.
//!
//! Gaussian elimination on symbols divides by pivots that may vanish at special
//! configurations even where `K` is regular (SymPy's `LU` gives NaN for the non-minimal
//! rolling disc at upright for this reason). Here the system is first peeled into its
//! triangular parts: an equation with one unknown left is solved for it (its coefficient is
//! then a factor of `det K`, so it vanishes only where `K` is singular), and an unknown that
//! appears in only one remaining equation is solved from it last. What is left is a coupled
//! core, split into its independent blocks in triangular order (`blocks.rs`: three
//! Euler-angle triples make three 3 × 3 blocks, not one 9 × 9 core), each solved by Cramer's
//! rule `x = adj(K_B) b_B / det K_B`, whose only denominator is the block's determinant,
//! again a factor of `det K` (so no `0/0` wherever `K` is regular). Determinants and
//! cofactors use Laplace expansion with memoized minors; blocks larger than [`MAX_CORE`]
//! or denser than [`MINOR_BUDGET`] allows are refused.

use super::blocks::block_triangular;
use crate::expr::hash::{FxHashMap, FxHashSet};
use crate::expr::rational::Rational;
use crate::expr::{Context, Evaluator, ExprId, Matrix, Node};

/// Largest coupled block solved by Cramer's rule (the blocks are independent, so the
/// system itself may be of any size).
pub(crate) const MAX_CORE: usize = 16;

/// Why a system was not solved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum SolveError {
    /// `K` is singular (structurally, or its determinant vanishes at random points).
    Singular,
    /// A coupled block has this many equations (more than [`MAX_CORE`], or too dense for
    /// [`MINOR_BUDGET`]).
    TooLarge(usize),
}

/// `x = K⁻¹ b` for a square `K` (`n × n`) and `b` (`n × m`).
pub(crate) fn solve(ctx: &mut Context, k: &Matrix, b: &Matrix) -> Result<Matrix, SolveError> {
    let n = k.rows;
    assert_eq!(k.cols, n, "square system");
    assert_eq!(b.rows, n, "right-hand side rows");
    let m = b.cols;
    let mut x: Vec<Option<Vec<ExprId>>> = vec![None; n];
    let mut rows: Vec<usize> = (0..n).collect();
    let mut cols: Vec<usize> = (0..n).collect();
    // Deferred (row, col) pairs from column peeling, solved in reverse order at the end.
    let mut deferred: Vec<(usize, usize)> = Vec::new();
    loop {
        let mut progress = false;
        // Row peeling: an equation with a single unknown left.
        let mut i = 0;
        while i < rows.len() {
            let r = rows[i];
            let live: Vec<usize> = cols
                .iter()
                .copied()
                .filter(|&c| !ctx.is_zero(k.get(r, c)))
                .collect();
            match live.len() {
                0 => return Err(SolveError::Singular),
                1 => {
                    let c = live[0];
                    x[c] = Some(back_substitute(ctx, k, b, &x, r, c, m));
                    rows.remove(i);
                    cols.retain(|&cc| cc != c);
                    progress = true;
                }
                _ => i += 1,
            }
        }
        // Column peeling: an unknown in a single remaining equation.
        let mut j = 0;
        while j < cols.len() {
            let c = cols[j];
            let live: Vec<usize> = rows
                .iter()
                .copied()
                .filter(|&r| !ctx.is_zero(k.get(r, c)))
                .collect();
            match live.len() {
                0 => return Err(SolveError::Singular),
                1 if rows.len() > 1 => {
                    deferred.push((live[0], c));
                    rows.retain(|&r| r != live[0]);
                    cols.remove(j);
                    progress = true;
                }
                _ => j += 1,
            }
        }
        if !progress || rows.is_empty() {
            break;
        }
    }
    if !rows.is_empty() {
        // The coupled core, split into its blocks (dependencies first); one block keeps
        // the core's order.
        let blocks = match block_triangular(ctx, k, &rows, &cols) {
            None => return Err(SolveError::Singular),
            Some(bl) if bl.len() == 1 => vec![(rows, cols)],
            Some(bl) => bl,
        };
        for (rows, cols) in blocks {
            if rows.len() == 1 {
                x[cols[0]] = Some(back_substitute(ctx, k, b, &x, rows[0], cols[0], m));
            } else {
                solve_block(ctx, k, b, &mut x, &rows, &cols)?;
            }
        }
    }
    for &(r, c) in deferred.iter().rev() {
        x[c] = Some(back_substitute(ctx, k, b, &x, r, c, m));
    }
    let mut out = Matrix::zeros(ctx, n, m);
    for (c, sol) in x.into_iter().enumerate() {
        let sol = sol.expect("every unknown solved");
        for (col, v) in sol.into_iter().enumerate() {
            out.set(c, col, v);
        }
    }
    Ok(out)
}

/// One coupled block: Cramer's rule on `b` minus the known unknowns' contributions,
/// `x = adj(K_B) b_B / det K_B`, whose only denominator is the block's determinant.
fn solve_block(
    ctx: &mut Context,
    k: &Matrix,
    b: &Matrix,
    x: &mut [Option<Vec<ExprId>>],
    rows: &[usize],
    cols: &[usize],
) -> Result<(), SolveError> {
    let m = b.cols;
    {
        if rows.len() > MAX_CORE {
            return Err(SolveError::TooLarge(rows.len()));
        }
        let core = sub_matrix(k, rows, cols);
        let (det, adj) = det_adj(ctx, &core).ok_or(SolveError::TooLarge(rows.len()))?;
        if is_singular(ctx, det) {
            return Err(SolveError::Singular);
        }
        let rhs: Vec<Vec<ExprId>> = rows
            .iter()
            .map(|&r| reduced_rhs(ctx, k, b, x, r, m))
            .collect();
        for (a, &c) in cols.iter().enumerate() {
            let sol: Vec<ExprId> = (0..m)
                .map(|col| {
                    let terms: Vec<ExprId> = rhs
                        .iter()
                        .enumerate()
                        .map(|(e, r)| ctx.mul(adj.get(a, e), r[col]))
                        .collect();
                    let s = ctx.sum(terms);
                    quotient(ctx, s, det)
                })
                .collect();
            x[c] = Some(sol);
        }
    }
    Ok(())
}

/// `b_r − Σ_{known k} K_rk x_k`, per column of `b`.
fn reduced_rhs(
    ctx: &mut Context,
    k: &Matrix,
    b: &Matrix,
    x: &[Option<Vec<ExprId>>],
    r: usize,
    m: usize,
) -> Vec<ExprId> {
    (0..m)
        .map(|col| {
            let mut terms = vec![b.get(r, col)];
            for (c, xc) in x.iter().enumerate() {
                if let Some(xc) = xc {
                    let kc = k.get(r, c);
                    if !ctx.is_zero(kc) {
                        let t = ctx.mul(kc, xc[col]);
                        terms.push(ctx.neg(t));
                    }
                }
            }
            ctx.sum(terms)
        })
        .collect()
}

/// `x_c = (b_r − Σ_{known} K_rk x_k) / K_rc`, where every other unknown of row `r` is known.
fn back_substitute(
    ctx: &mut Context,
    k: &Matrix,
    b: &Matrix,
    x: &[Option<Vec<ExprId>>],
    r: usize,
    c: usize,
    m: usize,
) -> Vec<ExprId> {
    let rhs = reduced_rhs(ctx, k, b, x, r, m);
    let piv = k.get(r, c);
    rhs.into_iter().map(|v| quotient(ctx, v, piv)).collect()
}

/// The factors `(base, exponent)` of one product term (none for a number, the term itself
/// when it is not a product).
fn factors_of(ctx: &Context, e: ExprId) -> Vec<(ExprId, i32)> {
    match ctx.node(e) {
        Node::Mul { factors, .. } => factors.to_vec(),
        Node::Num(_) => Vec::new(),
        _ => vec![(e, 1)],
    }
}

/// The terms `(term, coefficient)` of a sum without a constant, or `e` as its only term;
/// `None` for a sum with a constant or a number (no monomial divides them).
fn terms_of(ctx: &Context, e: ExprId) -> Option<Vec<(ExprId, Rational)>> {
    match ctx.node(e) {
        Node::Add { constant, terms } if constant.is_zero() => Some(terms.to_vec()),
        Node::Add { .. } | Node::Num(_) => None,
        _ => Some(vec![(e, Rational::ONE)]),
    }
}

/// `n / d`, with the monomial factors common to every term of `n` and of `d` cancelled
/// first: `(c·a + c·b) / (c·e + c·f) = (a + b) / (e + f)`. Cramer's cofactors and
/// determinants share such factors (`cos q₂` for a Z-X-Y gimbal's rates), which no later
/// pass would cancel. Exact where `d ≠ 0`, the only place the quotient is defined.
pub(crate) fn quotient(ctx: &mut Context, n: ExprId, d: ExprId) -> ExprId {
    let plain = |ctx: &mut Context| {
        let inv = ctx.pow(d, -1);
        ctx.mul(n, inv)
    };
    let (Some(nt), Some(dt)) = (terms_of(ctx, n), terms_of(ctx, d)) else {
        return plain(ctx);
    };
    let mut common: Vec<(ExprId, i32)> = factors_of(ctx, dt[0].0)
        .into_iter()
        .filter(|f| f.1 > 0)
        .collect();
    for &(t, _) in nt.iter().chain(&dt[1..]) {
        let tf = factors_of(ctx, t);
        common.retain_mut(|(b, e)| match tf.iter().find(|f| f.0 == *b && f.1 > 0) {
            Some(f) => {
                *e = (*e).min(f.1);
                true
            }
            None => false,
        });
        if common.is_empty() {
            return plain(ctx);
        }
    }
    let inv: Vec<ExprId> = common.iter().map(|&(b, e)| ctx.pow(b, -e)).collect();
    let divided = |ctx: &mut Context, terms: &[(ExprId, Rational)]| {
        let reduced: Vec<ExprId> = terms
            .iter()
            .map(|&(t, c)| {
                let scaled = ctx.scale(t, c);
                ctx.product(std::iter::once(scaled).chain(inv.iter().copied()))
            })
            .collect();
        ctx.sum(reduced)
    };
    let num = divided(ctx, &nt);
    let den = divided(ctx, &dt);
    let inv_den = ctx.pow(den, -1);
    ctx.mul(num, inv_den)
}

fn sub_matrix(k: &Matrix, rows: &[usize], cols: &[usize]) -> Matrix {
    Matrix {
        rows: rows.len(),
        cols: cols.len(),
        data: rows
            .iter()
            .flat_map(|&r| cols.iter().map(move |&c| k.get(r, c)))
            .collect(),
    }
}

/// `det K` and the adjugate `adj K` (so that `K⁻¹ = adj K / det K`), by Laplace expansion
/// with memoized minors, each expanded along its sparsest row. For `n ≤` [`MAX_CORE`] (bit
/// masks of rows and columns); `None` when more than [`MINOR_BUDGET`] distinct minors
/// would be needed (a dense block: `n · 2ⁿ` minors, 384 for 6 × 6, 49 152 for 12 × 12;
/// the 3 × 3 blocks of Euler-angle kinematics need a handful each).
pub(crate) fn det_adj(ctx: &mut Context, k: &Matrix) -> Option<(ExprId, Matrix)> {
    let n = k.rows;
    assert!(n <= MAX_CORE && k.cols == n);
    let mut memo: FxHashMap<(u32, u32), ExprId> = FxHashMap::default();
    let all = (1u32 << n) - 1;
    let det = minor(ctx, k, all, all, &mut memo)?;
    let mut adj = Matrix::zeros(ctx, n, n);
    if n == 1 {
        adj.set(0, 0, ctx.one());
        return Some((det, adj));
    }
    for i in 0..n {
        for j in 0..n {
            // adj_ji = (−1)^{i+j} M_ij, the minor without row i and column j.
            let mij = minor(ctx, k, all & !(1 << i), all & !(1 << j), &mut memo)?;
            let v = if (i + j) % 2 == 0 { mij } else { ctx.neg(mij) };
            adj.set(j, i, v);
        }
    }
    Some((det, adj))
}

/// The most distinct minors [`det_adj`] builds before it gives up.
pub(crate) const MINOR_BUDGET: usize = 200_000;

/// The determinant of the rows and columns of `k` in the masks (equal counts); `None`
/// past the budget.
fn minor(
    ctx: &mut Context,
    k: &Matrix,
    rows: u32,
    cols: u32,
    memo: &mut FxHashMap<(u32, u32), ExprId>,
) -> Option<ExprId> {
    if rows == 0 {
        return Some(ctx.one());
    }
    if let Some(&d) = memo.get(&(rows, cols)) {
        return Some(d);
    }
    if memo.len() >= MINOR_BUDGET {
        return None;
    }
    // Expand along the row with the fewest non-zero entries.
    let row_ids: Vec<usize> = (0..k.rows).filter(|r| rows & (1 << r) != 0).collect();
    let col_ids: Vec<usize> = (0..k.cols).filter(|c| cols & (1 << c) != 0).collect();
    let r = *row_ids
        .iter()
        .min_by_key(|&&r| {
            col_ids
                .iter()
                .filter(|&&c| !ctx.is_zero(k.get(r, c)))
                .count()
        })
        .expect("non-empty");
    let mut terms = Vec::new();
    for (pos, &c) in col_ids.iter().enumerate() {
        let e = k.get(r, c);
        if ctx.is_zero(e) {
            continue;
        }
        let sub = minor(ctx, k, rows & !(1 << r), cols & !(1 << c), memo)?;
        if ctx.is_zero(sub) {
            continue;
        }
        let rpos = row_ids.iter().position(|&x| x == r).expect("row in mask");
        let t = ctx.mul(e, sub);
        terms.push(if (rpos + pos) % 2 == 0 { t } else { ctx.neg(t) });
    }
    let d = ctx.sum(terms);
    memo.insert((rows, cols), d);
    Some(d)
}

/// Is `e` zero, structurally or at three pseudo-random points (every atom drawn in
/// `[0.3, 1.7]`, the time too)? A determinant that is a non-zero function vanishes only on
/// a set of measure zero, so three misses in a row mean it is identically zero (up to
/// rounding: `|e| < 1e-12` relative to the size of its terms is taken as zero).
pub(crate) fn is_singular(ctx: &Context, e: ExprId) -> bool {
    if ctx.is_zero(e) {
        return true;
    }
    let atoms: Vec<ExprId> = ctx
        .topo_order(&[e])
        .into_iter()
        .filter(|&a| matches!(ctx.node(a), Node::Sym(_) | Node::Dyn { .. } | Node::Time))
        .collect();
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut draw = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        0.3 + 1.4 * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    let scale = term_scale(ctx, e);
    (0..3).all(|_| {
        let mut ev = Evaluator::new();
        for &a in &atoms {
            ev.set(ctx, a, draw());
        }
        match ev.eval(ctx, &[e]) {
            Ok(v) => !v[0].is_finite() || v[0].abs() <= 1e-12 * scale,
            Err(_) => false,
        }
    })
}

/// A rough size of the terms of `e` (1 for non-sums), for the relative zero test.
fn term_scale(ctx: &Context, e: ExprId) -> f64 {
    match ctx.node(e) {
        Node::Add { terms, .. } => terms.len().max(1) as f64,
        _ => 1.0,
    }
}

/// Does `e` contain any of `atoms`?
pub(crate) fn contains_any(ctx: &Context, e: ExprId, atoms: &FxHashSet<ExprId>) -> bool {
    ctx.topo_order(&[e]).iter().any(|n| atoms.contains(n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangular_and_coupled_parts_solve_exactly() {
        // K = [[a, 0, 0], [1, b, c], [0, c, b]]: one peeled row, a 2 × 2 core.
        let mut ctx = Context::new();
        let a = ctx.symbol("a").unwrap();
        let bb = ctx.symbol("b").unwrap();
        let c = ctx.symbol("c").unwrap();
        let (z, o) = (ctx.zero(), ctx.one());
        let k = Matrix {
            rows: 3,
            cols: 3,
            data: vec![a, z, z, o, bb, c, z, c, bb],
        };
        let two = ctx.int(2);
        let rhs = Matrix::column(vec![o, two, o]);
        let x = solve(&mut ctx, &k, &rhs).unwrap();
        let mut ev = Evaluator::new();
        for (s, v) in [(a, 2.0), (bb, 3.0), (c, 0.5)] {
            ev.set(&ctx, s, v);
        }
        let xs = ev.eval(&ctx, &x.data).unwrap();
        // Residual K x − b with the same values.
        let kv = [[2.0, 0.0, 0.0], [1.0, 3.0, 0.5], [0.0, 0.5, 3.0]];
        let bv = [1.0, 2.0, 1.0];
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| kv[i][j] * xs[j]).sum::<f64>() - bv[i];
            assert!(r.abs() < 1e-14, "row {i}: {r}");
        }
    }

    #[test]
    fn singular_systems_are_refused() {
        let mut ctx = Context::new();
        let a = ctx.symbol("a").unwrap();
        let z = ctx.zero();
        let two_a = ctx.scale(a, Rational::int(2));
        // Rows (a, 2a) and (1, 2) are proportional.
        let one = ctx.one();
        let two = ctx.int(2);
        let k = Matrix {
            rows: 2,
            cols: 2,
            data: vec![a, two_a, one, two],
        };
        let b = Matrix::column(vec![one, z]);
        assert_eq!(solve(&mut ctx, &k, &b), Err(SolveError::Singular));
        let k0 = Matrix {
            rows: 2,
            cols: 2,
            data: vec![a, z, one, z],
        };
        assert_eq!(solve(&mut ctx, &k0, &b), Err(SolveError::Singular));
    }

    #[test]
    fn cramer_has_no_spurious_pivot() {
        // K = [[sin q, cos q], [−cos q, sin q]] is a rotation (det 1): its inverse must be
        // finite at q = 0, where elimination with the pivot sin q would divide by zero.
        let mut ctx = Context::new();
        let q = ctx.dynamic_symbol("q").unwrap();
        let (s, c) = (ctx.sin(q), ctx.cos(q));
        let nc = ctx.neg(c);
        let k = Matrix {
            rows: 2,
            cols: 2,
            data: vec![s, c, nc, s],
        };
        let (o, z) = (ctx.one(), ctx.zero());
        let b = Matrix::column(vec![o, z]);
        let x = solve(&mut ctx, &k, &b).unwrap();
        let mut ev = Evaluator::new();
        ev.set(&ctx, q, 0.0);
        let v = ev.eval(&ctx, &x.data).unwrap();
        assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
        assert!(
            (v[0] - 0.0).abs() < 1e-15 && (v[1] - 1.0).abs() < 1e-15,
            "{v:?}"
        );
    }
}
