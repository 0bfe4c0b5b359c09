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
}
