//! The targets: what a compiled model is written as. [`build`] is the build-script API
//! (models → `$OUT_DIR/<name>.rs`), [`crate_writer`] a standalone crate, [`python`] a pyo3
//! extension crate, and [`write`] the write-if-changed they share.

pub(crate) mod build;
pub(crate) mod crate_writer;
pub(crate) mod python;
pub(crate) mod write;

pub use build::{Build, MODEL_FILES_SUPPORTED, from_model_file};
pub use crate_writer::{
    CrateOptions, MARKER, RuntimeDependency, is_generated_crate, write_crate,
    write_crate_from_equations,
};
pub use python::{PythonOptions, write_python_crate};
pub use write::write_if_changed;
