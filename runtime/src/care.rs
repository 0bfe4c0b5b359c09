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
//!    [`LqrError::SignNotConverged`].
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

use nalgebra::{Complex, DMatrix};

use crate::eig::eigenvalues;
use crate::lqr::LqrError;
use crate::lyapunov::solve_continuous_lyapunov;

/// Tuning knobs of [`care_with_options`]; `Default` is what [`care`] and [`crate::lqr::lqr`]
/// use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CareOptions {
    /// Maximum number of sign-function Newton iterations (default 100).
    pub max_sign_iterations: usize,
    /// Maximum number of Newton–Kleinman refinement steps (default 4; usually 1–2 are taken).
    pub max_newton_steps: usize,
    /// Largest acceptable relative residual (default 1e-8); above it the solve fails with
    /// [`LqrError::Inaccurate`].
    pub max_relative_residual: f64,
    /// Scale `X = α X̃` to balance `G` and `Q` in the Hamiltonian (default true).
    pub scale: bool,
    /// Symplectic diagonal balancing of the Hamiltonian before the sign iteration (default
    /// true).
    pub balance: bool,
    /// Also run Newton–Kleinman in the balanced coordinates before the final refinement
    /// (default false: it costs ~2 Lyapunov solves and did not improve any test case).
    pub refine_balanced: bool,
    /// If the `f64` route ends with a relative residual above this (default 1e-12, the
    /// project's accuracy target), retry with the double-double sign function.
    pub escalate_above: f64,
    /// Largest `n` for which the double-double route is tried (default 64; it costs about
    /// 20× the `f64` sign iteration).
    pub double_double_max_n: usize,
}

impl Default for CareOptions {
    fn default() -> Self {
        CareOptions {
            max_sign_iterations: 100,
            max_newton_steps: 4,
            max_relative_residual: 1e-8,
            scale: true,
            balance: true,
            refine_balanced: false,
            escalate_above: 1e-12,
            double_double_max_n: 64,
        }
    }
}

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
) -> Result<CareSolution, LqrError> {
    care_with_options(a, b, q, r, None, &CareOptions::default())
}

fn check_dims(
    what: &'static str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), LqrError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(LqrError::Dimensions {
            what,
            rows: m.nrows(),
            cols: m.ncols(),
            expected_rows: rows,
            expected_cols: cols,
        });
    }
    Ok(())
}

fn check_finite(what: &'static str, m: &DMatrix<f64>) -> Result<(), LqrError> {
    if m.iter().any(|v| !v.is_finite()) {
        return Err(LqrError::NonFinite { what });
    }
    Ok(())
}

/// Relative asymmetry `‖M − Mᵀ‖_F / ‖M‖_F` (0 for the zero matrix).
pub(crate) fn asymmetry(m: &DMatrix<f64>) -> f64 {
    let nm = m.norm();
    if nm == 0.0 {
        0.0
    } else {
        (m - m.transpose()).norm() / nm
    }
}

/// Tolerance on the relative asymmetry of `Q`, `R`, `E`-free inputs: a few hundred ulps.
pub(crate) const SYMMETRY_TOL: f64 = 1e-13;

