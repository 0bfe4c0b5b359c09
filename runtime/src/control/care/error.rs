//! Why a CARE could not be solved.

/// Why [`super::care_with_options`] refused a problem or its own answer. A solver never
/// returns an `X` that fails its checks: every failure is one of these.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CareError {
    /// A matrix has the wrong shape.
    #[error("{what} is {rows}×{cols}, expected {expected_rows}×{expected_cols}")]
    Dimensions {
        /// Which matrix (`"A"`, `"B"`, `"Q"`, `"R"`, `"S"`).
        what: &'static str,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
        /// The rows it must have.
        expected_rows: usize,
        /// The columns it must have.
        expected_cols: usize,
    },
    /// A matrix has NaN or infinite entries.
    #[error("{what} has non-finite entries")]
    NonFinite {
        /// Which matrix.
        what: &'static str,
    },
    /// `R` is not symmetric positive definite (or is numerically singular).
    #[error("R is not symmetric positive definite: {reason}")]
    RNotPositiveDefinite {
        /// What the check found.
        reason: RDefect,
    },
    /// `Q` is not symmetric.
    #[error("Q is not symmetric (relative asymmetry {asymmetry:.3e})")]
    QNotSymmetric {
        /// `‖Q − Qᵀ‖_F / ‖Q‖_F`.
        asymmetry: f64,
    },
    /// The matrix-sign iteration on the Hamiltonian did not converge.
    #[error(
        "(A, B) not stabilizable or Hamiltonian has imaginary-axis eigenvalues: {reason} (after {iterations} sign iterations)"
    )]
    SignNotConverged {
        /// Iterations taken.
        iterations: usize,
        /// How the iteration failed.
        reason: SignFailure,
    },
    /// The stable invariant subspace does not define a stabilizing solution.
    #[error("no stabilizing solution: {reason}")]
    NoStabilizingSolution {
        /// Why not.
        reason: NoSolution,
    },
    /// The computed closed loop `A − B K` is not asymptotically stable.
    #[error(
        "the computed solution is not stabilizing: closed-loop eigenvalue with real part {max_real_part:.3e} ≥ 0 ((A, B) not stabilizable?)"
    )]
    NotStabilizing {
        /// The largest real part of an eigenvalue of `A − B K`.
        max_real_part: f64,
    },
    /// The Riccati residual is above tolerance even after refinement.
    #[error(
        "CARE solution inaccurate: relative residual {relative_residual:.3e} > {tolerance:.1e} (the problem is too ill-conditioned for this solver)"
    )]
    Inaccurate {
        /// The relative residual reached.
        relative_residual: f64,
        /// [`super::CareOptions::max_relative_residual`].
        tolerance: f64,
    },
    /// An eigenvalue computation (real Schur QR iteration) did not converge.
    #[error("eigenvalue computation (real Schur QR iteration) did not converge")]
    EigenvaluesFailed,
}

/// What is wrong with `R` ([`CareError::RNotPositiveDefinite`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RDefect {
    /// `‖R − Rᵀ‖_F / ‖R‖_F` above the symmetry tolerance.
    #[error("R is not symmetric (relative asymmetry {asymmetry:.3e})")]
    NotSymmetric {
        /// The relative asymmetry.
        asymmetry: f64,
    },
    /// The Cholesky factorization broke down.
    #[error("Cholesky factorization of R failed (R has a non-positive eigenvalue)")]
    CholeskyFailed,
    /// The Cholesky diagonal spans more than 7 decades: `cond(R) > 10¹⁴`.
    #[error(
        "R is numerically singular (Cholesky diagonal ratio {diagonal_ratio:.3e}, cond(R) ≳ {condition:.1e})"
    )]
    Singular {
        /// `min Lᵢᵢ / max Lᵢᵢ`.
        diagonal_ratio: f64,
        /// `(max Lᵢᵢ / min Lᵢᵢ)²`, an estimate of `cond(R)`.
        condition: f64,
    },
}

/// How the sign iteration failed ([`CareError::SignNotConverged`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SignFailure {
    /// An iterate had a zero or non-finite pivot.
    #[error(
        "the sign iteration became singular: the Hamiltonian has eigenvalues on (or numerically on) the imaginary axis"
    )]
    Singular,
    /// An iterate overflowed.
    #[error("the sign iteration overflowed")]
    Overflow,
    /// The iteration limit was reached.
    #[error(
        "no convergence in {iterations} iterations (last relative change {last_change:.3e}): the Hamiltonian has eigenvalues on or near the imaginary axis, so (A, B) is not stabilizable or (A, Q) has unobservable modes on the imaginary axis"
    )]
    NoConvergence {
        /// The limit ([`super::CareOptions::max_sign_iterations`]).
        iterations: usize,
        /// The last relative change `‖W_{k+1} − W_k‖_F / ‖W_{k+1}‖_F`.
        last_change: f64,
    },
    /// The double-double iteration failed (singular, overflow or no convergence).
    #[error("double-double sign iteration failed")]
    DoubleDouble,
}

/// Why no stabilizing solution was found ([`CareError::NoStabilizingSolution`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NoSolution {
    /// `[Z₁₂; Z₂₂ + I]` is rank deficient to working precision.
    #[error(
        "the stable invariant subspace of the Hamiltonian is not a graph [I; X] to double precision (|r_ii| ratio {diagonal_ratio:.3e}): either (A, B) is not stabilizable, or the Riccati solution is too ill-conditioned to compute in binary64 (try other weights: a larger R, or a Q that weights fewer states)"
    )]
    NotAGraph {
        /// `min |rᵢᵢ| / max |rᵢᵢ|` of its QR factor.
        diagonal_ratio: f64,
    },
    /// The triangular solve for `X` met a zero pivot.
    #[error("singular triangular factor in the subspace solve")]
    SingularSubspace,
    /// The computed `X` has NaN or infinite entries.
    #[error("the computed X is not finite")]
    NonFiniteX,
    /// Bass's Lyapunov equation could not be solved.
    #[error("Bass stabilization failed: {0}")]
    BassLyapunov(crate::control::lyapunov::LyapunovError),
    /// Bass's Gramian is not positive definite.
    #[error("Bass Gramian not positive definite: (A, B) is not controllable")]
    BassGramian,
    /// Newton–Kleinman from Bass's start produced nothing finite.
    #[error("Newton–Kleinman produced no finite iterate")]
    NoFiniteIterate,
}
