//! Host harness: run the balance loop from a tilted start and print the result as lines
//! `key value` (values as Rust debug output); exit 1 if the pendulum does not settle.

use embedded_balance::{balance, gain, model};

fn main() {
    // Tilted by 0.1 rad and 0.05 rad from upright, at rest.
    let mut x0 = gain::X_EQ;
    x0[1] += 0.1;
    x0[2] -= 0.05;
    let (dt, steps) = (1e-3, 10_000);
    let run = balance(x0, dt, steps);
    println!("final_state {:?}", run.x);
    println!("final_deviation {:?}", run.final_deviation);
    println!("max_input {:?}", run.max_input);
    // Values for the std comparison: rhs and one RK4 step at the start.
    let p = model::DEFAULT_PARAMETERS;
    let r = gain::control(&x0);
    println!("input {:?}", r);
    println!("rhs {:?}", model::rhs(0.0, &x0, &r, &p));
    let mut x = x0;
    model::step_rk4(0.0, &mut x, &r, dt, &p);
    println!("step {:?}", x);
    let balanced = run.final_deviation < 1e-3;
    println!("balanced {balanced}");
    std::process::exit(if balanced { 0 } else { 1 });
}
