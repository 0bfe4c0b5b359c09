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

// RADAU5's 20-digit constants are kept verbatim (the compiler rounds them to f64).
#![allow(clippy::excessive_precision)]

use nalgebra::Complex;

use super::dense::{Step, finish_step};
use super::{
    OdeError, OdeRhs, Options, Solution, all_finite, check_accepted, check_problem, emit_outputs,
    initial_step, lu, norm2,
};

// Transformation matrix T and its inverse (RADAU5's values, to 20 digits).
const T11: f64 = 9.123_239_487_089_294_279_2e-2;
const T12: f64 = -0.141_255_295_020_954_208_43;
const T13: f64 = -3.002_919_410_514_742_449_2e-2;
const T21: f64 = 0.241_717_932_707_107_018_96;
const T22: f64 = 0.204_129_352_293_799_931_99;
const T23: f64 = 0.382_942_112_757_261_937_79;
const T31: f64 = 0.966_048_182_615_092_936_19;
const TI11: f64 = 4.325_579_890_063_155_351_0;
const TI12: f64 = 0.339_199_251_815_809_869_54;
const TI13: f64 = 0.541_770_539_935_874_871_19;
const TI21: f64 = -4.178_718_591_551_904_727_3;
const TI22: f64 = -0.327_682_820_761_062_387_08;
const TI23: f64 = 0.476_623_554_500_550_451_96;
const TI31: f64 = -0.502_872_634_945_786_875_95;
const TI32: f64 = 2.571_926_949_855_605_429_2;
const TI33: f64 = -0.596_039_204_828_224_924_97;

/// Maximum Newton iterations per step.
const NIT: usize = 7;
const SAFE: f64 = 0.9;
/// Bound on the contraction rate below which the Jacobian is not recomputed.
const THET: f64 = 0.001;
/// `h_new/h ∈ [1/FACL, 1/FACR] = [0.2, 8]`.
const FACL: f64 = 5.0;
const FACR: f64 = 0.125;
/// Keep h (and the LU factors) when `h_new/h ∈ [QUOT1, QUOT2]`.
const QUOT1: f64 = 1.0;
const QUOT2: f64 = 1.2;

struct Consts {
    c1: f64,
    c2: f64,
    c1m1: f64,
    c2m1: f64,
    c1mc2: f64,
    dd1: f64,
    dd2: f64,
    dd3: f64,
    u1: f64,
    alph: f64,
    beta: f64,
}

