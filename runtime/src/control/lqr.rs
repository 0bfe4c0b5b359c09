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

use nalgebra::DMatrix;

use super::care::{CareError, CareOptions, CareSolution, prepare, solve_prepared};

/// Why an LQR problem could not be solved: the CARE solver's refusal, or a cost that is
/// unbounded below. A solver never returns an `X` that fails its own checks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LqrError {
    /// The Riccati equation was refused or could not be solved (shapes, finiteness,
    /// symmetry, `R > 0`, convergence, stability, accuracy).
    #[error(transparent)]
    Care(#[from] CareError),
    /// `Q − S R⁻¹ Sᵀ` has a negative eigenvalue (LQR cost unbounded below).
    #[error(
        "Q (minus S R⁻¹ Sᵀ) is not positive semidefinite: smallest eigenvalue {min_eigenvalue:.3e}"
    )]
    QNotPositiveSemidefinite {
        /// The smallest eigenvalue of `Q − S R⁻¹ Sᵀ`.
        min_eigenvalue: f64,
    },
}

/// Result of [`lqr`]: the CARE solution is the design. `k` is the state-feedback gain
/// `K = R⁻¹ (Bᵀ X + Sᵀ)` (`u = −K x`), `x` the stabilizing `X`, with the closed-loop
/// eigenvalues and the solver's diagnostics (see [`CareSolution`]).
pub type Lqr = CareSolution;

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
    // validates shapes, finiteness, symmetry, R > 0 and forms Q̂ = Q − S R⁻¹ Sᵀ (symmetric)
    let p = prepare(a, b, q, r, s)?;
    check_psd(&p.q_hat)?;
    Ok(solve_prepared(&p, &CareOptions::default())?)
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
