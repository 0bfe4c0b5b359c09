//! # pydy-codegen
//!
//! The compiler half of pydy-rs: a hash-consed symbolic core ([`expr`]), a SymPy-style
//! mechanics layer with Kane's method (`mechanics`), the model files (`model`), the
//! straight-line IR (`ir`) and the Rust emitter (`emit`). See `ARCHITECTURE.md`.
//!
//! This crate is a build-dependency of anything that generates code, so it stays light:
//! no linear-algebra or plotting crates.
#![forbid(unsafe_code)]

pub mod expr;
pub mod fsutil;
pub mod mechanics;
pub mod model;
pub mod systems;