fn symmetrize(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

/// Validated, cross-term-free data: `(Â, G, Q̂, R-Cholesky-based pieces)`.
pub(crate) struct Prepared {
    pub a_hat: DMatrix<f64>,
    pub g: DMatrix<f64>,
    pub q_hat: DMatrix<f64>,
    /// `R⁻¹ Bᵀ` (m × n) and `R⁻¹ Sᵀ` (m × n, zero if no S), to form `K`.
    pub rinv_bt: DMatrix<f64>,
    pub rinv_st: DMatrix<f64>,
}

pub(crate) fn prepare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<Prepared, LqrError> {
    let n = a.nrows();
    if !a.is_square() {
        return Err(LqrError::Dimensions {
            what: "A",
            rows: a.nrows(),
            cols: a.ncols(),
            expected_rows: n,
            expected_cols: n,
        });
    }
    let m = b.ncols();
    check_dims("B", b, n, m)?;
    check_dims("Q", q, n, n)?;
    check_dims("R", r, m, m)?;
    if let Some(s) = s {
        check_dims("S", s, n, m)?;
    }
    check_finite("A", a)?;
    check_finite("B", b)?;
    check_finite("Q", q)?;
    check_finite("R", r)?;
    if let Some(s) = s {
        check_finite("S", s)?;
    }
    let qa = asymmetry(q);
    if qa > SYMMETRY_TOL {
        return Err(LqrError::QNotSymmetric { asymmetry: qa });
    }
    let ra = asymmetry(r);
    if ra > SYMMETRY_TOL {
        return Err(LqrError::RNotPositiveDefinite {
            reason: format!("R is not symmetric (relative asymmetry {ra:.3e})"),
        });
    }
    let r = symmetrize(r);
    let chol = r
        .clone()
        .cholesky()
        .ok_or_else(|| LqrError::RNotPositiveDefinite {
            reason: "Cholesky factorization of R failed (R has a non-positive eigenvalue)".into(),
        })?;
    // Reject numerically singular R too: condition estimate from the Cholesky diagonal.
    let l = chol.l();
    let (dmin, dmax) = l
        .diagonal()
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &d| {
            (lo.min(d), hi.max(d))
        });
    if m > 0 && dmin <= dmax * 1e-7 {
        // cond(R) ≈ (dmax/dmin)² > 1e14
        return Err(LqrError::RNotPositiveDefinite {
            reason: format!(
                "R is numerically singular (Cholesky diagonal ratio {:.3e}, cond(R) ≳ {:.1e})",
                dmin / dmax,
                (dmax / dmin).powi(2)
            ),
        });
    }
    let rinv_bt = chol.solve(&b.transpose());
    // G = B R⁻¹ Bᵀ = (L⁻¹ Bᵀ)ᵀ (L⁻¹ Bᵀ), symmetric by construction
    let w = l
        .solve_lower_triangular(&b.transpose())
        .expect("Cholesky factor is nonsingular");
    let mut g = w.transpose() * &w;
    g = symmetrize(&g);
    let mut q_hat = symmetrize(q);
    let mut a_hat = a.clone();
    let rinv_st = match s {
        Some(s) => {
            let rinv_st = chol.solve(&s.transpose());
            a_hat -= b * &rinv_st;
            q_hat -= s * &rinv_st;
            q_hat = symmetrize(&q_hat);
            rinv_st
        }
        None => DMatrix::zeros(m, n),
    };
    Ok(Prepared {
        a_hat,
        g,
        q_hat,
        rinv_bt,
        rinv_st,
    })
}

/// `𝓡(X) = Âᵀ X + X Â − X G X + Q̂` (symmetrized) and its relative size.
pub(crate) fn riccati_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> (DMatrix<f64>, f64) {
    let atx = a.transpose() * x;
    let xa = x * a;
    let xgx = x * g * x;
    let res = &atx + &xa - &xgx + q;
    let res = symmetrize(&res);
    let denom = atx.norm() + xa.norm() + xgx.norm() + q.norm();
    let rel = if denom == 0.0 {
        0.0
    } else {
        res.norm() / denom
    };
    (res, rel)
}

