//! Controllability of `(A, B)`: PBH test with scaled singular values, staircase form rank,
//! and (for comparison only) the singular values of the raw controllability matrix.
//!
//! # Why not `rank [B, AB, …, Aⁿ⁻¹B]`
//!
//! The Kalman matrix `C = [B, AB, …, Aⁿ⁻¹B]` has columns growing like `‖A‖ᵏ`, so its
//! singular values spread over many decades even for robustly controllable systems; a rank
//! test with the usual `σ_max · max(rows, cols) · ε` threshold (NumPy's `matrix_rank`) then
//! declares controllable systems uncontrollable. This is what happens to the 5- and 6-link
//! cart pendulum in SymPy/PyDy's notebook (reference `ctrb_rank` 10 of 12 and 8 of 14).
//! The singular values are still reported ([`Controllability::ctrb_singular_values`]).
//!
//! # PBH (Popov–Belevitch–Hautus) test
//!
//! `(A, B)` is controllable iff `rank [A − λI, B] = n` for every eigenvalue `λ` of `A`.
//! The margin `min_λ σ_min([A − λI, B])` is a distance-like quantity: it bounds from above
//! the distance to the nearest uncontrollable pair (Eising 1984: the distance to
//! uncontrollability is `min over all complex λ`, here restricted to the eigenvalues of
//! `A`, exactly as the reference script does). Reported absolutely and relative to
//! `‖[A, B]‖₂`. Complex eigenvalues need the complex SVD (nalgebra's SVD over
//! `Complex<f64>`).
//!
//! # Staircase form (rank with a tolerance)
//!
//! Orthogonal transformations bring `(A, B)` to the controllability staircase form
//! (Rosenbrock 1970; Van Dooren 1981, "The generalized eigenstructure problem in linear
//! system theory", IEEE TAC 26; the form SLICOT's AB01ND computes): at step `k` the SVD of
//! the current input block `B_k` (`n_k × m_k`) gives its numerical rank `r_k` (singular
//! values above `tol = n² ε max(‖A‖_F, ‖B‖_F)`, our choice; MATLAB's `ctrbf` defaults to
//! `10 n ε ‖A‖₁`) and the orthogonal `U_k` that compresses it into `r_k`
//! rows; the transformed subsystem's block `A₂₁` (the part of the dynamics driven by the
//! `r_k` new controllable directions) becomes the next input block. The process ends when
//! all `n` states are reached (controllable) or an input block has rank 0 (the remaining
//! states form the uncontrollable part). The controllable dimension is `Σ r_k`; all rank
//! decisions use singular values of well-scaled blocks, never powers of `A`.

use nalgebra::{Complex, DMatrix};

use super::eig::eigenvalues;

/// Everything [`controllability`] finds out.
#[derive(Debug, Clone)]
pub struct Controllability {
    /// State dimension `n`.
    pub n: usize,
    /// Controllable dimension from the staircase form (the numerically sound rank).
    pub rank: usize,
    /// `rank == n`.
    pub controllable: bool,
    /// Smallest singular value kept in any staircase rank decision, divided by
    /// `max(‖A‖_F, ‖B‖_F)` (how far from a rank drop the decisions were).
    pub staircase_margin: f64,
    /// Rank tolerance used by the staircase (absolute).
    pub staircase_tol: f64,
    /// Sizes `r_k` of the staircase blocks.
    pub staircase_blocks: Vec<usize>,
    /// `min_λ σ_min([A − λI, B])` over the eigenvalues `λ` of `A`.
    pub pbh_min_singular_value: f64,
    /// The same divided by `‖[A, B]‖₂`.
    pub pbh_min_singular_value_rel: f64,
    /// The eigenvalue of `A` where the PBH minimum is attained.
    pub pbh_worst_eigenvalue: Complex<f64>,
    /// Singular values of the Kalman matrix `[B, AB, …, Aⁿ⁻¹B]`, descending.
    pub ctrb_singular_values: Vec<f64>,
    /// NumPy-`matrix_rank`-style rank of the Kalman matrix (threshold
    /// `σ_max · max(rows, cols) · ε`): unreliable, for comparison only.
    pub ctrb_rank_naive: usize,
}

/// Why [`controllability`] failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CtrbError {
    /// `A` not square or `B` with a different number of rows.
    #[error("controllability: A is {a_rows}×{a_cols}, B is {b_rows}×{b_cols}")]
    Dimensions {
        /// Rows of `A`.
        a_rows: usize,
        /// Columns of `A`.
        a_cols: usize,
        /// Rows of `B`.
        b_rows: usize,
        /// Columns of `B`.
        b_cols: usize,
    },
    /// Non-finite input.
    #[error("controllability: A or B has non-finite entries")]
    NonFinite,
    /// Eigenvalue or SVD iteration did not converge.
    #[error("controllability: eigenvalue/SVD iteration did not converge")]
    NoConvergence,
}

/// The Kalman controllability matrix `[B, AB, …, Aⁿ⁻¹B]` (`n × n·m`).
pub fn ctrb_matrix(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let m = b.ncols();
    let mut c = DMatrix::zeros(n, n * m);
    let mut blk = b.clone();
    for k in 0..n {
        c.view_mut((0, k * m), (n, m)).copy_from(&blk);
        blk = a * blk;
    }
    c
}

fn singular_values(m: DMatrix<f64>) -> Result<Vec<f64>, CtrbError> {
    let svd =
        nalgebra::SVD::try_new(m, false, false, f64::EPSILON, 0).ok_or(CtrbError::NoConvergence)?;
    Ok(svd.singular_values.iter().copied().collect())
}

