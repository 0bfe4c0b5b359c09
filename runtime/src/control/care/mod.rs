//! Continuous algebraic Riccati equation (CARE) by the matrix sign function of the
//! Hamiltonian, refined by Newton–Kleinman defect correction.
//!
//! # Problem
//!
//! Find the symmetric, *stabilizing* `X` (all eigenvalues of `A − B K` in the open left
//! half-plane, `K = R⁻¹ (Bᵀ X + Sᵀ)`) with
//!
//! ```text
//!     Aᵀ X + X A − (X B + S) R⁻¹ (Bᵀ X + Sᵀ) + Q = 0 .
//! ```
//!
//! The cross term is removed first: with `Â = A − B R⁻¹ Sᵀ`, `Q̂ = Q − S R⁻¹ Sᵀ` and
//! `G = B R⁻¹ Bᵀ` (through the Cholesky factor of `R`) the equation is
//! `Âᵀ X + X Â − X G X + Q̂ = 0` (for `S = 0`, `Â = A`, `Q̂ = Q`).
//!
//! # Method
//!
//! 1. **Hamiltonian.** `H = [[Â, −G], [−Q̂, −Âᵀ]]` (2n × 2n). If `H` has no eigenvalues on
//!    the imaginary axis and its stable invariant subspace is a graph `span [I; X]`, then
//!    `X` is the stabilizing solution and `H [I; X] = [I; X] (Â − G X)` (Laub 1979:
//!    A. J. Laub, "A Schur method for solving algebraic Riccati equations", IEEE TAC 24,
//!    913–921). Before forming `H`, `X = α X̃` is scaled so that `‖αG‖_F = ‖Q̂/α‖_F`
//!    (`α` rounded to a power of two, so the scaling is exact); this balances the two
//!    off-diagonal blocks, which matters for CAREX-like data with `R = 10⁶ I`.
//! 2. **Matrix sign function** (Roberts 1971; Byers 1987: R. Byers, "Solving the algebraic
//!    Riccati equation with the matrix sign function", Linear Algebra Appl. 85, 267–279),
//!    the scaled Newton iteration `Z ← (Z / c + c Z⁻¹) / 2`, `Z₀ = H`, with determinant
//!    scaling `c = |det Z|^{1/(2n)}`, which brings the eigenvalues' geometric mean to the
//!    unit circle and avoids the slow initial phase for eigenvalues far from ±1. Scaling is
//!    switched off once the relative change drops below 10⁻², so that the final steps
//!    converge quadratically. Following Byers, the iteration runs on the *symmetric*
//!    matrix `W = J Z` (`J = [[0, I], [−I, 0]]`; `J H` is symmetric because `H` is
//!    Hamiltonian): `W ← (W / c + c J W⁻¹ J) / 2`, and `W` is re-symmetrized each step, so
//!    the Hamiltonian structure is kept exactly. It stops when the relative change
//!    `‖W_{k+1} − W_k‖_F / ‖W_{k+1}‖_F` is below 10⁻¹⁰ (then one more step, since the
//!    iteration converges quadratically), or stagnates below 10⁻⁶. If `H` has eigenvalues
//!    on (or very near) the imaginary axis the iteration does not converge (eigenvalues on
//!    the axis are fixed points of `z ↦ (z + 1/z)/2` only in the limit, `Z` becomes
//!    singular or cycles): after 100 iterations this is reported as
//!    [`CareError::SignNotConverged`].
//! 3. **Invariant subspace.** `sign(H) = Z` has `(Z + I) [I; X] = 0`, i.e. the
//!    overdetermined but consistent system `[Z₁₂; Z₂₂ + I] X = −[Z₁₁ + I; Z₂₁]`, solved by
//!    Householder QR in the least-squares sense (Gardiner & Laub 1986). A rank-deficient
//!    `[Z₁₂; Z₂₂ + I]` means the stable subspace is not a graph: no stabilizing solution.
//! 4. **Newton–Kleinman refinement** (D. L. Kleinman, "On an iterative technique for
//!    Riccati equation computations", IEEE TAC 13 (1968) 114–115), in defect-correction
//!    form: with the residual `𝓡(X) = Âᵀ X + X Â − X G X + Q̂` and `A_c = Â − G X`,
//!    the Newton step `Δ` solves the Lyapunov equation `A_cᵀ Δ + Δ A_c = −𝓡(X)`
//!    (Bartels–Stewart, [`crate::lyapunov`]); then `𝓡(X + Δ) = −Δ G Δ`, quadratically
//!    small. Computing `𝓡` directly (rather than Kleinman's original `A_cᵀ X⁺ + X⁺ A_c =
//!    −Q̂ − X G X`) keeps the correction accurate when `‖X‖` is large. A step is kept only if
//!    it lowers the residual; at most [`CareOptions::max_newton_steps`] steps.
//! 5. **Escalation and fallback.** If the refined residual is above
//!    [`CareOptions::escalate_above`] (1e-12) or the `f64` route fails, and `n ≤ 64`, steps
//!    1–4 are redone with the sign function in double-double arithmetic (module `dd`; the
//!    9- and 10-link pendulum need it). If that fails too, the solver tries Newton–Kleinman
//!    from Bass's stabilizing feedback (see `bass_newton`); this solves CAREX #11, whose
//!    Hamiltonian eigenvalues lie `5.6·10⁻⁹` from the imaginary axis.
//! 6. **Checks.** Every closed-loop eigenvalue must satisfy `Re λ < −100 ε ‖D⁻¹(Â − G X)D‖_F`
//!    (`D` the eigensolver's balancing; distinguishably stable, not on the imaginary axis to
//!    rounding), and the relative
//!    residual
//!    `‖𝓡(X)‖_F / (‖Âᵀ X‖_F + ‖X Â‖_F + ‖X G X‖_F + ‖Q̂‖_F)`
//!    must be below [`CareOptions::max_relative_residual`]; otherwise an error, never a
//!    wrong `X`.
//!
//! Cost: each sign step is one `2n × 2n` LU inverse (`≈ (16/3)·2 n³` flops ≈ 21 n³), about
//! 8–15 steps for well-scaled problems; each Newton step a real Schur form of an `n × n`
//! matrix. Benner–Laub–Mehrmann's CAREX collection (1995) is the test suite
//! (`runtime/tests/carex.rs`).

