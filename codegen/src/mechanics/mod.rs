//! A SymPy-style mechanics layer: reference frames, vectors, points, particles, rigid bodies,
//! loads and Kane's method (Kane & Levinson, *Dynamics: Theory and Applications*, 1985).
//!
//! The names follow `sympy.physics.mechanics`, so that its users feel at home.

mod eom;

pub use eom::EquationsOfMotion;

mod error;
pub use error::MechanicsError;
