//! # pydy-codegen
//!
//! The compiler half of pydy-rs: a hash-consed symbolic core ([`expr`]), a SymPy-style
//! mechanics layer with Kane's method (`mechanics`), the model files (`model`), the
//! derived outputs ([`outputs`]), the straight-line IR ([`ir`]) and the Rust emitter
//! ([`mod@emit`]). See `ARCHITECTURE.md`.
//!
//! This crate is a build-dependency of anything that generates code, so it stays light:
//! no linear-algebra or plotting crates.
#![forbid(unsafe_code)]

pub mod build;
pub mod compile;
pub mod contract;
pub mod crate_writer;
pub mod emit;
pub mod error;
pub mod expr;
pub mod ident;
pub mod ir;
pub mod load;
pub mod mechanics;
pub mod model;
pub mod outputs;
mod par;
pub mod python;
pub mod subset;
pub mod sympy_dag;
pub mod systems;
pub mod write;

pub use build::{Build, from_model_file};
pub use compile::{
    CompiledModel, FnKind, RhsChoice, compile, compile_observed, compile_only,
    compile_only_choosing, compile_subset, compile_subset_choosing,
};
pub use crate_writer::{CrateOptions, RuntimeDependency, write_crate, write_crate_from_equations};
pub use emit::{EmitOptions, RuntimeImpl, Target, emit};
pub use error::CodegenError;
/// Atomic writes (temporary sibling, fsync, rename), shared with pydy-runtime: the
/// `pydy-fsutil` crate.
pub use pydy_fsutil as fsutil;
pub use python::{PythonOptions, write_python_crate};
