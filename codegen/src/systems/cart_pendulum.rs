//! The seed problem: an n-link pendulum on a sliding cart (PyDy's example), built exactly as
//! the SymPy script does it, with SymPy's names.

use crate::expr::Context;
use crate::mechanics::{EquationsOfMotion, MechanicsError};

/// Largest `n` accepted by [`cart_pendulum`] unless the caller raises it.
pub const MAX_LINKS: usize = 1000;

/// The seed's parameter values in the seed's order `[g, m0, l0, m1, l1, …, l(n-1), mn]`:
/// `g = 9.81`, every mass `0.01/n`, every length `1/n`.
pub fn seed_parameters(n: usize) -> Vec<f64> {
    let mut p = vec![9.81, 0.01 / n as f64];
    for _ in 0..n {
        p.push(1.0 / n as f64);
        p.push(0.01 / n as f64);
    }
    p
}

/// Derive the equations of motion of the `n`-link cart pendulum with Kane's method.
pub fn cart_pendulum(ctx: &mut Context, n: usize) -> Result<EquationsOfMotion, MechanicsError> {
    let _ = ctx;
    Err(MechanicsError::Unsupported(format!(
        "cart_pendulum({n}) not implemented yet"
    )))
}
