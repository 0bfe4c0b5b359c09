//! Benchmarks of the general models (issues 9 and 10):
//! - `derive+compile/NAME`: read, validate, derive (Kane) and compile to optimized IR each
//!   shipped model file, the first-use cost of a model that is not bundled (target: under
//!   20 ms for the small models);
//! - `bicycle/first_linearization`: the same for the Whipple bicycle plus one linearization
//!   through the IR interpreter, i.e. `pydy-gen linearize` on a bicycle that is not bundled
//!   (target: under 1 s; SymPy's `Linearizer` takes minutes);
//! - `bicycle/linearize`: one linearization from the generated code at 5 m/s: Newton for the
//!   pitch, the linear solve for the dependent speeds, the Jacobians and the reduction
//!   (target: under 100 µs);
//! - `bicycle/sweep_1001`: Meijaard's Fig. 3, 1001 speeds in [0, 10] m/s with the stable
//!   range's ends refined to 1e-12 (target: under 0.5 s).

use criterion::{Criterion, criterion_group, criterion_main};
use pydy::analysis;
use pydy::codegen::expr::Context;
use pydy::codegen::model::Model;
use std::hint::black_box;
use std::time::Duration;

const SMALL: [&str; 13] = [
    "one_dof",
    "two_dof",
    "pendulum",
    "rolling_disc",
    "parallel_axis",
    "double_pendulum_spring_damper",
    "multi_mass_spring_damper",
    "gimbal_zxy",
    "cart_pendulum_2_general",
    "rolling_disc_dependent",
    "rolling_disc_nonminimal",
    "four_bar",
    "two_wheeled_cart_incline",
];

fn text(name: &str) -> String {
    std::fs::read_to_string(format!("models/{name}.toml")).expect("a shipped model")
}

fn derive_compile(text: &str) -> pydy::codegen::CompiledModel {
    let m = Model::from_str(text, "bench.toml").unwrap();
    let mut ctx = Context::new();
    let eom = m.derive(&mut ctx).unwrap();
    pydy::codegen::compile(&mut ctx, &eom).unwrap()
}

fn small_models(c: &mut Criterion) {
    let mut g = c.benchmark_group("derive+compile");
    g.sample_size(20).measurement_time(Duration::from_secs(3));
    for name in SMALL {
        let t = text(name);
        g.bench_function(name, |b| b.iter(|| derive_compile(black_box(&t))));
    }
    g.finish();
}

fn bicycle(c: &mut Criterion) {
    let t = text("whipple_bicycle");
    let mut model = Model::from_str(&t, "whipple_bicycle.toml").unwrap();
    model.set_parameter("v", 5.0).unwrap();
    let sys = pydy::models::whipple_bicycle::Model::default();
    let mut g = c.benchmark_group("bicycle");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    g.bench_function("first_linearization", |b| {
        b.iter(|| {
            let compiled = derive_compile(black_box(&t));
            let sys = pydy::InterpretedModel::new(compiled);
            analysis::linearize_at_op(&model, &sys).unwrap()
        })
    });
    g.bench_function("linearize", |b| {
        b.iter(|| analysis::linearize_at_op(black_box(&model), &sys).unwrap())
    });
    let speeds: Vec<f64> = (0..1001).map(|i| i as f64 * 0.01).collect();
    g.bench_function("sweep_1001", |b| {
        b.iter(|| {
            let s = analysis::sweep(&model, &sys, "v", black_box(&speeds)).unwrap();
            assert_eq!(s.stable.len(), 1);
            s
        })
    });
    g.finish();
}

criterion_group!(benches, small_models, bicycle);
criterion_main!(benches);
