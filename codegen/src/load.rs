//! The default model loader: [`Model::from_file`] and [`Model::from_str`] read general model
//! files and every `[system]` shorthand of [`crate::systems`]. It sits above both the model
//! layer (which knows no shorthand by name) and the systems (which build general documents
//! with it), so neither imports the other's reader.

use crate::model::{Limits, Model, ModelError};
use crate::systems::SHORTHANDS;
use std::path::Path;

impl Model {
    /// Read and validate a model file with the default [`Limits`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Model, ModelError> {
        Model::from_file_with(path, &Limits::default())
    }

    /// Read and validate a model file (general, or a shorthand of [`crate::systems`]).
    pub fn from_file_with(path: impl AsRef<Path>, limits: &Limits) -> Result<Model, ModelError> {
        Model::read_file(path.as_ref(), limits, SHORTHANDS)
    }

    /// Parse and validate model text with the default [`Limits`]; `path` names the file in
    /// messages.
    pub fn from_str(text: &str, path: &str) -> Result<Model, ModelError> {
        Model::from_str_with(text, path, &Limits::default())
    }

    /// Parse and validate model text (general, or a shorthand of [`crate::systems`]); `path`
    /// names the file in messages.
    pub fn from_str_with(text: &str, path: &str, limits: &Limits) -> Result<Model, ModelError> {
        Model::read_str(text, path, limits, SHORTHANDS)
    }
}
