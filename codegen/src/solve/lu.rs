//! The `rhs` solve of models whose `M_full` is not symmetric positive definite (constrained
//! models): `A y = b` by Gaussian elimination with partial (row) pivoting, `P A = L U`.
//!
//! ```text
//! for k in 0..n:
//!     p = argmax_{i ≥ k} |A[i][k]|   (the first on ties)
//!     if A[p][k] = 0 (or NaN): A is singular → every y[i] = NaN, stop
//!     swap rows k and p of A and b
//!     for i > k:  l = A[i][k] / A[k][k];  A[i][j] −= l·A[k][j] (j > k);  b[i] −= l·b[k]
//! backward: y[k] = (b[k] − Σ_{j>k} A[k][j] y[j]) / A[k][k]
//! ```
//! The pivot is chosen numerically at run time, so no division is ever by a pivot that
//! can be zero (a straight-line program has no branches, which is why this solve is not
//! IR: the pivot row depends on the values). Rows whose multiplier is exactly zero are
//! skipped (the identity block of `M_full` costs nothing).
//!
//! This file is the one implementation: the interpreter calls [`lu_solve`], and the emitter
//! writes the very same function into generated code ([`SOURCE`] is this file's text, from
//! which the emitter takes the item), so compiled and interpreted `rhs` agree bit for bit.
//! It uses only `core` (`f64::abs`, `slice::swap`), so `no_std` code can carry it.

/// This file's source text (the emitter extracts [`lu_solve`] from it).
pub(crate) const SOURCE: &str = include_str!("lu.rs");

/// Solve `A y = b` in place: `a` is `n × n` row-major (overwritten by the factors), `b`
/// becomes `y`. A singular `A` (a zero pivot column) sets every entry of `b` to NaN.
///
/// # Panics
/// If `a` has fewer than `n·n` or `b` fewer than `n` entries.
#[allow(clippy::many_single_char_names, clippy::needless_range_loop)]
pub(crate) fn lu_solve(n: usize, a: &mut [f64], b: &mut [f64]) {
    for k in 0..n {
        let mut piv = k;
        let mut best = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                piv = i;
            }
        }
        if best == 0.0 || best.is_nan() {
            for y in b.iter_mut() {
                *y = f64::NAN;
            }
            return;
        }
        if piv != k {
            for j in 0..n {
                a.swap(k * n + j, piv * n + j);
            }
            b.swap(k, piv);
        }
        let d = a[k * n + k];
        let bk = b[k];
        for i in k + 1..n {
            let l = a[i * n + k] / d;
            if l != 0.0 {
                for j in k + 1..n {
                    a[i * n + j] -= l * a[k * n + j];
                }
                b[i] -= l * bk;
            }
        }
    }
    for k in (0..n).rev() {
        let mut s = b[k];
        for j in k + 1..n {
            s -= a[k * n + j] * b[j];
        }
        b[k] = s / a[k * n + k];
    }
}

#[cfg(test)]
mod tests {
    use super::lu_solve;

    /// A matrix that needs pivoting (zero leading entry) is solved to rounding: the
    /// residual of a 3 × 3 system with entries of order 1 is below 1e-15.
    #[test]
    fn pivots_past_a_zero_leading_entry() {
        let a0 = [0.0, 2.0, 1.0, 1.0, -1.0, 3.0, 4.0, 0.5, -2.0];
        let b0 = [1.0, -2.0, 0.5];
        let (mut a, mut b) = (a0, b0);
        lu_solve(3, &mut a, &mut b);
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| a0[i * 3 + j] * b[j]).sum::<f64>() - b0[i];
            assert!(r.abs() < 1e-15, "row {i}: residual {r}");
        }
    }

    /// A singular matrix gives NaN, not a division by zero's infinities.
    #[test]
    fn singular_gives_nan() {
        let mut a = [1.0, 2.0, 2.0, 4.0];
        let mut b = [1.0, 1.0];
        lu_solve(2, &mut a, &mut b);
        assert!(b.iter().all(|y| y.is_nan()), "{b:?}");
    }
}
