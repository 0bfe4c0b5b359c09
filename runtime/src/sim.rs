//! Simulation of a [`System`] under a controller.
//!
//! The closed loop is the first-order ODE
//!
//! ```text
//! ẋ = M_full(x)⁻¹ F_full(x, r, t),    r = c(t, x),
//! ```
//!
//! evaluated through [`System::rhs`] into preallocated storage (no allocation per step), with
//! the inputs `r` written by a [`Controller`] into a preallocated buffer. Any
//! `FnMut(t, x, r)` closure is a controller; [`LinearFeedback`] is the seed's
//! `r = r_ref + K (x_ref − x)`.
//!
//! For the implicit method the closed-loop Jacobian is exact when the controller knows
//! `∂r/∂x` (linear feedback, constant inputs):
//!
//! ```text
//! J = ∂ẋ/∂x = M⁻¹ ( ∂F/∂x + ∂F/∂r · ∂r/∂x − ∂(M v)/∂x |_{v = ẋ} )
//! ```
//!
//! (differentiate `M(x) ẋ = F(x, c(t, x), t)`), from the generated `forcing_full_jacobian_x`,
//! `forcing_full_jacobian_r` and `mass_matrix_full_times_jacobian_x` and one LU factorization
//! of `M_full`; otherwise the integrator falls back to finite differences.
//!
//! Divergence: after every accepted step the deviation `‖x − x_ref‖₂` (the reference being
//! [`Simulation::x_ref`], else the controller's, else none and `‖x‖₂`) is compared with [`Simulation::divergence_limit`]; past it, or if it is not
//! finite, the run stops with [`SimError::Diverged`] giving the time, the deviation, the state
//! norm and the step.
//!
//! Numerical faults are typed errors with the time and state where they happened, never NaN
//! in a trajectory ([`SimError::Fault`], [`Fault`]): non-finite parameters or initial state and
//! a mass matrix that is singular or not positive definite at `x0` (zero or negative masses
//! passed at run time; [`crate::fault::mass_matrix_problem`]) are refused before integrating;
//! during the run, [`ClosedLoop`] remembers the last point where the controller output or the
//! right-hand side stopped being finite (an `O(nx)` check per evaluation, no allocation), and
//! a non-finite integration is attributed to it — the controller, the mass matrix there, or the
//! right-hand side. Step-limit and step-size failures are [`SimError::Integration`] with the last
//! accepted state.

use thiserror::Error;

use crate::fault;
use crate::ode::{self, Method, OdeError, OdeRhs, Options, Stats, lu};
use crate::{System, Trajectory};

/// Computes the inputs `r` from the time and state.
pub trait Controller {
    /// Writes `r = c(t, x)` (length `nr`).
    fn control(&mut self, t: f64, x: &[f64], r: &mut [f64]);
    /// Writes `∂r/∂x` (`nr × nx`, row-major) and returns `true`, or returns `false` if unknown
    /// (implicit integration then uses finite differences).
    fn jacobian_x(&mut self, _t: f64, _x: &[f64], _out: &mut [f64]) -> bool {
        false
    }
    /// The state the controller regulates to, if any; the divergence check measures the
    /// deviation from it when [`Simulation::x_ref`] is not set.
    fn reference(&self) -> Option<&[f64]> {
        None
    }
    /// Checks the controller against the system's sizes.
    fn validate(&self, _nx: usize, _nr: usize) -> Result<(), String> {
        Ok(())
    }
}

impl<F: FnMut(f64, &[f64], &mut [f64])> Controller for F {
    fn control(&mut self, t: f64, x: &[f64], r: &mut [f64]) {
        self(t, x, r)
    }
}

/// Constant inputs (open loop): `r = r₀`, `∂r/∂x = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantInput(pub Vec<f64>);

impl Controller for ConstantInput {
    fn control(&mut self, _t: f64, _x: &[f64], r: &mut [f64]) {
        r.copy_from_slice(&self.0);
    }
    fn jacobian_x(&mut self, _t: f64, _x: &[f64], out: &mut [f64]) -> bool {
        out.fill(0.0);
        true
    }
    fn validate(&self, _nx: usize, nr: usize) -> Result<(), String> {
        if self.0.len() == nr {
            Ok(())
        } else {
            Err(format!(
                "constant input has length {}, the system has {nr} inputs",
                self.0.len()
            ))
        }
    }
}

