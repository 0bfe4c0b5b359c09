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
/// `total_energy`) plus a unit struct implementing [`pydy_runtime::System`].
pub mod models {
    /// The seed's 1-link cart pendulum (seed parameters as defaults).
    pub mod cart_pendulum_1 {
        include!(concat!(env!("OUT_DIR"), "/cart_pendulum_1.rs"));
    }
    /// The seed's 2-link cart pendulum (seed parameters as defaults).
    pub mod cart_pendulum_2 {
        include!(concat!(env!("OUT_DIR"), "/cart_pendulum_2.rs"));
    }
    /// The seed's 3-link cart pendulum (seed parameters as defaults).
    pub mod cart_pendulum_3 {
        include!(concat!(env!("OUT_DIR"), "/cart_pendulum_3.rs"));
    }
    /// The seed's 4-link cart pendulum (seed parameters as defaults).
    pub mod cart_pendulum_4 {
        include!(concat!(env!("OUT_DIR"), "/cart_pendulum_4.rs"));
    }
    /// The seed's 5-link cart pendulum (seed parameters as defaults).
    pub mod cart_pendulum_5 {
        include!(concat!(env!("OUT_DIR"), "/cart_pendulum_5.rs"));
    }
    /// The seed's 6-link cart pendulum (seed parameters as defaults).
    pub mod cart_pendulum_6 {
        include!(concat!(env!("OUT_DIR"), "/cart_pendulum_6.rs"));
    }
    /// The seed's 7-link cart pendulum (seed parameters as defaults).
    pub mod cart_pendulum_7 {
        include!(concat!(env!("OUT_DIR"), "/cart_pendulum_7.rs"));
    }
    /// The seed's 8-link cart pendulum (seed parameters as defaults).
    pub mod cart_pendulum_8 {
        include!(concat!(env!("OUT_DIR"), "/cart_pendulum_8.rs"));
    }
    /// The seed's 10-link cart pendulum (seed parameters as defaults).
    pub mod cart_pendulum_10 {
        include!(concat!(env!("OUT_DIR"), "/cart_pendulum_10.rs"));
    }
    /// The seed's 20-link cart pendulum (seed parameters as defaults).
    pub mod cart_pendulum_20 {
        include!(concat!(env!("OUT_DIR"), "/cart_pendulum_20.rs"));
    }
}
