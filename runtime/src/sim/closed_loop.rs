//! The closed loop `ẋ = M⁻¹ F(x, c(t, x), t)` as an [`OdeRhs`], with its exact Jacobian, the
//! divergence check and the bookkeeping that locates numerical faults (see the parent
//! module's documentation for the formulas).

use super::controller::Controller;
use super::error::SimError;
use super::events::Events;
use crate::System;
use crate::fault::{self, Fault};
use crate::ode::{self, OdeError, OdeRhs, lu};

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
    // Constraint projection (constrained systems only).
    project: bool,
    pub(super) projection: crate::ode::Projection,
    // Events located on every accepted step's interpolant (see `super::events`).
    events: Option<Events<'a>>,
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
            project: sys.n_dependent_q() + sys.n_dependent_u() > 0,
            projection: crate::ode::Projection::default(),
            events: None,
        }
    }

    /// Locate `events` on every accepted step (and stop at a terminal one); the detector
    /// starts at the state given to `ClosedLoop::start_at`.
    pub fn with_events(mut self, events: Events<'a>) -> Self {
        self.events = Some(events);
        self
    }

    /// The event detector, with the crossings found so far.
    pub fn take_events(&mut self) -> Option<Events<'a>> {
        self.events.take()
    }

    /// Project onto the constraint manifold after every accepted step (the default for
    /// constrained systems; see [`crate::constraints`]).
    pub fn with_projection(mut self, on: bool) -> Self {
        self.project = on && self.sys.n_dependent_q() + self.sys.n_dependent_u() > 0;
        self
    }

    /// Is projection on?
    pub fn projects(&self) -> bool {
        self.project
    }

    /// Make `x` consistent with the constraints (dependent coordinates by Newton from their
    /// current values, dependent speeds by a linear solve), recording the residuals before
    /// and after. This allocates (a few vectors of the constraint sizes): constrained runs
    /// pay it once per accepted step.
    pub(super) fn project_state(&mut self, t: f64, x: &mut [f64]) -> bool {
        self.controller.control(t, x, &mut self.r);
        let opts = crate::constraints::Consistency::default();
        let rec = &mut self.projection;
        rec.count += 1;
        match crate::constraints::make_consistent(self.sys, x, &self.r, t, self.p, &opts) {
            Ok(res) => {
                rec.max_before[0] = rec.max_before[0].max(res.configuration.0);
                rec.max_before[1] = rec.max_before[1].max(res.velocity.0);
                rec.max_after[0] = rec.max_after[0].max(res.configuration.1);
                rec.max_after[1] = rec.max_after[1].max(res.velocity.1);
                true
            }
            Err(_) => {
                rec.failures += 1;
                false
            }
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

    /// Starts the bookkeeping of accepted steps at `(t0, x0)`, so a failure before the first
    /// accepted step reports the initial point.
    pub(super) fn start_at(&mut self, t0: f64, x0: &[f64]) {
        self.t_last = t0;
        if x0.len() == self.x_last.len() {
            self.x_last.copy_from_slice(x0);
        }
        if let Some(ev) = &mut self.events {
            self.controller.control(t0, x0, &mut self.r);
            ev.start(t0, x0, &self.r, self.p);
        }
    }

    /// The simulation error for an integrator's error: [`SimError::Diverged`] when the
    /// divergence check stopped it, the located fault for a non-finite integration (see
    /// `diagnose`), else [`SimError::Integration`] with the last accepted state.
    pub(super) fn failure(&self, error: OdeError) -> SimError {
        match error {
            OdeError::Aborted {
                t,
                state_norm,
                step,
                ..
            } => SimError::Diverged {
                t,
                deviation: self.diverged.map_or(f64::NAN, |d| d.1),
                state_norm,
                step,
                limit: self.limit,
            },
            OdeError::InvalidInput(s) => SimError::InvalidInput(s),
            source @ OdeError::NonFinite { .. } => self.diagnose(source),
            source => self.integration_error(source),
        }
    }

    fn integration_error(&self, source: OdeError) -> SimError {
        SimError::Integration {
            source,
            steps: self.accepted,
            t_last: self.t_last,
            state: self.x_last.clone(),
        }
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
                    None => match (
                        fault::kinematics_problem(self.sys, &state, &r, t, self.p),
                        fault::mass_matrix_problem(self.sys, &state, self.p),
                    ) {
                        (Some(reason), _) => Fault::Kinematics { reason },
                        (None, Some(reason)) => Fault::MassMatrix { reason },
                        (None, None) => Fault::NonFiniteRhs { r },
                    },
                },
            };
            return SimError::Fault { t, state, fault };
        }
        self.integration_error(source)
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

    fn project(&mut self, t: f64, x: &mut [f64]) -> bool {
        self.project && self.project_state(t, x)
    }

    fn wants_dense(&self) -> bool {
        self.events.as_ref().is_some_and(|e| !e.is_empty())
    }

    fn dense_step(&mut self, step: &dyn ode::DenseStep) -> Option<f64> {
        let events = self.events.as_mut()?;
        let controller = &mut self.controller;
        events.step(step, &mut |t, x, r| controller.control(t, x, r), self.p)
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
