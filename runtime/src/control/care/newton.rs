//! Step 4 of the CARE solver and its fallback: Newton–Kleinman defect correction.
//!
//! With the residual `𝓡(X) = Âᵀ X + X Â − X G X + Q̂` and `A_c = Â − G X`, the Newton step
//! `Δ` solves the Lyapunov equation `A_cᵀ Δ + Δ A_c = −𝓡(X)` (Bartels–Stewart,
//! [`crate::lyapunov`]), and `𝓡(X + Δ) = −Δ G Δ`. [`refine`] polishes the sign-function
//! solution; [`bass_newton`] starts from Bass's stabilizing feedback when there is none.

use nalgebra::DMatrix;

use super::error::{CareError, NoSolution};
use super::options::CareOptions;
use super::prepare::symmetrize;
use crate::control::eig::eigenvalues;
use crate::control::lyapunov::solve_continuous_lyapunov;

/// `𝓡(X) = Âᵀ X + X Â − X G X + Q̂` (symmetrized) and its relative size.
pub(super) fn riccati_residual(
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

/// Step 4 with a congruence scaling that equilibrates `X`, then plain refinement.
///
/// With `D_i = 2^round(−log₂|X_ii| / 2)` the scaled solution `X̃ = D X D` has diagonal entries
/// near 1 (`Ã = D⁻¹ A D`, `G̃ = D⁻¹ G D⁻¹`, `Q̃ = D Q D`, all exact). Newton's method is
/// invariant under this change of coordinates, but its rounding errors are not: the
/// Bartels–Stewart step is accurate *normwise*, i.e. to `ε ‖Δ‖` in every entry, which for
/// the n-link pendulum (`X_ii` spanning ten decades at n = 9) destroys the small entries
/// unless `X` is equilibrated first. Of the two candidates (scaled-then-mapped-back, and
/// refined in the original coordinates) the one with the smaller residual is kept.
pub(super) fn refine(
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
pub(super) fn newton_kleinman_refine(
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
pub(super) fn bass_newton(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, usize), CareError> {
    let n = a.nrows();
    let eigs = eigenvalues(a).ok_or(CareError::EigenvaluesFailed)?;
    let max_re = eigs.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
    let beta = max_re.max(0.0) + 1e-2 * a.norm().max(1.0);
    let mut ab = a.clone();
    for i in 0..n {
        ab[(i, i)] += beta;
    }
    // our Lyapunov solver does Mᵀ Z + Z M = C; take M = (Â + βI)ᵀ
    let z = solve_continuous_lyapunov(&ab.transpose(), &(g * 2.0)).map_err(|e| {
        CareError::NoStabilizingSolution {
            reason: NoSolution::BassLyapunov(e),
        }
    })?;
    let z = symmetrize(&z);
    let p0 = z
        .clone()
        .cholesky()
        .map(|c| c.inverse())
        .ok_or(CareError::NoStabilizingSolution {
            reason: NoSolution::BassGramian,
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
        .ok_or(CareError::NoStabilizingSolution {
            reason: NoSolution::NoFiniteIterate,
        })
}
