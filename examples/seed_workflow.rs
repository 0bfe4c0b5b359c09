//! The seed notebook through the library API, in one program:
//! derive (Kane's method) → generate (IR + Rust source) → simulate the open loop →
//! linearize + LQR → simulate the balanced closed loop.
//!
//! ```sh
//! cargo run --release --example seed_workflow            # n = 5, prints a summary
//! cargo run --release --example seed_workflow -- 3       # another n
//! cargo run --release --example seed_workflow -- 5 docs  # also write the README pictures
//! ```
//! The runs go through [`pydy::Plant`], the layer `pydy-gen` runs on: the bundled compiled
//! code of the same equations when this build has it (n = 1..8, 10, 20), else the IR
//! interpreter on the freshly derived equations (no build step).

use pydy::Plant;
use pydy::codegen::expr::Context;
use pydy::codegen::{EmitOptions, compile, emit};
use pydy::plant::RunOptions;
use pydy::viz::{animate, plot};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(Ok(5), |s| s.parse())?;
    let pictures = args.next();

    // 1. Derive the equations of motion with Kane's method.
    let t0 = Instant::now();
    let mut ctx = Context::new();
    let model = pydy::cart_pendulum::model(n);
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
    let plant = Plant::new(model)?;
    let code = plant.bundled().unwrap_or("the IR interpreter");
    // The model's [simulation] span: t ∈ [0, 10] s, 1000 output times.
    let sim = &plant.model().simulation;
    let span = RunOptions::new(sim.t_end, sim.points);

    // 3. The open loop: released from upright with small speeds, it falls.
    let open = plant.open_loop(&span)?;
    println!(
        "open loop ({code}): {} steps, energy drift {:.1e} (relative)",
        open.stats.steps,
        open.energy_drift.unwrap_or(f64::NAN)
    );

    // 4. Linearize about upright, check controllability, design the LQR gain (Q = ones, R = 1).
    let design = plant.design_lqr()?;
    let d = &design.lqr;
    println!(
        "controllable: {} (staircase rank {} of {}); Riccati residual {:.1e}",
        d.controllability.controllable, d.controllability.rank, d.controllability.n, d.lqr.residual
    );
    println!("K = {:.4?}", d.gain_rows()[0]);

    // 5. The closed loop balances all n links.
    let t5 = Instant::now();
    let closed = plant.closed_loop(&design, &span)?;
    let (traj, stats) = (&closed.trajectory, &closed.stats);
    let last = traj.x.last().ok_or("an empty trajectory")?;
    let dev = last
        .iter()
        .zip(&d.x_eq)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    println!(
        "closed loop ({code}): {} steps, {} rhs evaluations, {:.1} ms; max |x(10) − x_eq| = {dev:.1e}",
        stats.steps,
        stats.rhs_evals,
        t5.elapsed().as_secs_f64() * 1e3
    );

    if let Some(dir) = pictures {
        let dir = std::path::Path::new(&dir);
        let opts = plot::PlotOptions {
            title: format!("{n}-link cart pendulum balanced by LQR"),
            ..Default::default()
        };
        plot::write_state_plot(dir.join(format!("states_{n}.png")), traj, &opts)?;
        // The model's own drawing (the cart and the links), as `pydy-gen simulate --animate`.
        let scene = animate::animation_scene(traj, &plant.scene(), 30.0)?;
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