/// Linear state feedback `r = r_ref + K (x_ref − x)`, `∂r/∂x = −K`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearFeedback {
    /// Gain `K`, `nr × nx`, row-major.
    pub k: Vec<f64>,
    /// Reference state (e.g. the upright equilibrium).
    pub x_ref: Vec<f64>,
    /// Feed-forward input at the reference (zeros by default).
    pub r_ref: Vec<f64>,
}

impl LinearFeedback {
    /// `r = K (x_ref − x)` with `K` row-major `nr × nx`, `nx = x_ref.len()`.
    pub fn new(k: Vec<f64>, x_ref: Vec<f64>) -> Self {
        let nr = k.len().checked_div(x_ref.len()).unwrap_or(0);
        Self {
            k,
            x_ref,
            r_ref: vec![0.0; nr],
        }
    }
}

impl Controller for LinearFeedback {
    fn control(&mut self, _t: f64, x: &[f64], r: &mut [f64]) {
        let nx = self.x_ref.len();
        for (i, ri) in r.iter_mut().enumerate() {
            let row = &self.k[i * nx..(i + 1) * nx];
            let mut s = self.r_ref[i];
            for j in 0..nx {
                s += row[j] * (self.x_ref[j] - x[j]);
            }
            *ri = s;
        }
    }
    fn jacobian_x(&mut self, _t: f64, _x: &[f64], out: &mut [f64]) -> bool {
        for (o, k) in out.iter_mut().zip(&self.k) {
            *o = -k;
        }
        true
    }
    fn reference(&self) -> Option<&[f64]> {
        Some(&self.x_ref)
    }
    fn validate(&self, nx: usize, nr: usize) -> Result<(), String> {
        if self.x_ref.len() != nx || self.k.len() != nr * nx || self.r_ref.len() != nr {
            return Err(format!(
                "linear feedback sizes: K has {} entries, x_ref {}, r_ref {}; the system needs \
                 K {nr}×{nx}, x_ref {nx}, r_ref {nr}",
                self.k.len(),
                self.x_ref.len(),
                self.r_ref.len()
            ));
        }
        Ok(())
    }
}

/// A system, its parameters and a controller as an [`OdeRhs`]: `ẋ = M⁻¹F(x, c(t, x), t)`,
/// with the closed-loop Jacobian (see the module docs) and the divergence check.
pub struct ClosedLoop<'a, S: System + ?Sized, C: Controller> {
    sys: &'a S,
    p: &'a [f64],
    controller: C,
    r: Vec<f64>,
    analytic_jacobian: bool,
    // Jacobian work storage.
    m: Vec<f64>,
    piv: Vec<usize>,
    fx: Vec<f64>,
    fr: Vec<f64>,
    drdx: Vec<f64>,
    mv: Vec<f64>,
    xdot: Vec<f64>,
    col: Vec<f64>,
    // Divergence check.
    x_ref: Option<Vec<f64>>,
    limit: f64,
    accepted: usize,
    t_last: f64,
    x_last: Vec<f64>,
    diverged: Option<(f64, f64)>,
    // The latest non-finite controller output or right-hand side seen (at any stage, accepted
    // or not): its time, state and inputs, kept to report a fault where it happened.
    fault: Option<(f64, FaultSite)>,
    fault_x: Vec<f64>,
    fault_r: Vec<f64>,
}

/// Where [`ClosedLoop::rhs`] last saw a non-finite value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FaultSite {
    Input,
    Rhs,
}

impl<'a, S: System + ?Sized, C: Controller> ClosedLoop<'a, S, C> {
    /// The closed loop of `sys` with parameters `p` under `controller` (no divergence limit).
    pub fn new(sys: &'a S, p: &'a [f64], controller: C) -> Self {
        let (nx, nr) = (sys.nx(), sys.nr());
        Self {
            sys,
            p,
            controller,
            r: vec![0.0; nr],
            analytic_jacobian: true,
            m: vec![0.0; nx * nx],
            piv: vec![0; nx],
            fx: vec![0.0; nx * nx],
            fr: vec![0.0; nx * nr],
            drdx: vec![0.0; nr * nx],
            mv: vec![0.0; nx * nx],
            xdot: vec![0.0; nx],
            col: vec![0.0; nx],
            x_ref: None,
            limit: f64::INFINITY,
            accepted: 0,
            t_last: f64::NAN,
            x_last: vec![f64::NAN; nx],
            diverged: None,
            fault: None,
            fault_x: vec![0.0; nx],
            fault_r: vec![0.0; nr],
        }
    }

