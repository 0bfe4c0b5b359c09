//! Ready-made systems, built as general model documents (`docs/model-format.md`), and the
//! `[system]` shorthands that stand for them (offered to the model reader by
//! `crate::load`).

pub mod cart_pendulum;

pub use cart_pendulum::{
    CartPendulumSpec, MAX_LINKS, cart_pendulum, seed_parameters,
    state_names as cart_pendulum_state_names,
};

use crate::model::Shorthand;

/// Every `[system]` shorthand, in the order an unknown kind's message lists them (the first
/// also reports a file whose kind none reads).
pub(crate) const SHORTHANDS: &[&dyn Shorthand] = &[&cart_pendulum::SHORTHAND];
