//! Ready-made systems, written as general models (`docs/model-format.md`).

mod cart_pendulum;

pub use cart_pendulum::{
    CartPendulumSpec, MAX_LINKS, cart_pendulum, document as cart_pendulum_document,
    seed_parameters, state_names as cart_pendulum_state_names,
};