impl Consts {
    fn new() -> Self {
        let sq6 = 6f64.sqrt();
        let c1 = (4.0 - sq6) / 10.0;
        let c2 = (4.0 + sq6) / 10.0;
        let cbrt81 = 81f64.cbrt();
        let cbrt9 = 9f64.cbrt();
        let u1 = 30.0 / (6.0 + cbrt81 - cbrt9);
        let alph = (12.0 - cbrt81 + cbrt9) / 60.0;
        let beta = (cbrt81 + cbrt9) * 3f64.sqrt() / 60.0;
        let cno = alph * alph + beta * beta;
        Self {
            c1,
            c2,
            c1m1: c1 - 1.0,
            c2m1: c2 - 1.0,
            c1mc2: c1 - c2,
            dd1: -(13.0 + 7.0 * sq6) / 3.0,
            dd2: (-13.0 + 7.0 * sq6) / 3.0,
            dd3: -1.0 / 3.0,
            u1,
            alph: alph / cno,
            beta: beta / cno,
        }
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
    let n = x0.len();
    let t_end = *t_eval.last().expect("checked non-empty");
    let k = Consts::new();

    // Tolerances for the order-3 error estimate (as RADAU5 does).
    let quot_tol = opts.atol / opts.rtol;
    let rtol = 0.1 * opts.rtol.powf(2.0 / 3.0);
    let atol = rtol * quot_tol;
    let fnewt = (10.0 * uround / rtol).max(0.03f64.min(rtol.sqrt()));

    // Work storage, allocated once.
    let mut work = vec![0.0; 15 * n];
    let mut ch = work.chunks_mut(n.max(1));
    let mut next = || ch.next().expect("15 chunks");
    let (y, y0, z1, z2, z3) = (next(), next(), next(), next(), next());
    let (f1, f2, f3, cont, scal) = (next(), next(), next(), next(), next());
    let (q1, q2, q3, tmp, tmp2) = (next(), next(), next(), next(), next());
    let mut fjac = vec![0.0; n * n];
    let mut e1 = vec![0.0; n * n];
    let mut e2 = vec![Complex::new(0.0, 0.0); n * n];
    let mut cz = vec![Complex::new(0.0, 0.0); n];
    let mut ip1 = vec![0usize; n];
    let mut ip2 = vec![0usize; n];
    let mut out_buf = vec![0.0; n];

    y.copy_from_slice(x0);
    let mut x = t0;
    let mut next_out = emit_outputs(&mut sol, 0, x, y, |_, _| {}, &mut out_buf);
    if next_out == sol.t.len() {
        return Ok(sol);
    }
    for i in 0..n {
        scal[i] = atol + rtol * y[i].abs();
    }
    f.rhs(x, y, y0);
    sol.stats.rhs_evals += 1;
    if !all_finite(y0) {
        return Err(OdeError::NonFinite {
            t: x,
            state_norm: norm2(y),
        });
    }

    let hmaxn = opts.h_max.min(t_end - t0);
    let mut h = match opts.h0 {
        Some(h0) => h0,
        None => {
            let o = Options {
                rtol,
                atol,
                ..opts.clone()
            };
            initial_step(f, x, y, y0, 3, &o, tmp, tmp2, &mut sol.stats)
        }
    };
    if h.abs() <= 10.0 * uround || !h.is_finite() {
        h = 1e-6;
    }
    h = h.min(hmaxn);
    let mut hold = h;
    let mut reject = false;
    let mut first = true;
    let mut last = false;
    if x + h * 1.0001 >= t_end {
        h = t_end - x;
        last = true;
    }
    let mut faccon: f64 = 1.0;
    let cfac = SAFE * (1 + 2 * NIT) as f64;
    let mut nsing = 0usize;
    let mut theta: f64;
    let mut thqold: f64 = 1.0;
    let mut dynold: f64 = 1.0;
    let mut hacc: f64 = 0.0;
    let mut erracc: f64 = 0.0;
    let mut caljac = false;
    let mut need_jac = true;
    let mut need_lu = true;
    let mut nonfinite = false;
    let mut attempts = 0usize;

    'outer: loop {
        if need_jac {
            sol.stats.jacobian_evals += 1;
            if !f.jacobian(x, y, &mut fjac) {
                // Forward differences, column by column.
                for j in 0..n {
                    let ysafe = y[j];
                    let delt = (uround * 1e-5f64.max(ysafe.abs())).sqrt();
                    y[j] = ysafe + delt;
                    f.rhs(x, y, tmp);
                    for i in 0..n {
                        fjac[i * n + j] = (tmp[i] - y0[i]) / delt;
                    }
                    y[j] = ysafe;
                }
                sol.stats.rhs_evals += n;
            }
            if !all_finite(&fjac) {
                return Err(OdeError::NonFinite {
                    t: x,
                    state_norm: norm2(y),
                });
            }
            caljac = true;
            need_jac = false;
            need_lu = true;
        }

        // Step-size checks before any factorization at this h.
        if attempts >= opts.max_steps {
            return Err(OdeError::MaxSteps {
                t: x,
                steps: attempts,
            });
        }
        if 0.1 * h.abs() <= x.abs() * uround || h <= 0.0 || !h.is_finite() {
            return Err(if nonfinite {
                OdeError::NonFinite {
                    t: x,
                    state_norm: norm2(y),
                }
            } else {
                OdeError::StepSizeUnderflow { t: x, h }
            });
        }

        let fac1 = k.u1 / h;
        let alphn = k.alph / h;
        let betan = k.beta / h;
        if need_lu {
            for i in 0..n {
                for j in 0..n {
                    let a = -fjac[i * n + j];
                    e1[i * n + j] = a;
                    e2[i * n + j] = Complex::new(a, 0.0);
                }
                e1[i * n + i] += fac1;
                e2[i * n + i] += Complex::new(alphn, betan);
            }
            sol.stats.lu_decompositions += 1;
            need_lu = false;
            if !lu::factor(&mut e1, n, &mut ip1) || !lu::factor(&mut e2, n, &mut ip2) {
                nsing += 1;
                if nsing >= 5 {
                    return Err(OdeError::Singular { t: x, h });
                }
                // Unexpected step rejection.
                h *= 0.5;
                reject = true;
                last = false;
                sol.stats.rejected += 1;
                need_lu = true;
                need_jac = !caljac;
                continue 'outer;
            }
        }

        // ---- One step attempt with the current factors.
        attempts += 1;
        let xph = x + h;
        if first {
            z1.fill(0.0);
            z2.fill(0.0);
            z3.fill(0.0);
            f1.fill(0.0);
            f2.fill(0.0);
            f3.fill(0.0);
        } else {
            let c3q = h / hold;
            let c1q = k.c1 * c3q;
            let c2q = k.c2 * c3q;
            for i in 0..n {
                let (ak1, ak2, ak3) = (q1[i], q2[i], q3[i]);
                let z1i = c1q * (ak1 + (c1q - k.c2m1) * (ak2 + (c1q - k.c1m1) * ak3));
                let z2i = c2q * (ak1 + (c2q - k.c2m1) * (ak2 + (c2q - k.c1m1) * ak3));
                let z3i = c3q * (ak1 + (c3q - k.c2m1) * (ak2 + (c3q - k.c1m1) * ak3));
                z1[i] = z1i;
                z2[i] = z2i;
                z3[i] = z3i;
                f1[i] = TI11 * z1i + TI12 * z2i + TI13 * z3i;
                f2[i] = TI21 * z1i + TI22 * z2i + TI23 * z3i;
                f3[i] = TI31 * z1i + TI32 * z2i + TI33 * z3i;
            }
        }

        // Simplified Newton iteration.
        let mut newt = 0usize;
        faccon = faccon.max(uround).powf(0.8);
        theta = THET;
        let converged = loop {
            if newt >= NIT {
                break false;
            }
            for i in 0..n {
                cont[i] = y[i] + z1[i];
            }
            f.rhs(x + k.c1 * h, cont, z1);
            for i in 0..n {
                cont[i] = y[i] + z2[i];
            }
            f.rhs(x + k.c2 * h, cont, z2);
            for i in 0..n {
                cont[i] = y[i] + z3[i];
            }
            f.rhs(xph, cont, z3);
            sol.stats.rhs_evals += 3;
            // Transform to W coordinates and solve the two linear systems.
            for i in 0..n {
                let (a1, a2, a3) = (z1[i], z2[i], z3[i]);
                z1[i] = TI11 * a1 + TI12 * a2 + TI13 * a3 - f1[i] * fac1;
                let w2 = TI21 * a1 + TI22 * a2 + TI23 * a3;
                let w3 = TI31 * a1 + TI32 * a2 + TI33 * a3;
                let (s2, s3) = (-f2[i], -f3[i]);
                cz[i] = Complex::new(w2 + s2 * alphn - s3 * betan, w3 + s3 * alphn + s2 * betan);
            }
            lu::solve(&e1, n, &ip1, z1);
            lu::solve(&e2, n, &ip2, &mut cz);
            for i in 0..n {
                z2[i] = cz[i].re;
                z3[i] = cz[i].im;
            }
            newt += 1;
            let mut dyno = 0.0;
            for i in 0..n {
                let d = scal[i];
                dyno += (z1[i] / d).powi(2) + (z2[i] / d).powi(2) + (z3[i] / d).powi(2);
            }
            let dyno = (dyno / (3 * n) as f64).sqrt();
            if !dyno.is_finite() {
                nonfinite = true;
                break false;
            }
            if newt > 1 && newt < NIT {
                let thq = dyno / dynold;
                theta = if newt == 2 {
                    thq
                } else {
                    (thq * thqold).sqrt()
                };
                thqold = thq;
                if theta < 0.99 {
                    faccon = theta / (1.0 - theta);
                    let dyth = faccon * dyno * theta.powi((NIT - 1 - newt) as i32) / fnewt;
                    if dyth >= 1.0 {
                        // Convergence too slow for the iterations left: smaller step.
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        let hhfac = 0.8 * qnewt.powf(-1.0 / (4.0 + (NIT - 1 - newt) as f64));
                        h *= hhfac;
                        reject = true;
                        last = false;
                        sol.stats.rejected += 1;
                        need_lu = true;
                        need_jac = !caljac;
                        continue 'outer;
                    }
                } else {
                    break false;
                }
            }
            dynold = dyno.max(uround);
            for i in 0..n {
                let f1i = f1[i] + z1[i];
                let f2i = f2[i] + z2[i];
                let f3i = f3[i] + z3[i];
                f1[i] = f1i;
                f2[i] = f2i;
                f3[i] = f3i;
                z1[i] = T11 * f1i + T12 * f2i + T13 * f3i;
                z2[i] = T21 * f1i + T22 * f2i + T23 * f3i;
                z3[i] = T31 * f1i + f2i;
            }
            if faccon * dyno <= fnewt {
                break true;
            }
        };

        let err = if converged {
            // Error estimate (uses f2 and cont as scratch).
            let (hee1, hee2, hee3) = (k.dd1 / h, k.dd2 / h, k.dd3 / h);
            for i in 0..n {
                f2[i] = hee1 * z1[i] + hee2 * z2[i] + hee3 * z3[i];
                cont[i] = f2[i] + y0[i];
            }
            lu::solve(&e1, n, &ip1, cont);
            let mut err = scaled_rms(cont, scal).max(1e-10);
            if err >= 1.0 && (first || reject) && err.is_finite() {
                for i in 0..n {
                    cont[i] += y[i];
                }
                f.rhs(x, cont, f1);
                sol.stats.rhs_evals += 1;
                for i in 0..n {
                    cont[i] = f1[i] + f2[i];
                }
                lu::solve(&e1, n, &ip1, cont);
                err = scaled_rms(cont, scal).max(1e-10);
            }
            if !err.is_finite() {
                nonfinite = true;
            }
            err
        } else {
            f64::NAN
        };

        if !err.is_finite() {
            // Unexpected step rejection: Newton diverged or non-finite values.
            h *= 0.5;
            reject = true;
            last = false;
            sol.stats.rejected += 1;
            need_lu = true;
            need_jac = !caljac;
            continue 'outer;
        }
        nonfinite = false;

        let fac = SAFE.min(cfac / (newt + 2 * NIT) as f64);
        let mut quot = (err.powf(0.25) / fac).clamp(FACR, FACL);
        let mut hnew = h / quot;
        if err < 1.0 {
            // Accepted.
            first = false;
            sol.stats.steps += 1;
            if sol.stats.steps > 1 {
                let facgus =
                    ((hacc / h) * (err * err / erracc).powf(0.25) / SAFE).clamp(FACR, FACL);
                quot = quot.max(facgus);
                hnew = h / quot;
            }
            hacc = h;
            erracc = err.max(1e-2);
            let x_old = x;
            hold = h;
            x = if last { t_end } else { xph };
            for i in 0..n {
                y[i] += z3[i];
                let (z1i, z2i) = (z1[i], z2[i]);
                q1[i] = (z2i - z3[i]) / k.c2m1;
                let ak = (z1i - z2i) / k.c1mc2;
                let acont3 = (ak - z1i / k.c1) / k.c2;
                q2[i] = (ak - q1[i]) / k.c1m1;
                q3[i] = q2[i] - acont3;
            }
            for i in 0..n {
                scal[i] = atol + rtol * y[i].abs();
            }
            {
                let (y, q1, q2, q3) = (&*y, &*q1, &*q2, &*q3);
                let (c1m1, c2m1) = (k.c1m1, k.c2m1);
                let step = Step {
                    t_old: x_old,
                    t_new: x,
                    x_new: y,
                    interp: |t: f64, out: &mut [f64]| {
                        let s = (t - x) / hold;
                        for i in 0..n {
                            out[i] = y[i] + s * (q1[i] + (s - c2m1) * (q2[i] + (s - c1m1) * q3[i]));
                        }
                    },
                };
                match finish_step(f, &mut sol, next_out, step, &mut out_buf) {
                    Some(after) => next_out = after,
                    None => return Ok(sol),
                }
            }
            check_accepted(f, x_old, x, y, sol.stats.steps, || norm2(y))?;
            if next_out == sol.t.len() {
                return Ok(sol);
            }
            // The derivative below is evaluated at the projected state.
            f.project(x, y);
            caljac = false;
            f.rhs(x, y, y0);
            sol.stats.rhs_evals += 1;
            if !all_finite(y0) {
                return Err(OdeError::NonFinite {
                    t: x,
                    state_norm: norm2(y),
                });
            }
            hnew = hnew.min(hmaxn);
            if reject {
                hnew = hnew.min(h);
            }
            reject = false;
            // (1.01: never leave a remainder step that is tiny compared with h.)
            if x + 1.01 * hnew / QUOT1 >= t_end {
                h = t_end - x;
                last = true;
            } else {
                let qt = hnew / h;
                if theta <= THET && (QUOT1..=QUOT2).contains(&qt) {
                    // Keep h, the Jacobian and the LU factors.
                    continue 'outer;
                }
                h = hnew;
            }
            if theta <= THET {
                need_lu = true;
            } else {
                need_jac = true;
            }
        } else {
            // Rejected by the error test.
            reject = true;
            last = false;
            if first {
                h *= 0.1;
            } else {
                h = hnew;
            }
            sol.stats.rejected += 1;
            need_lu = true;
            need_jac = !caljac;
        }
    }
}

fn scaled_rms(v: &[f64], scal: &[f64]) -> f64 {
    let n = v.len();
    let s: f64 = v.iter().zip(scal).map(|(a, s)| (a / s).powi(2)).sum();
    (s / n.max(1) as f64).sqrt()
}
