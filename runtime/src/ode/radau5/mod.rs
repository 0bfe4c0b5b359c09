//! Radau IIA of order 5: the implicit three-stage collocation method for stiff problems,
//! after Hairer & Wanner's `RADAU5` (HNW II, §IV.8).
//!
//! # Method
//!
//! Collocation at the right Radau points `c = ((4−√6)/10, (4+√6)/10, 1)`: the stage increments
//! `Z = (z₁, z₂, z₃)`, `zᵢ = Xᵢ − xₙ`, solve
//!
//! ```text
//! Z = h (A ⊗ I) F(Z),    F(Z)ᵢ = f(tₙ + cᵢh, xₙ + zᵢ),    xₙ₊₁ = xₙ + z₃   (stiffly accurate)
//! ```
//!
//! with `A` the Radau IIA matrix. The method is A- and L-stable, of order 5 (stage order 3).
//!
//! # Simplified Newton iteration (HNW II, §IV.8, (8.4)–(8.18))
//!
//! With `J ≈ ∂f/∂x` frozen, `W = (T⁻¹ ⊗ I) Z` decouples the Newton system through the
//! eigen-decomposition `T⁻¹ A⁻¹ T = diag(γ̂, α̂ ± iβ̂)`: each iteration solves one real system
//! with `E₁ = γ̂/h·I − J` and one complex system with `E₂ = (α̂ + iβ̂)/h·I − J`, both LU-factorized
//! once per step size (and reused over steps when the step size barely changes). The iteration
//! stops when the estimated error `θ/(1−θ)·‖ΔW‖ ≤ κ·tol` (`κ` = `fnewt`), with `θ` the observed
//! contraction rate; slow contraction shrinks the step (HNW II (8.10)–(8.11)). Starting values
//! come from extrapolating the previous step's collocation polynomial.
//!
//! # Error estimate and step-size control (HNW II, §IV.8, (8.19)–(8.25))
//!
//! The embedded order-3 formula gives
//! `err = E₁⁻¹ (f(tₙ, xₙ) + (d₁z₁ + d₂z₂ + d₃z₃)/h)` with
//! `d = (−(13 + 7√6)/3, (−13 + 7√6)/3, −1/3)`; the multiplication by `E₁⁻¹` filters the stiff
//! components (HNW II (8.20)). After a rejection or at the first step, if `‖err‖ ≥ 1`, the
//! estimate is improved once more as `E₁⁻¹ (f(tₙ, xₙ + err) + (d·z)/h)` (HNW II (8.21)). The new step is
//! `h_new = h / clamp(err^(1/4) / fac, 1/8, 5)`, `fac = min(0.9, 0.9(2·nit+1)/(newt + 2·nit))`,
//! combined with Gustafsson's predictive controller `(h/hₙ₋₁)(err²/errₙ₋₁)^(1/4)` (HNW II
//! (8.25)). As in `RADAU5`, the user's tolerances are mapped to the error estimate's order:
//! `rtol' = 0.1·rtol^(2/3)`, `atol' = rtol'·atol/rtol`.
//!
//! # Dense output
//!
//! The collocation polynomial through `xₙ₊₁` and the stages, evaluated in Newton form
//! (`s = (t − tₙ₊₁)/h ∈ [−1, 0]`): `x(t) ≈ xₙ₊₁ + s(q₁ + (s − c₂ + 1)(q₂ + (s − c₁ + 1) q₃))`.
//!
//! # Jacobian
//!
//! [`OdeRhs::jacobian`] if it returns `true`, else forward differences with increments
//! `δⱼ = √(ε·max(10⁻⁵, |xⱼ|))` (n extra evaluations of `f`).

mod stages;

use super::dense::{Step, finish_step};
use super::{
    OdeError, OdeRhs, Options, Solution, Stats, check_accepted, check_problem, emit_outputs,
    initial_step, norm2,
};
use stages::{Consts, Contraction, NIT, Newton, THET, Work};

const SAFE: f64 = 0.9;
/// `h_new/h ∈ [1/FACL, 1/FACR] = [0.2, 8]`.
const FACL: f64 = 5.0;
const FACR: f64 = 0.125;
/// Keep h (and the LU factors) when `h_new/h ∈ [QUOT1, QUOT2]`.
const QUOT1: f64 = 1.0;
const QUOT2: f64 = 1.2;

/// The step-size controller's state between attempts.
struct Control {
    h: f64,
    /// The last accepted step (for the starting values and the dense output).
    hold: f64,
    reject: bool,
    first: bool,
    last: bool,
    /// The Jacobian is current at the present state.
    caljac: bool,
    need_jac: bool,
    need_lu: bool,
    /// The last failure was a non-finite value (reported instead of an underflow).
    nonfinite: bool,
    /// Predictive (Gustafsson) controller memory: the last accepted step and its error.
    hacc: f64,
    erracc: f64,
}

