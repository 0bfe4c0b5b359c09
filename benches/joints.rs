//! Benchmarks of the joint and actuator models (issue 19): `joints/derive+compile/NAME`
//! reads each shipped joint model (the expansion of its joints and actuators included),
//! validates, derives (Kane) and compiles it to optimized IR, the first-use cost of a model
//! that is not bundled (target: under 20 ms each). `joints/derive+compile/baseline_*` does
//! the same for the second-version files of the same mechanisms (the seed's two-link cart
//! pendulum, the hand-written four-bar), measured in the same run.

use criterion::{Criterion, criterion_group, criterion_main};
use pydy::codegen::expr::Context;
use pydy::codegen::model::Model;
use std::hint::black_box;
use std::time::Duration;

const JOINT_MODELS: [&str; 10] = [
    "cart_pendulum_joints",
    "system_cart_pendulum",
    "joints_double_pendulum",
    "joints_four_bar",
    "joints_chaos_pendulum",
    "joints_spherical_pendulum",
    "joints_planar_puck",
    "joints_welded_pendulum",
    "joints_spring_damper",
    "joints_cylindrical_collar",
];

const BASELINES: [&str; 2] = ["cart_pendulum_2_general", "four_bar"];

fn text(name: &str) -> String {
    std::fs::read_to_string(format!("models/{name}.toml")).expect("a shipped model")
}

fn derive_compile(text: &str) -> pydy::codegen::CompiledModel {
    let m = Model::from_str(text, "bench.toml").unwrap();
    let mut ctx = Context::new();
    let eom = m.derive(&mut ctx).unwrap();
    pydy::codegen::compile(&mut ctx, &eom).unwrap()
}

fn joint_models(c: &mut Criterion) {
    let mut g = c.benchmark_group("joints/derive+compile");
    g.sample_size(20).measurement_time(Duration::from_secs(3));
    for name in JOINT_MODELS {
        let t = text(name);
        g.bench_function(name, |b| b.iter(|| derive_compile(black_box(&t))));
    }
    for name in BASELINES {
        let t = text(name);
        g.bench_function(format!("baseline_{name}"), |b| {
            b.iter(|| derive_compile(black_box(&t)))
        });
    }
    g.finish();
}

criterion_group!(benches, joint_models);
criterion_main!(benches);
