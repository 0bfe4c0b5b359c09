//! The `rhs` solve of large models with a symmetric positive definite mass matrix, as a
//! numeric loop: `M y = b` by the square-root-free Cholesky factorization `M = L D Lᵀ`
//! (Golub & Van Loan, *Matrix Computations*, §4.1, the outer-product form):
//!
//! ```text
//! for k in 0..n:
//!     d = A[k][k]                    (D[k]; not > 0, or NaN: not positive definite → NaN)
//!     for i > k, A[k][i] ≠ 0:        (A[k][i] = W[i][k], W = L·D)
//!         l = A[k][i] / d            (L[i][k])
//!         A[i][j] −= l · A[k][j]     for j ≥ i   (the trailing upper triangle, row by row)
//!         b[i]    −= l · b[k]                    (forward substitution)
//!     A[k][i] /= d for i > k;  b[k] /= d          (row k now holds Lᵀ; the scaling by D⁻¹)
//! backward: y[k] = b[k] − Σ_{i>k} A[k][i] · y[i]
//! ```
//!
//! Only the upper triangle is read and written (`A` is symmetric), so every inner loop runs
//! along a row: contiguous memory. `n³/6` multiply–adds, `n` divisions and no square roots
//! per solve; a zero `W[i][k]` skips its row (a block-diagonal `M_full` pays only for its
//! blocks).
//!
//! Why a loop and not the straight-line [`super::ldlt`]: the written-out factorization of a
//! dense `n × n` matrix is `n³/6` instructions of code. At the seed's n = 100 that is 410 k
//! of the crate's 660 k operations, most of `pydy-gen`'s time, and machine code that no
//! instruction cache holds. The loop does the same arithmetic in a few hundred bytes. Below
//! [`crate::contract::LDLT_KERNEL_MIN_SPEEDS`] speeds the written-out form is faster: its
//! structural zeros fold away and it shares subexpressions with `forcing_full`.
//!
//! This file is the one implementation: the interpreter calls [`ldlt_solve`], and the
//! emitter writes the very same function into generated code ([`SOURCE`] is this file's
//! text, from which the emitter takes the item), so compiled and interpreted `rhs` agree bit
//! for bit. It uses only `core`, so `no_std` code can carry it.

/// This file's source text (the emitter extracts [`ldlt_solve`] from it).
pub(crate) const SOURCE: &str = include_str!("ldlt_kernel.rs");

/// Solve `A y = b` in place for a symmetric positive definite `A`: `a` is `n × n` row-major
/// (only its upper triangle is read; it is overwritten by `Lᵀ` and `D`), `b` becomes `y`. A
/// pivot that is not positive (a matrix that is not positive definite) or NaN sets every
/// entry of `b` to NaN.
///
/// # Panics
/// If `a` has fewer than `n·n` or `b` fewer than `n` entries.
#[allow(clippy::many_single_char_names, clippy::needless_range_loop)]
pub(crate) fn ldlt_solve(n: usize, a: &mut [f64], b: &mut [f64]) {
    for k in 0..n {
        let d = a[k * n + k];
        if d.is_nan() || d <= 0.0 {
            for y in b.iter_mut() {
                *y = f64::NAN;
            }
            return;
        }
        let bk = b[k];
        for i in k + 1..n {
            let w = a[k * n + i];
            if w == 0.0 {
                continue;
            }
            let l = w / d;
            let (head, tail) = a.split_at_mut(i * n);
            let row_k = &head[k * n + i..k * n + n];
            let row_i = &mut tail[i..n];
            for (aij, akj) in row_i.iter_mut().zip(row_k) {
                *aij -= l * akj;
            }
            b[i] -= l * bk;
        }
        for akj in &mut a[k * n + k + 1..k * n + n] {
            *akj /= d;
        }
        b[k] = bk / d;
    }
    for k in (0..n).rev() {
        let row_k = &a[k * n + k + 1..k * n + n];
        let mut y = b[k];
        for (aki, yi) in row_k.iter().zip(&b[k + 1..n]) {
            y -= aki * yi;
        }
        b[k] = y;
    }
}

#[cfg(test)]
mod tests {
    use super::ldlt_solve;

    /// `A = B Bᵀ + I` for a fixed, dense `B`: symmetric positive definite, with condition
    /// number of a few hundred at n = 12.
    fn spd(n: usize) -> Vec<f64> {
        let b = |i: usize, j: usize| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4;
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = (0..n).map(|k| b(i, k) * b(j, k)).sum::<f64>();
            }
            a[i * n + i] += 1.0;
        }
        a
    }

    /// The solve recovers a known solution of a dense system to rounding (relative 1e-13:
    /// a few hundred times the unit roundoff, well above cond(A)·ε here), reading only the
    /// upper triangle (the lower one is garbage).
    #[test]
    fn solves_a_dense_spd_system_from_its_upper_triangle() {
        let n = 12;
        let a0 = spd(n);
        let y: Vec<f64> = (0..n).map(|i| (i as f64 - 5.5) / 3.0).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a0[i * n + j] * y[j]).sum())
            .collect();
        let mut a = a0.clone();
        for i in 0..n {
            for j in 0..i {
                a[i * n + j] = f64::NAN;
            }
        }
        ldlt_solve(n, &mut a, &mut b);
        for (got, want) in b.iter().zip(&y) {
            assert!(
                (got - want).abs() <= 1e-13 * want.abs().max(1.0),
                "{got} vs {want}"
            );
        }
    }

    /// A block-diagonal matrix with an identity block is solved exactly there (its rows are
    /// skipped), and the other block as a dense system.
    #[test]
    fn identity_block_passes_through() {
        let n = 6;
        let mut a = vec![0.0; n * n];
        for i in 0..3 {
            a[i * n + i] = 1.0;
        }
        let s = spd(3);
        for i in 0..3 {
            for j in 0..3 {
                a[(3 + i) * n + 3 + j] = s[i * 3 + j];
            }
        }
        let mut b = vec![0.1, 0.2, 0.3, 1.0, 2.0, 3.0];
        let mut sb = vec![1.0, 2.0, 3.0];
        let mut s2 = s.clone();
        ldlt_solve(3, &mut s2, &mut sb);
        ldlt_solve(n, &mut a, &mut b);
        assert_eq!(&b[..3], &[0.1, 0.2, 0.3]);
        assert_eq!(&b[3..], &sb[..]);
    }

    /// A matrix that is not positive definite (a zero or negative pivot, or NaN) gives NaN
    /// in every entry, never a division by zero that looks like a number.
    #[test]
    fn not_positive_definite_is_nan() {
        for bad in [0.0, -1.0, f64::NAN] {
            let mut a = vec![1.0, 1.0, 1.0, bad + 1.0];
            let mut b = vec![1.0, 2.0];
            ldlt_solve(2, &mut a, &mut b);
            assert!(b.iter().all(|v| v.is_nan()), "{bad}: {b:?}");
        }
    }
}
