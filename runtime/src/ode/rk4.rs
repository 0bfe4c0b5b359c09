//! Classical fixed-step Runge–Kutta method of order 4 (HNW I, §II.1, Table 1.2, "the"
//! Runge–Kutta method of Kutta 1901).
//!
//! ```text
//! k₁ = f(t, x)
//! k₂ = f(t + h/2, x + h/2 k₁)
//! k₃ = f(t + h/2, x + h/2 k₂)
//! k₄ = f(t + h, x + h k₃)
//! x₁ = x + h/6 (k₁ + 2k₂ + 2k₃ + k₄)
//! ```
//!
//! Steps are at `tₖ = t₀ + k·h` (computed from `k`, not accumulated, so the grid does not
//! drift); the last one is shortened to end at `t_eval.last()`. Each step costs four
//! evaluations of `f` (the next step's `k₁` is `f(t₁, x₁)`, reused for output).
//!
//! Output times between grid points come from the cubic Hermite interpolant through
//! `(tₙ, xₙ, f(tₙ, xₙ))` and `(tₙ₊₁, xₙ₊₁, f(tₙ₊₁, xₙ₊₁))`, whose local error is `O(h⁴)`,
//! the same order as the method's global error, so outputs keep the method's order and the
//! step sequence stays uniform (as a real-time loop needs). Output times on the grid get the
//! step values exactly.

use super::dense::{Step, finish_step};
use super::{OdeError, OdeRhs, Solution, all_finite, check_problem, emit_outputs, norm2};

