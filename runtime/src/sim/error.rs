//! Why a simulation stopped.

use thiserror::Error;

use crate::fault::Fault;
use crate::ode::OdeError;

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
