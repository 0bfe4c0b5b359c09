//! # pydy-runtime
//!
//! The thin runtime that turns generated equations of motion into results: the [`System`]
//! trait that generated modules implement, ODE integrators (`ode`), linearization,
//! controllability, LQR (`lqr`), simulation scenarios (`sim`) and visualization (`viz`).
#![forbid(unsafe_code)]

pub mod constraints;
pub mod control;
pub mod fault;
pub mod linearize;
pub mod ode;
pub mod reduced_lqr;
pub mod scenario;
pub mod sim;
pub mod sweep;
pub mod system;
pub mod trajectory;
pub mod viz;

pub use control::{care, ctrb, eig, lqr, lyapunov};
pub use system::System;
pub use trajectory::Trajectory;
