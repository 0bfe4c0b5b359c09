//! Continuous Lyapunov equation `Aᵀ X + X A = C` by the Bartels–Stewart algorithm.
//!
//! R. H. Bartels and G. W. Stewart, "Solution of the matrix equation AX + XB = C",
//! Comm. ACM 15 (1972) 820–826.
//!
//! 0. Balancing `A = D Ã D⁻¹` (`D` diagonal, powers of two, Parlett–Reinsch): with
//!    `X̃ = D X D` the equation becomes `Ãᵀ X̃ + X̃ Ã = D C D`, exactly (no rounding), and
//!    the Schur form of the balanced `Ã` is more accurate for badly scaled `A`.
//! 1. Real Schur form `A = U T Uᵀ` (`T` quasi-upper-triangular, 1×1 and 2×2 diagonal blocks).
//! 2. With `Y = Uᵀ X U` and `Ĉ = Uᵀ C U` the equation becomes `Tᵀ Y + Y T = Ĉ`.
//!    Partition `Y` like the diagonal blocks of `T`. Block `(i, j)` satisfies
//!
//!    ```text
//!    T_iiᵀ Y_ij + Y_ij T_jj = Ĉ_ij − Σ_{k<i} T_kiᵀ Y_kj − Σ_{k<j} Y_ik T_kj ,
//!    ```
//!
//!    so the blocks are found in row-major block order; each is a Sylvester equation of size
//!    at most 2×2 (4 unknowns), solved through its Kronecker form `(I ⊗ T_iiᵀ + T_jjᵀ ⊗ I)`
//!    with full pivoting. It is singular exactly when `λ_i(A) + λ_j(A) = 0` for some pair of
//!    eigenvalues, e.g. when `A` has eigenvalues on the imaginary axis; then no unique
//!    solution exists and an error is returned.
//! 3. `X = U Y Uᵀ`, symmetrized when `C` is symmetric.
//!
//! Cost `O(n³)` (the Schur form dominates), no `n² × n²` Kronecker system, so it is usable
//! for the 64-state and 421-state CAREX cases.

use nalgebra::{DMatrix, Matrix4, Vector4};

use super::eig::real_schur;

/// Why a Lyapunov equation could not be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LyapunovError {
    /// `A` and `C` must be square and of the same size.
    #[error("Lyapunov equation: A is {a_rows}×{a_cols}, C is {c_rows}×{c_cols}; both must be n×n")]
    Dimensions {
        /// Rows of `A`.
        a_rows: usize,
        /// Columns of `A`.
        a_cols: usize,
        /// Rows of `C`.
        c_rows: usize,
        /// Columns of `C`.
        c_cols: usize,
    },
    /// The real Schur QR iteration did not converge (or the input was not finite).
    #[error("Lyapunov equation: real Schur decomposition did not converge (non-finite input?)")]
    SchurFailed,
    /// `λ_i + λ_j ≈ 0` for eigenvalues of `A`: the solution is not unique.
    #[error("Lyapunov equation is singular: A has eigenvalues λ_i, λ_j with λ_i + λ_j ≈ 0")]
    Singular,
}

/// Solve `Aᵀ X + X A = C` for `X` (Bartels–Stewart, see the module documentation).
///
/// If `C` is symmetric the returned `X` is symmetrized.
pub fn solve_continuous_lyapunov(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
) -> Result<DMatrix<f64>, LyapunovError> {
    let n = a.nrows();
    if !a.is_square() || c.nrows() != n || c.ncols() != n {
        return Err(LyapunovError::Dimensions {
            a_rows: a.nrows(),
            a_cols: a.ncols(),
            c_rows: c.nrows(),
            c_cols: c.ncols(),
        });
    }
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let mut ab = a.clone();
    let d = if ab.iter().any(|v| *v != 0.0) && ab.iter().all(|v| v.is_finite()) {
        nalgebra::linalg::balancing::balance_parlett_reinsch(&mut ab)
    } else {
        nalgebra::DVector::from_element(n, 1.0)
    };
    // D C D
    let cb = DMatrix::from_fn(n, n, |i, j| d[i] * c[(i, j)] * d[j]);
    let (u, t) = real_schur(&ab).ok_or(LyapunovError::SchurFailed)?;
    let ch = u.transpose() * cb * &u;
    let y = solve_quasi_triangular(&t, &ch)?;
    let xb = &u * y * u.transpose();
    let mut x = DMatrix::from_fn(n, n, |i, j| xb[(i, j)] / (d[i] * d[j]));
    let symmetric = (c - c.transpose()).amax() <= 8.0 * f64::EPSILON * c.amax();
    if symmetric {
        x = (&x + x.transpose()) * 0.5;
    }
    Ok(x)
}

/// Diagonal blocks `(start, size)` of a quasi-upper-triangular `T`.
fn diagonal_blocks(t: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            blocks.push((i, 2));
            i += 2;
        } else {
            blocks.push((i, 1));
            i += 1;
        }
    }
    blocks
}

