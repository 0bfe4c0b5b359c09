//! The seed's closed loop end to end (LQR gain given, 10 s, 1000 output points) with the
//! generated n = 5 code, at rtol 1e-8 and 1e-12, for each integrator that can do it; and
//! the LQR design (linearize + controllability + CARE) for n = 5 and n = 20.
//!
//! Baselines measured on this machine: SciPy's `odeint` with the seed's lambdify rhs takes
//! 0.4 s of CPU at its default tolerance and 3.2 s at 1e-12 (31 528 rhs evaluations).
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::DMatrix;
use pydy::runtime::ode::Method;
use pydy::runtime::scenario::{StateWeight, closed_loop, design_lqr};
use pydy::runtime::sim::Simulation;
use std::hint::black_box;

/// The seed model's operating point (upright), from its model file.
fn equilibrium(n: usize) -> Vec<f64> {
    let op = pydy::codegen::systems::cart_pendulum::model(n).operating_point();
    op.q.into_iter().chain(op.u).collect()
}

fn seed_closed_loop(c: &mut Criterion) {
    let n = 5;
    let sys = pydy::bundled_named(&pydy::codegen::systems::cart_pendulum::name(n)).unwrap();
    let p = pydy::codegen::systems::seed_parameters(n);
    let x_eq = equilibrium(n);
    let r = DMatrix::from_element(1, 1, 1.0);
    let d = design_lqr(sys.as_ref(), &p, &x_eq, &[0.0], &StateWeight::Ones, &r).unwrap();
    let x0 = pydy::codegen::systems::cart_pendulum::model(n).initial_state(true);
    let mut g = c.benchmark_group("seed_closed_loop_n5");
    g.sample_size(10);
    for (name, method) in [("radau5", Method::Radau5), ("dopri5", Method::Dopri5)] {
        for tol in [1e-8, 1e-12] {
            let sim = Simulation::linspace(0.0, 10.0, 1000)
                .method(method)
                .tolerances(tol, tol * 1e-2)
                .max_steps(10_000_000);
            g.bench_with_input(BenchmarkId::new(name, tol), &sim, |b, sim| {
                b.iter(|| {
                    black_box(closed_loop(sys.as_ref(), &p, &d, black_box(&x0), sim).unwrap())
                })
            });
        }
    }
    g.finish();
}

fn lqr_design(c: &mut Criterion) {
    let mut g = c.benchmark_group("lqr_design");
    g.sample_size(10);
    for n in [5usize, 20] {
        let sys = pydy::bundled_named(&pydy::codegen::systems::cart_pendulum::name(n)).unwrap();
        let p = pydy::codegen::systems::seed_parameters(n);
        let x_eq = equilibrium(n);
        let r = DMatrix::from_element(1, 1, 1.0);
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                // Q = identity; at n = 20 the Riccati equation is so badly conditioned that the design
                // may be refused as inaccurate; the benchmark times the attempt either way.
                let _ = black_box(design_lqr(
                    sys.as_ref(),
                    &p,
                    &x_eq,
                    &[0.0],
                    &StateWeight::Identity,
                    &r,
                ));
            })
        });
    }
    g.finish();
}

criterion_group!(benches, seed_closed_loop, lqr_design);
criterion_main!(benches);
