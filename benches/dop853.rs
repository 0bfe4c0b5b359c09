//! DOP853 against Dopri5 at tight tolerance (rtol = atol = 1e-10, the CLI's open-loop
//! tolerance): the seed's open loop from its model start over 10 s with 1000 output points,
//! with the bundled compiled code at n = 5 and n = 20. The evaluation counts of both methods
//! are printed once before timing (they do not depend on the machine); criterion times
//! each run, the two methods in the same process and group, so they share a baseline.
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use pydy::runtime::ode::Method;
use pydy::runtime::scenario::open_loop;
use pydy::runtime::sim::Simulation;
use std::hint::black_box;

fn dop853_vs_dopri5(c: &mut Criterion) {
    let mut g = c.benchmark_group("open_loop_rtol_1e-10");
    g.sample_size(10);
    for n in [5usize, 20] {
        let sys = pydy::bundled_named(&pydy::codegen::systems::cart_pendulum::name(n))
            .expect("bundled seed");
        let model = pydy::codegen::systems::cart_pendulum::model(n);
        let p = model.parameters();
        let x0 = model.initial_state(false);
        for (name, method) in [("dopri5", Method::Dopri5), ("dop853", Method::Dop853)] {
            let sim = Simulation::linspace(0.0, 10.0, 1000)
                .method(method)
                .tolerances(1e-10, 1e-10)
                .max_steps(10_000_000);
            let run = open_loop(sys.as_ref(), &p, &x0, &sim).expect("simulates");
            eprintln!(
                "n = {n}, {name}: {} rhs evaluations, {} steps, {} rejected, energy drift {:.2e}",
                run.stats.rhs_evals,
                run.stats.steps,
                run.stats.rejected,
                run.energy_drift.unwrap_or(f64::NAN)
            );
            g.bench_with_input(BenchmarkId::new(name, n), &sim, |b, sim| {
                b.iter(|| black_box(open_loop(sys.as_ref(), &p, black_box(&x0), sim).unwrap()))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, dop853_vs_dopri5);
criterion_main!(benches);
