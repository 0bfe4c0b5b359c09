//! Derive the n-link cart pendulum and report time and DAG sizes:
//! `cargo run --release -p pydy-codegen --example derive_stats -- 100`
//! (wrap in `/usr/bin/time -v` for peak memory).
use pydy_codegen::expr::Context;
use pydy_codegen::systems::cart_pendulum;
use std::time::Instant;

fn main() {
    let ns: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("link counts"))
        .collect();
    let ns = if ns.is_empty() {
        vec![5, 10, 20, 50, 100]
    } else {
        ns
    };
    for n in ns {
        let mut ctx = Context::new();
        let t0 = Instant::now();
        let eom = cart_pendulum(&mut ctx, n).expect("derivation");
        let dt = t0.elapsed();
        let mut roots = eom.mass_matrix_full.data.clone();
        roots.extend(&eom.forcing_full.data);
        println!(
            "n = {n:3}: derive {:9.3} ms, context nodes {:8}, DAG nodes of M_full+F_full {:8}",
            dt.as_secs_f64() * 1e3,
            ctx.len(),
            ctx.dag_size(&roots)
        );
    }
}
