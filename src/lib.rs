//! # pydy
//!
//! Facade of pydy-rs: re-exports [`pydy_codegen`] (derive and generate) and [`pydy_runtime`]
//! (simulate, linearize, control), and hosts the `pydy-gen` command-line tool.
#![forbid(unsafe_code)]

pub use pydy_codegen as codegen;
pub use pydy_runtime as runtime;
