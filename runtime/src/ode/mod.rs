//! ODE integrators for `ẋ = f(t, x)`: one method per file, a common problem/options/stats API.
//!
//! * [`dopri5`] — explicit Dormand–Prince 5(4) with Hairer's PI step-size control and 4th-order
//!   dense output (HNW I, §II.4–II.6). The default for non-stiff problems.
//! * [`rk4`] — classical fixed-step Runge–Kutta of order 4 (HNW I, §II.1), for real-time use.
//! * [`radau5`] — implicit Radau IIA of order 5 with simplified Newton iterations (HNW II,
//!   §IV.8), for stiff problems (closed loops with fast poles).
//! * [`dop853`] — explicit Dormand–Prince 8(5,3) with its order-7 dense output (HNW I,
//!   §II.5–II.6, Hairer's `DOP853`), for tight tolerances.
//!
//! Every method shows each accepted step's interpolant to [`OdeRhs::dense_step`] when the
//! right-hand side asks for it ([`OdeRhs::wants_dense`]), which may end the integration inside
//! the step ([`Solution::stopped_at`]; the simulator's events, [`crate::sim::events`]).
//!
//! All of them take an [`OdeRhs`], an initial time and state, and a list of output times
//! `t_eval` (non-decreasing, all `≥ t0`; integration runs to the last of them). The adaptive
//! methods never shorten a step to hit an output time: outputs come from the method's dense
//! output, as with SciPy's `odeint` time array. The only shortened step is the last, which ends
//! exactly at `t_eval.last()`. Integration runs forward in time only.
//!
//! Errors are typed ([`OdeError`]) and every loop is bounded: the step count by
//! [`Options::max_steps`], the step size from below by the floating-point resolution of `t`
//! (`0.1·|h| ≤ |t|·ε` is an underflow, as in Hairer's codes), and non-finite right-hand sides
//! are detected (a step whose stages are not finite is retried with a smaller step; if the state
//! itself or `f` at an accepted state is not finite, integration stops with
//! [`OdeError::NonFinite`]).
//!
//! Error norm (all methods): Hairer's weighted RMS norm
//! `‖e‖ = sqrt(1/n Σ (eᵢ / skᵢ)²)`, `skᵢ = atol + rtol · max(|x₀ᵢ|, |x₁ᵢ|)`.

pub mod dense;
pub mod dop853;
mod dop853_tableau;
pub mod dopri5;
mod explicit;
pub(crate) mod lu;
pub mod radau5;
pub mod rk4;

pub use dense::DenseStep;
use thiserror::Error;

/// The right-hand side of `ẋ = f(t, x)`, with optional Jacobian and a per-step hook.
pub trait OdeRhs {
    /// Length of the state `x`.
    fn dim(&self) -> usize;
    /// Evaluates `dx = f(t, x)`. Must not allocate if the caller wants an allocation-free run.
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]);
    /// Writes `J = ∂f/∂x` (`dim × dim`, row-major: `jac[i * dim + j] = ∂fᵢ/∂xⱼ`) and returns
    /// `true`, or returns `false` if no analytic Jacobian is provided (implicit methods then use
    /// forward finite differences).
    fn jacobian(&mut self, _t: f64, _x: &[f64], _jac: &mut [f64]) -> bool {
        false
    }
    /// Called after every accepted step with the new time and state. Returning `false` stops
    /// the integration with [`OdeError::Aborted`] (used by the simulator's divergence check).
    fn accept_step(&mut self, _t: f64, _x: &[f64]) -> bool {
        true
    }
    /// Called after every accepted step (after [`OdeRhs::accept_step`]): may move `x` back
    /// onto a manifold the solution must stay on (constraint projection). Returns whether
    /// `x` changed, in which case the method re-evaluates the derivative there.
    fn project(&mut self, _t: f64, _x: &mut [f64]) -> bool {
        false
    }
    /// Whether [`OdeRhs::dense_step`] wants to see every accepted step (default `false`; DOP853
    /// then computes its dense output only for steps with output times).
    fn wants_dense(&self) -> bool {
        false
    }
    /// Called after every accepted step (before [`OdeRhs::accept_step`]) with the step's
    /// interpolant, if [`OdeRhs::wants_dense`]. Returning `Some(t_stop)`, `t_old < t_stop ≤
    /// t_new`, ends the integration at `t_stop`: the solution then has the outputs before it
    /// and the interpolated state at `t_stop` as its last row ([`Solution::stopped_at`]).
    fn dense_step(&mut self, _step: &dyn DenseStep) -> Option<f64> {
        None
    }
}

