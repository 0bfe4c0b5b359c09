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

mod closed_loop;
mod controller;
mod error;
pub mod events;

/// The kinds of [`SimError::Fault`] (defined in [`crate::fault`], re-exported here).
pub use crate::fault::Fault;
pub use closed_loop::ClosedLoop;
pub use controller::{ConstantInput, Controller, LinearFeedback};
pub use error::SimError;
pub use events::{Direction, Event, EventHit, Events};

use crate::fault;
use crate::ode::{self, Method, Options, Stats};
use crate::{System, Trajectory};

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
    /// Project onto the constraint manifold after every accepted step and at every output
    /// (default `true`; only constrained systems are affected). The residuals before and
    /// after are in [`Stats::projection`].
    pub project: bool,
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
            project: true,
        }
    }

    /// Turn constraint projection on or off (see [`Simulation::project`]).
    pub fn projection(mut self, on: bool) -> Self {
        self.project = on;
        self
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
        self.run_inner(sys, p, x0, controller, None)
            .map(|(traj, stats, _)| (traj, stats))
    }

    /// [`Simulation::run`] with `events` located along the run ([`events`]): the crossings
    /// found, in time order; a terminal one ends the trajectory at its time (its last row).
    pub fn run_with_events<S: System + ?Sized, C: Controller>(
        &self,
        sys: &S,
        p: &[f64],
        x0: &[f64],
        controller: C,
        events: Events<'_>,
    ) -> Result<(Trajectory, Stats, Vec<EventHit>), SimError> {
        self.run_inner(sys, p, x0, controller, Some(events))
    }

    fn run_inner<S: System + ?Sized, C: Controller>(
        &self,
        sys: &S,
        p: &[f64],
        x0: &[f64],
        controller: C,
        events: Option<Events<'_>>,
    ) -> Result<(Trajectory, Stats, Vec<EventHit>), SimError> {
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
            .with_analytic_jacobian(self.analytic_jacobian)
            .with_projection(self.project);
        if let Some(ev) = events {
            cl = cl.with_events(ev);
        }
        cl.start_at(t0, x0);
        let mut sol = ode::solve(self.method, &mut cl, t0, x0, &self.t_eval, &self.options())
            .map_err(|e| cl.failure(e))?;
        let mut names = sys.coordinate_names();
        names.extend(sys.speed_names());
        let mut rows = sol.rows();
        if cl.projects() {
            // The output points are interpolated between accepted (projected) states: project
            // them as well, so that every reported state is consistent.
            for (row, &t) in rows.iter_mut().zip(&sol.t) {
                cl.project_state(t, row);
            }
        }
        let mut hits = cl.take_events().map_or(vec![], |mut e| e.take_hits());
        if cl.projects() {
            for h in &mut hits {
                cl.project_state(h.t, &mut h.state);
            }
            sol.stats.projection = Some(cl.projection);
        }
        let traj = Trajectory {
            names,
            nq: sys.nq(),
            x: rows,
            t: sol.t,
        };
        Ok((traj, sol.stats, hits))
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