    /// Stops integration when `‖x − x_ref‖₂` (or `‖x‖₂`) exceeds `limit` or is not finite.
    pub fn with_divergence_limit(mut self, limit: f64, x_ref: Option<Vec<f64>>) -> Self {
        self.limit = limit;
        self.x_ref = x_ref;
        self
    }

    /// Whether [`OdeRhs::jacobian`] uses the model's Jacobians (`true`, the default, effective
    /// only if the controller provides `∂r/∂x`) or reports none (finite differences).
    pub fn with_analytic_jacobian(mut self, on: bool) -> Self {
        self.analytic_jacobian = on;
        self
    }

    /// The inputs at `(t, x)`, as the controller computes them.
    pub fn inputs(&mut self, t: f64, x: &[f64]) -> &[f64] {
        self.controller.control(t, x, &mut self.r);
        &self.r
    }

    /// The error for a non-finite integration: the fault where it was seen (a non-finite
    /// controller output, a singular or indefinite mass matrix, a non-finite right-hand side),
    /// with its time and state; otherwise the integrator's error with the last accepted state.
    fn diagnose(&self, source: OdeError) -> SimError {
        if let Some((t, site)) = self.fault {
            let state = self.fault_x.clone();
            let r = self.fault_r.clone();
            let fault = match site {
                FaultSite::Input => Fault::NonFiniteInput { r },
                FaultSite::Rhs => match fault::first_non_finite(&state) {
                    Some((index, value)) => Fault::NonFiniteState { index, value },
                    None => match fault::mass_matrix_problem(self.sys, &state, self.p) {
                        Some(reason) => Fault::MassMatrix { reason },
                        None => Fault::NonFiniteRhs { r },
                    },
                },
            };
            return SimError::Fault { t, state, fault };
        }
        SimError::Integration {
            source,
            steps: self.accepted,
            t_last: self.t_last,
            state: self.x_last.clone(),
        }
    }

    /// Deviation norm used by the divergence check.
    fn deviation(&self, x: &[f64]) -> f64 {
        match &self.x_ref {
            Some(r) => x
                .iter()
                .zip(r)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt(),
            None => x.iter().map(|a| a * a).sum::<f64>().sqrt(),
        }
    }
}

