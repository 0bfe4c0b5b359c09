//! Whole-pipeline benchmark: what `pydy-gen --links N -o DIR` does, from nothing to a
//! written crate: Kane's method on the n-link cart pendulum, compilation of every
//! generated function (lowering, the Jacobians on the IR, every pass) and emission of the
//! crate (formatted Rust source) into a temporary directory, in a fresh context each
//! iteration. `compile` alone is benchmarked too, since it is what `eval` and the
//! interpreter pay. The targets (issue 11) on this 2-core machine: n = 50 under 1 s,
//! n = 100 under 5 s, n = 200 under 60 s. Large n and peak memory are measured one process
//! per n by `benches/pipeline_memory.sh` on the CLI (README, "Compiler scaling").
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pydy_codegen::expr::Context;
use pydy_codegen::systems::cart_pendulum;
use pydy_codegen::{CrateOptions, compile, write_crate};
use std::hint::black_box;

fn sizes() -> Vec<usize> {
    // `PYDY_BENCH_LINKS=20,100` picks the sizes; the default stops at 50 to keep a run short
    // (larger n: `benches/pipeline_memory.sh`).
    std::env::var("PYDY_BENCH_LINKS")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![10, 20, 50])
}

fn pipeline(c: &mut Criterion) {
    let mut g = c.benchmark_group("pipeline_cart_pendulum");
    g.sample_size(10);
    for n in sizes() {
        g.bench_with_input(BenchmarkId::new("compile", n), &n, |b, &n| {
            b.iter(|| {
                let mut ctx = Context::new();
                let eom = cart_pendulum(&mut ctx, black_box(n)).unwrap();
                black_box(compile(&mut ctx, &eom).unwrap());
            })
        });
        g.bench_with_input(BenchmarkId::new("write_crate", n), &n, |b, &n| {
            let tmp = tempfile::tempdir().unwrap();
            let options = CrateOptions {
                force: true,
                ..CrateOptions::default()
            };
            b.iter(|| {
                let mut ctx = Context::new();
                let eom = cart_pendulum(&mut ctx, black_box(n)).unwrap();
                let model = compile(&mut ctx, &eom).unwrap();
                let dir = tmp.path().join(format!("cart_pendulum_{n}"));
                black_box(write_crate(&dir, &model, &options).unwrap());
            })
        });
    }
    g.finish();
}

criterion_group!(benches, pipeline);
criterion_main!(benches);
