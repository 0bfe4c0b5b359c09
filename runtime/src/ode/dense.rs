//! Every accepted step's continuous extension, shown to the caller ([`OdeRhs::dense_step`]),
//! which may end the integration inside the step (a terminal event).
//!
//! Each method's interpolant on `[tₙ, tₙ₊₁]` (HNW I, §II.6): Dopri5's order-4 and DOP853's
//! order-7 continuous extensions, Radau5's collocation polynomial (order 3 in the interior),
//! and for RK4 the cubic Hermite interpolant through both ends' values and slopes.

use super::{OdeRhs, Solution, emit_outputs};

/// One accepted step with its interpolant.
pub trait DenseStep {
    /// Start of the step.
    fn t_old(&self) -> f64;
    /// End of the step.
    fn t_new(&self) -> f64;
    /// The interpolated state at `t ∈ [t_old, t_new]` into `out` (the step's end state
    /// exactly at `t_new`).
    fn eval(&self, t: f64, out: &mut [f64]);
}

/// A step `[t_old, t_new]` ending at `x_new`, interpolated by `interp`.
pub(crate) struct Step<'a, I> {
    pub t_old: f64,
    pub t_new: f64,
    pub x_new: &'a [f64],
    pub interp: I,
}

impl<I: Fn(f64, &mut [f64])> DenseStep for Step<'_, I> {
    fn t_old(&self) -> f64 {
        self.t_old
    }
    fn t_new(&self) -> f64 {
        self.t_new
    }
    fn eval(&self, t: f64, out: &mut [f64]) {
        if t >= self.t_new {
            out.copy_from_slice(self.x_new);
        } else {
            (self.interp)(t, out);
        }
    }
}

/// After an accepted step: shows the step to `f` (if it [wants to see
/// it](OdeRhs::wants_dense)), then writes the pending outputs up to the step's end, or up to
/// the stop time `f` asked for. Returns the index of the next pending output, or `None` when
/// the integration ends at a stop time: then `sol` holds the outputs before it and, as its
/// last row, the state at the stop time ([`Solution::stopped_at`]).
pub(crate) fn finish_step<F: OdeRhs + ?Sized>(
    f: &mut F,
    sol: &mut Solution,
    next: usize,
    step: Step<'_, impl Fn(f64, &mut [f64])>,
    buf: &mut [f64],
) -> Option<usize> {
    let stop = if f.wants_dense() {
        f.dense_step(&step)
    } else {
        None
    };
    let Some(ts) = stop else {
        return Some(emit_outputs(
            sol,
            next,
            step.t_new,
            step.x_new,
            &step.interp,
            buf,
        ));
    };
    let ts = ts.clamp(step.t_old, step.t_new);
    let mut next = next;
    while next < sol.t.len() && sol.t[next] <= ts {
        step.eval(sol.t[next], buf);
        sol.x.extend_from_slice(buf);
        next += 1;
    }
    sol.t.truncate(next);
    if sol.t.last() != Some(&ts) {
        step.eval(ts, buf);
        sol.t.push(ts);
        sol.x.extend_from_slice(buf);
    }
    sol.stopped_at = Some(ts);
    None
}