impl<S: System + ?Sized, C: Controller> OdeRhs for ClosedLoop<'_, S, C> {
    fn dim(&self) -> usize {
        self.sys.nx()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.controller.control(t, x, &mut self.r);
        self.sys.rhs(t, x, &self.r, self.p, dx);
        // O(nx) checks, no allocation: remember where values stopped being finite (at a
        // finite state: a non-finite stage state is a consequence, not a cause).
        let site = if !ode::all_finite(x) {
            None
        } else if !ode::all_finite(&self.r) {
            Some(FaultSite::Input)
        } else if !ode::all_finite(dx) {
            Some(FaultSite::Rhs)
        } else {
            None
        };
        if let Some(site) = site
            && x.len() == self.fault_x.len()
        {
            self.fault = Some((t, site));
            self.fault_x.copy_from_slice(x);
            self.fault_r.copy_from_slice(&self.r);
        }
    }

    fn jacobian(&mut self, t: f64, x: &[f64], jac: &mut [f64]) -> bool {
        if !self.analytic_jacobian || !self.controller.jacobian_x(t, x, &mut self.drdx) {
            return false;
        }
        let (nx, nr) = (self.sys.nx(), self.sys.nr());
        let (sys, p) = (self.sys, self.p);
        self.controller.control(t, x, &mut self.r);
        sys.rhs(t, x, &self.r, p, &mut self.xdot);
        sys.forcing_full_jacobian_x(x, &self.r, t, p, &mut self.fx);
        sys.forcing_full_jacobian_r(x, &self.r, t, p, &mut self.fr);
        sys.mass_matrix_full_times_jacobian_x(x, &self.xdot, p, &mut self.mv);
        sys.mass_matrix_full(x, p, &mut self.m);
        // G = ∂F/∂x + ∂F/∂r·∂r/∂x − ∂(M v)/∂x, stored in jac.
        for i in 0..nx {
            for j in 0..nx {
                let mut g = self.fx[i * nx + j] - self.mv[i * nx + j];
                for k in 0..nr {
                    g += self.fr[i * nr + k] * self.drdx[k * nx + j];
                }
                jac[i * nx + j] = g;
            }
        }
        if !lu::factor(&mut self.m, nx, &mut self.piv) {
            return false;
        }
        // J = M⁻¹ G, column by column.
        for j in 0..nx {
            for i in 0..nx {
                self.col[i] = jac[i * nx + j];
            }
            lu::solve(&self.m, nx, &self.piv, &mut self.col);
            for i in 0..nx {
                jac[i * nx + j] = self.col[i];
            }
        }
        true
    }

    fn accept_step(&mut self, t: f64, x: &[f64]) -> bool {
        let dev = self.deviation(x);
        if dev.is_nan() || dev > self.limit {
            self.diverged = Some((t, dev));
            return false;
        }
        self.accepted += 1;
        self.t_last = t;
        if x.len() == self.x_last.len() {
            self.x_last.copy_from_slice(x);
        }
        true
    }
}

/// Why a simulation stopped.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// The state left the allowed region around the reference (or became non-finite).
    #[error(
        "simulation diverged at t = {t} s on step {step}: |x - x_ref| = {deviation:e} exceeds \
         the limit {limit:e} (|x| = {state_norm:e})"
    )]
    Diverged {
        /// Time of the first state past the limit.
        t: f64,
        /// `‖x − x_ref‖₂` (or `‖x‖₂`) there.
        deviation: f64,
        /// `‖x‖₂` there.
        state_norm: f64,
        /// The accepted step that produced it (1-based).
        step: usize,
        /// The limit.
        limit: f64,
    },
    /// The integrator failed (step limit, step-size underflow, non-finite values it could
    /// not attribute, …).
    #[error(
        "integration failed after {steps} accepted steps (last accepted t = {t_last}): {source}"
    )]
    Integration {
        /// The integrator's error.
        #[source]
        source: OdeError,
        /// Accepted steps before the failure.
        steps: usize,
        /// Time of the last accepted step (t0 if none).
        t_last: f64,
        /// The state at `t_last` (x0 if no step was accepted).
        state: Vec<f64>,
    },
    /// A numerical fault at a known time and state: non-finite parameters, state, controller
    /// output or right-hand side, or a mass matrix that is singular or not positive definite
    /// (e.g. zero or negative masses passed at run time). The simulation stops instead of
    /// writing NaN or meaningless values.
    #[error("numerical fault at t = {t} s: {fault} (state x = {state:?})")]
    Fault {
        /// Time of the fault.
        t: f64,
        /// The state where it happened.
        state: Vec<f64>,
        /// What went wrong.
        fault: Fault,
    },
    /// Inconsistent sizes or settings.
    #[error("invalid simulation setup: {0}")]
    InvalidInput(String),
}

