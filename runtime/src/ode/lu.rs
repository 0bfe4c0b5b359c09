//! In-place LU factorization with partial pivoting (Doolittle, row interchanges), for real and
//! complex matrices stored row-major in preallocated slices, so implicit methods can
//! refactorize their iteration matrices without allocating.
//!
//! `P A = L U` with unit lower-triangular `L` below the diagonal and `U` on and above it;
//! `piv[k]` is the row swapped with row `k` at elimination step `k`.

use nalgebra::ComplexField;

/// Factorizes the `n × n` row-major matrix `a` in place. Returns `false` if a pivot is exactly
/// zero or not finite (singular or garbage matrix).
pub(crate) fn factor<T: ComplexField<RealField = f64> + Copy>(
    a: &mut [T],
    n: usize,
    piv: &mut [usize],
) -> bool {
    for k in 0..n {
        // Pivot: largest modulus in column k at or below the diagonal.
        let mut p = k;
        let mut best = a[k * n + k].modulus();
        for i in k + 1..n {
            let v = a[i * n + k].modulus();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        piv[k] = p;
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        let inv = T::from_real(1.0) / a[k * n + k];
        for i in k + 1..n {
            let l = a[i * n + k] * inv;
            a[i * n + k] = l;
            if l != T::from_real(0.0) {
                for j in k + 1..n {
                    let u = a[k * n + j];
                    a[i * n + j] -= l * u;
                }
            }
        }
    }
    true
}

/// Solves `A x = b` in place (`b` becomes `x`) with the factors from [`factor`].
pub(crate) fn solve<T: ComplexField<RealField = f64> + Copy>(
    a: &[T],
    n: usize,
    piv: &[usize],
    b: &mut [T],
) {
    for (k, &p) in piv.iter().enumerate().take(n) {
        b.swap(k, p);
    }
    for i in 0..n {
        let mut s = b[i];
        for j in 0..i {
            s -= a[i * n + j] * b[j];
        }
        b[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for j in i + 1..n {
            s -= a[i * n + j] * b[j];
        }
        b[i] = s / a[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    /// A 3×3 real system that needs pivoting (zero leading entry), solved to rounding.
    #[test]
    fn real_pivoting() {
        let mut a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let x = [1.0, -2.0, 3.0];
        let mut b = [0.0; 3];
        for i in 0..3 {
            b[i] = (0..3).map(|j| a[i * 3 + j] * x[j]).sum();
        }
        let mut piv = [0; 3];
        assert!(factor(&mut a, 3, &mut piv));
        solve(&a, 3, &piv, &mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
        let mut s = [1.0, 2.0, 2.0, 4.0];
        assert!(!factor(&mut s, 2, &mut piv), "singular");
    }

    /// A complex 2×2 system: (a + ib) I − J as in Radau5.
    #[test]
    fn complex_solve() {
        let z = |re, im| Complex::new(re, im);
        let mut a = [z(1.0, 2.0), z(-1.0, 0.0), z(3.0, 0.0), z(2.0, -1.0)];
        let a0 = a;
        let x = [z(0.5, -1.0), z(2.0, 0.25)];
        let mut b = [a0[0] * x[0] + a0[1] * x[1], a0[2] * x[0] + a0[3] * x[1]];
        let mut piv = [0; 2];
        assert!(factor(&mut a, 2, &mut piv));
        solve(&a, 2, &piv, &mut b);
        assert!((b[0] - x[0]).norm() < 1e-14 && (b[1] - x[1]).norm() < 1e-14);
    }
}
