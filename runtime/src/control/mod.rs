//! Linear control design on `ẋ = A x + B u`: controllability ([`ctrb`]), the continuous
//! algebraic Riccati equation ([`care`]), LQR ([`lqr`]) and the dense linear algebra they
//! share: eigenvalues and real Schur forms ([`eig`]), Bartels–Stewart Lyapunov solves
//! ([`lyapunov`]) and double-double arithmetic for the sign function (`dd`).
//!
//! Dependencies point one way: `lqr → care → {lyapunov, eig, dd}`, `ctrb → eig`,
//! `lyapunov → eig`. The crate root re-exports each module (`pydy_runtime::lqr`, …).

pub mod care;
pub mod ctrb;
mod dd;
pub mod eig;
pub mod lqr;
pub mod lyapunov;