/// The kinds of [`SimError::Fault`].
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Fault {
    /// A parameter is NaN or infinite.
    #[error("parameter {name} = {value} (p[{index}]) is not finite")]
    NonFiniteParameter {
        /// Its index in `p`.
        index: usize,
        /// Its name.
        name: String,
        /// Its value.
        value: f64,
    },
    /// The state is NaN or infinite.
    #[error("the state is not finite (x[{index}] = {value})")]
    NonFiniteState {
        /// The first non-finite entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The controller returned NaN or infinite inputs.
    #[error("the controller output r = {r:?} is not finite")]
    NonFiniteInput {
        /// The inputs it returned.
        r: Vec<f64>,
    },
    /// `M` (the dynamic block of `M_full`) is singular or not positive definite.
    #[error("the mass matrix is {reason}")]
    MassMatrix {
        /// What the factorization found.
        reason: String,
    },
    /// The right-hand side `ẋ` is not finite although state, inputs and mass matrix are.
    #[error("the right-hand side is not finite (inputs r = {r:?})")]
    NonFiniteRhs {
        /// The inputs at that point.
        r: Vec<f64>,
    },
}

/// How to simulate: method, tolerances, output times, limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Integrator.
    pub method: Method,
    /// Relative tolerance (adaptive methods).
    pub rtol: f64,
    /// Absolute tolerance (adaptive methods).
    pub atol: f64,
    /// Start time; `None` means `t_eval[0]`.
    pub t0: Option<f64>,
    /// Output times (non-decreasing; the run ends at the last).
    pub t_eval: Vec<f64>,
    /// Step limit (accepted + rejected).
    pub max_steps: usize,
    /// Initial step (adaptive methods); `None` for automatic selection.
    pub h0: Option<f64>,
    /// Largest step (adaptive methods).
    pub h_max: f64,
    /// Largest allowed `‖x − x_ref‖₂` (or `‖x‖₂` without `x_ref`).
    pub divergence_limit: f64,
    /// Reference for the divergence check; `None` uses the controller's
    /// [`Controller::reference`] if it has one (as [`LinearFeedback`] does), else `‖x‖₂`.
    pub x_ref: Option<Vec<f64>>,
    /// Use the model's Jacobians for Radau5 when the controller knows `∂r/∂x` (default `true`);
    /// `false` forces finite differences.
    pub analytic_jacobian: bool,
}

impl Simulation {
    /// Dopri5 at rtol = 1e-8, atol = 1e-10, outputs at `t_eval`, divergence limit 1e6.
    pub fn new(t_eval: Vec<f64>) -> Self {
        Self {
            method: Method::Dopri5,
            rtol: 1e-8,
            atol: 1e-10,
            t0: None,
            t_eval,
            max_steps: 1_000_000,
            h0: None,
            h_max: f64::INFINITY,
            divergence_limit: 1e6,
            x_ref: None,
            analytic_jacobian: true,
        }
    }

    /// Outputs at `points` evenly spaced times in `[t0, t_end]` (both included).
    pub fn linspace(t0: f64, t_end: f64, points: usize) -> Self {
        let t_eval = match points {
            0 => vec![],
            1 => vec![t_end],
            _ => (0..points)
                .map(|k| t0 + (t_end - t0) * k as f64 / (points - 1) as f64)
                .collect(),
        };
        let mut s = Self::new(t_eval);
        s.t0 = Some(t0);
        s
    }

