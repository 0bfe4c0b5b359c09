//! Errors of the mechanics layer.

use crate::expr::ExprError;

/// What can go wrong while building a system or applying Kane's method.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MechanicsError {
    /// An error of the symbolic core.
    #[error(transparent)]
    Expr(#[from] ExprError),
    /// A point's velocity in a frame is neither set nor derivable from a position.
    #[error("the velocity of point `{point}` in frame `{frame}` is not defined")]
    UndefinedVelocity {
        /// The point.
        point: String,
        /// The frame.
        frame: String,
    },
    /// Two frames with no orientation (or angular velocity) relating them.
    #[error("frames `{0}` and `{1}` are not {2} relative to each other")]
    UnrelatedFrames(String, String, &'static str),
    /// Two points with no position relating them.
    #[error("points `{0}` and `{1}` are not located relative to each other")]
    UnrelatedPoints(String, String),
    /// A kinematic differential equation is not linear in the coordinate rates.
    #[error("kinematic equation {index} is not linear in the coordinate rates q'")]
    KinematicsNotLinear {
        /// Equation index (file order).
        index: usize,
    },
    /// The kinematic equations cannot be solved for the coordinate rates.
    #[error(
        "the kinematic equations cannot be solved for the coordinate rates q' (k_q' is singular)"
    )]
    KinematicsSingular,
    /// A velocity-level constraint is not linear in the speeds. `index` counts the
    /// velocity-level constraints: the derivatives of the configuration constraints first.
    #[error("velocity constraint {index} is not linear in the speeds u")]
    ConstraintNotLinear {
        /// Constraint index.
        index: usize,
    },
    /// The velocity constraints cannot be solved for the dependent speeds.
    #[error(
        "the velocity constraints cannot be solved for the dependent speeds (their Jacobian with respect to them is singular)"
    )]
    ConstraintsSingular,
    /// The numbers of equations and unknowns do not match.
    #[error("{0}")]
    Count(String),
    /// A request the mechanics layer does not support (a real limitation).
    #[error("{0}")]
    Unsupported(String),
}
