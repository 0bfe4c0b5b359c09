//! Derivation benchmark: Kane's method on the n-link cart pendulum, from nothing to
//! `M`, `f`, `M_full`, `F_full` (and the energies), in a fresh context each iteration.
//! SymPy 1.14 needs about 1 s for `kanes_equations` alone at n = 10 on this machine.
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pydy_codegen::expr::Context;
use pydy_codegen::systems::cart_pendulum;
use std::hint::black_box;

fn derive(c: &mut Criterion) {
    let mut g = c.benchmark_group("derive_cart_pendulum");
    g.sample_size(10);
    for n in [5usize, 10, 20, 50, 100] {
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter(|| {
                let mut ctx = Context::new();
                black_box(cart_pendulum(&mut ctx, black_box(n)).unwrap());
            })
        });
    }
    g.finish();
}

criterion_group!(benches, derive);
criterion_main!(benches);
