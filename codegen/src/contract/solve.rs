//! How `rhs` solves, and the measured sizes from which each way is chosen.

use super::*;

/// How `rhs` solves `M_full ẋ = F_full`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RhsSolve {
    /// A square-root-free Cholesky (`L D Lᵀ`) written into the program ([`crate::ir::ldlt`]),
    /// by blocks when `M_full` is block diagonal: `M_full` symmetric positive definite.
    #[default]
    Ldlt,
    /// `mass_matrix_full` and `forcing_full`, then an LU factorization with partial
    /// (row) pivoting ([`crate::ir::lu`]): any nonsingular `M_full`, e.g. a constrained
    /// model's, whose velocity-constraint rows make it unsymmetric.
    Lu,
    /// `forcing_full` and `mass_matrix`, then `L D Lᵀ` of `M` by a loop
    /// ([`crate::ir::ldlt_kernel`]): `M_full = diag(I, M)` with a symmetric positive definite
    /// `M` of at least [`LDLT_KERNEL_MIN_SPEEDS`] speeds, where the written-out
    /// factorization would be most of the generated code.
    LdltKernel,
    /// No mass matrix: `u̇` by the articulated-body algorithm, expanded per body into
    /// straight-line code ([`crate::mechanics::EquationsOfMotion::order_n`]): a kinematic
    /// tree whose speeds are joint rates, unconstrained, with at least
    /// [`ORDER_N_MIN_SPEEDS`] speeds.
    OrderN,
}

/// From this many speeds on, `rhs` of a model with `M_full = diag(I, M)` factors `M` by the
/// loop of [`RhsSolve::LdltKernel`] instead of writing the factorization out
/// ([`RhsSolve::Ldlt`]). Measured on the seed (README, "The rhs solve"): `rhs` by the
/// written-out form is 2× faster at 11 speeds, 6 % faster at 31, and 25 % slower at 51,
/// where the loop also halves the crate's build time.
pub const LDLT_KERNEL_MIN_SPEEDS: usize = 31;

/// From this many speeds on, a model with an order-n `u̇` (a kinematic tree whose speeds
/// are joint rates) gets the order-n `rhs` ([`RhsSolve::OrderN`]); below, the dense path.
/// Measured on the seed (`benches/order_n/run.sh`, criterion medians, docs/benchmarks.md
/// "Order-n"): the order-n `rhs` is 15–27 % slower at 6 speeds (n = 5: 226 against 197 ns
/// on a quiet machine), 28 % slower at 9, equal to 6 % slower at 11 (455 against 458 ns;
/// 435 against 409 ns), and faster from 13 speeds on (504 against 591 ns at 13, 713
/// against 1 055 ns at 16, 2.4× at 21, 7.9× at 51). So the dense path up to 10 links.
pub const ORDER_N_MIN_SPEEDS: usize = 12;

/// From this many speeds on, `mass_matrix_full` and `forcing_full` call `mass_matrix` and
/// `forcing` for the blocks that are those outputs node for node ([`FnKind::embeddable`]),
/// instead of repeating their programs. At 100 links the repeats were a sixth of the
/// crate's code and of its build time; below this size a model's crate builds in seconds
/// either way, and a straight-line `M_full` saves the call and the copy.
pub const EMBED_MIN_SPEEDS: usize = 31;

impl RhsSolve {
    /// The matrix a numeric solve factors (with `forcing_full` as the right-hand side, whose
    /// last rows it solves for when the matrix is `mass_matrix`); `None` when the solve is
    /// part of `rhs`'s own program.
    pub fn matrix(self) -> Option<FnKind> {
        match self {
            RhsSolve::Ldlt | RhsSolve::OrderN => None,
            RhsSolve::Lu => Some(FnKind::MassMatrixFull),
            RhsSolve::LdltKernel => Some(FnKind::MassMatrix),
        }
    }

    /// The name `pydy-gen stats` shows.
    pub fn name(self) -> &'static str {
        match self {
            RhsSolve::Ldlt => "dense, LDLT written out",
            RhsSolve::Lu => "dense, LU with partial pivoting",
            RhsSolve::LdltKernel => "dense, LDLT loop",
            RhsSolve::OrderN => "order-n (articulated-body algorithm)",
        }
    }

    /// The sentence the `rhs` doc adds.
    pub fn doc(self) -> &'static str {
        match self {
            RhsSolve::Ldlt => {
                "The solve is a square-root-free Cholesky (`L D Lᵀ`) factorization written out in the code (no allocation, no loops); `M_full` must be positive definite (positive masses and lengths)."
            }
            RhsSolve::Lu => {
                "The solve is an LU factorization with partial pivoting (no allocation); a singular `M_full` (a zero pivot column) gives NaN in every entry instead of dividing by zero."
            }
            RhsSolve::OrderN => {
                "The system is a kinematic tree whose speeds are joint rates: `u̇` is computed in `O(n)` by the articulated-body algorithm (Featherstone 2008, ch. 7) on Kane's per-body quantities, unrolled into straight-line code (no mass matrix, no allocation, no loops); it equals `M⁻¹ f`."
            }
            RhsSolve::LdltKernel => {
                "`M_full = diag(I, M)`: the first `NQ` entries are those of `forcing_full`, the last `NU` solve `M u̇ = f` by a square-root-free Cholesky (`L D Lᵀ`) loop over `mass_matrix` (no allocation); a pivot that is not positive (an `M` that is not positive definite) gives NaN in every entry."
            }
        }
    }
}
