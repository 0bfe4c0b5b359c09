//! Dormand–Prince 5(4) with PI step-size control and Hairer's dense output.
//!
//! # Method (HNW I, §II.5, Table 5.2; Dormand & Prince 1980)
//!
//! Seven stages with the FSAL property (`k₇` of a step is `k₁` of the next):
//!
//! ```text
//! kᵢ = f(t + cᵢh, x + h Σⱼ aᵢⱼ kⱼ),     x₁ = x + h Σᵢ bᵢ kᵢ      (order 5, bᵢ = a₇ᵢ)
//! err = h Σᵢ eᵢ kᵢ                       (eᵢ = bᵢ − b̂ᵢ, b̂ the embedded order-4 weights)
//! ```
//!
//! # Step-size control (HNW I, §II.4 and the PI controller of §IV.2 / Gustafsson)
//!
//! With `‖err‖` the weighted RMS norm (`sk = atol + rtol·max(|x|, |x₁|)`), the step is accepted
//! iff `‖err‖ ≤ 1`, and the new step is
//!
//! ```text
//! h_new = h / clamp( ‖err‖ₙ^(α) · ‖err‖ₙ₋₁^(−β) / 0.9 ,  1/10, 5 ),   α = 0.2 − 0.75β, β = 0.04
//! ```
//!
//! exactly as in Hairer's `DOPRI5` (after a rejection the step may not grow). The first step
//! comes from Hairer's starting-step algorithm (HNW I, §II.4, "Starting step size"), which
//! [`super::radau5`] shares.
//!
//! # Dense output (HNW I, §II.6, the continuous extension of order 4 of Dormand & Prince)
//!
//! For `θ = (t − tₙ)/h ∈ [0, 1]`,
//!
//! ```text
//! x(tₙ + θh) ≈ r₁ + θ (r₂ + (1−θ)(r₃ + θ (r₄ + (1−θ) r₅)))
//! r₁ = xₙ,  r₂ = xₙ₊₁ − xₙ,  r₃ = h k₁ − r₂,  r₄ = r₂ − h k₇ − r₃,  r₅ = h Σ dᵢ kᵢ
//! ```
//!
//! so output times never shorten the steps. All work vectors are allocated once, before the
//! first step.

use super::dense::{Step, finish_step};
use super::explicit::{self, Start};
use super::{OdeError, OdeRhs, Options, Solution, check_accepted, norm2};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// PI controller parameters of Hairer's DOPRI5.
const BETA: f64 = 0.04;
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.2; // h_new/h ≥ 0.2 …
const FAC_MAX: f64 = 10.0; // … ≤ 10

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

    // Work storage, allocated once: the state, the seven stages, the stage argument and the
    // new state, the dense-output coefficients.
    let mut x = x0.to_vec();
    let mut k: [Vec<f64>; 7] = std::array::from_fn(|_| vec![0.0; n]);
    let (mut x1, mut ysti, mut errv) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut r: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; n]);
    let mut out_buf = vec![0.0; n];

    let (mut sol, mut next_out, mut h) = {
        let [k1, k2, ..] = &mut k;
        match explicit::start(
            f,
            (t0, x0, t_eval),
            opts,
            5,
            k1,
            (&mut x1, k2),
            &mut out_buf,
        )? {
            Start::Done(sol) => return Ok(sol),
            Start::Run { sol, next_out, h } => (sol, next_out, h),
        }
    };
    let mut t = t0;
    let mut facold: f64 = 1e-4;
    let mut reject = false;
    let mut last_nonfinite = false;
    let mut nsteps = 0usize;
    let expo1 = 0.2 - BETA * 0.75;

    loop {
        let (hs, last) = explicit::next_step((t, &x, t_end), h, &mut nsteps, last_nonfinite, opts)?;
        h = hs;
        let t_new = if last { t_end } else { t + h };
        stages(f, (t, t_new, h), &x, &mut k, (&mut x1, &mut ysti));
        sol.stats.rhs_evals += 6;

        // Error estimate.
        for i in 0..n {
            errv[i] = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
        }
        let err = super::error_norm(&errv, &x, &x1, opts.rtol, opts.atol);

        if !err.is_finite() {
            // Some stage was not finite: retry with a much smaller step.
            last_nonfinite = true;
            reject = true;
            sol.stats.rejected += 1;
            h *= 0.1;
            continue;
        }
        last_nonfinite = false;

        let fac11 = err.powf(expo1);
        // Lund stabilisation (PI control).
        let fac = fac11 / facold.powf(BETA);
        let fac = (fac / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
        let h_new = h / fac;

        if err > 1.0 {
            // Rejected: shrink (no PI memory).
            h /= (1.0 / FAC_MIN).min(fac11 / SAFE);
            reject = true;
            sol.stats.rejected += 1;
            continue;
        }
        // Accepted.
        facold = err.max(1e-4);
        sol.stats.steps += 1;
        dense_coefficients(h, &x, &x1, &k, &mut r);
        let t_old = t;
        t = t_new;
        x.copy_from_slice(&x1);
        let [k1, .., k7] = &mut k;
        k1.copy_from_slice(k7);
        {
            let [r1, r2, r3, r4, r5] = &r;
            let h_inv = 1.0 / h;
            let step = Step {
                t_old,
                t_new: t,
                x_new: &x,
                interp: |ti: f64, out: &mut [f64]| {
                    let th = (ti - t_old) * h_inv;
                    let th1 = 1.0 - th;
                    for i in 0..n {
                        out[i] = r1[i] + th * (r2[i] + th1 * (r3[i] + th * (r4[i] + th1 * r5[i])));
                    }
                },
            };
            let Some(after) = finish_step(f, &mut sol, next_out, step, &mut out_buf) else {
                return Ok(sol);
            };
            next_out = after;
        }
        check_accepted(f, t_old, t, &x, sol.stats.steps, || norm2(&r[0]))?;
        if next_out == sol.t.len() {
            return Ok(sol);
        }
        if f.project(t, &mut x) {
            // First same as last no more: the derivative at the projected state.
            f.rhs(t, &x, &mut k[0]);
            sol.stats.rhs_evals += 1;
        }
        h = explicit::step_after_accept(h_new, h, &mut reject, opts);
    }
}

