//! Why a [`Plant`](super::Plant) could not do what was asked.

use crate::analysis::AnalysisError;
use pydy_codegen::CodegenError;
use pydy_codegen::mechanics::MechanicsError;
use pydy_codegen::model::ModelError;
use pydy_runtime::constraints::ConstraintError;
use pydy_runtime::scenario::ScenarioError;
use pydy_runtime::sim::SimError;

/// A failure of a [`Plant`](super::Plant). [`PlantError::is_input`] tells a fault of the
/// model file (its values, weights or expressions: the user's to fix) from a failure of
/// the derivation or the numerics.
#[derive(Debug, thiserror::Error)]
pub enum PlantError {
    /// A value or expression of the model is refused (input).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The linear analysis failed (see [`AnalysisError`]).
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// Kane's method failed.
    #[error("cannot derive the equations of motion of {model}")]
    Derive {
        /// The model's name.
        model: String,
        /// What failed.
        source: MechanicsError,
    },
    /// The equations could not be compiled to IR.
    #[error("cannot compile the equations of motion of {model}")]
    Compile {
        /// The model's name.
        model: String,
        /// What failed.
        source: CodegenError,
    },
    /// The initial state cannot be made consistent with the constraints.
    #[error("the initial state of {model} is not consistent")]
    Start {
        /// The model's name.
        model: String,
        /// Newton's or the linear solve's failure.
        source: ConstraintError,
    },
    /// A controller was asked of a model without inputs (input).
    #[error("{model} has no inputs, so there is no controller to design (add an [inputs] section)")]
    NoInputs {
        /// The model's name.
        model: String,
    },
    /// `[controller] r` is not `nr × nr` (input).
    #[error("{model}: controller r must be {nr} × {nr}")]
    Weights {
        /// The model's name.
        model: String,
        /// The number of inputs.
        nr: usize,
    },
    /// The LQR design failed (not stabilizable, or not computable in binary64).
    #[error("LQR design for {model} failed")]
    Design {
        /// The model's name.
        model: String,
        /// What failed.
        source: ScenarioError,
    },
    /// The open-loop simulation failed.
    #[error("open-loop simulation of {model}")]
    OpenLoop {
        /// The model's name.
        model: String,
        /// What failed.
        source: SimError,
    },
    /// The closed-loop simulation failed.
    #[error("closed-loop simulation of {model}")]
    ClosedLoop {
        /// The model's name.
        model: String,
        /// What failed.
        source: SimError,
    },
}

impl PlantError {
    /// Is this a fault of what the user gave (the model file's values, weights or
    /// expressions), rather than of the derivation or the numerics?
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            PlantError::Model(_)
                | PlantError::Analysis(AnalysisError::Parameter(_))
                | PlantError::NoInputs { .. }
                | PlantError::Weights { .. }
        )
    }
}
