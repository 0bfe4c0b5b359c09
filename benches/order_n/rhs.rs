//! Criterion benchmark of the seed's `rhs`, order-n against dense, and of `rhs_jacobian_x`
//! at n = 50 against one `rhs` call, all in one run. Built and run by
//! `benches/order_n/run.sh`, which generates the crates `on_N` (`pydy-gen --rhs order-n`)
//! and `dense_N` (`--rhs dense`) this file names; not a target of the workspace.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

/// The state of the seed's benchmarks: cart at 0.1, links near upright, unit speeds.
fn state<const NX: usize>(nq: usize) -> [f64; NX] {
    let mut x = [0.0; NX];
    for (i, xi) in x.iter_mut().enumerate() {
        *xi = if i == 0 {
            0.1
        } else if i < nq {
            1.5 + 0.01 * i as f64
        } else {
            1.0
        };
    }
    x
}

macro_rules! bench_rhs {
    ($c:expr, $m:ident, $label:expr) => {{
        use $m as m;
        let p = m::DEFAULT_PARAMETERS;
        let x: [f64; m::NX] = state(m::NQ);
        let r = [0.25];
        $c.bench_function($label, |b| {
            b.iter(|| m::rhs(black_box(0.0), black_box(&x), black_box(&r), black_box(&p)))
        });
    }};
}

fn rhs(c: &mut Criterion) {
    include!(concat!(env!("OUT_DIR"), "/cases.rs"));
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    targets = rhs
}
criterion_main!(benches);