/// Controllability of `(A, B)` (PBH, staircase and raw Kalman matrix; see module docs).
pub fn controllability(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<Controllability, CtrbError> {
    let n = a.nrows();
    let m = b.ncols();
    if !a.is_square() || b.nrows() != n {
        return Err(CtrbError::Dimensions {
            a_rows: a.nrows(),
            a_cols: a.ncols(),
            b_rows: b.nrows(),
            b_cols: b.ncols(),
        });
    }
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return Err(CtrbError::NonFinite);
    }
    // --- raw Kalman matrix (comparison only) ---
    let c = ctrb_matrix(a, b);
    let sv = if n > 0 && m > 0 {
        singular_values(c)?
    } else {
        vec![]
    };
    let smax = sv.first().copied().unwrap_or(0.0);
    let naive_tol = smax * (n.max(n * m) as f64) * f64::EPSILON;
    let ctrb_rank_naive = sv.iter().filter(|&&s| s > naive_tol).count();

    // --- PBH ---
    let mut ab = DMatrix::zeros(n, n + m);
    ab.view_mut((0, 0), (n, n)).copy_from(a);
    ab.view_mut((0, n), (n, m)).copy_from(b);
    let ab_norm = singular_values(ab.clone())?.first().copied().unwrap_or(0.0);
    let eigs = eigenvalues(a).ok_or(CtrbError::NoConvergence)?;
    let mut pbh_min = f64::INFINITY;
    let mut worst = Complex::new(0.0, 0.0);
    for &lam in &eigs {
        let s = if lam.im == 0.0 {
            let mut h = ab.clone();
            for i in 0..n {
                h[(i, i)] -= lam.re;
            }
            singular_values(h)?.last().copied().unwrap_or(0.0)
        } else {
            let mut h: DMatrix<Complex<f64>> = ab.map(|v| Complex::new(v, 0.0));
            for i in 0..n {
                h[(i, i)] -= lam;
            }
            let svd = nalgebra::SVD::try_new(h, false, false, f64::EPSILON, 0)
                .ok_or(CtrbError::NoConvergence)?;
            svd.singular_values
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
        };
        if s < pbh_min {
            pbh_min = s;
            worst = lam;
        }
    }
    if n == 0 {
        pbh_min = 0.0;
    }
    let pbh_rel = if ab_norm > 0.0 {
        pbh_min / ab_norm
    } else {
        0.0
    };

    // --- staircase ---
    let scale = a.norm().max(b.norm());
    let tol = (n * n).max(1) as f64 * f64::EPSILON * scale;
    let mut rank = 0;
    let mut blocks = Vec::new();
    let mut margin = f64::INFINITY;
    let mut a_rem = a.clone();
    let mut b_rem = b.clone();
    while a_rem.nrows() > 0 && b_rem.ncols() > 0 {
        let k = a_rem.nrows();
        let mk = b_rem.ncols();
        // full orthogonal U (k × k): pad B with zero columns when it has fewer than k
        let padded = if mk < k {
            let mut p = DMatrix::zeros(k, k);
            p.view_mut((0, 0), (k, mk)).copy_from(&b_rem);
            p
        } else {
            b_rem.clone()
        };
        let svd = nalgebra::SVD::try_new(padded, true, false, f64::EPSILON, 0)
            .ok_or(CtrbError::NoConvergence)?;
        let u = svd.u.as_ref().expect("U requested");
        let r = svd.singular_values.iter().filter(|&&s| s > tol).count();
        if r == 0 {
            break;
        }
        let kept_min = svd.singular_values[r - 1];
        margin = margin.min(kept_min / scale);
        rank += r;
        blocks.push(r);
        if r >= k {
            break;
        }
        let u = u.columns(0, k).clone_owned();
        let at = u.transpose() * &a_rem * &u;
        b_rem = at.view((r, 0), (k - r, r)).clone_owned();
        a_rem = at.view((r, r), (k - r, k - r)).clone_owned();
    }
    if blocks.is_empty() {
        margin = 0.0;
    }
    Ok(Controllability {
        n,
        rank,
        controllable: rank == n,
        staircase_margin: margin,
        staircase_tol: tol,
        staircase_blocks: blocks,
        pbh_min_singular_value: pbh_min,
        pbh_min_singular_value_rel: pbh_rel,
        pbh_worst_eigenvalue: worst,
        ctrb_singular_values: sv,
        ctrb_rank_naive,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two decoupled integrators driven by one input through only the first: the second
    /// state is unreachable, so rank 1, PBH margin 0 (to rounding) at λ = 0.
    #[test]
    fn uncontrollable_detected() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
        let c = controllability(&a, &b).unwrap();
        assert_eq!(c.rank, 1);
        assert!(!c.controllable);
        assert!(c.pbh_min_singular_value < 1e-14);
    }

    /// A chain of 8 integrators driven at the end: controllable (staircase blocks of size 1)
    /// with PBH margin well away from zero.
    #[test]
    fn integrator_chain_controllable() {
        let n = 8;
        let a = DMatrix::from_fn(n, n, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
        let mut b = DMatrix::zeros(n, 1);
        b[(n - 1, 0)] = 1.0;
        let c = controllability(&a, &b).unwrap();
        assert_eq!(c.rank, n);
        assert_eq!(c.staircase_blocks, vec![1; n]);
        assert!(c.pbh_min_singular_value_rel > 1e-3);
    }
}
