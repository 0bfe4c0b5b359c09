//! The linear solve of `rhs`, written into the program: `M y = b` for a symmetric positive
//! definite `M` by the square-root-free Cholesky factorization `M = L D Lᵀ`.
//!
//! ```text
//! for j in 0..n:
//!     D[j]    = M[j][j] − Σ_{k<j} W[j][k] · L[j][k]
//!     E[j]    = 1 / D[j]
//!     W[i][j] = M[i][j] − Σ_{k<j} W[i][k] · L[j][k]     (i > j; W = L·D)
//!     L[i][j] = W[i][j] · E[j]
//! forward:  z[i] = b[i] − Σ_{k<i} L[i][k] · z[k]
//! scale:    w[i] = z[i] · E[i]
//! backward: y[i] = w[i] − Σ_{k>i} L[k][i] · y[k]
//! ```
//! Only the lower triangle of `M` is read. Every index is a constant, so the emitted code
//! has no loops, no bounds checks and no allocation. `n` divisions, no square roots;
//! structural zeros of `M` fold away ([`crate::ir::fold`]).

use crate::ir::{Builder, Inst, Val};

fn dot_sub(b: &mut Builder, start: Val, pairs: &[(Val, Val)]) -> Val {
    pairs.iter().fold(start, |acc, &(x, y)| {
        let m = b.push(Inst::Mul(x, y));
        b.push(Inst::Sub(acc, m))
    })
}

/// Append the solve of `M y = rhs`; `m[i][j]` for `j ≤ i` are the lower triangle's values.
/// Returns `y`.
pub(crate) fn solve(b: &mut Builder, m: &[Vec<Val>], rhs: &[Val]) -> Vec<Val> {
    let n = rhs.len();
    let mut l = vec![vec![0 as Val; n]; n];
    let mut w = vec![vec![0 as Val; n]; n];
    let mut e = vec![0 as Val; n];
    let one = b.constant(1.0);
    for j in 0..n {
        let pairs: Vec<(Val, Val)> = (0..j).map(|k| (w[j][k], l[j][k])).collect();
        let d = dot_sub(b, m[j][j], &pairs);
        e[j] = b.push(Inst::Div(one, d));
        for i in j + 1..n {
            let pairs: Vec<(Val, Val)> = (0..j).map(|k| (w[i][k], l[j][k])).collect();
            let s = dot_sub(b, m[i][j], &pairs);
            l[i][j] = b.push(Inst::Mul(s, e[j]));
            // W[i][j] = L[i][j]·D[j] is the unscaled numerator itself.
            w[i][j] = s;
        }
    }
    let mut z = vec![0 as Val; n];
    for i in 0..n {
        let pairs: Vec<(Val, Val)> = (0..i).map(|k| (l[i][k], z[k])).collect();
        z[i] = dot_sub(b, rhs[i], &pairs);
    }
    let mut y = vec![0 as Val; n];
    for i in (0..n).rev() {
        let wi = b.push(Inst::Mul(z[i], e[i]));
        let pairs: Vec<(Val, Val)> = (i + 1..n).map(|k| (l[k][i], y[k])).collect();
        y[i] = dot_sub(b, wi, &pairs);
    }
    y
}