/// The six new stages `k₂ … k₇` of a step `h` from `(t, x)` (`k₁ = f(t, x)` is held), and the
/// order-5 solution `x₁` (the argument of `k₇`, FSAL). Stages 6 and 7 are evaluated at
/// `t_new` (exactly `t_end` on the last step).
fn stages<F: OdeRhs + ?Sized>(
    f: &mut F,
    (t, t_new, h): (f64, f64, f64),
    x: &[f64],
    k: &mut [Vec<f64>; 7],
    (x1, ysti): (&mut [f64], &mut [f64]),
) {
    let n = x.len();
    let [k1, k2, k3, k4, k5, k6, k7] = k;
    for i in 0..n {
        x1[i] = x[i] + h * A21 * k1[i];
    }
    f.rhs(t + C2 * h, x1, k2);
    for i in 0..n {
        x1[i] = x[i] + h * (A31 * k1[i] + A32 * k2[i]);
    }
    f.rhs(t + C3 * h, x1, k3);
    for i in 0..n {
        x1[i] = x[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
    }
    f.rhs(t + C4 * h, x1, k4);
    for i in 0..n {
        x1[i] = x[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
    }
    f.rhs(t + C5 * h, x1, k5);
    for i in 0..n {
        ysti[i] = x[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
    }
    f.rhs(t_new, ysti, k6);
    for i in 0..n {
        x1[i] = x[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
    }
    f.rhs(t_new, x1, k7);
}

/// The continuous extension's coefficients `r₁ … r₅` of an accepted step (module docs).
fn dense_coefficients(h: f64, x: &[f64], x1: &[f64], k: &[Vec<f64>; 7], r: &mut [Vec<f64>; 5]) {
    let [k1, _, k3, k4, k5, k6, k7] = k;
    let [r1, r2, r3, r4, r5] = r;
    for i in 0..x.len() {
        let ydiff = x1[i] - x[i];
        let bspl = h * k1[i] - ydiff;
        r1[i] = x[i];
        r2[i] = ydiff;
        r3[i] = bspl;
        r4[i] = ydiff - h * k7[i] - bspl;
        r5[i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::FnRhs;

    /// The dense output reproduces a cubic exactly: the continuous extension has order 4, so
    /// for `ẋ = 3t²` (solution `t³`) interpolated values are exact up to rounding.
    #[test]
    fn dense_output_exact_for_cubic() {
        let mut f = FnRhs::new(1, |t, _x: &[f64], dx: &mut [f64]| dx[0] = 3.0 * t * t);
        let t_eval: Vec<f64> = (0..=50).map(|k| k as f64 * 0.037).collect();
        let s = solve(&mut f, 0.0, &[0.0], &t_eval, &Options::with_tol(1e-3, 1e-3)).unwrap();
        for (k, &t) in s.t.iter().enumerate() {
            assert!((s.state(k)[0] - t * t * t).abs() < 1e-13, "t = {t}");
        }
        // The steps were not shortened to the 50 output times.
        assert!(s.stats.steps < 10, "{:?}", s.stats);
    }
}