/// The general solver: `S` is the optional cross term (`n × m`), see the module docs.
pub fn care_with_options(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
    opts: &CareOptions,
) -> Result<CareSolution, LqrError> {
    let p = prepare(a, b, q, r, s)?;
    let n = a.nrows();
    if n == 0 {
        return Ok(CareSolution {
            x: DMatrix::zeros(0, 0),
            k: DMatrix::zeros(b.ncols(), 0),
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
            match finish(&p, x, opts) {
                Ok(mut sol) => {
                    sol.residual_sign = residual_sign;
                    sol.sign_iterations = sign_iterations;
                    sol.newton_steps = newton_steps;
                    if sol.residual > opts.escalate_above && use_dd {
                        if let Some(better) = double_double_route(&p, opts) {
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
        if let Some(sol) = double_double_route(&p, opts) {
            return Ok(sol);
        }
    }
    // Fallback: Newton–Kleinman from Bass's stabilizing gain (see `bass_newton`); if it does
    // not produce a solution that passes the checks either, report the first error.
    match bass_newton(&p.a_hat, &p.g, &p.q_hat, opts) {
        Ok((x, steps)) => match finish(&p, x, opts) {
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

/// The sign function in double-double (see [`crate::dd`]), then the usual refinement and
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
fn finish(p: &Prepared, x: DMatrix<f64>, opts: &CareOptions) -> Result<CareSolution, LqrError> {
    if x.iter().any(|v| !v.is_finite()) {
        return Err(LqrError::NoStabilizingSolution {
            reason: "the computed X is not finite".into(),
        });
    }
    let (res, residual) = riccati_residual(&p.a_hat, &p.g, &p.q_hat, &x);
    let acl = &p.a_hat - &p.g * &x;
    let mut eigs = eigenvalues(&acl).ok_or(LqrError::EigenvaluesFailed)?;
    crate::eig::sort_eigenvalues(&mut eigs);
    let max_re = eigs.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
    // "stable" must be distinguishable from rounding: a closed-loop eigenvalue with
    // Re λ > −100 ε ‖D⁻¹ A_c D‖_F (D: the eigensolver's balancing) is treated as on the
    // imaginary axis
    let margin = 100.0 * f64::EPSILON * crate::eig::balanced_norm(&acl);
    if max_re >= -margin {
        return Err(LqrError::NotStabilizing {
            max_real_part: max_re,
        });
    }
    if residual > opts.max_relative_residual || !residual.is_finite() {
        return Err(LqrError::Inaccurate {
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

/// Fallback when the sign iteration fails (Hamiltonian eigenvalues so close to the imaginary
/// axis that rounding moves them across it, e.g. CAREX #11 with eigenvalues `±5.6·10⁻⁹ ± i`):
/// Newton–Kleinman from a stabilizing start.
///
/// The start is Bass's stabilizing feedback (Armstrong 1975, "An extension of Bass' algorithm
/// for stabilizing linear continuous constant systems", IEEE TAC 20): with
/// `β > max Re λ(Â)` (so `−(Â + βI)` is stable) solve
/// `(Â + βI) Z + Z (Â + βI)ᵀ = 2 G`; for controllable `(Â, B)`, `Z > 0` and
/// `(Â − G Z⁻¹) Z + Z (Â − G Z⁻¹)ᵀ = −2βZ`, so `Â − G Z⁻¹` is stable. The first Kleinman
/// step from the gain `R⁻¹BᵀZ⁻¹` is the Newton step from `P₀ = Z⁻¹`; then up to 60 Newton
/// steps (defect-correction form), stopped once three steps in a row fail to improve the
/// best residual. Near-imaginary closed-loop poles make the convergence
/// linear rather than quadratic, hence the generous step count. Returns the iterate with the
/// smallest residual and the number of steps.
fn bass_newton(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    _opts: &CareOptions,
) -> Result<(DMatrix<f64>, usize), LqrError> {
    let n = a.nrows();
    let eigs = eigenvalues(a).ok_or(LqrError::EigenvaluesFailed)?;
    let max_re = eigs.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
    let beta = max_re.max(0.0) + 1e-2 * a.norm().max(1.0);
    let mut ab = a.clone();
    for i in 0..n {
        ab[(i, i)] += beta;
    }
    // our Lyapunov solver does Mᵀ Z + Z M = C; take M = (Â + βI)ᵀ
    let z = solve_continuous_lyapunov(&ab.transpose(), &(g * 2.0)).map_err(|e| {
        LqrError::NoStabilizingSolution {
            reason: format!("Bass stabilization failed: {e}"),
        }
    })?;
    let z = symmetrize(&z);
    let p0 = z.clone().cholesky().map(|c| c.inverse()).ok_or_else(|| {
        LqrError::NoStabilizingSolution {
            reason: "Bass Gramian not positive definite: (A, B) is not controllable".into(),
        }
    })?;
    let mut x = symmetrize(&p0);
    let mut best: Option<(f64, DMatrix<f64>)> = None;
    let mut steps = 0;
    let mut since_best = 0;
    for _ in 0..60 {
        let (res, rel) = riccati_residual(a, g, q, &x);
        if best.as_ref().is_none_or(|(r, _)| rel < *r) {
            best = Some((rel, x.clone()));
            since_best = 0;
        } else {
            since_best += 1;
        }
        // linear convergence near a double root: keep going while the residual improves
        if rel == 0.0 || since_best >= 3 {
            break;
        }
        let acl = a - g * &x;
        let Ok(delta) = solve_continuous_lyapunov(&acl, &(-&res)) else {
            break;
        };
        let x_new = symmetrize(&(&x + &delta));
        if x_new.iter().any(|v| !v.is_finite()) {
            break;
        }
        steps += 1;
        let small = delta.norm() <= 1e-15 * x_new.norm();
        x = x_new;
        if small {
            let (_, rel) = riccati_residual(a, g, q, &x);
            if best.as_ref().is_none_or(|(r, _)| rel < *r) {
                best = Some((rel, x.clone()));
            }
            break;
        }
    }
    best.map(|(_, x)| (x, steps))
        .ok_or_else(|| LqrError::NoStabilizingSolution {
            reason: "Newton–Kleinman produced no finite iterate".into(),
        })
}

/// Largest power of two not above `v` (for exact scaling); `v > 0`.
fn pow2_near(v: f64) -> f64 {
    2f64.powi(v.log2().round() as i32)
}

/// Symplectic diagonal balancing, then steps 1–3 and a first refinement in the balanced
/// coordinates.
///
/// The Hamiltonian is balanced by Parlett–Reinsch (`H_b = Δ⁻¹ H Δ`, `Δ = diag(d)`); the
/// nearest *symplectic* diagonal scaling `diag(D, D⁻¹)` has `D_i = 2^round(log₂(d_i /
/// d_{n+i}) / 2)` (the same idea as SciPy's balancing of the Hamiltonian pencil). It maps
/// the problem to `Ã = D⁻¹ A D`, `G̃ = D⁻¹ G D⁻¹`, `Q̃ = D Q D` with solution `X̃ = D X D`,
/// exactly (powers of two). For the n-link pendulum, whose states span many orders of
/// magnitude in `X`, this is what keeps the sign function accurate beyond n ≈ 8.
fn balanced_sign_solution(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    opts: &CareOptions,
    double_double: bool,
) -> Result<(DMatrix<f64>, usize), LqrError> {
    let n = a.nrows();
    if !opts.balance {
        return sign_function_solution(a, g, q, opts, double_double);
    }
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let dd = if h.iter().any(|v| *v != 0.0) {
        nalgebra::linalg::balancing::balance_parlett_reinsch(&mut h)
    } else {
        nalgebra::DVector::from_element(2 * n, 1.0)
    };
    let dvec: Vec<f64> = (0..n)
        .map(|i| 2f64.powi(((dd[i].log2() - dd[n + i].log2()) / 2.0).round() as i32))
        .collect();
    let at = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * dvec[j] / dvec[i]);
    let gt = DMatrix::from_fn(n, n, |i, j| g[(i, j)] / (dvec[i] * dvec[j]));
    let qt = DMatrix::from_fn(n, n, |i, j| q[(i, j)] * dvec[i] * dvec[j]);
    let (xt, its) = sign_function_solution(&at, &gt, &qt, opts, double_double)?;
    // (the double-double result is already accurate; a balanced-coordinates f64 step could
    // only trade accuracy between entries)
    let xt = if double_double || !opts.refine_balanced {
        xt
    } else {
        newton_kleinman_refine(&at, &gt, &qt, xt, opts).0
    };
    let x = DMatrix::from_fn(n, n, |i, j| xt[(i, j)] / (dvec[i] * dvec[j]));
    Ok((x, its))
}

/// Steps 1–3: the sign-function solution `X` (before refinement) and the iteration count.
fn sign_function_solution(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    opts: &CareOptions,
    dd: bool,
) -> Result<(DMatrix<f64>, usize), LqrError> {
    let n = a.nrows();
    let (gn, qn) = (g.norm(), q.norm());
    let alpha = if opts.scale && gn > 0.0 && qn > 0.0 {
        pow2_near((qn / gn).sqrt())
    } else {
        1.0
    };
    // scaled problem: G̃ = αG, Q̃ = Q/α (exact: α is a power of two)
    let gs = g * alpha;
    let qs = q / alpha;
    if dd {
        return crate::dd::sign_solution_dd(a, &gs, &qs, opts.max_sign_iterations)
            .map(|(x, its)| (x * alpha, its))
            .ok_or_else(|| LqrError::SignNotConverged {
                iterations: opts.max_sign_iterations,
                reason: "double-double sign iteration failed".into(),
            });
    }
    // W = J H = [[-Q̃, -Aᵀ], [-A, G̃]]
    let n2 = 2 * n;
    let mut w = DMatrix::<f64>::zeros(n2, n2);
    w.view_mut((0, 0), (n, n)).copy_from(&(-&qs));
    w.view_mut((0, n), (n, n)).copy_from(&(-a.transpose()));
    w.view_mut((n, 0), (n, n)).copy_from(&(-a));
    w.view_mut((n, n), (n, n)).copy_from(&gs);

    let mut scaling = true;
    let mut converged = false;
    let mut prev_change = f64::INFINITY;
    let mut iterations = 0;
    let mut extra_done = false;
    for it in 0..opts.max_sign_iterations {
        iterations = it + 1;
        let lu = w.clone().lu();
        // log|det W| from the LU diagonal (det J = 1, so det Z = det W)
        let u = lu.u();
        let mut logdet = 0.0;
        let mut singular = false;
        for i in 0..n2 {
            let d = u[(i, i)].abs();
            if d == 0.0 || !d.is_finite() {
                singular = true;
                break;
            }
            logdet += d.ln();
        }
        if singular {
            return Err(LqrError::SignNotConverged {
                iterations,
                reason: "the sign iteration became singular: the Hamiltonian has eigenvalues \
                         on (or numerically on) the imaginary axis"
                    .into(),
            });
        }
        let v = match lu.try_inverse() {
            Some(v) => v,
            None => {
                return Err(LqrError::SignNotConverged {
                    iterations,
                    reason: "the sign iteration became singular".into(),
                });
            }
        };
        let c = if scaling {
            (logdet / n2 as f64).exp()
        } else {
            1.0
        };
        // J V J = [[-V22, V21], [V12, -V11]]
        let mut jvj = DMatrix::<f64>::zeros(n2, n2);
        jvj.view_mut((0, 0), (n, n))
            .copy_from(&(-v.view((n, n), (n, n))));
        jvj.view_mut((0, n), (n, n))
            .copy_from(&v.view((n, 0), (n, n)));
        jvj.view_mut((n, 0), (n, n))
            .copy_from(&v.view((0, n), (n, n)));
        jvj.view_mut((n, n), (n, n))
            .copy_from(&(-v.view((0, 0), (n, n))));
        let mut w_new = (&w / c + jvj * c) * 0.5;
        w_new = symmetrize(&w_new);
        if w_new.iter().any(|x| !x.is_finite()) {
            return Err(LqrError::SignNotConverged {
                iterations,
                reason: "the sign iteration overflowed".into(),
            });
        }
        let change = (&w_new - &w).norm() / w_new.norm();
        w = w_new;
        if extra_done {
            converged = true;
            break;
        }
        if change < 1e-2 {
            scaling = false;
        }
        if change <= 1e-10 || (change <= 1e-6 && change >= prev_change) {
            // one more (unscaled) step: quadratic convergence takes it to rounding level
            extra_done = true;
        }
        prev_change = change;
    }
    if !converged {
        return Err(LqrError::SignNotConverged {
            iterations,
            reason: format!(
                "no convergence in {} iterations (last relative change {prev_change:.3e}): \
                 the Hamiltonian has eigenvalues on or near the imaginary axis, so (A, B) is \
                 not stabilizable or (A, Q) has unobservable modes on the imaginary axis",
                opts.max_sign_iterations
            ),
        });
    }
    // Z = -J W = [[-W21, -W22], [W11, W12]];
    // [Z12; Z22 + I] X = -[Z11 + I; Z21]  ⇔  [-W22; W12 + I] X = -[I - W21; W11]
    let mut lhs = DMatrix::<f64>::zeros(n2, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&(-w.view((n, n), (n, n))));
    let mut lower = w.view((0, n), (n, n)).clone_owned();
    for i in 0..n {
        lower[(i, i)] += 1.0;
    }
    lhs.view_mut((n, 0), (n, n)).copy_from(&lower);
    let mut rhs = DMatrix::<f64>::zeros(n2, n);
    let mut upper = -w.view((n, 0), (n, n)).clone_owned();
    for i in 0..n {
        upper[(i, i)] += 1.0;
    }
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-upper));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-w.view((0, 0), (n, n))));
    let qr = lhs.qr();
    let rr = qr.r();
    let dmax = rr.diagonal().amax();
    let dmin = rr
        .diagonal()
        .iter()
        .fold(f64::INFINITY, |m, d| m.min(d.abs()));
    if dmax == 0.0 || dmin <= dmax * (n2 as f64) * f64::EPSILON {
        return Err(LqrError::NoStabilizingSolution {
            reason: format!(
                "the stable invariant subspace of the Hamiltonian is not a graph [I; X] \
                 to double precision (|r_ii| ratio {:.3e}): either (A, B) is not \
                 stabilizable, or the Riccati solution is too ill-conditioned to compute in \
                 binary64 (try other weights: a larger R, or a Q that weights fewer states)",
                if dmax == 0.0 { 0.0 } else { dmin / dmax }
            ),
        });
    }
    let mut qtb = rhs;
    qr.q_tr_mul(&mut qtb);
    let top = qtb.rows(0, n).clone_owned();
    let xs = rr
        .solve_upper_triangular(&top)
        .ok_or_else(|| LqrError::NoStabilizingSolution {
            reason: "singular triangular factor in the subspace solve".into(),
        })?;
    let x = symmetrize(&xs) * alpha;
    Ok((x, iterations))
}

/// Step 4 with a congruence scaling that equilibrates `X`, then plain refinement.
///
/// With `D_i = 2^round(−log₂|X_ii| / 2)` the scaled solution `X̃ = D X D` has diagonal entries
/// near 1 (`Ã = D⁻¹ A D`, `G̃ = D⁻¹ G D⁻¹`, `Q̃ = D Q D`, all exact). Newton's method is
/// invariant under this change of coordinates, but its rounding errors are not: the
/// Bartels–Stewart step is accurate *normwise*, i.e. to `ε ‖Δ‖` in every entry, which for
/// the n-link pendulum (`X_ii` spanning ten decades at n = 9) destroys the small entries
/// unless `X` is equilibrated first. Of the two candidates (scaled-then-mapped-back, and
/// refined in the original coordinates) the one with the smaller residual is kept.
fn refine(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x0: DMatrix<f64>,
    opts: &CareOptions,
) -> (DMatrix<f64>, usize) {
    let n = a.nrows();
    let d: Vec<f64> = (0..n)
        .map(|i| {
            let v = x0[(i, i)].abs();
            if v > 0.0 && v.is_finite() {
                2f64.powi((-v.log2() / 2.0).round() as i32)
            } else {
                1.0
            }
        })
        .collect();
    let at = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * d[j] / d[i]);
    let gt = DMatrix::from_fn(n, n, |i, j| g[(i, j)] / (d[i] * d[j]));
    let qt = DMatrix::from_fn(n, n, |i, j| q[(i, j)] * d[i] * d[j]);
    let xt = DMatrix::from_fn(n, n, |i, j| x0[(i, j)] * d[i] * d[j]);
    let (xt, steps_scaled) = newton_kleinman_refine(&at, &gt, &qt, xt, opts);
    let x_scaled = DMatrix::from_fn(n, n, |i, j| xt[(i, j)] / (d[i] * d[j]));
    let (x_scaled, steps_more) = newton_kleinman_refine(a, g, q, x_scaled, opts);
    let (_, r_scaled) = riccati_residual(a, g, q, &x_scaled);
    if r_scaled <= 64.0 * f64::EPSILON {
        return (x_scaled, steps_scaled + steps_more);
    }
    let (x_plain, steps_plain) = newton_kleinman_refine(a, g, q, x0, opts);
    let (_, r_plain) = riccati_residual(a, g, q, &x_plain);
    if r_scaled <= r_plain {
        (x_scaled, steps_scaled + steps_more)
    } else {
        (x_plain, steps_plain)
    }
}

/// Step 4: Newton–Kleinman defect correction; returns the refined `X` and the steps kept.
fn newton_kleinman_refine(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    mut x: DMatrix<f64>,
    opts: &CareOptions,
) -> (DMatrix<f64>, usize) {
    let (mut res, mut rel) = riccati_residual(a, g, q, &x);
    let mut kept = 0;
    for _ in 0..opts.max_newton_steps {
        if rel <= 4.0 * f64::EPSILON {
            break;
        }
        let acl = a - g * &x;
        let delta = match solve_continuous_lyapunov(&acl, &(-&res)) {
            Ok(d) => d,
            Err(_) => break,
        };
        let x_new = symmetrize(&(&x + &delta));
        let (res_new, rel_new) = riccati_residual(a, g, q, &x_new);
        if rel_new.is_nan() || rel_new >= rel {
            break;
        }
        let improvement = rel / rel_new;
        x = x_new;
        res = res_new;
        rel = rel_new;
        kept += 1;
        if improvement < 1.05 {
            break;
        }
    }
    (x, kept)
}
