//! Integrator tests: problems with known solutions (orders of convergence, dense output), the
//! standard test problems of Hairer, Nørsett & Wanner with published reference solutions, error
//! handling, and a cross-check against an independent crate (`differential-equations`).

// Published constants (periods, initial values, references) are kept to all quoted digits.
#![allow(clippy::excessive_precision)]

mod cross_check;
mod errors;
mod known;
mod problems;
mod reference;
