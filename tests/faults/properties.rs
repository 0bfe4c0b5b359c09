//! A property: random (also hostile) parameters and states give a finite trajectory or a
//! typed error, never NaN.

use super::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => 1e-3f64..1.0,
        1 => prop::sample::select(vec![0.0, -0.0, -1e-3, -1.0, 1e-300, 1e300, f64::NAN, f64::INFINITY]),
    ]
}

/// Random (also hostile) masses, lengths, gravity, start and method: a finite trajectory or
/// a typed error with a state of the right length; never NaN in a result.
#[test]
fn random_runs_are_finite_or_typed_errors() {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(32u32);
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 16,
        ..Config::default()
    });
    let input = (
        1usize..=3,
        prop::collection::vec(value(), 8),
        prop::collection::vec(-3.0f64..3.0, 8),
        0usize..3,
        -1.0f64..1.0,
    );
    runner
        .run(&input, |(n, pv, xv, m, f)| {
            let sys = system(n);
            let p: Vec<f64> = pv[..sys.np()].to_vec();
            let x0: Vec<f64> = xv[..sys.nx()].to_vec();
            let sim = Simulation::linspace(0.0, 0.5, 6)
                .method(METHODS[m])
                .max_steps(20_000);
            match sim.run(sys.as_ref(), &p, &x0, ConstantInput(vec![f])) {
                Ok((traj, _)) => {
                    prop_assert!(
                        traj.x.iter().flatten().all(|v| v.is_finite()),
                        "NaN in a result: p = {p:?}, x0 = {x0:?}"
                    );
                    prop_assert!(p.iter().all(|v| v.is_finite()));
                }
                Err(e) => assert_typed_with_state(&e, sys.nx()),
            }
            Ok(())
        })
        .unwrap();
}
