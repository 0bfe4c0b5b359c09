//! Linear–quadratic regulator design, like python-control's `lqr(A, B, Q, R)`.
//!
//! For `ẋ = A x + B u` and the cost `∫ (xᵀ Q x + uᵀ R u + 2 xᵀ S u) dt`, the optimal
//! state feedback is `u = −K x` with `K = R⁻¹ (Bᵀ X + Sᵀ)` and `X` the stabilizing solution
//! of the continuous algebraic Riccati equation
//!
//! ```text
//!     Aᵀ X + X A − (X B + S) R⁻¹ (Bᵀ X + Sᵀ) + Q = 0
//! ```
//!
//! solved by [`crate::care`] (matrix sign function with determinant scaling, Byers 1987,
//! then Newton–Kleinman refinement, Kleinman 1968). On top of the CARE solver this checks
//! the LQR admissibility conditions: `Q − S R⁻¹ Sᵀ` symmetric positive semidefinite (the
//! cost is bounded below) and `R` symmetric positive definite. `(A, B)` stabilizable and no
//! unobservable modes of `(A, Q)` on the imaginary axis are needed for a stabilizing
//! solution; when they fail the solver reports it (sign iteration does not converge, or the
//! stable subspace is not a graph, or the closed loop is not stable).
//!
//! Accuracy is reported as the relative residual
//! `‖AᵀX + XA − XBR⁻¹BᵀX + Q‖_F / (‖AᵀX‖_F + ‖XA‖_F + ‖XBR⁻¹BᵀX‖_F + ‖Q‖_F)`.

use nalgebra::{Complex, DMatrix};

use crate::care::{CareMethod, CareOptions, asymmetry, care_with_options, prepare};

/// Why an LQR / CARE problem could not be solved. Every failure is one of these; a solver
/// never returns an `X` that fails its own checks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LqrError {
    /// A matrix has the wrong shape.
    #[error("{what} is {rows}×{cols}, expected {expected_rows}×{expected_cols}")]
    Dimensions {
        what: &'static str,
        rows: usize,
        cols: usize,
        expected_rows: usize,
        expected_cols: usize,
    },
    /// A matrix has NaN or infinite entries.
    #[error("{what} has non-finite entries")]
    NonFinite { what: &'static str },
    /// `R` is not symmetric positive definite (or is numerically singular).
    #[error("R is not symmetric positive definite: {reason}")]
    RNotPositiveDefinite { reason: String },
    /// `Q` is not symmetric.
    #[error("Q is not symmetric (relative asymmetry {asymmetry:.3e})")]
    QNotSymmetric { asymmetry: f64 },
    /// `Q − S R⁻¹ Sᵀ` has a negative eigenvalue (LQR cost unbounded below).
    #[error(
        "Q (minus S R⁻¹ Sᵀ) is not positive semidefinite: smallest eigenvalue {min_eigenvalue:.3e}"
    )]
    QNotPositiveSemidefinite { min_eigenvalue: f64 },
    /// The matrix-sign iteration on the Hamiltonian did not converge.
    #[error(
        "(A, B) not stabilizable or Hamiltonian has imaginary-axis eigenvalues: {reason} (after {iterations} sign iterations)"
    )]
    SignNotConverged { iterations: usize, reason: String },
    /// The stable invariant subspace does not define a stabilizing solution.
    #[error("no stabilizing solution: {reason}")]
    NoStabilizingSolution { reason: String },
    /// The computed closed loop `A − B K` is not asymptotically stable.
    #[error(
        "the computed solution is not stabilizing: closed-loop eigenvalue with real part {max_real_part:.3e} ≥ 0 ((A, B) not stabilizable?)"
    )]
    NotStabilizing { max_real_part: f64 },
    /// The Riccati residual is above tolerance even after refinement.
    #[error(
        "CARE solution inaccurate: relative residual {relative_residual:.3e} > {tolerance:.1e} (the problem is too ill-conditioned for this solver)"
    )]
    Inaccurate {
        relative_residual: f64,
        tolerance: f64,
    },
    /// An eigenvalue computation (real Schur QR iteration) did not converge.
    #[error("eigenvalue computation (real Schur QR iteration) did not converge")]
    EigenvaluesFailed,
}

/// Result of [`lqr`]: the gain, the Riccati solution and diagnostics.
#[derive(Debug, Clone)]
pub struct Lqr {
    /// State-feedback gain `K = R⁻¹ (Bᵀ X + Sᵀ)`, `m × n` (`u = −K x`).
    pub k: DMatrix<f64>,
    /// Stabilizing solution of the CARE, `n × n`, symmetric.
    pub x: DMatrix<f64>,
    /// Eigenvalues of `A − B K`, sorted by real part then imaginary part.
    pub closed_loop_eigs: Vec<Complex<f64>>,
    /// Relative Riccati residual (Frobenius norms, see the module documentation).
    pub residual: f64,
    /// Sign-function iterations used.
    pub sign_iterations: usize,
    /// Newton–Kleinman refinement steps kept.
    pub newton_steps: usize,
    /// Which route of the CARE solver produced `X`.
    pub method: CareMethod,
}

/// LQR gain for `ẋ = A x + B u` with cost `∫ xᵀQx + uᵀRu dt` (python-control's `lqr`).
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Lqr, LqrError> {
    lqr_with_cross(a, b, q, r, None)
}

/// LQR with the cross term `2 xᵀ S u` in the cost (`S` is `n × m`).
pub fn lqr_with_cross(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<Lqr, LqrError> {
    // validates shapes, finiteness, symmetry, R > 0 and forms Q̂ = Q − S R⁻¹ Sᵀ
    let p = prepare(a, b, q, r, s)?;
    debug_assert!(asymmetry(&p.q_hat) <= 1e-12);
    check_psd(&p.q_hat)?;
    let sol = care_with_options(a, b, q, r, s, &CareOptions::default())?;
    Ok(Lqr {
        k: sol.k,
        x: sol.x,
        closed_loop_eigs: sol.closed_loop_eigs,
        residual: sol.residual,
        sign_iterations: sol.sign_iterations,
        newton_steps: sol.newton_steps,
        method: sol.method,
    })
}

/// Positive semidefiniteness with a rounding tolerance: the smallest eigenvalue must be
/// `≥ −n · 64ε · ‖Q‖₂` (a rank-one `Q = 1 1ᵀ` has computed zero eigenvalues of order
/// `n ε ‖Q‖`).
fn check_psd(q: &DMatrix<f64>) -> Result<(), LqrError> {
    let n = q.nrows();
    if n == 0 {
        return Ok(());
    }
    let ev = q.clone().symmetric_eigenvalues();
    let max = ev.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let min = ev.iter().copied().fold(f64::INFINITY, f64::min);
    if min < -(n as f64) * 64.0 * f64::EPSILON * max {
        return Err(LqrError::QNotPositiveSemidefinite {
            min_eigenvalue: min,
        });
    }
    Ok(())
}
