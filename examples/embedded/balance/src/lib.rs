//! The LQR balance loop of the 2-link cart pendulum as a microcontroller would run it:
//! `#![no_std]`, no allocator, the model's math from `libm` (through the generated crate).
//!
//! Every control period `dt` the controller samples the state, computes
//! `r = R_EQ + K (X_EQ − x)` ([`gain::control`]) and holds it while the plant advances one
//! classical RK4 step (`cart_pendulum_2::step_rk4`): a zero-order-hold digital controller.
#![no_std]
#![forbid(unsafe_code)]

pub mod gain;

pub use cart_pendulum_2 as model;

use model::NX;

/// The outcome of a closed-loop run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Run {
    /// The final state.
    pub x: [f64; NX],
    /// The largest `|x_i − X_EQ_i|` over the last tenth of the run.
    pub final_deviation: f64,
    /// The largest `|r|` applied.
    pub max_input: f64,
}

/// Run the loop from `x0` for `steps` periods of `dt` seconds.
pub fn balance(x0: [f64; NX], dt: f64, steps: usize) -> Run {
    let p = model::DEFAULT_PARAMETERS;
    let mut x = x0;
    let mut final_deviation = 0.0_f64;
    let mut max_input = 0.0_f64;
    for k in 0..steps {
        let r = gain::control(&x);
        max_input = max_input.max(r[0].abs());
        model::step_rk4(k as f64 * dt, &mut x, &r, dt, &p);
        if 10 * k >= 9 * steps {
            for (xi, x0) in x.iter().zip(&gain::X_EQ) {
                final_deviation = final_deviation.max((xi - x0).abs());
            }
        }
    }
    Run {
        x,
        final_deviation,
        max_input,
    }
}