/// Integrates `ẋ = f(t, x)` with fixed step `h` from `(t0, x0)`; states at `t_eval`.
///
/// Fails with [`OdeError::MaxSteps`] if more than `max_steps` steps would be needed, and with
/// [`OdeError::NonFinite`] as soon as a step produces a non-finite state.
pub fn solve<F: OdeRhs + ?Sized>(
    f: &mut F,
    t0: f64,
    x0: &[f64],
    t_eval: &[f64],
    h: f64,
    max_steps: usize,
) -> Result<Solution, OdeError> {
    if !(h.is_finite() && h > 0.0) {
        return Err(OdeError::InvalidInput(format!(
            "RK4 step must be finite and > 0 (h = {h})"
        )));
    }
    let mut sol = check_problem(f, t0, x0, t_eval)?;
    let n = x0.len();
    let t_end = *t_eval.last().expect("checked non-empty");

    let mut work = vec![0.0; 8 * n];
    let mut chunks = work.chunks_mut(n.max(1));
    let mut next = || chunks.next().expect("8 chunks");
    let (x, x1, k1, k2, k3, k4, xt, f_new) = (
        next(),
        next(),
        next(),
        next(),
        next(),
        next(),
        next(),
        next(),
    );
    let mut out_buf = vec![0.0; n];

    x.copy_from_slice(x0);
    let mut t = t0;
    let mut next_out = emit_outputs(&mut sol, 0, t, x, |_, _| {}, &mut out_buf);
    if next_out == sol.t.len() {
        return Ok(sol);
    }
    // Number of steps: ⌈(t_end − t0)/h⌉, ignoring a last step shorter than 1e-9 h.
    let n_steps_f = ((t_end - t0) / h * (1.0 - 1e-9)).ceil().max(1.0);
    if n_steps_f > max_steps as f64 {
        return Err(OdeError::MaxSteps {
            t: t0,
            steps: max_steps,
        });
    }
    let n_steps = n_steps_f as usize;

    f.rhs(t, x, k1);
    sol.stats.rhs_evals += 1;
    if !all_finite(k1) {
        return Err(OdeError::NonFinite {
            t,
            state_norm: norm2(x),
        });
    }
    for step in 1..=n_steps {
        let t_new = if step == n_steps {
            t_end
        } else {
            t0 + step as f64 * h
        };
        let hs = t_new - t;
        let h2 = 0.5 * hs;
        for i in 0..n {
            xt[i] = x[i] + h2 * k1[i];
        }
        f.rhs(t + h2, xt, k2);
        for i in 0..n {
            xt[i] = x[i] + h2 * k2[i];
        }
        f.rhs(t + h2, xt, k3);
        for i in 0..n {
            xt[i] = x[i] + hs * k3[i];
        }
        f.rhs(t_new, xt, k4);
        for i in 0..n {
            x1[i] = x[i] + hs / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        f.rhs(t_new, x1, f_new);
        sol.stats.rhs_evals += 4;
        sol.stats.steps += 1;
        if !all_finite(x1) || !all_finite(f_new) {
            return Err(OdeError::NonFinite {
                t,
                state_norm: norm2(x),
            });
        }
        let t_old = t;
        {
            let (x, x1, k1, f_new) = (&*x, &*x1, &*k1, &*f_new);
            let step = Step {
                t_old,
                t_new,
                x_new: x1,
                interp: |ti: f64, out: &mut [f64]| hermite(t_old, hs, x, k1, x1, f_new, ti, out),
            };
            match finish_step(f, &mut sol, next_out, step, &mut out_buf) {
                Some(after) => next_out = after,
                None => return Ok(sol),
            }
        }
        t = t_new;
        x.copy_from_slice(x1);
        k1.copy_from_slice(f_new);
        if !f.accept_step(t, x) {
            return Err(OdeError::Aborted {
                t,
                state_norm: norm2(x),
                step,
            });
        }
        if next_out == sol.t.len() {
            break;
        }
        if f.project(t, x) {
            f.rhs(t, x, k1);
        }
    }
    Ok(sol)
}

/// A single-step RK4 integrator with preallocated stages, for real-time loops that advance
/// the state one fixed step at a time (no allocation per step).
#[derive(Debug, Clone)]
pub struct Rk4Stepper {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    xt: Vec<f64>,
}

impl Rk4Stepper {
    /// Work storage for states of length `dim`.
    pub fn new(dim: usize) -> Self {
        Self {
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            k3: vec![0.0; dim],
            k4: vec![0.0; dim],
            xt: vec![0.0; dim],
        }
    }

    /// Advances `x` in place from `t` to `t + h` (four evaluations of `f`). Returns
    /// [`OdeError::NonFinite`] (leaving `x` unchanged) if a stage or the result is not finite.
    // Index loops over several parallel slices read like the formulas.
    #[allow(clippy::needless_range_loop)]
    pub fn step<F: OdeRhs + ?Sized>(
        &mut self,
        f: &mut F,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<(), OdeError> {
        let n = x.len();
        let h2 = 0.5 * h;
        f.rhs(t, x, &mut self.k1);
        for i in 0..n {
            self.xt[i] = x[i] + h2 * self.k1[i];
        }
        f.rhs(t + h2, &self.xt, &mut self.k2);
        for i in 0..n {
            self.xt[i] = x[i] + h2 * self.k2[i];
        }
        f.rhs(t + h2, &self.xt, &mut self.k3);
        for i in 0..n {
            self.xt[i] = x[i] + h * self.k3[i];
        }
        f.rhs(t + h, &self.xt, &mut self.k4);
        for i in 0..n {
            self.xt[i] =
                x[i] + h / 6.0 * (self.k1[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
        if !all_finite(&self.xt) {
            return Err(OdeError::NonFinite {
                t,
                state_norm: norm2(x),
            });
        }
        x.copy_from_slice(&self.xt);
        Ok(())
    }
}

/// Cubic Hermite interpolation on `[t0, t0 + h]` with values `x0, x1` and slopes `f0, f1`:
/// `x(t0 + θh) = (1−θ)x₀ + θx₁ + θ(θ−1)((1−2θ)(x₁−x₀) + (θ−1)h f₀ + θ h f₁)`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn hermite(
    t0: f64,
    h: f64,
    x0: &[f64],
    f0: &[f64],
    x1: &[f64],
    f1: &[f64],
    t: f64,
    out: &mut [f64],
) {
    let th = (t - t0) / h;
    for i in 0..out.len() {
        let d = x1[i] - x0[i];
        out[i] = (1.0 - th) * x0[i]
            + th * x1[i]
            + th * (th - 1.0) * ((1.0 - 2.0 * th) * d + (th - 1.0) * h * f0[i] + th * h * f1[i]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::FnRhs;

    /// The Hermite interpolant is exact for cubics: x(t) = t³ − 2t + 1 sampled at 0 and 0.5.
    #[test]
    fn hermite_exact_for_cubic() {
        let p = |t: f64| t * t * t - 2.0 * t + 1.0;
        let dp = |t: f64| 3.0 * t * t - 2.0;
        let mut out = [0.0];
        for &t in &[0.0, 0.1, 0.25, 0.4, 0.5] {
            hermite(
                0.0,
                0.5,
                &[p(0.0)],
                &[dp(0.0)],
                &[p(0.5)],
                &[dp(0.5)],
                t,
                &mut out,
            );
            assert!((out[0] - p(t)).abs() < 1e-15);
        }
    }

    /// The stepper and `solve` agree to rounding over 100 steps (solve recomputes each step
    /// size from the grid, so the two may differ in the last bit), and a non-finite step
    /// leaves the state untouched.
    #[test]
    fn stepper_matches_solve() {
        let mut f = FnRhs::new(2, |_t, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = -x[0].sin();
        });
        let s = solve(&mut f, 0.0, &[1.0, 0.0], &[1.0], 0.01, 1000).unwrap();
        let mut st = Rk4Stepper::new(2);
        let mut x = [1.0, 0.0];
        for k in 0..100 {
            st.step(&mut f, k as f64 * 0.01, &mut x, 0.01).unwrap();
        }
        assert!(max_diff(&x, s.last()) < 1e-15);
        let mut bad = FnRhs::new(1, |_t, _x: &[f64], dx: &mut [f64]| dx[0] = f64::NAN);
        let mut x = [1.0];
        assert!(Rk4Stepper::new(1).step(&mut bad, 0.0, &mut x, 0.1).is_err());
        assert_eq!(x, [1.0]);
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    /// RK4 integrates polynomials of degree ≤ 4 in t exactly (order 4): ẋ = 4t³.
    #[test]
    fn exact_for_quartic() {
        let mut f = FnRhs::new(1, |t, _x: &[f64], dx: &mut [f64]| dx[0] = 4.0 * t * t * t);
        let s = solve(&mut f, 0.0, &[0.0], &[1.0, 2.0], 0.1, 1000).unwrap();
        assert!((s.state(0)[0] - 1.0).abs() < 1e-13);
        assert!((s.state(1)[0] - 16.0).abs() < 1e-12);
        assert_eq!(s.stats.steps, 20);
        assert_eq!(s.stats.rhs_evals, 81);
    }
}
