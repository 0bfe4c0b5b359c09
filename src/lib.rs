//! # pydy
//!
//! Facade of pydy-rs: re-exports [`pydy_codegen`] (derive and generate) and [`pydy_runtime`]
//! (simulate, linearize, control), and hosts the `pydy-gen` command-line tool.
#![forbid(unsafe_code)]

mod interpreted;

pub use interpreted::InterpretedModel;
pub use pydy_codegen as codegen;
pub use pydy_runtime as runtime;

/// Models generated at build time by `build.rs` with [`pydy_codegen::Build`]: each module is
/// the generated-code contract of DESIGN.md (constants, `mass_matrix` … `rhs`,
/// `total_energy`) plus a unit struct implementing [`pydy_runtime::System`]. Bundled: the
/// seed's n-link cart pendulums `cart_pendulum_1` … `cart_pendulum_8`, `cart_pendulum_10`,
/// `cart_pendulum_20`, and every model file in `models/`.
pub mod models {
    include!(concat!(env!("OUT_DIR"), "/models.rs"));
}
