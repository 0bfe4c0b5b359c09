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

/// The bundled, compiled `n`-link cart pendulum behind the runtime's [`System`] trait, if this
/// build has one (n = 1..8, 10, 20). Parameters are passed at run time, so it serves any
/// parameter values, not only the defaults it was generated with.
///
/// [`System`]: pydy_runtime::System
pub fn bundled_cart_pendulum(links: usize) -> Option<Box<dyn pydy_runtime::System>> {
    use models::*;
    Some(match links {
        1 => Box::new(cart_pendulum_1::Model::default()),
        2 => Box::new(cart_pendulum_2::Model::default()),
        3 => Box::new(cart_pendulum_3::Model::default()),
        4 => Box::new(cart_pendulum_4::Model::default()),
        5 => Box::new(cart_pendulum_5::Model::default()),
        6 => Box::new(cart_pendulum_6::Model::default()),
        7 => Box::new(cart_pendulum_7::Model::default()),
        8 => Box::new(cart_pendulum_8::Model::default()),
        10 => Box::new(cart_pendulum_10::Model::default()),
        20 => Box::new(cart_pendulum_20::Model::default()),
        _ => return None,
    })
}