    /// Sets the integrator.
    pub fn method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }
    /// Sets both tolerances.
    pub fn tolerances(mut self, rtol: f64, atol: f64) -> Self {
        self.rtol = rtol;
        self.atol = atol;
        self
    }
    /// Sets the step limit.
    pub fn max_steps(mut self, n: usize) -> Self {
        self.max_steps = n;
        self
    }
    /// Sets the divergence limit and (optionally) the reference state.
    pub fn divergence(mut self, limit: f64, x_ref: Option<Vec<f64>>) -> Self {
        self.divergence_limit = limit;
        self.x_ref = x_ref;
        self
    }

    /// Integrator options for these settings.
    pub fn options(&self) -> Options {
        Options {
            rtol: self.rtol,
            atol: self.atol,
            h0: self.h0,
            h_max: self.h_max,
            max_steps: self.max_steps,
        }
    }

    /// Simulates `sys` with parameters `p` from `x0` under `controller`.
    ///
    /// Returns the trajectory at `t_eval` (names: coordinates then speeds) and the integrator's
    /// work counters.
    pub fn run<S: System + ?Sized, C: Controller>(
        &self,
        sys: &S,
        p: &[f64],
        x0: &[f64],
        controller: C,
    ) -> Result<(Trajectory, Stats), SimError> {
        let (nx, nr, np) = (sys.nx(), sys.nr(), sys.np());
        let bad = |s: String| Err(SimError::InvalidInput(s));
        if x0.len() != nx {
            return bad(format!(
                "x0 has length {}, the system's state {nx}",
                x0.len()
            ));
        }
        if p.len() != np {
            return bad(format!(
                "p has length {}, the system has {np} parameters",
                p.len()
            ));
        }
        if let Some(r) = &self.x_ref
            && r.len() != nx
        {
            return bad(format!("x_ref has length {}, the state {nx}", r.len()));
        }
        controller
            .validate(nx, nr)
            .map_err(SimError::InvalidInput)?;
        let t0 = match (self.t0, self.t_eval.first()) {
            (Some(t0), _) => t0,
            (None, Some(&t)) => t,
            (None, None) => return bad("t_eval is empty".into()),
        };
        // Faults at the start, each with t0 and x0: non-finite parameters or state, a mass
        // matrix that is singular or not positive definite there.
        let fault = |fault: Fault| {
            Err(SimError::Fault {
                t: t0,
                state: x0.to_vec(),
                fault,
            })
        };
        if let Some((index, value)) = fault::first_non_finite(p) {
            let name = sys
                .parameter_names()
                .get(index)
                .cloned()
                .unwrap_or_else(|| format!("p[{index}]"));
            return fault(Fault::NonFiniteParameter { index, name, value });
        }
        if let Some((index, value)) = fault::first_non_finite(x0) {
            return fault(Fault::NonFiniteState { index, value });
        }
        if let Some(reason) = fault::mass_matrix_problem(sys, x0, p) {
            return fault(Fault::MassMatrix { reason });
        }
        let x_ref = self
            .x_ref
            .clone()
            .or_else(|| controller.reference().map(<[f64]>::to_vec));
        let mut cl = ClosedLoop::new(sys, p, controller)
            .with_divergence_limit(self.divergence_limit, x_ref)
            .with_analytic_jacobian(self.analytic_jacobian);
        cl.t_last = t0;
        cl.x_last.copy_from_slice(x0);
        let result = ode::solve(self.method, &mut cl, t0, x0, &self.t_eval, &self.options());
        match result {
            Ok(sol) => {
                let mut names = sys.coordinate_names();
                names.extend(sys.speed_names());
                let traj = Trajectory {
                    names,
                    nq: sys.nq(),
                    x: sol.rows(),
                    t: sol.t,
                };
                Ok((traj, sol.stats))
            }
            Err(OdeError::Aborted {
                t,
                state_norm,
                step,
                ..
            }) => {
                let deviation = cl.diverged.map_or(f64::NAN, |d| d.1);
                Err(SimError::Diverged {
                    t,
                    deviation,
                    state_norm,
                    step,
                    limit: self.divergence_limit,
                })
            }
            Err(OdeError::InvalidInput(s)) => Err(SimError::InvalidInput(s)),
            Err(source @ OdeError::NonFinite { .. }) => Err(cl.diagnose(source)),
            Err(source) => Err(SimError::Integration {
                source,
                steps: cl.accepted,
                t_last: cl.t_last,
                state: cl.x_last.clone(),
            }),
        }
    }

    /// Open-loop simulation with constant inputs `r`.
    pub fn run_open_loop<S: System + ?Sized>(
        &self,
        sys: &S,
        p: &[f64],
        x0: &[f64],
        r: &[f64],
    ) -> Result<(Trajectory, Stats), SimError> {
        self.run(sys, p, x0, ConstantInput(r.to_vec()))
    }
}

/// Largest relative change of the total mechanical energy along a trajectory,
/// `max_k |E(x_k) − E(x_0)| / |E(x_0)|` (a diagnostic for conservative open-loop runs), or
/// `None` if the model does not provide [`System::total_energy`] or the trajectory is empty.
/// If `E(x_0) = 0` the absolute change is returned.
pub fn energy_drift<S: System + ?Sized>(sys: &S, p: &[f64], traj: &Trajectory) -> Option<f64> {
    let e0 = sys.total_energy(traj.x.first()?, p)?;
    let scale = if e0 == 0.0 { 1.0 } else { e0.abs() };
    let mut drift: f64 = 0.0;
    for x in &traj.x {
        let d = (sys.total_energy(x, p)? - e0).abs() / scale;
        if d.is_nan() {
            return Some(f64::NAN);
        }
        drift = drift.max(d);
    }
    Some(drift)
}
