//! The seed notebook through the library API, in one program:
//! derive (Kane's method) → generate (IR + Rust source) → simulate the open loop →
//! linearize + LQR → simulate the balanced closed loop.
//!
//! ```sh
//! cargo run --release --example seed_workflow            # n = 5, prints a summary
//! cargo run --release --example seed_workflow -- 3       # another n
//! cargo run --release --example seed_workflow -- 5 docs  # also write the README pictures
//! ```
//! The simulations run the IR interpreter on the freshly derived equations (no build step);
//! `pydy::bundled_named(&pydy::codegen::systems::cart_pendulum::name(n))` gives the compiled code of the same equations.

use nalgebra::DMatrix;
use pydy::InterpretedModel;
use pydy::codegen::expr::Context;
use pydy::codegen::{EmitOptions, compile, emit};
use pydy::runtime::ode::Method;
use pydy::runtime::scenario::{self, StateWeight};
use pydy::runtime::sim::Simulation;
use pydy::runtime::viz::{PointGeometry, ViewPlane, Visual, animate, plot};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(Ok(5), |s| s.parse())?;
    let pictures = args.next();

    // 1. Derive the equations of motion with Kane's method.
    let t0 = Instant::now();
    let mut ctx = Context::new();
    let model = pydy::codegen::systems::cart_pendulum::model(n);
    let eom = model.derive(&mut ctx)?;
    println!(
        "derived the {n}-link cart pendulum in {:.2} ms ({} DAG nodes)",
        t0.elapsed().as_secs_f64() * 1e3,
        ctx.len()
    );

    // 2. Generate optimized code: the IR (shared by the interpreter and the emitter) and Rust.
    let t1 = Instant::now();
    let compiled = compile(&mut ctx, &eom)?;
    let source = emit(&compiled, &EmitOptions::default())?;
    let joint = compiled
        .joint_full
        .stats
        .last()
        .map(|s| s.counts.total())
        .unwrap_or(0);
    println!(
        "generated {} lines of Rust in {:.1} ms; mass_matrix_full + forcing_full cost {joint} operations",
        source.lines().count(),
        t1.elapsed().as_secs_f64() * 1e3
    );
    let sys = InterpretedModel::new(compiled);
    let p = eom.default_params.clone();

    // 3. The open loop: released from upright with small speeds, it falls.
    let open = scenario::open_loop(
        &sys,
        &p,
        &model.initial_state(false),
        &Simulation::linspace(0.0, 10.0, 1000)
            .method(Method::Dopri5)
            .tolerances(1e-10, 1e-10),
    )?;
    println!(
        "open loop: {} steps, energy drift {:.1e} (relative)",
        open.stats.steps,
        open.energy_drift.unwrap_or(f64::NAN)
    );

    // 4. Linearize about upright, check controllability, design the LQR gain (Q = ones, R = 1).
    let op = model.operating_point();
    let x_eq: Vec<f64> = op.q.iter().chain(&op.u).copied().collect();
    let r = DMatrix::from_element(1, 1, 1.0);
    let design = scenario::design_lqr(&sys, &p, &x_eq, &[0.0], &StateWeight::Ones, &r)?;
    println!(
        "controllable: {} (staircase rank {} of {}); Riccati residual {:.1e}",
        design.controllability.controllable,
        design.controllability.rank,
        design.controllability.n,
        design.lqr.residual
    );
    println!("K = {:.4?}", design.gain_rows()[0]);

    // 5. The closed loop balances all n links.
    let t5 = Instant::now();
    let sim = Simulation::linspace(0.0, 10.0, 1000)
        .method(Method::Radau5)
        .tolerances(1e-8, 1e-10);
    let (traj, stats) = scenario::closed_loop(&sys, &p, &design, &model.initial_state(true), &sim)?;
    let last = traj.x.last().unwrap();
    let dev = last
        .iter()
        .zip(&x_eq)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    println!(
        "closed loop (interpreted): {} steps, {} rhs evaluations, {:.1} ms; max |x(10) − x_eq| = {dev:.1e}",
        stats.steps,
        stats.rhs_evals,
        t5.elapsed().as_secs_f64() * 1e3
    );

    if let Some(dir) = pictures {
        let dir = std::path::Path::new(&dir);
        let lengths: Vec<f64> = (0..n).map(|_| 1.0 / n as f64).collect();
        // The cart P0 (a box) and the bobs Pi = P(i-1) + l (cos qi, sin qi, 0), in the xy plane.
        let geometry = PointGeometry {
            visual: Visual {
                points: (0..=n).map(|i| format!("P{i}")).collect(),
                chains: vec![(0..=n).collect()],
                boxes: vec![0],
                view: Some(ViewPlane::Xy),
                ..Visual::default()
            },
            nq: Some(n + 1),
            positions: |x: &[f64], out: &mut [[f64; 3]]| {
                out[0] = [x[0], 0.0, 0.0];
                for (i, l) in lengths.iter().enumerate() {
                    let p = out[i];
                    out[i + 1] = [p[0] + l * x[i + 1].cos(), p[1] + l * x[i + 1].sin(), 0.0];
                }
            },
        };
        let opts = plot::PlotOptions {
            title: format!("{n}-link cart pendulum balanced by LQR"),
            ..Default::default()
        };
        plot::write_state_plot(dir.join(format!("states_{n}.png")), &traj, &opts)?;
        let scene = animate::animation_scene(&traj, &geometry, 30.0)?;
        // A frame early in the recovery, when the links are visibly bent.
        let k = scene.frames.iter().position(|f| f.t >= 0.5).unwrap_or(0);
        animate::write_frame_png(
            dir.join(format!("balanced_{n}.png")),
            &scene,
            k,
            &animate::AnimationOptions::default(),
        )?;
        println!(
            "wrote {}/states_{n}.png and {}/balanced_{n}.png",
            dir.display(),
            dir.display()
        );
    }
    Ok(())
}