/// Solve `Tᵀ Y + Y T = C` with `T` quasi-upper-triangular.
fn solve_quasi_triangular(
    t: &DMatrix<f64>,
    c: &DMatrix<f64>,
) -> Result<DMatrix<f64>, LyapunovError> {
    let n = t.nrows();
    let blocks = diagonal_blocks(t);
    let mut y = DMatrix::<f64>::zeros(n, n);
    let scale = t.amax().max(f64::MIN_POSITIVE);
    for &(r0, p) in &blocks {
        for &(c0, q) in &blocks {
            // right-hand side of the small Sylvester equation
            let mut rhs = [[0.0f64; 2]; 2];
            for (a, row) in rhs.iter_mut().enumerate().take(p) {
                for (b, val) in row.iter_mut().enumerate().take(q) {
                    let (r, cc) = (r0 + a, c0 + b);
                    let mut s = c[(r, cc)];
                    for k in 0..r0 {
                        s -= t[(k, r)] * y[(k, cc)];
                    }
                    for k in 0..c0 {
                        s -= y[(r, k)] * t[(k, cc)];
                    }
                    *val = s;
                }
            }
            // Kronecker form: unknown y[a][b] at index a*q + b;
            // equation (a, b): Σ_a' T[r0+a', r0+a] y[a'][b] + Σ_b' y[a][b'] T[c0+b', c0+b]
            let dim = p * q;
            let mut k = Matrix4::<f64>::identity();
            let mut v = Vector4::<f64>::zeros();
            for a in 0..p {
                for b in 0..q {
                    let e = a * q + b;
                    k[(e, e)] = 0.0;
                    v[e] = rhs[a][b];
                    for a2 in 0..p {
                        k[(e, a2 * q + b)] += t[(r0 + a2, r0 + a)];
                    }
                    for b2 in 0..q {
                        k[(e, a * q + b2)] += t[(c0 + b2, c0 + b)];
                    }
                }
            }
            let sol = solve_small(&k, &v, dim, scale)?;
            for a in 0..p {
                for b in 0..q {
                    y[(r0 + a, c0 + b)] = sol[a * q + b];
                }
            }
        }
    }
    Ok(y)
}

/// Gaussian elimination with complete pivoting on the leading `dim × dim` block.
fn solve_small(
    k: &Matrix4<f64>,
    v: &Vector4<f64>,
    dim: usize,
    scale: f64,
) -> Result<Vector4<f64>, LyapunovError> {
    let mut m = *k;
    let mut rhs = *v;
    let mut col_perm = [0usize, 1, 2, 3];
    let tiny = 64.0 * f64::EPSILON * scale;
    for s in 0..dim {
        // complete pivot
        let (mut pi, mut pj, mut best) = (s, s, 0.0f64);
        for i in s..dim {
            for j in s..dim {
                if m[(i, j)].abs() > best {
                    best = m[(i, j)].abs();
                    pi = i;
                    pj = j;
                }
            }
        }
        if best <= tiny {
            return Err(LyapunovError::Singular);
        }
        m.swap_rows(s, pi);
        rhs.swap_rows(s, pi);
        m.swap_columns(s, pj);
        col_perm.swap(s, pj);
        for i in s + 1..dim {
            let f = m[(i, s)] / m[(s, s)];
            for j in s..dim {
                m[(i, j)] -= f * m[(s, j)];
            }
            rhs[i] -= f * rhs[s];
        }
    }
    let mut z = Vector4::<f64>::zeros();
    for s in (0..dim).rev() {
        let mut acc = rhs[s];
        for j in s + 1..dim {
            acc -= m[(s, j)] * z[j];
        }
        z[s] = acc / m[(s, s)];
    }
    let mut out = Vector4::<f64>::zeros();
    for s in 0..dim {
        out[col_perm[s]] = z[s];
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pseudo_random(n: usize, seed: u64) -> DMatrix<f64> {
        let mut s = seed;
        DMatrix::from_fn(n, n, |_, _| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        })
    }

    /// Bartels–Stewart against the defining equation on a random stable matrix with complex
    /// eigenvalues (2×2 blocks) and a non-symmetric right-hand side: the residual is at
    /// rounding level (1e-12 relative to ‖A‖‖X‖ + ‖C‖, n = 12).
    #[test]
    fn random_stable_residual() {
        let n = 12;
        let a = pseudo_random(n, 7) * 3.0 - DMatrix::identity(n, n) * 2.0;
        let c = pseudo_random(n, 11);
        let x = solve_continuous_lyapunov(&a, &c).unwrap();
        let res = a.transpose() * &x + &x * &a - &c;
        let scale = a.norm() * x.norm() + c.norm();
        assert!(
            res.norm() <= 1e-12 * scale,
            "residual {}",
            res.norm() / scale
        );
    }

    /// A with eigenvalues ±i: λ + λ̄ = 0, so the equation is singular and must say so.
    #[test]
    fn singular_is_reported() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        let c = DMatrix::identity(2, 2);
        assert_eq!(
            solve_continuous_lyapunov(&a, &c),
            Err(LyapunovError::Singular)
        );
    }
}