mod error;
mod newton;
mod options;
mod prepare;
mod sign;

use nalgebra::{Complex, DMatrix};

pub use error::{CareError, NoSolution, RDefect, SignFailure};
use newton::{bass_newton, refine, riccati_residual};
pub use options::CareOptions;
pub(crate) use prepare::{Prepared, prepare};
use sign::balanced_sign_solution;

use crate::control::eig::{balanced_norm, eigenvalues, sort_eigenvalues};

/// The stabilizing solution of a CARE and how it was obtained.
#[derive(Debug, Clone)]
pub struct CareSolution {
    /// The symmetric stabilizing solution `X`.
    pub x: DMatrix<f64>,
    /// `K = R⁻¹ (Bᵀ X + Sᵀ)`, `m × n`.
    pub k: DMatrix<f64>,
    /// Eigenvalues of `A − B K`, sorted by real then imaginary part.
    pub closed_loop_eigs: Vec<Complex<f64>>,
    /// Relative residual `‖𝓡(X)‖_F / (‖ÂᵀX‖_F + ‖XÂ‖_F + ‖XGX‖_F + ‖Q̂‖_F)`.
    pub residual: f64,
    /// The same relative residual before Newton–Kleinman refinement (sign function only).
    pub residual_sign: f64,
    /// Largest absolute entry of `𝓡(X)` (what SciPy's CAREX test bounds).
    pub residual_max_abs: f64,
    /// Number of sign-function iterations taken.
    pub sign_iterations: usize,
    /// Number of Newton–Kleinman steps kept.
    pub newton_steps: usize,
    /// Which route produced `X`.
    pub method: CareMethod,
}

/// How [`care_with_options`] obtained its solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CareMethod {
    /// Matrix sign function, then Newton–Kleinman refinement (the normal route).
    SignFunction,
    /// The sign iteration failed; Newton–Kleinman from Bass's stabilizing feedback.
    BassNewtonKleinman,
    /// The `f64` result missed [`CareOptions::escalate_above`] (or failed); the sign
    /// function was recomputed in double-double arithmetic, then refined.
    DoubleDoubleSign,
}

/// Solve `Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0` (stabilizing solution) with default options.
///
/// `Q` must be symmetric (it need not be positive semidefinite: CAREX #11 has an indefinite
/// `Q`); `R` symmetric positive definite. See the module documentation for the method.
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<CareSolution, CareError> {
    care_with_options(a, b, q, r, None, &CareOptions::default())
}

/// The general solver: `S` is the optional cross term (`n × m`), see the module docs.
pub fn care_with_options(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
    opts: &CareOptions,
) -> Result<CareSolution, CareError> {
    solve_prepared(&prepare(a, b, q, r, s)?, opts)
}

