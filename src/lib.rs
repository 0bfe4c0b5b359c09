//! # pydy
//!
//! Facade of pydy-rs: re-exports [`pydy_codegen`] (derive and generate) and [`pydy_runtime`]
//! (simulate, linearize, control), and hosts the `pydy-gen` command-line tool.
#![forbid(unsafe_code)]

pub mod analysis;
pub mod driven;
pub mod events;
mod interpreted;
pub mod plant;

pub use interpreted::InterpretedModel;
pub use plant::{Plant, PlantError};
pub use pydy_codegen as codegen;
pub use pydy_runtime as runtime;

// What `pydy-gen` (which imports only this crate) and most users need, under one roof.
pub use pydy_codegen::fsutil;
pub use pydy_codegen::model::{
    EventDirection, ExtraEvent, Limits, MAX_POINTS, Model, ModelError, SweepSpec, line_column,
    one_line, parse_sweep, quote, sanitize,
};
/// The seed, the n-link cart pendulum (`--links N`): its model, name and `links` limits.
pub use pydy_codegen::systems::cart_pendulum;
pub use pydy_codegen::systems::cart_pendulum::{DEFAULT_MAX_LINKS, MAX_LINKS};
pub use pydy_runtime::sim::EventHit;
pub use pydy_runtime::{System, Trajectory, fault, ode, viz};

/// Expressions and the equations of motion: what `pydy-gen eom` prints.
pub mod expr {
    pub use pydy_codegen::expr::{Context, ExprId, Matrix, Node, SharedPrint, Style};
    pub use pydy_codegen::mechanics::EquationsOfMotion;
}

/// Compiling the equations to IR and writing them as crates: what `pydy-gen -o DIR`,
/// `eval` and `stats` run.
pub mod generate {
    pub use pydy_codegen::MARKER;
    pub use pydy_codegen::parse_functions;
    pub use pydy_codegen::{
        CodegenError, CompiledModel, CrateOptions, FnKind, PythonOptions, RhsChoice, compile,
        compile_only, compile_only_choosing, compile_subset_choosing, write_crate,
        write_python_crate,
    };
}

/// The README's Rust examples, compiled (and run, where they can) as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// Models generated at build time by `build.rs` with [`pydy_codegen::Build`]: each module is
/// the generated-code contract (the README's "Generated code"; constants, `mass_matrix` … `rhs`,
/// `total_energy`) plus a unit struct implementing [`pydy_runtime::System`]. Bundled: the
/// seed's n-link cart pendulums `cart_pendulum_1` … `cart_pendulum_8`, `cart_pendulum_10`,
/// `cart_pendulum_20`, and every model file in `models/`.
pub mod models {
    include!(concat!(env!("OUT_DIR"), "/models.rs"));
}

/// One bundled model: compiled code for one model structure.
pub struct Bundled {
    /// The module under [`models`].
    pub name: &'static str,
    /// Its [`Model::structure_key`](pydy_codegen::model::Model::structure_key).
    pub structure: &'static str,
    /// A new instance behind the runtime's [`System`] trait.
    pub new: fn() -> Box<dyn pydy_runtime::System + Send>,
}

mod bundled_index {
    include!(concat!(env!("OUT_DIR"), "/bundled.rs"));
}

pub use bundled_index::BUNDLED;

/// The bundled compiled code for `model`'s structure, if this build has it. Parameters,
/// inputs and states are passed at run time, so it serves any model with the same
/// [`Model::structure_key`](pydy_codegen::model::Model::structure_key): a shipped model
/// file with other parameter values or another operating point, a shorthand cart pendulum.
pub fn bundled(model: &pydy_codegen::model::Model) -> Option<Box<dyn pydy_runtime::System + Send>> {
    bundled_code(model).map(|b| (b.new)())
}

/// The entry of [`BUNDLED`] with `model`'s structure, if this build has one.
pub fn bundled_code(model: &pydy_codegen::model::Model) -> Option<&'static Bundled> {
    let key = model.structure_key();
    BUNDLED.iter().find(|b| b.structure == key)
}

/// The bundled compiled code of the module `name` under [`models`] behind the runtime's
/// [`System`] trait, if this build has it (e.g. the seed's
/// `pydy::bundled_named(&pydy::codegen::systems::cart_pendulum::name(5))`). Parameters are
/// passed at run time, so it serves any parameter values, not only the defaults it was
/// generated with.
///
/// [`System`]: pydy_runtime::System
pub fn bundled_named(name: &str) -> Option<Box<dyn pydy_runtime::System + Send>> {
    BUNDLED.iter().find(|b| b.name == name).map(|b| (b.new)())
}