/// A closure `FnMut(t, x, dx)` as a right-hand side without Jacobian.
pub struct FnRhs<F> {
    dim: usize,
    f: F,
}

impl<F: FnMut(f64, &[f64], &mut [f64])> FnRhs<F> {
    /// Wraps `f` as an [`OdeRhs`] of dimension `dim`.
    pub fn new(dim: usize, f: F) -> Self {
        Self { dim, f }
    }
}

impl<F: FnMut(f64, &[f64], &mut [f64])> OdeRhs for FnRhs<F> {
    fn dim(&self) -> usize {
        self.dim
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        (self.f)(t, x, dx)
    }
}

/// Integration options (scalar tolerances).
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (> 0).
    pub atol: f64,
    /// Initial step size; `None` selects it automatically (Hairer's algorithm, HNW I §II.4).
    pub h0: Option<f64>,
    /// Largest step size allowed.
    pub h_max: f64,
    /// Largest number of steps (accepted + rejected) before [`OdeError::MaxSteps`].
    pub max_steps: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            h0: None,
            h_max: f64::INFINITY,
            max_steps: 100_000,
        }
    }
}

impl Options {
    /// Default options with the given tolerances.
    pub fn with_tol(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            ..Self::default()
        }
    }

    fn validate(&self) -> Result<(), OdeError> {
        let bad = |what: &str| Err(OdeError::InvalidInput(what.to_string()));
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return bad("rtol must be finite and > 0");
        }
        if !(self.atol.is_finite() && self.atol > 0.0) {
            // atol = 0 makes the error weights vanish where a component is exactly zero.
            return bad("atol must be finite and > 0");
        }
        if let Some(h0) = self.h0
            && !(h0.is_finite() && h0 > 0.0)
        {
            return bad("h0 must be finite and > 0");
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad("h_max must be > 0");
        }
        Ok(())
    }
}

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// Evaluations of `f` (including those for finite-difference Jacobians).
    pub rhs_evals: usize,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (error test failures, Newton failures, non-finite stages).
    pub rejected: usize,
    /// Jacobian evaluations (analytic or finite-difference).
    pub jacobian_evals: usize,
    /// LU decompositions (one real + one complex counts as one, as in Hairer's RADAU5).
    pub lu_decompositions: usize,
    /// Projections onto a manifold ([`OdeRhs::project`]), if the caller projects.
    pub projection: Option<Projection>,
}

/// What projecting onto a constraint manifold did over a run: the largest residuals
/// (`max |f_c|`, `max |f_v|`) seen before and after each projection.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Projection {
    /// Projections made (accepted steps and output points).
    pub count: usize,
    /// Largest configuration and velocity residuals before projecting.
    pub max_before: [f64; 2],
    /// Largest residuals after projecting.
    pub max_after: [f64; 2],
    /// Projections that failed (the state was left as it was).
    pub failures: usize,
}

/// Why an integration stopped early.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OdeError {
    /// More than [`Options::max_steps`] steps were needed.
    #[error("maximum number of steps ({steps}) reached at t = {t}")]
    MaxSteps {
        /// Time reached.
        t: f64,
        /// Steps taken (accepted + rejected).
        steps: usize,
    },
    /// The step size became too small for the floating-point resolution of `t`.
    #[error("step size underflow at t = {t} (h = {h:e})")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// The step size that was too small.
        h: f64,
    },
    /// The right-hand side or the state became non-finite (NaN or ±∞).
    #[error("non-finite state or right-hand side at t = {t} (|x| = {state_norm:e})")]
    NonFinite {
        /// Time of the last finite state.
        t: f64,
        /// Euclidean norm of the state there.
        state_norm: f64,
    },
    /// [`OdeRhs::accept_step`] returned `false` (divergence detected by the caller).
    #[error("integration aborted at t = {t} after {step} accepted steps (|x| = {state_norm:e})")]
    Aborted {
        /// Time of the rejected-by-the-caller state.
        t: f64,
        /// Euclidean norm of that state.
        state_norm: f64,
        /// Number of accepted steps, the last of which produced that state.
        step: usize,
    },
    /// The iteration matrix of an implicit method stayed singular.
    #[error("singular iteration matrix at t = {t} (h = {h:e})")]
    Singular {
        /// Time reached.
        t: f64,
        /// Step size.
        h: f64,
    },
    /// Invalid arguments (dimensions, output times, options).
    #[error("invalid input: {0}")]
    InvalidInput(String),
}

