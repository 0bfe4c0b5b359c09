//! Simulating constrained models keeps them on the constraint manifold: 10 s of the
//! non-minimal rolling disc (one configuration and three velocity constraints) and of the
//! Whipple bicycle at 5 m/s, with projection after every accepted step (the default), keep
//! both residuals below 1e-10 at every output, checked here independently of the
//! simulator's own statistics; without projection the drift is printed for comparison (it
//! grows with the integration error and is not asserted).

use pydy::InterpretedModel;
use pydy::codegen::expr::Context;
use pydy::codegen::model::Model;
use pydy::runtime::System;
use pydy::runtime::constraints::{Consistency, make_consistent, residuals};
use pydy::runtime::sim::Simulation;
use std::path::Path;

fn system(stem: &str, params: &[(&str, f64)]) -> (Model, InterpretedModel) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("models/{stem}.toml"));
    let mut model = Model::from_file(path).unwrap();
    for (n, v) in params {
        model.set_parameter(n, *v).unwrap();
    }
    let mut ctx = Context::new();
    let eom = model.derive(&mut ctx).unwrap();
    let compiled = pydy::codegen::compile(&mut ctx, &eom).unwrap();
    (model, InterpretedModel::new(compiled))
}

/// Worst residuals over the trajectory, and the simulator's projection record.
fn drift(
    stem: &str,
    params: &[(&str, f64)],
    project: bool,
) -> ((f64, f64), Option<pydy::runtime::ode::Projection>) {
    let (model, sys) = system(stem, params);
    let p = model.parameters();
    let mut x0 = model.initial_state(false);
    let r = vec![0.0; sys.nr()];
    make_consistent(&sys, &mut x0, &r, 0.0, &p, &Consistency::default()).unwrap();
    let sim = Simulation::linspace(0.0, 10.0, 201)
        .tolerances(1e-8, 1e-10)
        .projection(project);
    let (traj, stats) = sim.run_open_loop(&sys, &p, &x0, &r).unwrap();
    let worst = traj.x.iter().fold((0.0f64, 0.0f64), |m, x| {
        let (c, v) = residuals(&sys, x, &r, 0.0, &p);
        (m.0.max(c), m.1.max(v))
    });
    (worst, stats.projection)
}

fn check(stem: &str, params: &[(&str, f64)]) {
    let (free, none) = drift(stem, params, false);
    assert!(
        none.is_none(),
        "{stem}: no projection record without projection"
    );
    let (kept, rec) = drift(stem, params, true);
    let rec = rec.expect("projection record");
    eprintln!(
        "{stem}: max residuals over 10 s without projection: configuration {:.2e}, velocity \
         {:.2e}; with projection: {:.2e}, {:.2e} ({} projections, worst before {:.2e}/{:.2e})",
        free.0, free.1, kept.0, kept.1, rec.count, rec.max_before[0], rec.max_before[1]
    );
    assert!(
        kept.0 < 1e-10 && kept.1 < 1e-10,
        "{stem}: drift {kept:?} with projection"
    );
    assert_eq!(rec.failures, 0, "{stem}: failed projections");
    assert!(rec.count > 10, "{stem}: projections made: {}", rec.count);
}

#[test]
fn rolling_disc_stays_on_its_constraints() {
    check("rolling_disc_nonminimal", &[]);
}

#[test]
fn bicycle_at_5_m_s_stays_on_its_constraints() {
    check("whipple_bicycle", &[("v", 5.0)]);
}
