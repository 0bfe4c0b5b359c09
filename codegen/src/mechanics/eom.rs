//! The result of Kane's method, ready for code generation.

use crate::expr::{ExprId, Matrix};

/// Equations of motion `M(q, t) u̇ = f(q, u, r, t)` with the kinematic differential equations
/// `q̇ = u` folded into the full forms over the state `x = [q; u]`:
///
/// ```text
///     M_full(x) ẋ = F_full(x, r, t),   M_full = [[I, 0], [0, M]],   F_full = [u; f]
/// ```
/// (the general case with `q̇ = k(q, u)` puts that kinematic mass matrix in the upper block).
#[derive(Clone, Debug)]
pub struct EquationsOfMotion {
    /// The model name (a Rust identifier).
    pub name: String,
    /// Generalized coordinates `q` (dynamic symbols).
    pub q: Vec<ExprId>,
    /// Generalized speeds `u` (dynamic symbols).
    pub u: Vec<ExprId>,
    /// Inputs `r` (specified dynamic symbols, e.g. the cart force `f`).
    pub r: Vec<ExprId>,
    /// Parameters `p` (constant symbols), in the model's order.
    pub params: Vec<ExprId>,
    /// Default numeric values of the parameters.
    pub default_params: Vec<f64>,
    /// Generalized active forces `Fr` (column, length `nu`).
    pub fr: Matrix,
    /// Generalized inertia forces `Fr*` (column, length `nu`).
    pub frstar: Matrix,
    /// Mass matrix `M` (`nu × nu`).
    pub mass_matrix: Matrix,
    /// Forcing `f` (column, length `nu`).
    pub forcing: Matrix,
    /// `M_full` (`nx × nx`).
    pub mass_matrix_full: Matrix,
    /// `F_full` (column, length `nx`).
    pub forcing_full: Matrix,
    /// Kinetic energy `T` and potential energy `V`, if known (for diagnostics).
    pub energy: Option<(ExprId, ExprId)>,
    /// Constraints, if the model has dependent coordinates or speeds.
    pub constraints: Constraints,
    /// Named points whose positions the generated code reports (`point_positions`): each
    /// name with the components, in the inertial frame, of its position from the model's
    /// origin (or from the common root point of the drawn points), functions of `q` and `p`.
    pub points: Vec<(String, [ExprId; 3])>,
    /// Named frames whose orientations the generated code reports (`frame_orientations`):
    /// each name with `ᴺR_F` row-major (`[v]_N = ᴺR_F [v]_F`), functions of `q` and `p`.
    pub frames: Vec<(String, [ExprId; 9])>,
    /// Named scalar outputs (`outputs(x, r, t, p)`): functions of `q`, `u`, `r`, `t`, `p`
    /// and the accelerations `u̇` (the speeds' first derivatives, which the generated code
    /// takes from the solved dynamics); no coordinate rates (substitute `q̇(q, u)`). The
    /// energies are appended by code generation when [`EquationsOfMotion::energy`] is known.
    pub outputs: Vec<(String, ExprId)>,
    /// `u̇(q, u, r, t)` by the articulated-body algorithm (column, length `nu`), when the
    /// model is a kinematic tree whose speeds are joint rates and has no constraints:
    /// equal to `M⁻¹ f`, in `O(n)` operations. `None`: only the dense path.
    pub order_n: Option<Matrix>,
}

/// The constraints of a model with dependent coordinates and speeds (docs/model-format.md): the
/// last `n_dependent_q` entries of `q` and the last `n_dependent_u` entries of `u` are
/// dependent. Empty for unconstrained models.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Constraints {
    /// Number of dependent coordinates (the last entries of `q`).
    pub n_dependent_q: usize,
    /// Number of dependent speeds (the last entries of `u`).
    pub n_dependent_u: usize,
    /// `f_c(q) = 0`, one per dependent coordinate (column).
    pub configuration: Vec<ExprId>,
    /// The velocity-level constraints `f_v(q, u, t) = 0`, linear in `u`, one per dependent
    /// speed: the time derivatives of the configuration constraints, then the nonholonomic
    /// ones, in file order (column).
    pub velocity: Vec<ExprId>,
}

impl Constraints {
    /// Does the model have no constraints at all?
    pub fn is_empty(&self) -> bool {
        self.n_dependent_q == 0 && self.n_dependent_u == 0
    }
}