/// Which integrator to use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Adaptive Dormand–Prince 5(4) ([`dopri5`]).
    Dopri5,
    /// Fixed-step classical RK4 with step `h` ([`rk4`]).
    Rk4 {
        /// Step size.
        h: f64,
    },
    /// Implicit Radau IIA order 5 ([`radau5`]).
    Radau5,
    /// Adaptive Dormand–Prince 8(5,3) ([`dop853`]).
    Dop853,
}

impl Method {
    /// The method's name as the CLI spells it (`dopri5`, `dop853`, `rk4`, `radau5`).
    pub fn name(&self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
            Method::Rk4 { .. } => "rk4",
            Method::Radau5 => "radau5",
        }
    }
}

/// States at the requested output times, and the work done.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Solution {
    /// Output times (a copy of `t_eval`; when the integration was stopped inside a step, the
    /// entries up to the stop time and then the stop time itself).
    pub t: Vec<f64>,
    /// States, row `k` (`x[k * dim .. (k + 1) * dim]`) at `t[k]`.
    pub x: Vec<f64>,
    /// State dimension.
    pub dim: usize,
    /// Work counters.
    pub stats: Stats,
    /// The time at which [`OdeRhs::dense_step`] ended the integration, if it did.
    pub stopped_at: Option<f64>,
}

impl Solution {
    /// The state at `t[k]`.
    pub fn state(&self, k: usize) -> &[f64] {
        &self.x[k * self.dim..(k + 1) * self.dim]
    }
    /// The last output state.
    pub fn last(&self) -> &[f64] {
        self.state(self.t.len() - 1)
    }
    /// Number of output times.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// Whether there are no outputs.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// The states as one `Vec` per output time.
    pub fn rows(&self) -> Vec<Vec<f64>> {
        self.x
            .chunks(self.dim.max(1))
            .map(<[f64]>::to_vec)
            .collect()
    }
}

/// Integrates with the chosen method; see [`dopri5::solve`], [`dop853::solve`], [`rk4::solve`],
/// [`radau5::solve`].
pub fn solve<F: OdeRhs + ?Sized>(
    method: Method,
    f: &mut F,
    t0: f64,
    x0: &[f64],
    t_eval: &[f64],
    opts: &Options,
) -> Result<Solution, OdeError> {
    match method {
        Method::Dopri5 => dopri5::solve(f, t0, x0, t_eval, opts),
        Method::Rk4 { h } => rk4::solve(f, t0, x0, t_eval, h, opts.max_steps),
        Method::Radau5 => radau5::solve(f, t0, x0, t_eval, opts),
        Method::Dop853 => dop853::solve(f, t0, x0, t_eval, opts),
    }
}

/// Checks dimensions and output times; returns an output buffer with capacity for all rows.
pub(crate) fn check_problem<F: OdeRhs + ?Sized>(
    f: &F,
    t0: f64,
    x0: &[f64],
    t_eval: &[f64],
) -> Result<Solution, OdeError> {
    let n = f.dim();
    let bad = |s: String| Err(OdeError::InvalidInput(s));
    if x0.len() != n {
        return bad(format!("x0 has length {}, the system {}", x0.len(), n));
    }
    if !t0.is_finite() {
        return bad("t0 must be finite".into());
    }
    if t_eval.is_empty() {
        return bad("t_eval is empty".into());
    }
    let mut prev = t0;
    for (k, &t) in t_eval.iter().enumerate() {
        if !t.is_finite() || t < prev {
            return bad(format!(
                "t_eval must be finite, non-decreasing and >= t0 (t_eval[{k}] = {t})"
            ));
        }
        prev = t;
    }
    if x0.iter().any(|v| !v.is_finite()) {
        return Err(OdeError::NonFinite {
            t: t0,
            state_norm: norm2(x0),
        });
    }
    Ok(Solution {
        t: t_eval.to_vec(),
        x: Vec::with_capacity(t_eval.len() * n),
        dim: n,
        stats: Stats::default(),
        stopped_at: None,
    })
}