/// Steps 1–6 on validated, cross-term-free data (what [`crate::lqr`] calls after its own
/// admissibility check on `Q̂`).
pub(crate) fn solve_prepared(p: &Prepared, opts: &CareOptions) -> Result<CareSolution, CareError> {
    let n = p.a_hat.nrows();
    if n == 0 {
        return Ok(CareSolution {
            x: DMatrix::zeros(0, 0),
            k: DMatrix::zeros(p.rinv_bt.nrows(), 0),
            closed_loop_eigs: vec![],
            residual: 0.0,
            residual_sign: 0.0,
            residual_max_abs: 0.0,
            sign_iterations: 0,
            newton_steps: 0,
            method: CareMethod::SignFunction,
        });
    }
    // Primary route: sign function + Newton refinement.
    let use_dd = n <= opts.double_double_max_n;
    let first_error = match balanced_sign_solution(&p.a_hat, &p.g, &p.q_hat, opts, false) {
        Ok((x0, sign_iterations)) => {
            let (_, residual_sign) = riccati_residual(&p.a_hat, &p.g, &p.q_hat, &x0);
            let (x, newton_steps) = refine(&p.a_hat, &p.g, &p.q_hat, x0, opts);
            match finish(p, x, opts) {
                Ok(mut sol) => {
                    sol.residual_sign = residual_sign;
                    sol.sign_iterations = sign_iterations;
                    sol.newton_steps = newton_steps;
                    if sol.residual > opts.escalate_above && use_dd {
                        if let Some(better) = double_double_route(p, opts) {
                            if better.residual < sol.residual {
                                return Ok(better);
                            }
                        }
                    }
                    return Ok(sol);
                }
                Err(e) => e,
            }
        }
        Err(e) => e,
    };
    if use_dd {
        if let Some(sol) = double_double_route(p, opts) {
            return Ok(sol);
        }
    }
    // Fallback: Newton–Kleinman from Bass's stabilizing gain (see `bass_newton`); if it does
    // not produce a solution that passes the checks either, report the first error.
    match bass_newton(&p.a_hat, &p.g, &p.q_hat) {
        Ok((x, steps)) => match finish(p, x, opts) {
            Ok(mut sol) => {
                sol.method = CareMethod::BassNewtonKleinman;
                sol.newton_steps = steps;
                sol.residual_sign = f64::NAN;
                Ok(sol)
            }
            Err(_) => Err(first_error),
        },
        Err(_) => Err(first_error),
    }
}

/// The sign function in double-double (see `control::dd`), then the usual refinement and
/// checks; `None` if any of it fails.
fn double_double_route(p: &Prepared, opts: &CareOptions) -> Option<CareSolution> {
    let (x0, its) = balanced_sign_solution(&p.a_hat, &p.g, &p.q_hat, opts, true).ok()?;
    let (_, residual_sign) = riccati_residual(&p.a_hat, &p.g, &p.q_hat, &x0);
    let (x, steps) = refine(&p.a_hat, &p.g, &p.q_hat, x0, opts);
    let mut sol = finish(p, x, opts).ok()?;
    sol.method = CareMethod::DoubleDoubleSign;
    sol.sign_iterations = its;
    sol.residual_sign = residual_sign;
    sol.newton_steps = steps;
    Some(sol)
}

/// Step 5: the checks, and `K`; fills the residuals and eigenvalues.
fn finish(p: &Prepared, x: DMatrix<f64>, opts: &CareOptions) -> Result<CareSolution, CareError> {
    if x.iter().any(|v| !v.is_finite()) {
        return Err(CareError::NoStabilizingSolution {
            reason: NoSolution::NonFiniteX,
        });
    }
    let (res, residual) = riccati_residual(&p.a_hat, &p.g, &p.q_hat, &x);
    let acl = &p.a_hat - &p.g * &x;
    let mut eigs = eigenvalues(&acl).ok_or(CareError::EigenvaluesFailed)?;
    sort_eigenvalues(&mut eigs);
    let max_re = eigs.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
    // "stable" must be distinguishable from rounding: a closed-loop eigenvalue with
    // Re λ > −100 ε ‖D⁻¹ A_c D‖_F (D: the eigensolver's balancing) is treated as on the
    // imaginary axis
    let margin = 100.0 * f64::EPSILON * balanced_norm(&acl);
    if max_re >= -margin {
        return Err(CareError::NotStabilizing {
            max_real_part: max_re,
        });
    }
    if residual > opts.max_relative_residual || !residual.is_finite() {
        return Err(CareError::Inaccurate {
            relative_residual: residual,
            tolerance: opts.max_relative_residual,
        });
    }
    let k = &p.rinv_bt * &x + &p.rinv_st;
    Ok(CareSolution {
        x,
        k,
        closed_loop_eigs: eigs,
        residual,
        residual_sign: residual,
        residual_max_abs: res.amax(),
        sign_iterations: 0,
        newton_steps: 0,
        method: CareMethod::SignFunction,
    })
}
