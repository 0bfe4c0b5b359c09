//! # pydy-codegen
//!
//! The compiler half of pydy-rs: a hash-consed symbolic core ([`expr`]), a SymPy-style
//! mechanics layer with Kane's method ([`mechanics`]), the model files ([`model`]) and the
//! ready-made systems ([`systems`]), SymPy's own matrices as a second front end
//! ([`sympy_dag`]), the straight-line IR that every generated function is compiled to
//! ([`ir`]), and the targets that write it as Rust: a module ([`emit()`], [`Build`]), a
//! crate ([`write_crate`]) or a Python extension ([`write_python_crate`]). See
//! `ARCHITECTURE.md`.
//!
//! The public face is this page: the five modules above, which users program against, and
//! the items re-exported here from the internal stages (compiling, the generated-code
//! contract, emitting, the targets), which stay private.
//!
//! This crate is a build-dependency of anything that generates code, so it stays light:
//! no linear-algebra or plotting crates.
#![forbid(unsafe_code)]

mod compile;
mod contract;
mod emit;
mod error;
pub mod expr;
mod ident;
pub mod ir;
mod load;
pub mod mechanics;
pub mod model;
mod outputs;
mod par;
mod solve;
pub mod sympy_dag;
pub mod systems;
mod targets;

/// Atomic writes (temporary sibling, fsync, rename), shared with pydy-runtime: the
/// `pydy-fsutil` crate.
pub use pydy_fsutil as fsutil;

// Compiling equations of motion: one optimized IR program per generated function.
pub use compile::{
    CompiledModel, Function, RhsChoice, Scratch, Subset, compile, compile_observed, compile_only,
    compile_only_choosing, compile_only_with_rhs, compile_subset, compile_subset_choosing,
};
// The generated-code contract: the functions, their arguments and shapes, and the solves.
pub use contract::subset::parse_functions;
pub use contract::{
    Arg, Dim, EMBED_MIN_SPEEDS, FnKind, LDLT_KERNEL_MIN_SPEEDS, ORDER_N_MIN_SPEEDS, Presence,
    RhsSolve, Shape, Sizes,
};
// The Rust emitter.
pub use emit::{EmitOptions, RuntimeImpl, Target, emit, gain_module};
pub use error::CodegenError;
// The contract's matrices on the expression DAG.
pub use outputs::{ConstraintOutputs, Outputs, derive_outputs};
// The targets: build scripts, standalone crates, Python extension crates.
pub use targets::{
    Build, CrateOptions, MARKER, MODEL_FILES_SUPPORTED, PythonOptions, RuntimeDependency,
    from_model_file, is_generated_crate, write_crate, write_crate_from_equations, write_if_changed,
    write_python_crate,
};