/// Euclidean norm.
pub(crate) fn norm2(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

pub(crate) fn all_finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// The checks every adaptive method makes after accepting a step to `(t, x)` from `t_prev`:
/// a non-finite state is [`OdeError::NonFinite`] at `t_prev` (with `nonfinite_norm()` as the
/// reported norm), and a state the caller refuses ([`OdeRhs::accept_step`]) is
/// [`OdeError::Aborted`] after `steps` accepted steps.
pub(crate) fn check_accepted<F: OdeRhs + ?Sized>(
    f: &mut F,
    t_prev: f64,
    t: f64,
    x: &[f64],
    steps: usize,
    nonfinite_norm: impl FnOnce() -> f64,
) -> Result<(), OdeError> {
    if !all_finite(x) {
        return Err(OdeError::NonFinite {
            t: t_prev,
            state_norm: nonfinite_norm(),
        });
    }
    if !f.accept_step(t, x) {
        return Err(OdeError::Aborted {
            t,
            state_norm: norm2(x),
            step: steps,
        });
    }
    Ok(())
}

/// Hairer's weighted RMS error norm with `sk = atol + rtol·max(|a|, |b|)`.
pub(crate) fn error_norm(err: &[f64], a: &[f64], b: &[f64], rtol: f64, atol: f64) -> f64 {
    let n = err.len();
    let mut s = 0.0;
    for i in 0..n {
        let sk = atol + rtol * a[i].abs().max(b[i].abs());
        let e = err[i] / sk;
        s += e * e;
    }
    (s / n.max(1) as f64).sqrt()
}

/// Hairer's initial step-size guess (HNW I, §II.4, "Starting step size"; `HINIT` of
/// DOPRI5): with `d₀ = ‖x₀‖`, `d₁ = ‖f(t₀, x₀)‖` (weighted by `sk = atol + rtol·|x₀|`),
/// `h₀ = 0.01·d₀/d₁` (or 1e-6 if either is tiny), one explicit Euler step to estimate
/// `d₂ = ‖f(t₀+h₀, x₀+h₀f₀) − f₀‖/h₀`, then `h₁ = (0.01/max(d₁, d₂))^(1/order)` and
/// `h = min(100·h₀, h₁, h_max)`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step<F: OdeRhs + ?Sized>(
    f: &mut F,
    t0: f64,
    x0: &[f64],
    f0: &[f64],
    order: i32,
    opts: &Options,
    x1: &mut [f64],
    f1: &mut [f64],
    stats: &mut Stats,
) -> f64 {
    let n = x0.len();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..n {
        let sk = opts.atol + opts.rtol * x0[i].abs();
        dnf += (f0[i] / sk).powi(2);
        dny += (x0[i] / sk).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(opts.h_max);
    for i in 0..n {
        x1[i] = x0[i] + h * f0[i];
    }
    f.rhs(t0 + h, x1, f1);
    stats.rhs_evals += 1;
    let mut der2 = 0.0;
    for i in 0..n {
        let sk = opts.atol + opts.rtol * x0[i].abs();
        der2 += ((f1[i] - f0[i]) / sk).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if !der12.is_finite() {
        // The trial point was not finite: fall back to a small step; the method's
        // step-size control takes it from there.
        h * 1e-3
    } else if der12 <= 1e-15 {
        1e-6_f64.max(h * 1e-3)
    } else {
        (0.01 / der12).powf(1.0 / order as f64)
    };
    (100.0 * h).min(h1).min(opts.h_max)
}

/// Fills every pending output time `t_eval[k] ≤ t_new` using `interp(t, out)`; returns the
/// index of the next pending output. Times equal to `t_new` take `x_new` exactly.
pub(crate) fn emit_outputs(
    sol: &mut Solution,
    mut next: usize,
    t_new: f64,
    x_new: &[f64],
    mut interp: impl FnMut(f64, &mut [f64]),
    buf: &mut [f64],
) -> usize {
    while next < sol.t.len() && sol.t[next] <= t_new {
        let t = sol.t[next];
        if t == t_new {
            sol.x.extend_from_slice(x_new);
        } else {
            interp(t, buf);
            sol.x.extend_from_slice(buf);
        }
        next += 1;
    }
    next
}
