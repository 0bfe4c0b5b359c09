//! Dormand–Prince 8(5,3) with Hairer's step-size control and dense output of order 7, after
//! Hairer's `DOP853` (HNW I, §II.5 and §II.6; Dormand & Prince 1981). For tight tolerances:
//! at rtol ≈ 1e-10 it needs far fewer steps than [`super::dopri5`].
//!
//! # Method
//!
//! Twelve stages (`k₁ = f(tₙ, xₙ)` is the previous step's last evaluation, FSAL) give the
//! order-8 solution `xₙ₊₁ = xₙ + h Σ bᵢ kᵢ`; the thirteenth, `f(tₙ₊₁, xₙ₊₁)`, is the next
//! step's first (the tableau: `dop853_tableau.rs`).
//!
//! # Error estimate and step-size control (HNW I, §II.10, "DOP853")
//!
//! Two embedded estimates, of orders 5 and 3, `e₅ = h Σ e⁽⁵⁾ᵢ kᵢ`, `e₃ = h Σ e⁽³⁾ᵢ kᵢ`, combine
//! into
//!
//! ```text
//! ‖err‖ = Σ(e₅ᵢ/skᵢ)² / sqrt(n · (Σ(e₅ᵢ/skᵢ)² + 0.01 Σ(e₃ᵢ/skᵢ)²)),   sk = atol + rtol·max(|xₙ|, |xₙ₊₁|)
//! ```
//!
//! (in the weighted norm; it behaves like the order-5 estimate where that is reliable and
//! like `e₅²/e₃` — order 8 — where it is not). The step is accepted iff `‖err‖ ≤ 1`, and
//! `h_new = h / clamp(‖err‖^(1/8) / 0.9, 1/6, 1/0.333)` (after a rejection the step may not
//! grow), Hairer's defaults. The first step comes from Hairer's starting-step algorithm with
//! order 8.
//!
//! # Dense output (HNW I, §II.6)
//!
//! Three more stages (14–16) give a continuous extension of order 7: for `θ = (t − tₙ)/h`,
//!
//! ```text
//! x(tₙ + θh) ≈ xₙ + θ(F₀ + (1−θ)(F₁ + θ(F₂ + (1−θ)(F₃ + θ(F₄ + (1−θ)(F₅ + θF₆))))))
//! F₀ = xₙ₊₁ − xₙ,  F₁ = h k₁ − F₀,  F₂ = 2F₀ − h(k₁ + k₁₃),  F₃..F₆ = h Σⱼ dᵢⱼ kⱼ
//! ```
//!
//! computed only for steps that contain an output time or whose interpolant the right-hand
//! side wants ([`OdeRhs::wants_dense`]), so dense output costs three evaluations on those
//! steps only. All work vectors are allocated once.

use super::dense::{Step, finish_step};
use super::dop853_tableau::{A, C, D, E3, E5};
use super::explicit::{self, Start};
use super::{OdeError, OdeRhs, Options, Solution, all_finite, check_accepted, norm2};

/// Hairer's defaults: safety factor and the bounds of `h_new/h`.
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.333;
const FAC_MAX: f64 = 6.0;
/// Stages of a step (12 + the FSAL stage) and with the dense output's three.
const STAGES: usize = 13;
const STAGES_DENSE: usize = 16;

/// `out = x + h Σⱼ aⱼ kⱼ` over the non-zero entries of a tableau row.
fn combine(out: &mut [f64], x: &[f64], h: f64, row: &[(usize, f64)], k: &[Vec<f64>]) {
    out.copy_from_slice(x);
    for &(j, a) in row {
        let ha = h * a;
        for (o, kj) in out.iter_mut().zip(&k[j]) {
            *o += ha * kj;
        }
    }
}

/// `Σᵢ (Σⱼ eⱼ kⱼᵢ / skᵢ)²` for an error estimator row.
fn weighted_sq(row: &[(usize, f64)], k: &[Vec<f64>], sk: &[f64], buf: &mut [f64]) -> f64 {
    buf.fill(0.0);
    for &(j, e) in row {
        for (b, kj) in buf.iter_mut().zip(&k[j]) {
            *b += e * kj;
        }
    }
    buf.iter().zip(sk).map(|(b, s)| (b / s).powi(2)).sum()
}

