//! Eigenvalues of a real square matrix, with a bounded iteration count.
//!
//! nalgebra's `complex_eigenvalues` runs its implicit double-shift QR iteration without an
//! iteration limit and without balancing. Here the matrix is first balanced (a diagonal
//! similarity `D⁻¹ A D` by powers of two, Parlett & Reinsch 1969, as in LAPACK's `gebal`;
//! it does not change the eigenvalues but makes them better conditioned for badly scaled
//! matrices), then reduced to real Schur form `A = U T Uᵀ` (`T` quasi-upper-triangular with
//! 1×1 blocks for real eigenvalues and 2×2 blocks for complex-conjugate pairs) with at most
//! `100·n` QR sweeps; failure to converge is reported as `None`, never a hang.
//!
//! nalgebra's QR iteration has no exceptional shifts, so it can stall on structured matrices
//! (it does on CAREX #6's `A`). Then the decomposition is retried on `P M P` with `P` a
//! Householder reflector built from a fixed pseudo-random vector (an exact orthogonal
//! similarity up to rounding, which breaks the structure that makes the shifts stall), and
//! `U` is mapped back as `P U`.

use nalgebra::{Complex, DMatrix, Schur};

/// Maximum number of implicit double-shift QR sweeps allowed for an `n × n` matrix.
pub(crate) fn schur_max_iterations(n: usize) -> usize {
    100 * n.max(10)
}

/// Real Schur decomposition `(U, T)` with `A = U T Uᵀ`, or `None` if the QR iteration does
/// not converge (or the input is not finite).
pub(crate) fn real_schur(a: &DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let n = a.nrows();
    if let Some(s) = Schur::try_new(a.clone(), f64::EPSILON, schur_max_iterations(n)) {
        return Some(s.unpack());
    }
    for seed in 1..=3u64 {
        let p = householder(n, seed);
        let m = &p * a * &p;
        if let Some(s) = Schur::try_new(m, f64::EPSILON, schur_max_iterations(n)) {
            let (u, t) = s.unpack();
            return Some((p * u, t));
        }
    }
    None
}

/// `I − 2 v vᵀ / (vᵀ v)` for a deterministic pseudo-random `v`.
fn householder(n: usize, seed: u64) -> DMatrix<f64> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let v: Vec<f64> = (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        })
        .collect();
    let vv: f64 = v.iter().map(|x| x * x).sum();
    DMatrix::from_fn(n, n, |i, j| {
        let d = if i == j { 1.0 } else { 0.0 };
        d - 2.0 * v[i] * v[j] / vv
    })
}

/// All eigenvalues of the square matrix `a`, in the order the Schur form delivers them
/// (complex pairs adjacent, positive imaginary part first). `None` if the QR iteration
/// fails to converge or `a` has non-finite entries.
pub fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    assert!(a.is_square(), "eigenvalues of a non-square matrix");
    let n = a.nrows();
    if n == 0 {
        return Some(Vec::new());
    }
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut m = a.clone();
    if m.iter().any(|v| *v != 0.0) {
        let _ = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut m);
    }
    let (_, t) = real_schur(&m)?;
    Some(schur_eigenvalues(&t))
}

/// Eigenvalues of a quasi-upper-triangular `T` (1×1 blocks and 2×2 complex-pair blocks).
fn schur_eigenvalues(t: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let half_tr = 0.5 * (a + d);
            let val = 0.5 * (a - d);
            let disc = val * val + b * c;
            if disc >= 0.0 {
                let sq = disc.sqrt();
                out.push(Complex::new(half_tr + sq, 0.0));
                out.push(Complex::new(half_tr - sq, 0.0));
            } else {
                let sq = (-disc).sqrt();
                out.push(Complex::new(half_tr, sq));
                out.push(Complex::new(half_tr, -sq));
            }
            i += 2;
        } else {
            out.push(Complex::new(t[(i, i)], 0.0));
            i += 1;
        }
    }
    out
}

/// Frobenius norm of the balanced `D⁻¹ A D` that [`eigenvalues`] works on: the scale of the
/// eigenvalues' rounding errors (for well-conditioned eigenvalues, about `ε` times this).
pub fn balanced_norm(a: &DMatrix<f64>) -> f64 {
    let mut m = a.clone();
    if m.iter().any(|v| *v != 0.0) && m.iter().all(|v| v.is_finite()) {
        let _ = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut m);
    }
    m.norm()
}

/// Sort eigenvalues by real part, then imaginary part (NumPy's `lexsort((imag, real))`, the
/// order of the reference data).
pub fn sort_eigenvalues(ev: &mut [Complex<f64>]) {
    ev.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rotation generator plus a real eigenvalue: eigenvalues ±i and 2 are found exactly
    /// (to rounding), which proves the 2×2-block handling and the ordering helper.
    #[test]
    fn rotation_and_real() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 2.0]);
        let mut ev = eigenvalues(&a).unwrap();
        sort_eigenvalues(&mut ev);
        assert!((ev[0] - Complex::new(0.0, -1.0)).norm() < 1e-14);
        assert!((ev[1] - Complex::new(0.0, 1.0)).norm() < 1e-14);
        assert!((ev[2] - Complex::new(2.0, 0.0)).norm() < 1e-14);
    }
}
