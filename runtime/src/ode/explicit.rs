//! What the explicit embedded Runge–Kutta methods ([`super::dopri5`], [`super::dop853`]) share
//! around their stages: the start (problem checks, the first output, `f(t₀, x₀)` and Hairer's
//! starting step, HNW I §II.4) and the guard before each step (the step budget, the step-size
//! underflow `0.1·|h| ≤ |t|·ε`, and the shortened last step that ends exactly at `t_end`).

use super::{
    OdeError, OdeRhs, Options, Solution, all_finite, check_problem, emit_outputs, initial_step,
    norm2,
};

/// How an explicit method begins.
pub(super) enum Start {
    /// Every output time is `t₀`: the solution is complete.
    Done(Solution),
    /// Integrate from `t₀` with the first step `h`; outputs before `next_out` are written.
    Run {
        sol: Solution,
        next_out: usize,
        h: f64,
    },
}

/// The start of an explicit method of order `order` from `(t0, x)`: checks the problem,
/// writes the outputs at `t₀`, evaluates `k1 = f(t₀, x)` (which must be finite) and chooses the
/// first step (`opts.h0`, capped by `h_max`, or Hairer's estimate using `s1`, `s2` as scratch).
#[allow(clippy::too_many_arguments)]
pub(super) fn start<F: OdeRhs + ?Sized>(
    f: &mut F,
    (t0, x, t_eval): (f64, &[f64], &[f64]),
    opts: &Options,
    order: i32,
    k1: &mut [f64],
    (s1, s2): (&mut [f64], &mut [f64]),
    out_buf: &mut [f64],
) -> Result<Start, OdeError> {
    opts.validate()?;
    let mut sol = check_problem(f, t0, x, t_eval)?;
    let next_out = emit_outputs(&mut sol, 0, t0, x, |_, _| {}, out_buf);
    if next_out == sol.t.len() {
        return Ok(Start::Done(sol));
    }
    f.rhs(t0, x, k1);
    sol.stats.rhs_evals += 1;
    if !all_finite(k1) {
        return Err(OdeError::NonFinite {
            t: t0,
            state_norm: norm2(x),
        });
    }
    let h = match opts.h0 {
        Some(h0) => h0.min(opts.h_max),
        None => initial_step(f, t0, x, k1, order, opts, s1, s2, &mut sol.stats),
    };
    Ok(Start::Run { sol, next_out, h })
}

/// The guard before an explicit step: counts it against `opts.max_steps`, stops at a step-size
/// underflow (reported as [`OdeError::NonFinite`] when the last rejection was for non-finite
/// stages), and shortens the step that reaches `t_end` (`t + 1.01·h ≥ t_end`: never leave a
/// remainder tiny compared with `h`). Returns the step and whether it is the last.
pub(super) fn next_step(
    (t, x, t_end): (f64, &[f64], f64),
    h: f64,
    nsteps: &mut usize,
    last_nonfinite: bool,
    opts: &Options,
) -> Result<(f64, bool), OdeError> {
    if *nsteps >= opts.max_steps {
        return Err(OdeError::MaxSteps { t, steps: *nsteps });
    }
    if 0.1 * h.abs() <= t.abs() * f64::EPSILON || h <= 0.0 || !h.is_finite() {
        return Err(if last_nonfinite {
            OdeError::NonFinite {
                t,
                state_norm: norm2(x),
            }
        } else {
            OdeError::StepSizeUnderflow { t, h }
        });
    }
    *nsteps += 1;
    let last = t + 1.01 * h >= t_end;
    Ok((if last { t_end - t } else { h }, last))
}

/// The step after an accepted one: `h_new`, at most `opts.h_max`, and no larger than the
/// accepted step when a rejection came just before it (HNW I, §II.4: after a rejection the
/// step may not grow). Clears `reject`.
pub(super) fn step_after_accept(h_new: f64, h: f64, reject: &mut bool, opts: &Options) -> f64 {
    let h_new = h_new.min(opts.h_max);
    let h_new = if *reject { h_new.min(h) } else { h_new };
    *reject = false;
    h_new
}