/// Integrates `ẋ = f(t, x)` from `(t0, x0)` and returns the states at `t_eval`.
///
/// `t_eval` must be non-decreasing with `t_eval[0] ≥ t0`; the integration ends at its last
/// entry. See the module documentation for the method.
pub fn solve<F: OdeRhs + ?Sized>(
    f: &mut F,
    t0: f64,
    x0: &[f64],
    t_eval: &[f64],
    opts: &Options,
) -> Result<Solution, OdeError> {
    let n = x0.len();
    let t_end = *t_eval.last().unwrap_or(&t0);
    let (rtol, atol) = (opts.rtol, opts.atol);

    let mut k: Vec<Vec<f64>> = vec![vec![0.0; n]; STAGES_DENSE];
    let mut x = x0.to_vec();
    let mut x1 = vec![0.0; n];
    let mut xs = vec![0.0; n];
    let mut sk = vec![0.0; n];
    let mut buf = vec![0.0; n];
    // Dense output: F₀..F₆ of the last accepted step.
    let mut fd: Vec<Vec<f64>> = vec![vec![0.0; n]; 7];
    let mut x_old = vec![0.0; n];
    let mut out_buf = vec![0.0; n];

    let (mut sol, mut next_out, mut h) = {
        let (k0, rest) = k.split_first_mut().expect("16 stages");
        match explicit::start(
            f,
            (t0, x0, t_eval),
            opts,
            8,
            k0,
            (&mut x1, &mut rest[0]),
            &mut out_buf,
        )? {
            Start::Done(sol) => return Ok(sol),
            Start::Run { sol, next_out, h } => (sol, next_out, h),
        }
    };
    let mut t = t0;
    let mut reject = false;
    let mut last_nonfinite = false;
    let mut nsteps = 0usize;

    loop {
        let (hs, last) = explicit::next_step((t, &x, t_end), h, &mut nsteps, last_nonfinite, opts)?;
        h = hs;
        let t_new = if last { t_end } else { t + h };

        // Stages 2..12, then the order-8 solution (row 12 of the tableau is b).
        for s in 1..12 {
            combine(&mut xs, &x, h, A[s], &k);
            let ts = if s == 11 { t_new } else { t + C[s] * h };
            f.rhs(ts, &xs, &mut k[s]);
        }
        sol.stats.rhs_evals += 11;
        combine(&mut x1, &x, h, A[12], &k);

        for i in 0..n {
            sk[i] = atol + rtol * x[i].abs().max(x1[i].abs());
        }
        let err5 = weighted_sq(E5, &k, &sk, &mut buf);
        let err3 = weighted_sq(E3, &k, &sk, &mut buf);
        let deno = match err5 + 0.01 * err3 {
            d if d > 0.0 => d,
            _ => 1.0,
        };
        let err = h.abs() * err5 * (1.0 / (n.max(1) as f64 * deno)).sqrt();

        if !err.is_finite() || !all_finite(&x1) {
            // Some stage was not finite: retry with a much smaller step.
            last_nonfinite = true;
            reject = true;
            sol.stats.rejected += 1;
            h *= 0.1;
            continue;
        }
        last_nonfinite = false;

        let fac11 = err.powf(0.125);
        let fac = (fac11 / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
        let h_new = h / fac;

        if err > 1.0 {
            h /= (1.0 / FAC_MIN).min(fac11 / SAFE);
            reject = true;
            sol.stats.rejected += 1;
            continue;
        }

        // Accepted: the FSAL stage.
        sol.stats.steps += 1;
        f.rhs(t_new, &x1, &mut k[12]);
        sol.stats.rhs_evals += 1;
        let interior_output = next_out < sol.t.len() && sol.t[next_out] < t_new;
        if interior_output || f.wants_dense() {
            dense_coefficients(f, (t, h), (&x, &x1), &mut xs, &mut k, &mut fd);
            sol.stats.rhs_evals += STAGES_DENSE - STAGES;
        }
        let t_old = t;
        x_old.copy_from_slice(&x);
        t = t_new;
        x.copy_from_slice(&x1);
        {
            let (xo, fd) = (&x_old, &fd);
            let h_inv = 1.0 / h;
            let step = Step {
                t_old,
                t_new: t,
                x_new: &x,
                interp: |ti: f64, out: &mut [f64]| {
                    let th = (ti - t_old) * h_inv;
                    let th1 = 1.0 - th;
                    for i in 0..n {
                        let inner = fd[3][i] + th * (fd[4][i] + th1 * (fd[5][i] + th * fd[6][i]));
                        out[i] = xo[i]
                            + th * (fd[0][i] + th1 * (fd[1][i] + th * (fd[2][i] + th1 * inner)));
                    }
                },
            };
            match finish_step(f, &mut sol, next_out, step, &mut out_buf) {
                Some(after) => next_out = after,
                None => return Ok(sol),
            }
        }
        check_accepted(f, t_old, t, &x, sol.stats.steps, || norm2(&x_old))?;
        if next_out == sol.t.len() {
            return Ok(sol);
        }
        let (k0, rest) = k.split_first_mut().expect("16 stages");
        if f.project(t, &mut x) {
            f.rhs(t, &x, k0);
            sol.stats.rhs_evals += 1;
        } else {
            k0.copy_from_slice(&rest[11]);
        }
        h = explicit::step_after_accept(h_new, h, &mut reject, opts);
    }
}

/// The dense output of an accepted step `h` from `(t, x)` to `x1`: the three extra stages
/// `k₁₄ … k₁₆` (`xs` is their argument), then `F₀ … F₆` (HNW I, §II.6, Hairer's `DOP853`
/// `CONTD8`).
fn dense_coefficients<F: OdeRhs + ?Sized>(
    f: &mut F,
    (t, h): (f64, f64),
    (x, x1): (&[f64], &[f64]),
    xs: &mut [f64],
    k: &mut [Vec<f64>],
    fd: &mut [Vec<f64>],
) {
    for s in STAGES..STAGES_DENSE {
        combine(xs, x, h, A[s], k);
        f.rhs(t + C[s] * h, xs, &mut k[s]);
    }
    for i in 0..x.len() {
        let d = x1[i] - x[i];
        let bspl = h * k[0][i] - d;
        fd[0][i] = d;
        fd[1][i] = bspl;
        fd[2][i] = d - h * k[12][i] - bspl;
    }
    for (row, out) in D.iter().zip(fd.iter_mut().skip(3)) {
        out.fill(0.0);
        for &(j, dj) in *row {
            let hd = h * dj;
            for (o, kj) in out.iter_mut().zip(&k[j]) {
                *o += hd * kj;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::FnRhs;

    /// The dense output has order 7: for `ẋ = 7t⁶` (solution `t⁷`) a single step's
    /// interpolant is exact up to rounding at every interior output.
    #[test]
    fn dense_output_exact_for_degree_7() {
        let mut f = FnRhs::new(1, |t: f64, _x: &[f64], dx: &mut [f64]| {
            dx[0] = 7.0 * t.powi(6)
        });
        let t_eval: Vec<f64> = (0..=40).map(|k| k as f64 * 0.025).collect();
        let s = solve(&mut f, 0.0, &[0.0], &t_eval, &Options::with_tol(1e-3, 1e-3)).unwrap();
        for (k, &t) in s.t.iter().enumerate() {
            assert!((s.state(k)[0] - t.powi(7)).abs() < 1e-13, "t = {t}");
        }
        assert!(s.stats.steps < 10, "{:?}", s.stats);
    }

    /// Order 8 of the step: `ẋ = 8t⁷` is integrated exactly (to rounding) whatever the steps.
    #[test]
    fn exact_for_degree_8_polynomial() {
        let mut f = FnRhs::new(1, |t: f64, _x: &[f64], dx: &mut [f64]| {
            dx[0] = 8.0 * t.powi(7)
        });
        let s = solve(&mut f, 0.0, &[0.0], &[2.0], &Options::with_tol(1e-2, 1e-2)).unwrap();
        assert!((s.last()[0] - 256.0).abs() < 1e-11, "{}", s.last()[0]);
    }
}