impl Control {
    /// The state before the first step `h` from `x` (the whole remainder if it nearly
    /// reaches `t_end`).
    fn new(h: f64, x: f64, t_end: f64) -> Self {
        let last = x + h * 1.0001 >= t_end;
        Self {
            h: if last { t_end - x } else { h },
            hold: h,
            reject: false,
            first: true,
            last,
            caljac: false,
            need_jac: true,
            need_lu: true,
            nonfinite: false,
            hacc: 0.0,
            erracc: 0.0,
        }
    }

    /// The checks before an attempt at `x`: the step budget, and the step-size underflow
    /// `0.1·|h| ≤ |x|·ε` (reported as non-finite values when those caused the rejections).
    fn check(&self, x: f64, y: &[f64], attempts: usize, max_steps: usize) -> Result<(), OdeError> {
        let h = self.h;
        if attempts >= max_steps {
            return Err(OdeError::MaxSteps {
                t: x,
                steps: attempts,
            });
        }
        if 0.1 * h.abs() <= x.abs() * f64::EPSILON || h <= 0.0 || !h.is_finite() {
            return Err(if self.nonfinite {
                OdeError::NonFinite {
                    t: x,
                    state_norm: norm2(y),
                }
            } else {
                OdeError::StepSizeUnderflow { t: x, h }
            });
        }
        Ok(())
    }

    /// An accepted step (the `steps`-th) with error `err`: Gustafsson's predictive controller
    /// `h_new = h / max(quot, (hₙ₋₁/h)(err²/errₙ₋₁)^(1/4)/SAFE)` from the second step on (HNW
    /// II (8.25)), else `hnew`.
    fn accepted(&mut self, err: f64, quot: f64, hnew: f64, steps: usize) -> f64 {
        let h = self.h;
        self.first = false;
        let hnew = if steps > 1 {
            let facgus =
                ((self.hacc / h) * (err * err / self.erracc).powf(0.25) / SAFE).clamp(FACR, FACL);
            h / quot.max(facgus)
        } else {
            hnew
        };
        self.hacc = h;
        self.erracc = err.max(1e-2);
        self.hold = h;
        hnew
    }

    /// An unexpected or error-test rejection: retry at the step `h`, with new factors (and a
    /// new Jacobian unless the present one is current).
    fn retry(&mut self, h: f64, stats: &mut Stats) {
        self.h = h;
        self.reject = true;
        self.last = false;
        stats.rejected += 1;
        self.need_lu = true;
        self.need_jac = !self.caljac;
    }
}

