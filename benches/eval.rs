//! Evaluation benchmarks of the bundled generated models: one `mass_matrix_full` +
//! `forcing_full`, and one `rhs` (with its inline Cholesky solve), for n = 1, 2, 5, 10, 20.
//! Every input goes through `std::hint::black_box`, so nothing is hoisted out of the loop.
//!
//! The C baseline (SymPy's joint `cse` printed as C with a Cholesky solve, what PyDy's Cython
//! backend compiles) is measured by `benches/compare/cbench.sh` in the same session.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

macro_rules! bench_model {
    ($c:expr, $m:ident, $n:expr) => {{
        use pydy::models::$m as m;
        let p = m::DEFAULT_PARAMETERS;
        let mut x = [0.0; m::NX];
        for (i, xi) in x.iter_mut().enumerate() {
            // q0 = 0.1, angles near upright, speeds 1 (the seed's start, perturbed)
            *xi = if i == 0 {
                0.1
            } else if i < m::NQ {
                1.5 + 0.01 * i as f64
            } else {
                1.0
            };
        }
        let r = [0.25];
        $c.bench_function(concat!("mass_matrix_full+forcing_full/", $n), |b| {
            b.iter(|| {
                let mm = m::mass_matrix_full(black_box(&x), black_box(&p));
                let ff =
                    m::forcing_full(black_box(&x), black_box(&r), black_box(0.0), black_box(&p));
                black_box((mm, ff))
            })
        });
        $c.bench_function(concat!("rhs/", $n), |b| {
            b.iter(|| {
                black_box(m::rhs(
                    black_box(0.0),
                    black_box(&x),
                    black_box(&r),
                    black_box(&p),
                ))
            })
        });
    }};
}

fn eval(c: &mut Criterion) {
    bench_model!(c, cart_pendulum_1, 1);
    bench_model!(c, cart_pendulum_2, 2);
    bench_model!(c, cart_pendulum_5, 5);
    bench_model!(c, cart_pendulum_10, 10);
    bench_model!(c, cart_pendulum_20, 20);
}

criterion_group!(benches, eval);
criterion_main!(benches);
