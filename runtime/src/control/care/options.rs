//! Tuning knobs of the CARE solver.

/// Tuning knobs of [`super::care_with_options`]; `Default` is what [`super::care`] and
/// [`crate::lqr::lqr`] use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CareOptions {
    /// Maximum number of sign-function Newton iterations (default 100).
    pub max_sign_iterations: usize,
    /// Maximum number of Newton–Kleinman refinement steps (default 4; usually 1–2 are taken).
    pub max_newton_steps: usize,
    /// Largest acceptable relative residual (default 1e-8); above it the solve fails with
    /// [`super::CareError::Inaccurate`].
    pub max_relative_residual: f64,
    /// Scale `X = α X̃` to balance `G` and `Q` in the Hamiltonian (default true).
    pub scale: bool,
    /// Symplectic diagonal balancing of the Hamiltonian before the sign iteration (default
    /// true).
    pub balance: bool,
    /// Also run Newton–Kleinman in the balanced coordinates before the final refinement
    /// (default false: it costs ~2 Lyapunov solves and did not improve any test case).
    pub refine_balanced: bool,
    /// If the `f64` route ends with a relative residual above this (default 1e-12, the
    /// project's accuracy target), retry with the double-double sign function.
    pub escalate_above: f64,
    /// Largest `n` for which the double-double route is tried (default 64; it costs about
    /// 20× the `f64` sign iteration).
    pub double_double_max_n: usize,
}

impl Default for CareOptions {
    fn default() -> Self {
        CareOptions {
            max_sign_iterations: 100,
            max_newton_steps: 4,
            max_relative_residual: 1e-8,
            scale: true,
            balance: true,
            refine_balanced: false,
            escalate_above: 1e-12,
            double_double_max_n: 64,
        }
    }
}
