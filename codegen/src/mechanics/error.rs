//! Errors of the mechanics layer.

use crate::expr::ExprError;

/// What can go wrong while building a system or applying Kane's method.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MechanicsError {
    /// An error of the symbolic core.
    #[error(transparent)]
    Expr(#[from] ExprError),
    /// A request the mechanics layer does not support.
    #[error("{0}")]
    Unsupported(String),
}
