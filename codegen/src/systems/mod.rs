//! Ready-made systems built with the mechanics layer.

mod cart_pendulum;

pub use cart_pendulum::{MAX_LINKS, cart_pendulum, seed_parameters};