/// Integrates the (stiff) problem `ẋ = f(t, x)` from `(t0, x0)`; states at `t_eval`.
///
/// Uses `f.jacobian` when provided, else finite differences. `rtol` must exceed `10ε`.
/// `Stats::jacobian_evals` and `Stats::lu_decompositions` count the linear-algebra work.
pub fn solve<F: OdeRhs + ?Sized>(
    f: &mut F,
    t0: f64,
    x0: &[f64],
    t_eval: &[f64],
    opts: &Options,
) -> Result<Solution, OdeError> {
    opts.validate()?;
    let uround = f64::EPSILON;
    if opts.rtol <= 10.0 * uround {
        return Err(OdeError::InvalidInput(format!(
            "Radau5 needs rtol > 10·ε (rtol = {:e})",
            opts.rtol
        )));
    }
    let mut sol = check_problem(f, t0, x0, t_eval)?;
    let t_end = *t_eval.last().expect("checked non-empty");
    let k = Consts::new();

    // Tolerances for the order-3 error estimate (as RADAU5 does).
    let quot_tol = opts.atol / opts.rtol;
    let rtol = 0.1 * opts.rtol.powf(2.0 / 3.0);
    let atol = rtol * quot_tol;
    let fnewt = (10.0 * uround / rtol).max(0.03f64.min(rtol.sqrt()));

    let mut w = Work::new(x0);
    let mut out_buf = vec![0.0; x0.len()];
    let mut x = t0;
    let mut next_out = emit_outputs(&mut sol, 0, x, &w.y, |_, _| {}, &mut out_buf);
    if next_out == sol.t.len() {
        return Ok(sol);
    }
    w.rescale(atol, rtol);
    w.derivative(f, x, &mut sol.stats)?;

    let hmaxn = opts.h_max.min(t_end - t0);
    let mut h = match opts.h0 {
        Some(h0) => h0,
        None => {
            let o = Options {
                rtol,
                atol,
                ..opts.clone()
            };
            let Work {
                y, y0, tmp, tmp2, ..
            } = &mut w;
            initial_step(f, x, y, y0, 3, &o, tmp, tmp2, &mut sol.stats)
        }
    };
    if h.abs() <= 10.0 * uround || !h.is_finite() {
        h = 1e-6;
    }
    h = h.min(hmaxn);
    let mut c = Control::new(h, x, t_end);
    let cfac = SAFE * (1 + 2 * NIT) as f64;
    let mut newton = Contraction::new();
    let mut nsing = 0usize;
    let mut attempts = 0usize;

    loop {
        if c.need_jac {
            w.jacobian(f, x, &mut sol.stats)?;
            c.caljac = true;
            c.need_jac = false;
            c.need_lu = true;
        }

        // Step-size checks before any factorization at this h.
        let h = c.h;
        c.check(x, &w.y, attempts, opts.max_steps)?;
        if c.need_lu {
            c.need_lu = false;
            if !w.factor(&k, h, &mut sol.stats) {
                nsing += 1;
                if nsing >= 5 {
                    return Err(OdeError::Singular { t: x, h });
                }
                // Unexpected step rejection.
                c.retry(h * 0.5, &mut sol.stats);
                continue;
            }
        }

        // ---- One step attempt with the current factors.
        attempts += 1;
        w.predict(&k, c.first, h, c.hold);
        let newt = match w.newton(f, &k, (x, h, fnewt), &mut newton, &mut sol.stats) {
            Newton::Converged(newt) => Some(newt),
            Newton::Failed { nonfinite } => {
                c.nonfinite |= nonfinite;
                None
            }
            Newton::Slow(factor) => {
                c.retry(h * factor, &mut sol.stats);
                continue;
            }
        };
        let err = match newt {
            Some(_) => w.error(f, &k, (x, h, c.first || c.reject), &mut sol.stats),
            None => f64::NAN,
        };
        let Some(newt) = newt.filter(|_| err.is_finite()) else {
            // Unexpected step rejection: Newton diverged or non-finite values.
            c.nonfinite |= newt.is_some();
            c.retry(h * 0.5, &mut sol.stats);
            continue;
        };
        c.nonfinite = false;

        let fac = SAFE.min(cfac / (newt + 2 * NIT) as f64);
        let quot = (err.powf(0.25) / fac).clamp(FACR, FACL);
        let hnew = h / quot;
        if err >= 1.0 {
            // Rejected by the error test.
            c.retry(if c.first { h * 0.1 } else { hnew }, &mut sol.stats);
            continue;
        }

        // Accepted.
        sol.stats.steps += 1;
        let hnew = c.accepted(err, quot, hnew, sol.stats.steps);
        let x_old = x;
        x = if c.last { t_end } else { x + h };
        w.advance(&k);
        w.rescale(atol, rtol);
        match output(f, &mut sol, next_out, (&w, &k), (x_old, x, h), &mut out_buf) {
            Some(after) => next_out = after,
            None => return Ok(sol),
        }
        check_accepted(f, x_old, x, &w.y, sol.stats.steps, || norm2(&w.y))?;
        if next_out == sol.t.len() {
            return Ok(sol);
        }
        // The derivative below is evaluated at the projected state.
        f.project(x, &mut w.y);
        c.caljac = false;
        w.derivative(f, x, &mut sol.stats)?;
        next_step(&mut c, &newton, (x, t_end, hnew.min(hmaxn)));
    }
}

/// Shows the accepted step from `x_old` to `x` (step `h`) and its collocation polynomial to
/// [`finish_step`]: `None` when the integration stops there.
fn output<F: OdeRhs + ?Sized>(
    f: &mut F,
    sol: &mut Solution,
    next_out: usize,
    (w, k): (&Work, &Consts),
    (x_old, x, h): (f64, f64, f64),
    out_buf: &mut [f64],
) -> Option<usize> {
    let (y, [q1, q2, q3]) = (&w.y, &w.q);
    let (c1m1, c2m1, n) = (k.c1m1, k.c2m1, y.len());
    let step = Step {
        t_old: x_old,
        t_new: x,
        x_new: y,
        interp: |t: f64, out: &mut [f64]| {
            let s = (t - x) / h;
            for i in 0..n {
                out[i] = y[i] + s * (q1[i] + (s - c2m1) * (q2[i] + (s - c1m1) * q3[i]));
            }
        },
    };
    finish_step(f, sol, next_out, step, out_buf)
}

/// Chooses the step after an accepted one: the remainder when `t_end` is near, else `hnew`
/// (never larger than a rejected step just before). Keeps `h`, the Jacobian and the factors
/// when the contraction was fast and `hnew/h ∈ [QUOT1, QUOT2]`; else asks for new factors
/// (fast contraction) or a new Jacobian.
fn next_step(c: &mut Control, newton: &Contraction, (x, t_end, hnew): (f64, f64, f64)) {
    let hnew = if c.reject { hnew.min(c.h) } else { hnew };
    c.reject = false;
    // (1.01: never leave a remainder step that is tiny compared with h.)
    if x + 1.01 * hnew / QUOT1 >= t_end {
        c.h = t_end - x;
        c.last = true;
    } else {
        let qt = hnew / c.h;
        if newton.theta <= THET && (QUOT1..=QUOT2).contains(&qt) {
            return;
        }
        c.h = hnew;
    }
    if newton.theta <= THET {
        c.need_lu = true;
    } else {
        c.need_jac = true;
    }
}
